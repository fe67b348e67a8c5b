"""``swarmstab safety`` and ``swarmstab validate safety``: outputs against the library and the
exact head-on distance, and bad input as one line with exit status 2."""

from __future__ import annotations

import json

import pytest

from swarmstab.cli import main
from swarmstab.stability import reachability as rc

pytest.importorskip("hj_reachability")

SMALL = ("--radius", "30", "--grid", "24")


def _run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_safety_json_holds_every_key_and_the_exact_head_on(capsys, tmp_path):
    plot = tmp_path / "sets.svg"
    code, out, _ = _run(capsys, "safety", *SMALL, "--mode", "non-cooperative", "--json",
                        "--plot", str(plot))
    assert code == 0
    d = json.loads(out)
    for key in ("mode", "head_on_distance", "guaranteed_range", "turn_radius", "grid",
                "convergence", "solve_seconds", "cached", "error_bound", "tube_time"):
        assert key in d
    L = 20.0**2 / 4.905
    assert d["turn_radius"] == pytest.approx(L)
    exact = rc.exact_head_on(30.0 / L, 1.0, "non-cooperative") * L
    assert d["head_on_exact"] == pytest.approx(exact)
    assert d["head_on_distance"] >= exact - 0.1  # the grid errs on the safe side
    assert d["guaranteed_range"] >= d["head_on_distance"] - 1e-9
    assert len(d["grid"]) == 3 and len(d["convergence"]["head_on_distance"]["values_m"]) == 3
    assert plot.read_text().startswith("<?xml")
    code, out, _ = _run(capsys, "safety", *SMALL, "--mode", "non-cooperative", "--json")
    assert json.loads(out)["cached"] is True


def test_safety_text_output(capsys):
    code, out, _ = _run(capsys, "safety", *SMALL, "--quiet")
    assert code == 0
    assert "head-on distance" in out and "guaranteed range" in out and "observed order" in out


@pytest.mark.parametrize("argv, needle", [
    (("--mode", "friendly"), "invalid choice"),
    (("--grid", "13"), "grid must be an even number"),
    (("--grid", "24"), "too coarse"),
    (("--speed", "-5"), "speed must be within"),
    (("--radius", "900"), "turn radii"),
    (("--speed2", "200"), "speed ratio"),
    (("--plot", "sets.txt"), "--plot"),
])
def test_safety_bad_input_is_one_line_and_exit_2(capsys, tmp_path, monkeypatch, argv, needle):
    monkeypatch.chdir(tmp_path)
    code, _, err = _run(capsys, "safety", *argv)
    assert code == 2
    assert needle in err and len(err.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_validate_safety_refuses_single_case_options(capsys):
    code, _, err = _run(capsys, "validate", "safety", "--n", "3")
    assert code == 2 and "--n" in err
