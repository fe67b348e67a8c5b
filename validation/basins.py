"""Basin atlases of n = 3 UAVs under cohesion: the outcome against the initial condition on
documented two-dimensional slices of the start.

Slices (lengths in units of ``L = 0.75 V^2/k``, 300 m at V = 20 m/s, k = 1):

``headings``
    The three UAVs start at the corners of an equilateral triangle of side ``L`` centred at the
    origin; UAV 2 heads along +x; the headings of UAVs 0 and 1 run over ``[-pi, pi)``.
``position``
    UAVs 0 and 1 start at ``(-L/2, 0)`` and ``(L/2, 0)`` flying at each other (headings 0 and
    pi); UAV 2 heads along +y from a position that runs over ``[-2L, 2L]^2``.

Each grid point is one run of the simulator (cohesion alone, the census's horizon), classified
by its end (:func:`swarmstab.validation.radius.classify`) into ``circle`` (counter-clockwise),
``mirror circle`` (clockwise), ``periodic orbit`` (the census's limit cycle), ``merged``,
``several radii`` or ``unsettled``. Each task is a block of grid rows (one batch of runs), so a
sweep is parallel and resumable like every other; :func:`summarise` turns the blocks into the
area fraction of each outcome with a 95 % Wilson interval (the grid points are the trials).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from swarmstab.stability.scenario import Group
from swarmstab.stability.simulate import simulate
from swarmstab.validation.census import WINDOW, wilson
from swarmstab.validation.pair import cohesion_scenario
from swarmstab.validation.radius import classify
from swarmstab.validation.runner import Row, Task

SLICES = ("headings", "position")
OUTCOMES = ("circle", "mirror circle", "periodic orbit", "merged", "several radii",
            "unsettled")
_CENSUS_NAMES = {"single circle": "circle", "merged circle": "merged",
                 "limit cycle": "periodic orbit", "several radii": "several radii",
                 "unsettled": "unsettled"}


def grid_axes(slice_: str, grid: int, V: float, k: float) -> tuple[np.ndarray, np.ndarray]:
    """The two coordinates of the slice at ``grid`` points each (cell centres)."""
    L = 0.75 * V * V / k
    if slice_ == "headings":
        a = -np.pi + (np.arange(grid) + 0.5) * 2 * np.pi / grid
        return a, a
    a = -2 * L + (np.arange(grid) + 0.5) * 4 * L / grid
    return a, a


def initial_states(slice_: str, u: np.ndarray, v: np.ndarray, V: float, k: float
                   ) -> np.ndarray:
    """Initial states ``(runs, 3, 5)`` for the slice coordinates ``(u[r], v[r])``."""
    L = 0.75 * V * V / k
    runs = len(u)
    X = np.zeros((runs, 3, 5))
    if slice_ == "headings":
        angles = np.radians([90.0, 210.0, 330.0])
        corners = (L / np.sqrt(3.0)) * np.column_stack([np.cos(angles), np.sin(angles)])
        X[:, :, :2] = corners
        X[:, 0, 3], X[:, 1, 3], X[:, 2, 3] = u, v, 0.0
    else:
        X[:, 0, :2], X[:, 1, :2] = (-L / 2, 0.0), (L / 2, 0.0)
        X[:, 0, 3], X[:, 1, 3] = 0.0, np.pi
        X[:, 2, 0], X[:, 2, 1], X[:, 2, 3] = u, v, np.pi / 2
    X[..., 3] = np.pi - np.remainder(np.pi - X[..., 3], 2 * np.pi)
    return X


def outcome_of(window: np.ndarray) -> str:
    """The class of one run's final window; circles split by their sense of rotation."""
    census = classify(window)[0]
    name = _CENSUS_NAMES[census]
    if name == "circle":
        turn = np.angle(np.exp(1j * np.diff(window[:, :, 3], axis=0))).mean()
        return "circle" if turn > 0 else "mirror circle"
    return name


def basin_block(slice: str, grid: int, first_row: int, rows: int, V: float, k: float,
                horizon: float) -> list[Row]:
    """Outcomes of grid rows ``first_row .. first_row + rows - 1`` of a slice (one batch)."""
    ua, va = grid_axes(slice, grid, V, k)
    jj, ii = np.meshgrid(np.arange(grid), np.arange(first_row, first_row + rows))
    u, v = ua[jj.ravel()], va[ii.ravel()]
    sc = replace(cohesion_scenario(3, V, k, dims=2, horizon=horizon), record_every=10,
                 groups=(Group(name="A", size=3),))
    result = simulate(sc, seeds=list(range(len(u))), X0=initial_states(slice, u, v, V, k))
    keep = result.times >= (1 - WINDOW) * horizon
    cells = [outcome_of(result.states[b, keep]) for b in range(len(u))]
    return [{"slice": slice, "grid": grid, "first_row": first_row, "rows": rows,
             "speed": V, "gain": k, "horizon": horizon,
             "cells": [OUTCOMES.index(c) for c in cells]}]


def tasks(quick: bool = False, grid: int | None = None, slices: tuple[str, ...] = SLICES,
          V: float = 20.0, k: float = 1.0) -> list[Task]:
    """Blocks of grid rows for every slice."""
    g = grid if grid is not None else (8 if quick else 60)
    horizon = 300.0 if quick else 900.0
    block = max(1, 2000 // g)  # about 2000 runs per batch
    return [Task(f"{s},grid={g},rows={r}-{min(g, r + block) - 1}", basin_block,
                 {"slice": s, "grid": g, "first_row": r, "rows": min(block, g - r), "V": V,
                  "k": k, "horizon": horizon})
            for s in slices for r in range(0, g, block)]


def image(rows: list[Row], slice_: str) -> np.ndarray:
    """The outcome index of every grid point of a slice, shape ``(grid, grid)``."""
    sel = sorted((r for r in rows if r["slice"] == slice_), key=lambda r: r["first_row"])
    grid = sel[0]["grid"]
    return np.array([c for r in sel for c in r["cells"]], dtype=int).reshape(grid, grid)


def summarise(rows: list[Row]) -> list[Row]:
    """One row per slice and outcome: ``slice``, ``outcome``, ``fraction`` of the grid points,
    ``ci_low``, ``ci_high`` (95 % Wilson), ``count`` and ``points``."""
    out = []
    for s in dict.fromkeys(r["slice"] for r in rows):
        cells = image(rows, s).ravel()
        total = len(cells)
        for index, name in enumerate(OUTCOMES):
            count = int(np.sum(cells == index))
            lo, hi = wilson(count, total)
            out.append({"slice": s, "outcome": name, "fraction": count / total, "ci_low": lo,
                        "ci_high": hi, "count": count, "points": total})
    return out


#: Columns of ``swarmstab validate basins`` as text.
TEXT_COLUMNS = (("slice", "slice"), ("outcome", "outcome"), ("fraction", "fraction"),
                ("95% CI low", "ci_low"), ("95% CI high", "ci_high"), ("points", "count"))

__all__ = ["OUTCOMES", "SLICES", "basin_block", "grid_axes", "image", "initial_states",
           "outcome_of", "summarise", "tasks"]
