"""Random numbers of a simulation, the same for every backend and every batch layout.

* The initial state of a run is drawn from ``numpy.random.default_rng(seed)`` (its own
  generator, so a run's initial state does not depend on the batch it is in).
* Per-step draws are *counter-based*: a pure function of ``(seed, stream, counter, UAV,
  component)``, hashed with SplitMix64. The perceived-position noise of step ``s`` and the
  following rule's key of redraw epoch ``e`` therefore come out the same whatever the batch
  size, the position of the run in the batch, or the backend that asks for them.

The normal deviates use the Box-Muller transform of two hashed uniforms.

Examples
--------
>>> a = position_noise([7, 8], step=3, n_uavs=4)
>>> b = position_noise([8], step=3, n_uavs=4)
>>> bool((a[1] == b[0]).all())
True
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

#: SplitMix64's constants (Steele, Lea and Flood 2014): the golden-ratio increment and the two
#: multipliers of its finaliser; the compiled kernel's draws use the same ones.
GOLDEN = np.uint64(0x9E3779B97F4A7C15)
MIX1 = np.uint64(0xBF58476D1CE4E5B9)
MIX2 = np.uint64(0x94D049BB133111EB)
#: Stream identifiers: each kind of draw hashes under its own constant.
NOISE_STREAM = np.uint64(0x6E6F697365)  # "noise"
FOLLOW_STREAM = np.uint64(0x666F6C6C6F77)  # "follow"


def splitmix64(z: np.ndarray) -> np.ndarray:
    """The SplitMix64 finaliser (a bijection of uint64 with full avalanche)."""
    with np.errstate(over="ignore"):
        z = (z ^ (z >> np.uint64(30))) * MIX1
        z = (z ^ (z >> np.uint64(27))) * MIX2
        return z ^ (z >> np.uint64(31))


def hashed(seeds: Sequence[int], stream: np.uint64, counter: int, lanes: int) -> np.ndarray:
    """uint64 hashes, shape ``(runs, lanes)``, of ``(seed, stream, counter, lane)``."""
    with np.errstate(over="ignore"):
        s = np.asarray([int(v) for v in seeds], dtype=np.uint64)[:, None]
        z = splitmix64(s * GOLDEN + stream)
        z = splitmix64(z + np.uint64(counter) * GOLDEN)
        lane = np.arange(lanes, dtype=np.uint64)[None, :]
        return splitmix64(z + (lane + np.uint64(1)) * GOLDEN)


def _unit(h: np.ndarray) -> np.ndarray:
    """Uniform doubles in (0, 1] from the top 53 bits."""
    return ((h >> np.uint64(11)).astype(np.float64) + 1.0) * (1.0 / 9007199254740992.0)


def position_noise(seeds: Sequence[int], step: int, n_uavs: int) -> np.ndarray:
    """Standard-normal perceived-position noise of step ``step``, shape ``(runs, N, 3)``."""
    h = hashed(seeds, NOISE_STREAM, step, 6 * n_uavs).reshape(len(seeds), n_uavs, 3, 2)
    u1, u2 = _unit(h[..., 0]), _unit(h[..., 1])
    return np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u2)


def follow_keys(seeds: Sequence[int], epoch: int, n_uavs: int) -> np.ndarray:
    """uint64 keys of the following rule's random draw in redraw epoch ``epoch``,
    shape ``(runs, N)``."""
    return hashed(seeds, FOLLOW_STREAM, epoch, n_uavs)


def initial_generators(seeds: Sequence[int]) -> list[np.random.Generator]:
    """One ``default_rng`` per run for its initial state."""
    return [np.random.default_rng(np.random.SeedSequence(int(s)).spawn(1)[0]) for s in seeds]


__all__ = ["GOLDEN", "MIX1", "MIX2", "follow_keys", "hashed", "initial_generators",
           "position_noise", "splitmix64"]
