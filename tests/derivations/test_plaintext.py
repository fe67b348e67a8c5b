"""The terminal form of LaTeX reads back as the same expression."""

from __future__ import annotations

import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from sympy.parsing.sympy_parser import (
    implicit_multiplication_application,
    parse_expr,
    standard_transformations,
)

from swarmstab.derivations.plaintext import latex_to_text
from swarmstab.derivations.relative import derive_relative_model

NAMES = {name: sp.Symbol(name, real=True) for name in
         ("x", "y", "V", "k", "R", "psi", "theta", "theta_1", "theta_2", "V_1", "V_2")}
TRANSFORMS = (*standard_transformations, implicit_multiplication_application)


def read_back(text: str, names: dict[str, sp.Symbol] = NAMES) -> sp.Expr:
    """Parse the terminal form with ``names`` standing for its symbols (their assumptions
    included: a symbol parsed without them is another symbol)."""
    local = {**names, "pi": sp.pi, "sqrt": sp.sqrt, "sin": sp.sin, "cos": sp.cos}
    return parse_expr(text.replace("^", "**"), local_dict=local, transformations=TRANSFORMS)


ATOMS = st.sampled_from([NAMES[n] for n in NAMES] + [sp.pi, sp.Integer(2), sp.Rational(3, 4)])


def _combine(children):
    return st.one_of(
        st.tuples(children, children).map(lambda t: t[0] + t[1]),
        st.tuples(children, children).map(lambda t: t[0] * t[1]),
        st.tuples(children, children).map(lambda t: t[0] / (t[1] + 7)),
        children.map(sp.sin), children.map(sp.cos),
        children.map(lambda e: sp.sqrt(e ** 2 + 1)), children.map(lambda e: e ** 3),
    )


@settings(max_examples=150, deadline=None)
@given(st.recursive(ATOMS, _combine, max_leaves=6))
def test_sympy_latex_reads_back(expr):
    text = latex_to_text(sp.latex(expr))
    assert sp.simplify(read_back(text) - expr) == 0, text


def test_the_derived_relative_rates_read_back():
    """Every derived rate (32)-(38), printed as text, parses back to itself, each symbol read
    as the derivation's own (``V_1`` positive, ``psi_1`` real, ...)."""
    rates = derive_relative_model().rates
    checked = []
    for name, rate in rates.items():
        names = {s.name: s for s in rate.free_symbols}
        assert {"psi", "theta"} & set(names), name  # every rate involves the LOS angles
        back = read_back(latex_to_text(sp.latex(rate)), names)
        assert back.free_symbols == rate.free_symbols, name
        assert sp.simplify(back - rate) == 0, name
        checked.append(name)
    assert checked == list(rates) and len(checked) == 7


def test_matrices_and_fences():
    assert latex_to_text(sp.latex(sp.Matrix([[1, NAMES["x"]], [0, 2]]))) == "[1, x; 0, 2]"
    assert latex_to_text(r"\left\{a \right\}") == "{a}"
    assert latex_to_text(r"\dot R = \frac{1}{2 k}") == "R' = 1/(2 k)"
