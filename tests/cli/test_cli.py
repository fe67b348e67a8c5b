"""The swarmstab CLI: outputs against closed forms and numpy, and bad-input handling."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from swarmstab.cli import main
from swarmstab.stability import compiled
from tests.spectra import assert_same_spectrum


def _run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_eigen_json_against_closed_form_and_fd_jacobian(capsys):
    code, out, _ = _run(capsys, "eigen", "--speed", "20", "--gain", "1", "--json")
    assert code == 0
    data = json.loads(out)
    for key in ("R0", "circle_radius", "eigenvalues", "damping", "natural_frequency", "stable"):
        assert key in data
    # closed-form case worked by hand: R0 = 4 V^2/(k pi), radius half of it
    assert data["R0"] == pytest.approx(4 * 400 / np.pi, rel=1e-12)
    assert data["circle_radius"] == pytest.approx(2 * 400 / np.pi, rel=1e-12)
    assert data["stable"] is True
    # eigenvalues against numpy on a finite-difference Jacobian of the lambdified model
    f = compiled.relative_rhs()
    x0 = compiled.equilibrium_point()(20.0, 1.0)
    J = np.empty((6, 6))
    for j in range(6):
        e = np.zeros(6)
        e[j] = 1e-6 * max(1, abs(x0[j]))
        J[:, j] = (f(x0 + e, (20, 20, 1, 1)) - f(x0 - e, (20, 20, 1, 1))) / (2 * e[j])
    ours = [complex(a, b) for a, b in data["eigenvalues"]]
    assert_same_spectrum(ours, np.linalg.eigvals(J), atol=1e-7)
    zeta = np.array(data["damping"])
    lam = np.array([complex(a, b) for a, b in data["eigenvalues"]])
    np.testing.assert_allclose(zeta, -lam.real / np.abs(lam), atol=1e-12)


def test_eigen_with_weight_equals_scaled_gain(capsys):
    _, out_w, _ = _run(capsys, "eigen", "--speed", "20", "--gain", "2", "--weight", "0.5",
                       "--json")
    _, out_k, _ = _run(capsys, "eigen", "--speed", "20", "--gain", "1", "--json")
    a, b = json.loads(out_w), json.loads(out_k)
    assert a["R0"] == pytest.approx(b["R0"])
    np.testing.assert_allclose(a["eigenvalues"], b["eigenvalues"], rtol=1e-12, atol=1e-15)


def test_eigen_with_active_load_limit(capsys):
    code, out, _ = _run(capsys, "eigen", "--speed", "20", "--gain", "1", "--eta-max", "1",
                        "--json")
    data = json.loads(out)
    assert code == 0 and data["saturated"] and not data["stable"] and data["marginal"]
    assert data["circle_radius"] == pytest.approx(400.0)  # V^2 / eta_max


def test_eigen_text(capsys):
    code, out, _ = _run(capsys, "eigen", "--speed", "20", "--gain", "1")
    assert code == 0 and "asymptotically stable" in out


def test_errata_json(capsys):
    code, out, _ = _run(capsys, "errata", "--json")
    rows = json.loads(out)
    assert code == 0 and rows
    for row in rows:
        assert {"equation", "verdict", "printed", "derived", "consequence"} <= set(row)
    assert {"34", "39", "section 4.3"} <= {r["equation"] for r in rows}


def test_errata_text(capsys):
    code, out, _ = _run(capsys, "errata")
    assert code == 0 and "(39) ERROR" in out


def test_derive(capsys):
    code, out, _ = _run(capsys, "derive")
    assert code == 0 and "characteristic polynomial" in out
    code, out, _ = _run(capsys, "derive", "--latex")
    assert code == 0 and "\\frac" in out


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["eigen", "--speed", "-1", "--gain", "1"],
         "speed must be within [0.001, 10000] m/s, got -1"),
        (["eigen", "--speed", "0", "--gain", "1"], "speed must be within"),
        (["eigen", "--speed", "nan", "--gain", "1"], "speed must be finite"),
        (["eigen", "--speed", "20", "--gain", "inf"], "gain must be finite"),
        (["eigen", "--speed", "abc", "--gain", "1"], "speed must be a number"),
        (["eigen", "--speed", "20", "--gain", "1", "--weight", "-2"],
         "weight must be within [1e-06, 1000]"),
        (["eigen", "--speed", "20", "--gain", "1", "--eta-max", "0"],
         "eta_max must be within [1e-06, 1e+06] m/s^2"),
        (["eigen", "--gain", "1"], "required"),
        (["nonsense"], "invalid choice"),
        ([], "required"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(argv, needle):
    proc = subprocess.run([sys.executable, "-m", "swarmstab.cli", *argv], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0]
    assert "Traceback" not in proc.stderr


def test_help_of_each_subcommand():
    for sub in ("derive", "eigen", "errata"):
        proc = subprocess.run([sys.executable, "-m", "swarmstab.cli", sub, "--help"],
                              capture_output=True, text=True, timeout=60)
        assert proc.returncode == 0 and "usage" in proc.stdout
