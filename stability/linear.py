"""Numeric linear analysis of the two-UAV relative model on python-control objects.

The relative model is a :class:`control.NonlinearIOSystem` built from the compiled
(lambdified) derived equations; its operating point is found by
:func:`control.find_operating_point` seeded from the exact equilibrium; the linear model comes
from :func:`control.linearize` and is held against the symbolic Jacobian. Eigenvalue loci run
over the speed, the gain, the cohesion weight, unequal speeds and the load-factor limit;
where the equilibrium ceases to exist the locus says so instead of plotting a number.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import control
import numpy as np
from scipy.optimize import brentq

from swarmstab.derivations.errors import InputError
from swarmstab.derivations.symbols import STATE
from swarmstab.stability import compiled
from swarmstab.support.checks import check_number

STATE_NAMES = [str(s) for s in STATE]
PARAMETERS = ("V", "k", "w_c", "V2", "eta_max")


class OperatingPointError(RuntimeError):
    """The root finder did not converge to a valid equilibrium."""


def relative_system(V1: float, V2: float, k1: float, k2: float) -> control.NonlinearIOSystem:
    """The derived relative model (6 states, no inputs) as a python-control ``nlsys``."""
    rhs = compiled.relative_rhs()

    def update(_t, x, _u, params):
        return rhs(x, (params["V1"], params["V2"], params["k1"], params["k2"]))

    return control.nlsys(update, None, states=STATE_NAMES, inputs=0, outputs=6,
                         params={"V1": V1, "V2": V2, "k1": k1, "k2": k2}, name="relative")


def _valid_chart(x: np.ndarray) -> bool:
    return bool(x[0] > 0 and -np.pi < x[1] <= np.pi and 0 <= x[2] < 2 * np.pi
                and np.all(np.abs(x[3:]) < np.pi / 2))


def operating_point(sys: control.NonlinearIOSystem, guess: np.ndarray,
                    tol: float = 1e-9) -> np.ndarray:
    """``find_operating_point`` from ``guess``; raises :class:`OperatingPointError` when the
    solver fails, the residual is not small, or the point leaves the derivation's chart."""
    op = control.find_operating_point(sys, np.asarray(guess, float), return_result=True)
    x = np.asarray(op.states, float)
    residual = np.max(np.abs(sys._rhs(0.0, x, np.zeros(0)))) if np.all(np.isfinite(x)) \
        else np.inf
    scale = max(1.0, float(np.max(np.abs(x[np.isfinite(x)]), initial=1.0)))
    if not op.result.success or residual > tol * scale or not _valid_chart(x):
        raise OperatingPointError(
            f"no equilibrium found from guess {np.round(guess, 4).tolist()}: "
            f"success={op.result.success}, residual={residual:.3g}, state={x.tolist()}"
        )
    return x


@dataclass(frozen=True)
class LinearModelResult:
    """Operating point, ``control.ss`` linear model and its damping table."""

    state: np.ndarray
    ss: control.StateSpace
    poles: np.ndarray
    natural_frequency: np.ndarray
    damping: np.ndarray
    jacobian_error: float


def linear_model(V1: float, V2: float, k1: float, k2: float,
                 guess: np.ndarray | None = None) -> LinearModelResult:
    """Linearise at the circular equilibrium; check ``control.linearize`` against the
    lambdified symbolic Jacobian (``jacobian_error``, max abs difference)."""
    sys = relative_system(V1, V2, k1, k2)
    if guess is None:
        guess = compiled.equilibrium_point()(V1, k1)
    x = operating_point(sys, guess)
    lin = control.linearize(sys, x, [])
    J = compiled.relative_jacobian()(x, (V1, V2, k1, k2))
    wn, zeta, poles = control.damp(lin, doprint=False)
    return LinearModelResult(x, control.ss(lin.A, np.zeros((6, 0)), np.eye(6), np.zeros((6, 0))),
                             np.asarray(poles), np.asarray(wn), np.asarray(zeta),
                             float(np.max(np.abs(lin.A - J))))


def unequal_speed_equilibrium(V1: float, V2: float, k: float) -> np.ndarray | None:
    """Level circular equilibrium for ``V1 != V2``, equal gains (transcendental in the turn
    rate ``omega``): ``V2 cos(pi - omega V2/k) = V1 cos(omega V1/k)``, root continued from
    ``omega = k pi/(2 V1)``; ``None`` where no root lies on the chart."""
    def g(w: float) -> float:
        return V2 * np.cos(np.pi - w * V2 / k) - V1 * np.cos(w * V1 / k)

    lo, hi = 1e-9, np.pi * k / max(V1, V2) * (1 - 1e-12)  # both heading errors inside (0, pi)
    grid = np.linspace(lo, hi, 400)
    vals = np.array([g(w) for w in grid])
    roots = [brentq(g, a, b_) for a, b_, fa, fb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:],
                                                       strict=True) if fa * fb < 0]
    if not roots:
        return None
    target = np.pi * k / (V1 + V2)
    w = min(roots, key=lambda r: abs(r - target))
    d1, d2 = -w * V1 / k, np.pi - w * V2 / k
    R = (V2 * np.sin(d2) - V1 * np.sin(d1)) / w
    if R <= 0:
        return None
    return np.array([R, d1, d2, 0.0, 0.0, 0.0])


@dataclass(frozen=True)
class LocusRow:
    """Spectrum at one parameter value; ``exists`` is False where there is no equilibrium."""

    parameter: str
    value: float
    exists: bool
    reason: str
    R0: float | None
    eigenvalues: list[list[float]]
    max_real: float | None

    def as_dict(self) -> dict[str, object]:
        """Plain mapping for JSON and CSV."""
        return asdict(self)


#: Range kind of each locus parameter (:data:`swarmstab.support.checks.RANGES`).
LOCUS_KINDS = {"V": "speed", "V2": "speed", "k": "gain", "w_c": "positive_weight",
               "eta_max": "acceleration"}
#: Most points of one locus.
MAX_LOCUS_POINTS = 10_000


def eigen_locus(parameter: str, values: np.ndarray | list[float], V: float = 20.0, k: float = 1.0,
                w_c: float = 1.0, eta_max: float | None = None) -> list[LocusRow]:
    """Eigenvalues of the two-UAV equilibrium as ``parameter`` runs over ``values``.

    ``V``, ``k``, ``w_c``: identical UAVs (effective gain ``w_c k``). ``V2``: UAV 2's speed
    with ``V_1 = V`` and equal gains. ``eta_max``: the horizontal load-factor limit (the
    saturated family's member at ``Delta_phi = pi`` below ``w_c k pi/2``).
    """
    if parameter not in PARAMETERS:
        raise InputError(f"parameter must be one of {', '.join(PARAMETERS)}, got {parameter!r}")
    values = np.asarray(values, float).ravel()
    if values.size == 0:
        raise InputError(f"{parameter}: no values given")
    if values.size > MAX_LOCUS_POINTS:
        raise InputError(f"{parameter}: {values.size} values; at most {MAX_LOCUS_POINTS}")
    fixed = {"V": V, "k": k, "w_c": w_c, "eta_max": eta_max}
    for name, value in fixed.items():
        if value is not None and name != parameter:
            check_number(name, value, LOCUS_KINDS[name])
    for value in values:
        check_number(f"{parameter} value", value, LOCUS_KINDS[parameter])
    rows = []
    for value in values:
        p: dict[str, float | None] = {"V": V, "k": k, "w_c": w_c, "eta_max": eta_max}
        if parameter != "V2":
            p[parameter] = float(value)
        g = float(p["k"]) * float(p["w_c"])  # type: ignore[arg-type]
        check_number("effective gain w_c k", g, "gain")
        if parameter == "V2":
            x = unequal_speed_equilibrium(V, value, g)
            if x is None:
                rows.append(LocusRow(parameter, float(value), False,
                                     "no level circular equilibrium on the chart", None, [], None))
                continue
            J = compiled.relative_jacobian()(x, (V, value, g, g))
            ev = np.linalg.eigvals(J)
        elif (eta := p["eta_max"]) is not None and eta < g * np.pi / 2:
            x = compiled.load_limited_point()(p["V"], g, eta, np.pi)
            ev = compiled.load_limited_eigenvalues()(p["V"], g, eta, np.pi)
        else:
            speed = float(p["V"])  # type: ignore[arg-type]  # V is always set
            x = compiled.equilibrium_point()(speed, g)
            ev = compiled.closed_form_eigenvalues()(speed, g)
        ev = ev[np.lexsort((ev.imag, ev.real))]
        rows.append(LocusRow(parameter, float(value), True, "", float(x[0]),
                             [[float(e.real), float(e.imag)] for e in ev],
                             float(np.max(ev.real))))
    return rows
