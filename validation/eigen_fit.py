"""Experiment 1: the six eigenvalues, estimated from the nonlinear inertial simulation.

Two UAVs start at the derived circular equilibrium plus a perturbation of relative size
``epsilon`` in every state; the simulated trajectory is converted to relative coordinates and
a least-squares linear map ``y_{k+1} = A y_k`` (dynamic mode decomposition) is fitted to the
sampled deviations; ``log(eig(A))/dt_sample`` estimates the continuous eigenvalues, which are
matched to the closed-form ones. The eigenvalue ``-k/V`` is double with two eigenvectors (one
per plane), so one trajectory spans only five modes (its Krylov space); the fit therefore
stacks two trajectories with independent perturbation directions. The error has a nonlinear
part O(epsilon) and an integration part O(dt^4); both orders are measured.
"""

from __future__ import annotations

import numpy as np

from swarmstab.stability import compiled
from swarmstab.validation.pair import pair_relative_trajectory
from swarmstab.validation.runner import Row, Task

SAMPLE = 1.0  # s between fitted samples
DIRECTION_SEED = 12345  # the perturbation direction (fixed, documented)


#: Columns of ``swarmstab validate eigen`` as text: (header with unit, row key).
TEXT_COLUMNS = (("epsilon", "epsilon"), ("dt (s)", "dt"), ("V (m/s)", "speed"), ("k", "gain"),
                ("horizon (s)", "horizon"), ("max rel. eigenvalue error", "rel_error"))


def fit_eigenvalues(trajectories: list[np.ndarray], sample: float) -> np.ndarray:
    """Continuous eigenvalues of the best linear map between successive rows of each
    trajectory (shape ``(T, 6)``), all trajectories fitted together."""
    Y0 = np.hstack([y[:-1].T for y in trajectories])
    Y1 = np.hstack([y[1:].T for y in trajectories])
    A = Y1 @ np.linalg.pinv(Y0)
    return np.log(np.linalg.eigvals(A).astype(complex)) / sample


def match_error(fitted: np.ndarray, exact: np.ndarray) -> float:
    """Largest |fitted - exact| / |exact| after greedy nearest matching."""
    remaining = list(fitted)
    worst = 0.0
    for lam in exact:
        j = int(np.argmin([abs(lam - f) for f in remaining]))
        worst = max(worst, abs(lam - remaining.pop(j)) / abs(lam))
    return worst


def run_case(epsilon: float, dt: float, V: float, k: float, horizon: float) -> list[Row]:
    """One simulation and fit; returns one row."""
    x_eq = compiled.equilibrium_point()(V, k)
    directions = np.random.default_rng(DIRECTION_SEED).uniform(-1, 1, (2, 6))
    scale = np.array([x_eq[0], 1.0, 1.0, 1.0, 1.0, 1.0])
    ys = []
    for direction in directions:
        _, rel = pair_relative_trajectory(x_eq + epsilon * direction * scale, V, k, dt,
                                          horizon, SAMPLE)
        ys.append((rel - x_eq) / scale)
    fitted = fit_eigenvalues(ys, SAMPLE)
    exact = compiled.closed_form_eigenvalues()(V, k)
    return [{
        "epsilon": epsilon, "dt": dt, "speed": V, "gain": k, "horizon": horizon,
        "sample": SAMPLE, "direction_seed": DIRECTION_SEED,
        "fitted": [[float(e.real), float(e.imag)] for e in np.sort_complex(fitted)],
        "derived": [[float(e.real), float(e.imag)] for e in np.sort_complex(exact)],
        "rel_error": match_error(fitted, exact),
    }]


def tasks(quick: bool = False, V: float = 20.0, k: float = 1.0) -> list[Task]:
    """The epsilon sweep (dt fixed small) and the dt sweep (epsilon fixed small)."""
    horizon = 120.0 if quick else 200.0
    eps = [3e-2, 1e-2, 3e-3] if quick else [1e-1, 3e-2, 1e-2, 3e-3, 1e-3]
    dts = [1.0, 0.5] if quick else [1.0, 0.5, 0.25, 0.125]  # divide SAMPLE
    out = [Task(f"eps={e:g},dt=0.05", run_case, dict(epsilon=e, dt=0.05, V=V, k=k,
                                                     horizon=horizon)) for e in eps]
    out += [Task(f"eps=1e-05,dt={d:g}", run_case, dict(epsilon=1e-5, dt=d, V=V, k=k,
                                                       horizon=horizon)) for d in dts]
    return out


def observed_orders(rows: list[Row]) -> dict[str, float]:
    """Log-log slopes of the error against epsilon (dt = 0.05) and against dt (eps = 1e-5)."""
    def slope(pairs: list[tuple[float, float]]) -> float:
        x, y = np.log([p[0] for p in pairs]), np.log([p[1] for p in pairs])
        return float(np.polyfit(x, y, 1)[0])
    e = [(r["epsilon"], r["rel_error"]) for r in rows if r["dt"] == 0.05]
    d = [(r["dt"], r["rel_error"]) for r in rows if r["epsilon"] == 1e-5]
    return {"order_in_epsilon": slope(e) if len(e) > 1 else float("nan"),
            "order_in_dt": slope(d) if len(d) > 1 else float("nan")}
