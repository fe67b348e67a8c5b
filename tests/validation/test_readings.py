"""The readings audit: factors on constructed scenarios, the budget, verdicts on constructed
rows, and a reduced audit end to end through the CLI (resumable, JSON as the issue states)."""

from __future__ import annotations

import json

import pytest

from swarmstab.cli import main
from swarmstab.derivations.errors import InputError
from swarmstab.derivations.paper import SECTION_5
from swarmstab.stability.scenario import PRESETS
from swarmstab.validation import readings
from swarmstab.validation.evidence import audit_erratum
from swarmstab.validation.readings_factors import BY_NAME, FACTORS, configure, structure_radius


def test_every_factor_starts_at_todays_reading_and_each_level_changes_the_scenario():
    base = PRESETS["ica-3d"]
    assert configure(base, {f.name: 0 for f in FACTORS}) == base
    for f in FACTORS:
        for level in range(1, len(f.levels)):
            changed = configure(base, {f.name: level})
            if f.setter is None:  # acts on the outcome criterion only
                assert changed == base and structure_radius({f.name: level}) == f.levels[level]
            else:
                assert changed != base, (f.name, level)


def test_factor_levels_follow_the_paper():
    sc = configure(PRESETS["ica-3d"], {"eq31": 1})
    printed = SECTION_5["5.1 ranges"].values
    assert (sc.d1, sc.d2) == (printed["d1"], printed["d2"])
    h_min = SECTION_5["5.2 parameters"].values
    sc = configure(PRESETS["gca-3d"], {"boundary": 1})
    assert (sc.boundary_h, sc.boundary_v) == (h_min["H_min"], h_min["V_min"])
    g = configure(PRESETS["gca-3d"], {"gca_w_c": 1})
    assert g.alien_weights.w_c > g.weights.w_c  # raised, as section 3.1 says
    assert PRESETS["gca-3d"].alien_weights.w_c < PRESETS["gca-3d"].weights.w_c  # halved
    assert configure(PRESETS["gca-3d"], {"eta_limit": 1}).eta_H_max == \
        pytest.approx(2 * PRESETS["gca-3d"].eta_H_max, rel=1e-3)


def test_bad_configurations_are_refused():
    with pytest.raises(InputError, match="unknown factor 'zeta'"):
        configure(PRESETS["gca-3d"], {"zeta": 1})
    with pytest.raises(InputError, match=r"factor eq22: level must be 0\.\.1, got 2"):
        configure(PRESETS["gca-3d"], {"eq22": 2})


def test_budget_picks_the_resolution_or_refuses():
    assert readings.screen_design(18, 64)[1] == "IV"
    assert readings.screen_design(18, 30)[1] == "III"
    with pytest.raises(InputError, match="--budget 12 is too small to screen 18 factors"):
        readings.screen_design(18, 12)


def _row(config, changes, levels, items):
    return {"config": config, "changes": changes, "levels": levels, "items": items,
            "agreement": sum(items.values()) / len(items)}


def test_verdicts_on_constructed_rows():
    rows = [
        _row("nominal", [], {}, {"a": True, "b": False, "c": False, "d": False}),
        _row("k=1.0", ["k = 1"], {"k": 1}, {"a": True, "b": True, "c": False, "d": False}),
        _row("eq22=printed,k=1.0", ["eq22 = printed", "k = 1"], {"eq22": 1, "k": 1},
             {"a": False, "b": True, "c": True, "d": False}),
    ]
    v = {x["item"]: x for x in readings._verdicts(rows)}
    assert v["a"]["verdict"] == "reproduced under today's readings"
    assert v["b"]["verdict"] == "depends on unstated parameter(s): k = 1"  # fewest changes
    assert v["c"]["verdict"] == "reproduced under readings: eq22 = printed, k = 1"
    assert v["d"]["verdict"] == "not reproducible under any reading tried"
    assert v["b"]["reproduced_by"] == 2 and v["d"]["configurations"] == 3


def test_reduced_audit_through_the_cli_and_its_resume(tmp_path, capsys):
    argv = ["reproduce", "readings", "--quick", "--factors", "eq22,k", "--budget", "6",
            "--out", str(tmp_path), "--jobs", "2", "--json", "--quiet"]
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert {f["factor"] for f in doc["factors"]} == {"eq22", "k"}
    for f in doc["factors"]:
        assert {"factor", "levels", "table1_agree", "agreement"} <= set(f)
        e = f["table1_agree"]
        assert e["ci_low"] <= e["effect"] <= e["ci_high"]
    for key in ("best", "nominal"):
        assert {"table1_agree", "table2_agree", "claims_hold", "d_min_within"} <= \
            set(doc[key])
    assert doc["nominal"]["changes"] == []
    assert doc["best"]["agreement"] >= doc["nominal"]["agreement"]
    n_items = doc["nominal"]["items_count"]
    assert len(doc["verdicts"]) == n_items
    assert (tmp_path / "readings.json").is_file() and (tmp_path / "readings_effects.png").is_file()
    erratum = audit_erratum(doc)
    never = sum(v["verdict"].startswith("not reproducible") for v in doc["verdicts"])
    assert erratum.verdict == ("error" if never else "ambiguous")
    assert f"{never} items are reproduced under no reading" in erratum.consequence
    lines = (tmp_path / "readings-screen.jsonl").read_text().splitlines()
    # a rerun takes every configuration from the journals
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out)["best"] == doc["best"]
    assert (tmp_path / "readings-screen.jsonl").read_text().splitlines() == lines


@pytest.mark.parametrize(("argv", "needle"), [
    (["reproduce", "readings", "--quick"], "needs --out DIR"),
    (["reproduce", "readings", "--factors", "zeta", "--out", "{tmp}"], "unknown factor 'zeta'"),
    (["reproduce", "readings", "--budget", "5", "--out", "{tmp}"], "--budget 5 is too small"),
    (["reproduce", "readings", "--seeds", "3", "--out", "{tmp}"], "--seeds is fixed"),
    (["reproduce", "table1", "--budget", "9"], "--budget and --factors belong"),
    (["reproduce", "readings", "--factors", ",", "--out", "{tmp}"], "at least one factor"),
])
def test_readings_bad_input(argv, needle, capsys, tmp_path):
    out = tmp_path / "out"
    assert main([a.replace("{tmp}", str(out)) for a in argv]) == 2
    assert needle in capsys.readouterr().err
    assert not out.exists()  # refused before anything is written


def test_factor_names_are_unique_and_documented():
    assert len(BY_NAME) == len(FACTORS)
    assert all(f.kind in ("reading", "unstated", "variant") and f.text for f in FACTORS)
