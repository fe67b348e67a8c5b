"""Reduced-size validation experiments: derivation against the nonlinear simulator."""

from __future__ import annotations

import json

import numpy as np
import pytest

from swarmstab.cli import main
from swarmstab.validation import census, eigen_fit, nuav, radius
from swarmstab.validation.runner import Task, run_tasks


def test_eigenvalues_from_the_simulation_converge_in_epsilon():
    """Nonlinear terms bias the fitted linear map by O(epsilon): the relative eigenvalue error
    must stay below 2 epsilon and fall ~10x when epsilon does (dt = 0.05 s: RK4 error
    (k/V dt)^4 ~ 1e-11 is negligible)."""
    rows = [eigen_fit.run_case(e, 0.05, 20.0, 1.0, 120.0)[0] for e in (1e-2, 1e-3)]
    for r in rows:
        assert r["rel_error"] < 2 * r["epsilon"]
    order = np.log(rows[0]["rel_error"] / rows[1]["rel_error"]) / np.log(10)
    assert 0.8 < order < 1.2


def test_eigenvalues_from_the_simulation_converge_in_dt():
    """At epsilon = 1e-5 the error is dominated by RK4: halving dt from 1 s must cut it by
    more than 2^3.5."""
    a = eigen_fit.run_case(1e-5, 1.0, 20.0, 1.0, 120.0)[0]["rel_error"]
    b = eigen_fit.run_case(1e-5, 0.5, 20.0, 1.0, 120.0)[0]["rel_error"]
    assert a / b > 2**3.5


@pytest.mark.parametrize(("n", "dims"), [(2, 2), (3, 3), (5, 2)])
def test_measured_radius_matches_the_derivation(n, dims):
    """After 320 s the slowest mode (rate k/(2V) = 0.025/s) has decayed by e^-8 ~ 3e-4, so
    a settled run must match 2 V^2/(k pi) within 1e-3; the paper's 2 V^2 n/(k pi) is n times
    off."""
    row = radius.run_case(n, 20.0, 1.0, 1.0, None, dims, seed=0, horizon=400.0)[0]
    assert row["outcome"] == "single circle"
    assert row["rel_error"] < 1e-3
    assert row["measured_to_centroid_of_others"] == pytest.approx(
        row["predicted_to_centroid_of_others"], rel=1e-3)
    assert row["paper_value"] == pytest.approx(n * row["predicted_radius"])


def test_load_limited_radius():
    """eta_max = 1 < k pi/2: every UAV saturates and turns on V^2/eta_max = 400 m, but the
    derived spectrum on the saturated family is 0, +- i eta_max/V: the distance about the
    centroid keeps oscillating (no settling), exactly as the linearisation predicts."""
    row = radius.run_case(2, 20.0, 1.0, 1.0, 1.0, 2, seed=0, horizon=600.0)[0]
    assert row["predicted_radius"] == pytest.approx(400.0)
    assert row["eta_H"] == pytest.approx(1.0, rel=1e-9)
    assert row["turn_rel_error"] < 1e-9
    assert row["outcome"] == "limit cycle" and row["radius_variation"] > 0.01


def test_census_fractions_and_intervals():
    rows = census.run_census(3, 3, seeds=4, horizon=200.0)
    assert sum(r["count"] for r in rows) == 4
    for r in rows:
        assert r["ci_low"] <= r["fraction"] <= r["ci_high"]
    assert census.wilson(0, 10)[0] == 0.0 and census.wilson(10, 10)[1] == 1.0


@pytest.mark.parametrize("n", [2, 3, 4])
def test_nuav_spectrum(n):
    row = nuav.run_case(n, 20.0, 1.0)[0]
    assert row["equilibrium_residual"] < 1e-9
    assert row["contains_two_uav_spectrum"]
    assert row["zero_modes"] == row["expected_zero_modes"]
    assert row["translation_modes"] == 2
    assert row["max_real_nonneutral"] < 0


def _square(x):
    return [{"x": x, "y": x * x}]


def test_runner_parallel_matches_serial(tmp_path):
    tasks = [Task(f"x={i}", _square, {"x": i}) for i in range(4)]
    assert run_tasks("p", tasks, None, jobs=2, progress=False) == \
        run_tasks("s", tasks, None, jobs=1, progress=False)


def test_validate_cli(tmp_path, capsys):
    code = main(["validate", "nuav", "--quick", "--json", "--out", str(tmp_path), "--quiet"])
    rows = json.loads(capsys.readouterr().out)
    assert code == 0 and [r["n"] for r in rows] == [2, 3, 4]
    assert (tmp_path / "nuav.csv").exists() and (tmp_path / "figures" / "nuav.png").exists()


@pytest.mark.parametrize(("argv", "needle"), [
    (["validate", "nuav", "--jobs", "0"], "--jobs must be within [1, 512], got 0"),
    (["validate", "eigen", "--n", "3"],
     "--n does not apply to 'validate eigen' (only to radius, orbits, basins)"),
    (["validate", "basins", "--seed", "3"],
     "--seed does not apply to 'validate basins' (only to radius, orbits)"),
    (["validate", "all", "--grid", "9"], "apply to one experiment, not to 'validate all'"),
    (["validate", "radius", "--n", "1"], "--n must be within [2, 1000], got 1"),
    (["validate", "radius", "--speed", "-3"], "speed must be within [0.001, 10000] m/s, got -3"),
])
def test_validate_bad_input(argv, needle, capsys):
    assert main(argv) == 2
    assert needle in capsys.readouterr().err
