"""Equilibrium and eigenvalue/damping table at a numeric operating point.

The values come from the closed-form symbolic results (evaluated through
:mod:`swarmstab.stability.compiled`) and are cross-checked against ``numpy.linalg.eig`` of the
lambdified symbolic Jacobian evaluated at the numeric equilibrium.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from swarmstab.derivations.equilibrium import (
    derive_circular_equilibrium,
    derive_load_limited_equilibrium,
    derive_weighted_gain,
)
from swarmstab.derivations.errors import CheckFailedError
from swarmstab.derivations.symbols import V, k, w_c
from swarmstab.stability import compiled
from swarmstab.support.checks import check_number


@dataclass(frozen=True, kw_only=True)
class EigenParams:
    """Operating point of two identical UAVs under cohesion (mutual pursuit).

    Attributes
    ----------
    V
        Speed, m/s.
    k
        Pursuit gain (acceleration per radian of heading error), m/s^2/rad.
    w_c
        Cohesion rule weight; the effective gain is ``w_c k`` (superposition (10)).
    eta_H_max
        Horizontal load-factor limit (m/s^2), or ``None`` for no limit.
    """

    V: float
    k: float
    w_c: float = 1.0
    eta_H_max: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "V", check_number("speed", self.V, "speed"))
        object.__setattr__(self, "k", check_number("gain", self.k, "gain"))
        object.__setattr__(self, "w_c", check_number("weight", self.w_c, "positive_weight"))
        check_number("effective gain w_c k", self.w_c * self.k, "gain")
        if self.eta_H_max is not None:
            object.__setattr__(self, "eta_H_max", check_number("eta_max", self.eta_H_max,
                                                               "acceleration"))


@dataclass(frozen=True)
class EigenResult:
    """Equilibrium, spectrum and modal data at one operating point; see :func:`evaluate_eigen`."""

    speed: float
    gain: float
    weight: float
    effective_gain: float
    eta_max: float | None
    saturated: bool
    R0: float
    circle_radius: float
    turn_rate: float
    eigenvalues: list[list[float]]
    damping: list[float | None]
    natural_frequency: list[float]
    stable: bool
    marginal: bool
    numeric_eigenvalues: list[list[float]]
    max_abs_error: float

    def as_dict(self) -> dict[str, object]:
        """Plain mapping for JSON output."""
        return asdict(self)


def _damping(ev: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    wn = np.abs(ev)
    zeta = -ev.real / np.where(wn > 0, wn, 1.0)
    return zeta, wn


def _match_error(closed: np.ndarray, numeric: np.ndarray) -> float:
    """Largest distance between the two spectra after greedy nearest matching."""
    remaining = list(numeric)
    worst = 0.0
    for lam in closed:
        j = int(np.argmin([abs(lam - m) for m in remaining]))
        worst = max(worst, abs(lam - remaining.pop(j)))
    return worst


def evaluate_eigen(params: EigenParams) -> EigenResult:
    """Evaluate the derived equilibrium and eigenvalues at ``params`` and cross-check them.

    Without a load-factor limit, or with ``eta_H_max >= w_c k pi/2``, the equilibrium is the
    isolated circle of section 4.1 with ``k -> w_c k``. Below that the horizontal law saturates
    and the equilibrium is the member ``Delta_phi = pi`` of the load-limited family, whose
    linearisation has a zero and an undamped pair: ``stable`` (asymptotic stability of the
    linearisation) is then false and ``marginal`` true. ``damping`` is ``None`` for a zero
    eigenvalue.
    """
    gain_sym = derive_weighted_gain().effective_gain
    k_eff = float(gain_sym.subs({k: params.k, w_c: params.w_c}))
    fam = derive_load_limited_equilibrium()
    threshold = float(fam.threshold.subs(k, k_eff))
    saturated = params.eta_H_max is not None and params.eta_H_max < threshold
    x = (params.V, k_eff)
    if not saturated:
        eq = derive_circular_equilibrium().equal()
        x0 = compiled.equilibrium_point()(*x)
        J = compiled.relative_jacobian()(x0, (params.V, params.V, k_eff, k_eff))
        closed = compiled.closed_form_eigenvalues()(*x)
        R0 = float(eq.separation.subs({V: params.V, k: k_eff}))
        radius = float(eq.circle_radii[0].subs({V: params.V, k: k_eff}))
        rate = float(eq.turn_rate.subs({V: params.V, k: k_eff}))
    else:
        eta = float(params.eta_H_max)  # type: ignore[arg-type]  # saturated: a limit is set
        x0 = compiled.load_limited_point()(params.V, k_eff, eta, np.pi)
        J = compiled.saturated_jacobian()(x0, params.V, k_eff, eta)
        closed = compiled.load_limited_eigenvalues()(params.V, k_eff, eta, np.pi)
        R0, radius, rate = float(x0[0]), params.V**2 / eta, eta / params.V
    numeric = np.linalg.eigvals(J)
    if not np.all(np.isfinite(numeric)):
        raise CheckFailedError(f"Jacobian is not finite at speed={params.V!r}, "
                               f"gain={params.k!r}")
    error = _match_error(closed, numeric)
    # every eigenvalue is k/V (or eta/V) times a number of order one: all tolerances are
    # relative to the spectrum's own scale, never absolute
    scale = float(np.max(np.abs(closed)))
    if error > 1e-8 * scale:
        raise CheckFailedError(f"closed-form and numeric eigenvalues differ by {error:g} "
                               f"(spectral scale {scale:g})")
    order = np.lexsort((closed.imag, closed.real))
    closed = closed[order]
    zeta, wn = _damping(closed)
    # the closed-form real parts are -k/V, -k/(2V), or exactly 0 on the saturated family
    tol = 1e-9 * scale
    asymptotic = bool(np.all(closed.real < -tol))
    marginal = bool(not asymptotic and np.all(closed.real < tol))
    return EigenResult(
        speed=params.V,
        gain=params.k,
        weight=params.w_c,
        effective_gain=k_eff,
        eta_max=params.eta_H_max,
        saturated=saturated,
        R0=R0,
        circle_radius=radius,
        turn_rate=rate,
        eigenvalues=[[float(e.real), float(e.imag)] for e in closed],
        damping=[float(z) if w > 0 else None for z, w in zip(zeta, wn, strict=True)],
        natural_frequency=[float(w) for w in wn],
        stable=asymptotic,
        marginal=marginal,
        numeric_eigenvalues=[[float(e.real), float(e.imag)] for e in numeric],
        max_abs_error=float(error),
    )


__all__ = ["EigenParams", "EigenResult", "evaluate_eigen"]
