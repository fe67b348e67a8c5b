"""Every SymPy symbol of the analysis, created once.

Names follow the paper's nomenclature. The LOS (line-of-sight) azimuth and elevation of the
vector from UAV 1 to UAV 2 are ``psi`` and ``theta`` (the paper's psi, theta in (32)-(38));
``delta_psi_1 = psi_1 - psi`` and ``delta_psi_2 = psi_2 - psi`` are the paper's relative
headings of section 4.1.
"""

from __future__ import annotations

import sympy as sp

t = sp.Symbol("t", real=True)

# --- per-UAV inertial state (1)-(5) -------------------------------------------------------
x1, y1, z1 = sp.symbols("x_1 y_1 z_1", real=True)
x2, y2, z2 = sp.symbols("x_2 y_2 z_2", real=True)
psi1, psi2 = sp.symbols("psi_1 psi_2", real=True)
theta1, theta2 = sp.symbols("theta_1 theta_2", real=True)

# --- parameters ----------------------------------------------------------------------------
V1, V2 = sp.symbols("V_1 V_2", positive=True)
k1, k2 = sp.symbols("k_1 k_2", positive=True)
V, k = sp.symbols("V k", positive=True)
w_c = sp.Symbol("w_c", positive=True)
eta_H_max = sp.Symbol("eta_H_max", positive=True)
n = sp.Symbol("n", integer=True, positive=True)

# --- relative (LOS) coordinates of section 4.1 ------------------------------------------------
R = sp.Symbol("R", positive=True)
psi = sp.Symbol("psi", real=True)
theta = sp.Symbol("theta", real=True)
dpsi1 = sp.Symbol("delta_psi_1", real=True)
dpsi2 = sp.Symbol("delta_psi_2", real=True)

# --- derived quantities -----------------------------------------------------------------------
lam = sp.Symbol("lambda")
omega = sp.Symbol("omega", real=True)
b = sp.Symbol("b", positive=True)  # k/V, the paper's a_3
dphi = sp.Symbol("Delta_phi", positive=True)  # phase gap of two UAVs on one circle

#: State of the two-UAV relative model, in the order of the paper's (39).
STATE: tuple[sp.Symbol, ...] = (R, dpsi1, dpsi2, theta, theta1, theta2)
#: Per-UAV parameters of the two-UAV relative model.
PARAMS: tuple[sp.Symbol, ...] = (V1, V2, k1, k2)
#: Equal-UAV parameters (V_1 = V_2 = V, k_1 = k_2 = k).
EQUAL_PARAMS: tuple[sp.Symbol, ...] = (V, k)

#: LaTeX names used whenever an expression is rendered.
LATEX_NAMES: dict[sp.Symbol, str] = {
    dpsi1: r"\delta\psi_{1}",
    dpsi2: r"\delta\psi_{2}",
    eta_H_max: r"\eta_{H,\max}",
    dphi: r"\Delta\phi",
}


def to_latex(expr: sp.Basic) -> str:
    """Render ``expr`` as LaTeX with the project's symbol names."""
    return sp.latex(expr, symbol_names=LATEX_NAMES)
