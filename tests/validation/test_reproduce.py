"""Reproduction of section 5: data files, outcome criteria on constructed cases, reduced runs."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from swarmstab.cli import main
from swarmstab.stability.scenario import PRESETS, Weights
from swarmstab.stability.simulate import simulate
from swarmstab.validation import paper_data, reproduce
from swarmstab.validation.census import wilson
from swarmstab.validation.outcomes import (
    STRUCTURE_RADIUS,
    min_within_groups,
    table1_outcome,
    table2_success,
)


def test_table1_reconstruction_is_complete():
    t = paper_data.table1()
    assert set(t) == {(5.0 * i, s) for i in range(11) for s in (1, 2, 3)}
    assert set(t.values()) <= {"C", "CA", "GCA"}
    rows = paper_data.read_csv("table1")
    assert all(r["source"] and r["reading"] for r in rows)


def test_table1_reading_matches_the_prose():
    """Cells the prose of section 5.2 pins down independently of the garbled table."""
    t = paper_data.table1()
    assert t[(25.0, 1)] == "CA"  # Figure 15b: Scheme 1 avoids but loses the structure
    assert t[(25.0, 2)] == "GCA"  # Figure 16a
    assert t[(20.0, 2)] == "C"  # "below Z_D = 25, Scheme 2 fails"
    assert t[(50.0, 1)] == "GCA"  # Figure 15a
    assert all(t[(5.0 * i, 3)] == "GCA" for i in range(11))  # Scheme 3 for all conditions


def test_table2_and_claims():
    t = paper_data.table2()
    assert max(s for (m, s), ok in t.items() if m == "GCA" and ok) == 30.0
    assert max(s for (m, s), ok in t.items() if m == "ICA" and ok) == 20.0
    c = paper_data.claims()
    assert float(c["ica-sensor-range"]["value"]) == 400.0
    assert (float(c["fig14-w_c"]["value_high"]), float(c["conclusion-w_c"]["value_high"])) == \
        (0.4, 0.3)


def test_table1_outcome_criteria_on_constructed_cases():
    calm = np.full((10, 2), 120.0)
    strayed = calm.copy()
    strayed[6, 1] = STRUCTURE_RADIUS + 1.0  # one UAV leaves its group for a while
    assert table1_outcome(1, calm) == "C"
    assert table1_outcome(0, strayed) == "CA"
    assert table1_outcome(0, calm) == "GCA"
    assert table1_outcome(2, strayed) == "C"  # a collision dominates


def test_table2_criterion_on_constructed_cases():
    c_max = np.full((5, 2), 200.0)
    assert table2_success(25.0, c_max, rho=600.0)
    assert not table2_success(15.0, c_max, rho=600.0)  # D_min below 20 m
    c_max[2, 0] = 650.0
    assert not table2_success(25.0, c_max, rho=600.0)  # a group lost its stability


def _single_runs(sc, seeds: int) -> list:
    """Each seed simulated on its own (a batch of one): the cells below batch their seeds."""
    return [simulate(sc, seeds=[b]) for b in range(seeds)]


def test_reduced_table1_cell():
    """The cell's fractions and class are those of its seeds classified one by one, and its
    interval is the Wilson interval of the paper's class count."""
    seeds = 3
    row = reproduce.table1_cell(25.0, 3, seeds=seeds, horizon=110.0)[0]
    sc = replace(PRESETS["gca-3d"], z_offset=25.0, scheme="conflict-free", horizon=110.0,
                 k=2.0)
    labels = [table1_outcome(int(r.collisions_between[0]), r.series["c_max"][0])
              for r in _single_runs(sc, seeds)]
    for cls in ("C", "CA", "GCA"):
        assert row[f"fraction_{cls}"] == labels.count(cls) / seeds
    counts = {c: labels.count(c) for c in ("C", "CA", "GCA")}
    assert counts[row["ours"]] == max(counts.values())
    assert row["paper"] == paper_data.table1()[(25.0, 3)]
    assert (row["ci_low_paper_outcome"], row["ci_high_paper_outcome"]) == \
        wilson(labels.count(row["paper"]), seeds)
    for cls in ("C", "CA", "GCA"):
        assert (row[f"ci_low_{cls}"], row[f"ci_high_{cls}"]) == wilson(labels.count(cls), seeds)
    lo, hi = wilson(labels.count(row["paper"]), seeds)
    assert row["agree"] == (True if lo > 0.5 else False if hi < 0.5 else None)


def test_reduced_table2_cell():
    """Both success fractions are those of the seeds judged one by one, by the smallest
    distance between groups and within a group."""
    seeds = 2
    t2 = reproduce.table2_cell("ICA", 10.0, seeds=seeds, horizon=100.0)[0]
    sc = replace(PRESETS["ica-3d"], sigma=10.0, horizon=100.0)
    runs = _single_runs(sc, seeds)
    between = [table2_success(float(r.min_separation_between[0]), r.series["c_max"][0],
                              sc.rho) for r in runs]
    within = [table2_success(float(min_within_groups(r)[0]), r.series["c_max"][0], sc.rho)
              for r in runs]
    assert t2["success_fraction"] == sum(between) / seeds
    assert t2["success_fraction_within"] == sum(within) / seeds
    assert t2["paper"] == ("Yes" if paper_data.table2()[("ICA", 10.0)] else "No")
    for suffix, ok in (("", between), ("_within", within)):
        # the verdict of each reading from the Wilson interval of its count, by hand
        lo, hi = wilson(sum(ok), seeds)
        want = "Yes" if lo > 0.5 else "No" if hi < 0.5 else "inconclusive"
        assert t2[f"ours{suffix}"] == want
        assert t2[f"agree{suffix}"] == (None if want == "inconclusive"
                                        else want == t2["paper"])


def test_reduced_fig14_point_and_sensor_range_cell():
    seeds = 2
    f = reproduce.fig14_point(0.3, 0.5, 0.5, seeds=seeds, horizon=100.0)[0]
    base = PRESETS["gca-3d"]
    sc = replace(base, avoidance="none", groups=(base.groups[0],), horizon=100.0,
                 weights=Weights(w_c=0.3, w_d=0.5, w_h=0.5, w_f=base.weights.w_f, w_a=0.0))
    sizes = []
    for r in _single_runs(sc, seeds):
        half = r.times >= 50.0
        sizes.append(r.series["flock_size"][0, half, 0].mean())
    assert f["flock_size"] == pytest.approx(np.mean(sizes), rel=1e-12)
    assert f["flock_size_std"] == pytest.approx(np.std(sizes), rel=1e-9, abs=1e-12)
    s = reproduce.sensor_range_cell("GCA", 300.0, seeds=seeds, horizon=100.0)[0]
    sc = replace(PRESETS["gca-3d"], scheme="conflict-free", rho=300.0, z_offset=20.0,
                 horizon=100.0)
    ok = [table1_outcome(int(r.collisions_between[0]), r.series["c_max"][0]) == "GCA"
          for r in _single_runs(sc, seeds)]
    assert s["success_fraction"] == sum(ok) / seeds


def test_reproduce_cli_table1_json(tmp_path, capsys):
    code = main(["reproduce", "table1", "--quick", "--seeds", "2", "--json", "--quiet",
                 "--out", str(tmp_path)])
    rows = json.loads(capsys.readouterr().out)
    assert code == 0
    for r in rows:
        assert {"z_offset", "scheme", "ours", "paper"} <= set(r)
    assert (tmp_path / "table1_side_by_side.md").read_text().count("\n") == len(rows) + 2


@pytest.mark.parametrize(("argv", "needle"), [
    (["reproduce", "table1", "--seeds", "0"], "--seeds must be within [1, 100000], got 0"),
    (["reproduce", "table2", "--jobs", "0"], "--jobs must be within [1, 512], got 0"),
    (["reproduce", "figures"], "needs --out"),
])
def test_reproduce_bad_input(argv, needle, capsys):
    assert main(argv) == 2
    assert needle in capsys.readouterr().err


def test_claims_summary_is_plain_json():
    fake = {
        "sensor-range": [{"method": "ICA", "rho": 300.0, "success_fraction": np.float64(0.9),
                          "ci_low": np.float64(0.7), "ci_high": np.float64(0.97), "seeds": 20},
                         {"method": "GCA", "rho": 150.0, "success_fraction": np.float64(0.3),
                          "ci_low": np.float64(0.15), "ci_high": np.float64(0.52), "seeds": 20}],
        "table2": [{"method": "GCA", "sigma": s, "ours_within": "Yes" if s <= 30 else "No",
                    "ours": "Yes" if s <= 20 else "No",
                    "median_d_min_within": 25.0 if s <= 30 else 15.0,
                    "seeds": 20} for s in (0.0, 10.0, 20.0, 30.0, 40.0)],
    }
    claims = {c["claim"]: c for c in json.loads(json.dumps(reproduce.claims_summary(fake)))}
    assert claims["ica-sensor-range"]["holds"] is False  # 0.9 success at 300 m contradicts it
    # 0.3 [0.15, 0.52] straddles one half: neither holds nor fails
    assert claims["gca-sensor-range"]["holds"] is None
    assert claims["gca-noise"]["holds"] is True and claims["gca-noise"]["measured"] == 30.0
    assert "by the between-group D_min: 20.0" in claims["gca-noise"]["criterion"]
    assert claims["gca-noise-dmin"]["holds"] is True
    assert claims["gca-noise-dmin"]["measured"] == 30.0


def test_a_noise_claim_is_inconclusive_only_where_no_row_contradicts_it():
    """GCA's claimed limit is read from claims.csv; rows up to it succeed, rows above fail,
    and one row made inconclusive turns the verdict to None; one contradicting row to False."""
    limit = float(paper_data.claims()["gca-noise"]["value"])
    sigmas = (limit - 10.0, limit, limit + 10.0)

    def verdict(labels):
        rows = [{"method": "GCA", "sigma": s, "ours_within": lab, "ours": lab,
                 "median_d_min_within": 25.0, "seeds": 20}
                for s, lab in zip(sigmas, labels, strict=True)]
        return {c["claim"]: c for c in reproduce.claims_summary({"table2": rows})}[
            "gca-noise"]["holds"]

    assert verdict(("Yes", "Yes", "No")) is True
    assert verdict(("Yes", "inconclusive", "No")) is None
    assert verdict(("Yes", "inconclusive", "Yes")) is False
    assert verdict(("No", "Yes", "No")) is False


def test_within_group_d_min_is_the_smallest_same_group_distance_of_the_frames():
    """:func:`min_within_groups` against all pairs of the recorded states."""
    from dataclasses import replace as _replace

    from swarmstab.stability.scenario import PRESETS
    from swarmstab.stability.simulate import simulate
    from swarmstab.validation.outcomes import min_within_groups

    sc = _replace(PRESETS["gca-3d"], horizon=30.0)
    result = simulate(sc, seeds=[0, 1])
    group = np.repeat(np.arange(len(sc.groups)), [g.size for g in sc.groups])
    same = (group[:, None] == group[None, :]) & ~np.eye(len(group), dtype=bool)
    for b in range(2):
        P = result.states[b][..., :3]  # (F, N, 3)
        d = np.linalg.norm(P[:, :, None, :] - P[:, None, :, :], axis=-1)
        assert min_within_groups(result)[b] == pytest.approx(float(d[:, same].min()),
                                                             rel=1e-12)
