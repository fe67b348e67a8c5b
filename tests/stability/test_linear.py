"""python-control objects against the symbolic results."""

from __future__ import annotations

import numpy as np
import pytest

from swarmstab.derivations.errors import InputError
from swarmstab.derivations.linearize import derive_linearization
from swarmstab.derivations.symbols import V, k
from swarmstab.stability import compiled
from swarmstab.stability.linear import (
    OperatingPointError,
    eigen_locus,
    linear_model,
    operating_point,
    relative_system,
    unequal_speed_equilibrium,
)
from tests.spectra import assert_same_spectrum


def test_operating_point_linearize_and_damp(rng):
    for _ in range(3):
        v, g = rng.uniform(10, 40), rng.uniform(0.3, 3)
        lm = linear_model(v, v, g, g, guess=compiled.equilibrium_point()(v, g) * 1.03)
        np.testing.assert_allclose(lm.state, compiled.equilibrium_point()(v, g), rtol=1e-8,
                                   atol=1e-9)
        assert lm.jacobian_error < 1e-5 * max(1.0, g / v)  # finite-difference step of linearize
        assert_same_spectrum(lm.poles, compiled.closed_form_eigenvalues()(v, g), atol=1e-6)
        zeta = sorted(float(m.damping.subs({V: v, k: g})) for m in derive_linearization().modes
                      for _ in range(len(m.eigenvalues) * m.multiplicity))
        np.testing.assert_allclose(sorted(lm.damping), zeta, atol=1e-6)


def test_far_guess_fails_loudly():
    sys = relative_system(20, 20, 1, 1)
    with pytest.raises(OperatingPointError, match="no equilibrium found"):
        operating_point(sys, [100.0, 1.0, 1.0, 0.5, 0.1, 0.1])


def test_unequal_speed_equilibrium_is_a_rest_point():
    f = compiled.relative_rhs()
    for v2 in (12.0, 20.0, 31.0):
        x = unequal_speed_equilibrium(20.0, v2, 1.0)
        np.testing.assert_allclose(f(x, (20.0, v2, 1.0, 1.0)), 0.0, atol=1e-9)
    np.testing.assert_allclose(unequal_speed_equilibrium(20.0, 20.0, 1.0),
                               compiled.equilibrium_point()(20.0, 1.0), rtol=1e-9)


def test_loci():
    equal = eigen_locus("V2", [20.0])[0]
    base = eigen_locus("V", [20.0])[0]
    assert equal.exists
    assert_same_spectrum([complex(*e) for e in equal.eigenvalues],
                         [complex(*e) for e in base.eigenvalues], atol=1e-9)
    limited = eigen_locus("eta_max", [1.0, 2.0])
    assert limited[0].max_real == pytest.approx(0.0, abs=1e-12)  # saturated family: marginal
    assert_same_spectrum([complex(*e) for e in limited[1].eigenvalues],  # 2 > k pi/2: inactive
                         [complex(*e) for e in base.eigenvalues], atol=1e-12)
    w = eigen_locus("w_c", [0.5])[0]
    assert w.R0 == pytest.approx(eigen_locus("k", [0.5])[0].R0)
    with pytest.raises(InputError, match="parameter must be one of"):
        eigen_locus("mass", [1.0])
    with pytest.raises(InputError, match="k value must be within"):
        eigen_locus("k", [-1.0])


def test_locus_cli(tmp_path, capsys):
    import json

    from swarmstab.cli import main

    assert main(["locus", "V2", "--values", "10,20", "--json", "--plot",
                 str(tmp_path / "l.svg")]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["value"] for r in rows] == [10.0, 20.0] and (tmp_path / "l.svg").exists()
    assert main(["locus", "k", "--values", "1,-2"]) == 2
    assert "got -2" in capsys.readouterr().err
    assert main(["locus", "k", "--values", "1:2:1"]) == 2
