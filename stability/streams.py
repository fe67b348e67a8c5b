"""Seeded random streams of a batch: one independent family of streams per run.

Run ``r`` of a batch draws only from ``numpy.random.default_rng`` generators seeded by its
own seed, in the same order whatever the batch size, so the same seed gives the same bytes
alone or in a batch. Draws are generated in chunks to keep the per-run Python loop off the
per-step path.
"""

from __future__ import annotations

import numpy as np

CHUNK = 64


class RunStreams:
    """Initial-state, noise and following-rule streams for the runs of a batch."""

    def __init__(self, seeds: list[int], n_uavs: int) -> None:
        self.seeds = list(seeds)
        self.n = n_uavs
        children = [np.random.SeedSequence(s).spawn(3) for s in self.seeds]
        self.init = [np.random.default_rng(c[0]) for c in children]
        self._noise = [np.random.default_rng(c[1]) for c in children]
        self._follow = [np.random.default_rng(c[2]) for c in children]
        self._noise_buf = np.zeros((0, len(self.seeds), self.n, 3))
        self._noise_pos = CHUNK
        self._key_buf = np.zeros((0, len(self.seeds), self.n), dtype=np.uint64)
        self._key_pos = CHUNK

    def noise(self) -> np.ndarray:
        """Standard-normal perceived-position noise for the next step, shape ``(B, N, 3)``."""
        if self._noise_pos == CHUNK:
            self._noise_buf = np.stack(
                [g.standard_normal((CHUNK, self.n, 3)) for g in self._noise], axis=1
            )
            self._noise_pos = 0
        out = self._noise_buf[self._noise_pos]
        self._noise_pos += 1
        return out

    def follow_keys(self) -> np.ndarray:
        """uint64 keys of the following rule's next random draw, shape ``(B, N)``."""
        if self._key_pos == CHUNK:
            self._key_buf = np.stack(
                [g.integers(0, 2**63, size=(CHUNK, self.n), dtype=np.uint64)
                 for g in self._follow], axis=1
            )
            self._key_pos = 0
        out = self._key_buf[self._key_pos]
        self._key_pos += 1
        return out
