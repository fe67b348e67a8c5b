"""The derivation's results as rows: every derived expression the report shows, as LaTeX, and
every errata item.

The report renders from rows only (it computes nothing while it writes, so that it builds in
seconds on a fresh machine): the SymPy derivations run here, once, as the ``derivation``
experiment of the registry, and their rows are stored with the code version of the modules
they come from. Each LaTeX row is ``{"name": ..., "latex": ...}``; each errata row is an
:class:`~swarmstab.derivations.errata.ErratumResult` as a mapping.
"""

from __future__ import annotations

import sympy as sp

from swarmstab.derivations import agent, nuav, paper
from swarmstab.derivations.encounter import derive_encounter
from swarmstab.derivations.equilibrium import (
    derive_circular_equilibrium,
    derive_load_limited_equilibrium,
    derive_weighted_gain,
)
from swarmstab.derivations.errata import derive_errata
from swarmstab.derivations.linearize import derive_linearization, derive_load_limited_linearization
from swarmstab.derivations.relative import (
    derive_los_rates,
    derive_relative_model,
    planar_restriction,
)
from swarmstab.derivations.symbols import STATE, to_latex
from swarmstab.validation.runner import Row, Task

#: The counts of the n-UAV reduction table (section 5 of the report).
REDUCTION_SIZES = (2, 3, 4, 5)


def _model() -> dict[str, str]:
    """The agent model (1)-(11)."""
    psi, theta, V, k = sp.symbols("psi theta V k", real=True)
    eH, eV = sp.symbols("eta_H eta_V", real=True)
    rates = agent.kinematics(psi, theta, V, eH, eV)
    dpsi, dth = sp.symbols("Delta_psi Delta_theta", real=True)
    law = agent.pursuit_accelerations(dpsi, dth, k)
    w = sp.symbols("w_1:4", positive=True)
    req = sp.symbols("psi_req1:4", real=True)
    out = {f"model.rate.{i}": to_latex(r) for i, r in enumerate(rates)}
    out.update({"model.eta_H": to_latex(law[0]), "model.eta_V": to_latex(law[1]),
                "model.superposed": to_latex(agent.superposed_error(w, req, psi))})
    return out


def _relative() -> dict[str, str]:
    """The relative equations (32)-(38) and the planar restriction."""
    los = derive_los_rates()
    model = derive_relative_model()
    return {"relative.R_dot": to_latex(los.R_dot), "relative.psi_dot": to_latex(los.psi_dot),
            "relative.theta_dot": to_latex(los.theta_dot),
            "relative.state": to_latex(sp.Matrix(STATE).T),
            "relative.rhs": to_latex(model.rhs),
            "relative.planar_residual": to_latex(
                planar_restriction(model.rhs).invariance_residual.T)}


def _linear() -> dict[str, str]:
    """The equilibrium, its linearisation, the modes and the Routh conditions."""
    general = derive_circular_equilibrium()
    eq = general.equal()
    mirror = derive_circular_equilibrium("clockwise").equal()
    lin = derive_linearization()
    ll = derive_load_limited_equilibrium()
    sat = derive_load_limited_linearization()
    out = {
        "linear.residual": to_latex(general.residual.T),
        "linear.point": to_latex(sp.Matrix([general.point[s] for s in STATE]).T),
        "linear.separation": to_latex(eq.separation),
        "linear.circle_radius": to_latex(eq.circle_radii[0]),
        "linear.turn_rate": to_latex(eq.turn_rate),
        "linear.mirror_dpsi1": to_latex(mirror.point[STATE[1]]),
        "linear.mirror_dpsi2": to_latex(mirror.point[STATE[2]]),
        "linear.effective_gain": to_latex(derive_weighted_gain().effective_gain),
        "linear.load_threshold": to_latex(ll.threshold),
        "linear.load_circle_radius": to_latex(ll.circle_radius),
        "linear.load_separation": to_latex(ll.family[STATE[0]]),
        "linear.load_char_poly": to_latex(sat.horizontal_char_poly),
        "linear.jacobian": to_latex(lin.jacobian),
        "linear.char_poly": to_latex(lin.char_poly_factored),
        "linear.modes": str(len(lin.modes)),
        "linear.routh": str(len(lin.stability_conditions)),
    }
    for i, m in enumerate(lin.modes):
        out.update({f"linear.mode.{i}.plane": m.plane,
                    f"linear.mode.{i}.factor": to_latex(m.factor),
                    f"linear.mode.{i}.eigenvalues": ", ".join(
                        f"${to_latex(e)}$" for e in m.eigenvalues),
                    f"linear.mode.{i}.damping": to_latex(m.damping),
                    f"linear.mode.{i}.natural_frequency": to_latex(m.natural_frequency)})
    for i, c in enumerate(lin.stability_conditions):
        out[f"linear.routh.{i}"] = to_latex(c)
    return out


def _nuav() -> dict[str, str]:
    """The steady circle of n UAVs and the virtual-leader reduction (42)-(62)."""
    sc = nuav.derive_steady_circle()
    out = {"nuav.heading_error": to_latex(sc.heading_error),
           "nuav.turn_rate": to_latex(sc.turn_rate),
           "nuav.circle_radius": to_latex(sc.circle_radius),
           "nuav.to_centroid_of_others": to_latex(sc.distance_to_centroid_of_others),
           "nuav.printed_43": to_latex(paper.STEADY_STATE_43.expr)}
    for count in REDUCTION_SIZES:
        c = nuav.check_paper_reduction(count)
        for field in ("leader_speed", "mean_distance", "centroid_distance", "sum_57_exact",
                      "sum_57_printed"):
            out[f"nuav.{count}.{field}"] = to_latex(getattr(c, field))
    return out


def _encounter() -> dict[str, str]:
    """The nondimensional encounter of two UAVs with bounded turn rates (section 11)."""
    enc = derive_encounter()
    return {f"encounter.{i}": to_latex(e) for i, e in enumerate(enc.nondimensional)}


def latex_rows() -> list[Row]:
    """Every derived expression the report shows, one row per name."""
    facts = {**_model(), **_relative(), **_linear(), **_nuav(), **_encounter()}
    return [{"name": name, "latex": text} for name, text in facts.items()]


def errata_rows() -> list[Row]:
    """Every errata item of :func:`~swarmstab.derivations.errata.derive_errata`, in order."""
    return [{"name": f"erratum {e.equation}", **e.as_dict()} for e in derive_errata()]


def tasks() -> list[Task]:
    """The two tasks of the ``derivation`` experiment (the same at every size)."""
    return [Task("latex", latex_rows, {}), Task("errata", errata_rows, {})]


def latex(rows: list[Row]) -> dict[str, str]:
    """The LaTeX rows as a mapping from name to LaTeX."""
    return {r["name"]: r["latex"] for r in rows if "latex" in r}


def errata(rows: list[Row]) -> list[Row]:
    """The errata rows, in order."""
    return [r for r in rows if "verdict" in r]


__all__ = ["errata", "errata_rows", "latex", "latex_rows", "tasks"]
