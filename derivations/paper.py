"""The paper's equations and claims AS PRINTED, as data, with their equation numbers.

Nothing here is corrected: typos are kept (they are what :mod:`swarmstab.derivations.errata` finds).
Each printed equation is given twice: the text as it appears in the paper (LaTeX) and, where it
is an expression, the same expression in this project's symbols. In the paper's relative
equations ``psi`` and ``theta`` are the LOS azimuth and elevation and a single gain ``k``
is used for both UAVs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from swarmstab.derivations.symbols import V1, V2, R, V, k, n, psi, psi1, psi2, theta, theta1, theta2

# The section 2-3 rules' printed coordinates: UAV i at (X_i, Y_i, Z_i), the centroid it
# refers to at (X_C, Y_C, Z_C); the sums of (55) over the n - 1 other UAVs, indexed by j.
X_i, Y_i, Z_i, X_C, Y_C, Z_C = sp.symbols("X_i Y_i Z_i X_C Y_C Z_C", real=True)
_j = sp.Symbol("j", integer=True, positive=True)
theta_j = sp.IndexedBase("theta", real=True)
theta_CC = sp.IndexedBase("theta_CC", real=True)


@dataclass(frozen=True)
class PrintedItem:
    """One printed equation or claim.

    Attributes
    ----------
    label
        The paper's label: ``"34"``, ``"39"``, ``"section 4.3"``, ...
    latex
        The text as printed.
    expr
        The printed content in this project's symbols (``None`` for prose-only items).
    values
        Printed numeric values (section 5 parameters), keyed by name.
    """

    label: str
    latex: str
    expr: Any = None  # a SymPy object, or None
    values: dict[str, Any] = field(default_factory=dict)


# --- (32)-(38): relative equations of section 4.1 -------------------------------------------
RELATIVE: dict[str, PrintedItem] = {
    "32": PrintedItem(
        "32",
        r"\dot R = V_2\cos\theta_2\cos\theta\cos(\psi_2-\psi) + V_2\sin\theta_2\sin\theta"
        r" - V_1\cos\theta_1\cos\theta\cos(\psi_1-\psi) - V_1\sin\theta_1\sin\theta",
        V2 * sp.cos(theta2) * sp.cos(theta) * sp.cos(psi2 - psi)
        + V2 * sp.sin(theta2) * sp.sin(theta)
        - V1 * sp.cos(theta1) * sp.cos(theta) * sp.cos(psi1 - psi)
        - V1 * sp.sin(theta1) * sp.sin(theta),
    ),
    "33": PrintedItem(
        "33",
        r"\dot\psi = \frac{V_2\cos\theta_2\sin(\psi_2-\psi) - V_1\cos\theta_1\sin(\psi_1-\psi)}"
        r"{R\cos\theta}",
        (V2 * sp.cos(theta2) * sp.sin(psi2 - psi) - V1 * sp.cos(theta1) * sp.sin(psi1 - psi))
        / (R * sp.cos(theta)),
    ),
    # As printed there is no operator between the two V_2 terms: juxtaposition is a product.
    "34": PrintedItem(
        "34",
        r"\dot\theta = \frac{-V_2\cos\theta_2\sin\theta\cos(\psi_2-\psi) V_2\sin\theta_2\cos\theta}"
        r"{R} + \frac{V_1\cos\theta_1\sin\theta\cos(\psi_1-\psi) - V_1\sin\theta_1\cos\theta}{R}",
        (-V2 * sp.cos(theta2) * sp.sin(theta) * sp.cos(psi2 - psi))
        * (V2 * sp.sin(theta2) * sp.cos(theta))
        / R
        + (V1 * sp.cos(theta1) * sp.sin(theta) * sp.cos(psi1 - psi)
           - V1 * sp.sin(theta1) * sp.cos(theta)) / R,
    ),
    "35": PrintedItem(
        "35",
        r"\dot\psi_1 = \frac{-k(\psi_1-\psi)}{V_1\cos\theta_1}",
        -k * (psi1 - psi) / (V1 * sp.cos(theta1)),
    ),
    "36": PrintedItem("36", r"\dot\theta_1 = \frac{-k(\theta_1-\theta)}{V_1}",
                      -k * (theta1 - theta) / V1),
    "37": PrintedItem(
        "37",
        r"\dot\psi_2 = \frac{k[\pi-(\psi_2-\psi)]}{V_2\cos\theta_2}",
        k * (sp.pi - (psi2 - psi)) / (V2 * sp.cos(theta2)),
    ),
    "38": PrintedItem("38", r"\dot\theta_2 = \frac{k(-\theta_2-\theta)}{V_2}",
                      k * (-theta2 - theta) / V2),
}

#: Which derived rate each printed relative equation gives.
RELATIVE_RATE_OF: dict[str, str] = {
    "32": "R_dot",
    "33": "psi_dot",
    "34": "theta_dot",
    "35": "psi1_dot",
    "36": "theta1_dot",
    "37": "psi2_dot",
    "38": "theta2_dot",
}

# --- (39): the printed Jacobian, states (R, dpsi1, dpsi2, theta, theta1, theta2) --------------
JACOBIAN_39 = PrintedItem(
    "39",
    r"\begin{pmatrix} 0 & -V_1 & -V_2 & 0&0&0\\ \frac{V_1+V_2}{R^2} & \frac{-k}{V_1} &0&0&0&0\\"
    r" \frac{V_1+V_2}{R^2} & 0 & \frac{-k}{V_2} &0&0&0\\ 0&0&0&0& \frac{-V_1}{R} & \frac{V_2}{R}\\"
    r" 0&0&0& \frac{-k}{V_1} & \frac{k}{V_1} & 0\\ 0&0&0& \frac{-k}{V_2} & 0 & \frac{-k}{V_2}"
    r"\end{pmatrix}",
    sp.Matrix(
        [
            [0, -V1, -V2, 0, 0, 0],
            [(V1 + V2) / R**2, -k / V1, 0, 0, 0, 0],
            [(V1 + V2) / R**2, 0, -k / V2, 0, 0, 0],
            [0, 0, 0, 0, -V1 / R, V2 / R],
            [0, 0, 0, -k / V1, k / V1, 0],
            [0, 0, 0, -k / V2, 0, -k / V2],
        ]
    ),
)

#: Nominal (equilibrium) state printed before (39).
EQUILIBRIUM = PrintedItem(
    "section 4.1 equilibrium",
    r"R_0 = \frac{2V^2}{k\pi/2},\ \delta\psi_{10} = -\pi/2,\ \delta\psi_{20} = \pi/2,"
    r"\ \theta_0 = \theta_{10} = \theta_{20} = 0",
    sp.Tuple(2 * V**2 / (k * sp.pi / 2), -sp.pi / 2, sp.pi / 2, 0, 0, 0),
)

# --- (40)-(41): eigenvalues and the stability argument, with the paper's abbreviations ------
a1, a2, a3, a4 = sp.symbols("a_1 a_2 a_3 a_4", positive=True)
#: The paper's abbreviations, in terms of V, k and R.
ABBREVIATIONS = {a1: V, a2: 2 * V / R**2, a3: k / V, a4: V / R}

EIGENVALUES_40 = PrintedItem(
    "40",
    r"\lambda = -a_3, -a_3, -\tfrac12 a_3 \pm \sqrt{a_3^2 - 8 a_3 a_4}",
    sp.Tuple(
        -a3,
        -a3,
        -a3 / 2 + sp.sqrt(a3**2 - 8 * a3 * a4),
        -a3 / 2 - sp.sqrt(a3**2 - 8 * a3 * a4),
    ),
)

IDENTITIES_41 = PrintedItem(
    "41",
    r"a_3^2 = (k/V)^2,\ 8a_3a_4 = 2\pi(k/V)^2,\ 8a_1a_2 = \pi^2(k/V)^2",
    sp.Tuple(
        sp.Eq(a3**2, (k / V) ** 2),
        sp.Eq(8 * a3 * a4, 2 * sp.pi * (k / V) ** 2),
        sp.Eq(8 * a1 * a2, sp.pi**2 * (k / V) ** 2),
    ),
)

STABILITY_CLAIM = PrintedItem(
    "section 4.1 stability",
    r"8a_3a_4 > a_3^2 \text{ and } 8a_1a_2 > a_3^2 \Rightarrow \text{all the eigenvalues are "
    r"negative: the equilibrium is stable for all values of } k \text{ and } V",
)

# --- section 4.2: the n-UAV virtual-leader reduction ---------------------------------------
NUAV: dict[str, PrintedItem] = {
    "42-43": PrintedItem(
        "42-43",
        r"\psi_{Ci} = \frac{1}{n-1}\sum_{j\ne i}\psi_j,\quad"
        r" \theta_{Ci} = \frac{1}{n-1}\sum_{j\ne i}\theta_j",
    ),
    "44-46": PrintedItem(
        "44-46",
        r"R_{Ci} = \frac{1}{n-1}\sum_{j\ne i} R_{ij},\ \psi_{CCi} = \frac{1}{n-1}\sum_{j\ne i}"
        r"\psi_{ij},\ \theta_{CCi} = \frac{1}{n-1}\sum_{j\ne i}\theta_{ij}",
    ),
    "51": PrintedItem(
        "51",
        r"\psi_{ij} = \pi - \psi_{ji} \Rightarrow \sum_{j\ne 1}\psi_{CCj} = \pi(n-1) +"
        r" \sum_{j \ne 1}\psi_{1j}",
    ),
    "54": PrintedItem(
        "54",
        r"\dot\psi_{Ci} = \frac{k[\pi - (\psi_{Ci}-\psi_{CCi})]}{V\cos\theta_{Ci}}",
    ),
    "55": PrintedItem(
        "55",
        r"\eta_{CVi} = \frac{1}{n-1}\sum_{j\ne i} -k(\theta_j-\theta_{CCj}) = \frac{k}{n-1}"
        r"\left\{-\sum\theta_j - \sum\theta_{CCj}\right\}",
        # (left side as printed, right side as printed), sums over the n - 1 others
        (sp.Sum(-k * (theta_j[_j] - theta_CC[_j]), (_j, 1, n - 1)) / (n - 1),
         k / (n - 1) * (-sp.Sum(theta_j[_j], (_j, 1, n - 1))
                        - sp.Sum(theta_CC[_j], (_j, 1, n - 1)))),
    ),
    "57": PrintedItem(
        "57",
        r"\theta_{ij} = -\theta_{ji} \Rightarrow \sum_{j\ne 1}\theta_{CCj} = -\sum_{j\ne 1}"
        r"\theta_{1j}",
    ),
    "59": PrintedItem("59", r"\eta_{CVi} = -k\{\theta_{Ci} + \theta_{CCi}\}"),
    "section 4.2": PrintedItem(
        "section 4.2",
        r"\text{the linearised n-UAV system is similar to (39): the eigenvalues are negative and"
        r" the equilibrium of n UAVs is stable}",
    ),
}

# --- section 4.3 -------------------------------------------------------------------------------
STEADY_STATE_43 = PrintedItem(
    "section 4.3",
    r"\text{final value theorem on (39): } R_{ss} = \frac{2V^2 n}{k\pi},\ \theta = \theta_1 ="
    r" \theta_2 = 0",
    2 * V**2 * n / (k * sp.pi),
)
SETTLE_CLAIM = PrintedItem(
    "section 5.2 circle claim",
    r"\text{when the cohesion rule is applied, all the UAVs settle at the same altitude in a"
    r" circular trajectory of constant radius}",
)
ALTITUDE_61 = PrintedItem(
    "61",
    r"\eta_{Vi} = k\left[\tan^{-1}\frac{Z_{Ci}-z_i}{((X_{Ci}-x_i)^2+(Y_{Ci}-y_i)^2)^{0.5}}"
    r" - \theta_i\right],\ Z_{Ci}-z_i = \frac{1}{n-1}\sum_{j\ne i}(z_j - z_i)",
)

# --- section 2 and 3: rules and avoidance -----------------------------------------------------
RULES: dict[str, PrintedItem] = {
    "9": PrintedItem("9", r"\Delta\theta = \theta_{\rm reg} - \theta"),
    "12": PrintedItem("12", r"\psi_{Ci} = \arctan\left(\frac{Y_{Ci}-Y_i}{X_{Ci}-X_i}\right)",
                      sp.atan((Y_C - Y_i) / (X_C - X_i))),
    "18-19": PrintedItem("18-19", r"\psi_{Fi} = \frac{\psi_{Ri}+\psi_{Ni}}{2},\ "
                                  r"\theta_{Fi} = \frac{\theta_{Ri}+\theta_{Ni}}{2}"),
    "22": PrintedItem("22", r"\psi_{Di} = \arctan\left\{\frac{Y_i-Y_{Ci}}{X_{Ci}-X_i}\right\}",
                      sp.atan((Y_i - Y_C) / (X_C - X_i))),
    "23": PrintedItem("23", r"\theta_{Di} = \arctan\left\{\frac{Z_i-Z_{Ci}}"
                            r"{\sqrt{(Y_{Ci}-Y_i)^2+(X_{Ci}-X_i)^2}}\right\}",
                      sp.atan((Z_i - Z_C) / sp.sqrt((Y_C - Y_i)**2 + (X_C - X_i)**2))),
    "24-25": PrintedItem("24-25", r"\psi_{ALi} = \frac{1}{n_i}\sum_j\psi_j,\ "
                                  r"\theta_{ALi} = \frac{1}{n_i}\sum_j\theta_j"),
    "26": PrintedItem("26", r"w_{AVi} = 1 \text{ if } (P_i - C_{\rho,i}) \le \rho_{col},"
                            r"\ 0 \text{ if } (P_i - C_{\rho,i}) > \rho_{col}"),
    "27": PrintedItem("27", r"\psi_{AVi} = f_1(\pi/2) + \psi_i"),
    "29-30": PrintedItem("29-30", r"\theta_{AVi} = f_2(\pi/2) + \theta_i,\ f_2 = 1 \text{ if }"
                                  r" z_i \ge Z_{ca},\ -1 \text{ if } z_i < Z_{ca}"),
    "31": PrintedItem("31", r"d_{min} = d_1 \text{ if } (P_i - C_{\rho,i}) \le \rho_{exp},\ d_2"
                            r" \text{ if } (P_i - C_{\rho,i}) > \rho_{exp},\ d_1 > d_2"),
}


@dataclass(frozen=True)
class TurnRow:
    """One printed row of the turn-direction table (28).

    The row reads: ``f_1 = value`` if ``lo (<|<=) psi_i (<|<=) hi`` and
    ``coordinate (>=|<) reference``.
    """

    value: int
    lo: sp.Expr
    lo_inclusive: bool
    hi: sp.Expr
    hi_inclusive: bool
    coordinate: str  # "x" or "y"
    comparison: str  # ">=" or "<"
    reference: str  # "X_ca" or "Y_ca"


_p = sp.pi
#: Table (28) as printed, row by row.
TURN_TABLE_28: tuple[TurnRow, ...] = (
    TurnRow(1, _p / 4, False, 3 * _p / 4, True, "x", ">=", "X_ca"),
    TurnRow(-1, _p / 4, True, 3 * _p / 4, False, "x", "<", "X_ca"),
    TurnRow(-1, 5 * _p / 4, True, 7 * _p / 4, False, "x", "<", "X_ca"),
    TurnRow(1, 5 * _p / 4, True, 7 * _p / 4, False, "x", "<", "X_ca"),
    TurnRow(1, 3 * _p / 4, True, 7 * _p / 4, False, "y", ">=", "X_ca"),
    TurnRow(1, 3 * _p / 4, True, 5 * _p / 4, False, "y", ">=", "Y_ca"),
    TurnRow(-1, 3 * _p / 4, True, 5 * _p / 4, False, "y", "<", "Y_ca"),
    TurnRow(1, 7 * _p / 4, True, _p / 4, False, "y", "<", "Y_ca"),
)
TURN_TABLE_PROSE = (
    "the UAVs partition the plane into four regions by the lines X+Y=0 and X-Y=0 ... If the "
    "velocity lies in the first or third region, the UAV compares its y coordinates, otherwise "
    "it compares its x coordinates; both UAVs move normal to the original direction such that "
    "the distance between the UAVs increases"
)

# --- section 3.1 / 3.2 / 5: parameter statements -----------------------------------------------
GCA_COHESION_PROSE = PrintedItem(
    "section 3.1 w_c",
    r"\text{GCA: the cohesion rule weight } w_c \text{ is increased so that a UAV does not stray}",
)
ICA_COHESION_PROSE = PrintedItem(
    "section 3.2 w_c", r"\text{ICA: in contrast to GCA, } w_c \text{ is decreased}"
)
SECTION_5: dict[str, PrintedItem] = {
    "5.1 speed": PrintedItem("section 5.1 speed", r"V = 20\,\mathrm{m}^{-1}\,\mathrm{s}",
                             values={"V": 20, "unit": "m^-1 s"}),
    "5.2 speed": PrintedItem("section 5.2 speed", r"V = 20\,\mathrm{m}^{-1}\,\mathrm{s}",
                             values={"V": 20, "unit": "m^-1 s"}),
    "5.1 ranges": PrintedItem(
        "section 5.1 d1/d2",
        r"d_1 = 100\,\mathrm{m},\ d_2 = 200\,\mathrm{m},\ d_{min} = 125\,\mathrm{m},"
        r"\ \rho_{fix} = 600\,\mathrm{m}",
        values={"d1": 100, "d2": 200, "d_min": 125, "rho_fix": 600},
    ),
    "5.1 weights": PrintedItem(
        "section 5.1 weights",
        r"\text{nominal } w_c=0.5, w_h=0.7, w_d=0.5, w_{av}=0, w_f=0.12;\ \text{alien detected }"
        r" w_c=0.25, w_h=0.35, w_d=0.5, w_{av}=0.5, w_f=0.2",
        values={
            "nominal": {"w_c": 0.5, "w_h": 0.7, "w_d": 0.5, "w_av": 0.0, "w_f": 0.12},
            "alien": {"w_c": 0.25, "w_h": 0.35, "w_d": 0.5, "w_av": 0.5, "w_f": 0.2},
        },
    ),
    "5.2 parameters": PrintedItem(
        "section 5.2 parameters",
        r"\rho_{fix} = 600\,\mathrm{m},\ d_{min} = 100\,\mathrm{m},\ H_{min} = 600\,\mathrm{m},"
        r"\ V_{min} = 300\,\mathrm{m},\ X_D = 600\,\mathrm{m},\ Y_D = 0\,\mathrm{m}",
        values={"rho_fix": 600, "d_min": 100, "H_min": 600, "V_min": 300, "X_D": 600, "Y_D": 0},
    ),
    "5.2 weights": PrintedItem(
        "section 5.2 weights",
        r"\text{no alien } w_c=0.4, w_h=0.7, w_d=0.5, w_f=0.1, w_{av}=0;\ \text{alien }"
        r" w_c=0.2, w_h=0.35, w_d=0.5, w_f=0.2, w_{av}=0.5",
        values={
            "nominal": {"w_c": 0.4, "w_h": 0.7, "w_d": 0.5, "w_av": 0.0, "w_f": 0.1},
            "alien": {"w_c": 0.2, "w_h": 0.35, "w_d": 0.5, "w_av": 0.5, "w_f": 0.2},
        },
    ),
    "5.2 w_c range": PrintedItem(
        "section 5.2 w_c range", r"w_d = 0.5:\ 0.2 \le w_c \le 0.4",
        values={"w_c": (0.2, 0.4), "w_d": 0.5},
    ),
    "6 w_c range": PrintedItem(
        "section 6 w_c range",
        r"w_d, w_h \in [0.5, 0.7]:\ 0.2 \le w_c \le 0.3",
        values={"w_c": (0.2, 0.3), "w_d": (0.5, 0.7), "w_h": (0.5, 0.7)},
    ),
}
