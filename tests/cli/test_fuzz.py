"""Bad input never crashes: every case exits 0 with valid output or 2 with one error line.

The explicit cases are those a new user's bad-input sweep found; hypothesis then draws
``--set`` overrides and whole TOML documents. No case may print a traceback, and a failed
case leaves no output file.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from swarmstab.cli import main
from swarmstab.derivations.errors import InputError
from swarmstab.stability.scenario import PRESETS, Scenario
from swarmstab.stability.scenario_io import TYPES, apply_overrides, load_scenario


def _outcome(capsys, argv: list[str]) -> tuple[int, str, str]:
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def _assert_clean(code: int, out: str, err: str, argv: list[str]) -> None:
    assert "Traceback" not in err and "Traceback" not in out, argv
    assert code in (0, 2), (argv, code, err)
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and "error:" in lines[0], (argv, err)
    elif "--json" in argv:
        json.loads(out)  # strict JSON: no NaN or Infinity


SHORT = ["--set", "horizon=2", "--quiet"]
CASES = [
    # non-finite values reach --json output: null with a reason, never a crash
    ["simulate", "gca-2d-head-on", "--set", "group2.size=1", "--json", *SHORT],
    ["simulate", "cohesion-3d-circle", "--json", *SHORT],
    ["simulate", "gca-2d-head-on", "--set", "neighbour_search=kdtree", "--json", *SHORT],
    ["simulate", "gca-2d-head-on", "--set", "dense_limit=2", "--json", *SHORT],
    ["simulate", "gca-2d-head-on", "--set", "V=1e200", "--json", *SHORT],
    ["simulate", "gca-2d-head-on", "--set", "group1.x=1e200", "--json", *SHORT],
    ["simulate", "gca-2d-head-on", "--set", "group1.spread=1e200", "--json", *SHORT],
    ["simulate", "gca-3d", "--set", "z_offset=1e200", "--json", *SHORT],
    ["simulate", "gca-2d-head-on", "--set", "z_offset=5", *SHORT],
    ["simulate", "gca-2d-head-on", "--set", "weights.w_c=1e300", "--json", *SHORT],
    ["simulate", "gca-2d-head-on", "--set", "alien_weights.w_av=1e9", *SHORT],
    ["eigen", "--speed", "20", "--gain", "1e-308", "--json"],
    ["eigen", "--speed", "20", "--gain", "1", "--eta-max", "1e-308", "--json"],
    ["eigen", "--speed", "1e308", "--gain", "1"],
    ["eigen", "--speed", "1e-308", "--gain", "1"],
    ["eigen", "--speed", "20", "--gain", "1e308"],
    ["eigen", "--speed", "20", "--gain", "1e-11", "--json"],
    ["eigen", "--speed", "20", "--gain", "1", "--weight", "1e-300"],
    ["locus", "V", "--values", "1e308,2e308", "--json"],
    ["locus", "V2", "--values", "5e-324:1:3"],
    ["locus", "V", "--values", ""],
    ["locus", "V", "--values", ","],
    ["locus", "V", "--values", "1,,2"],
    ["locus", "V", "--values", "1,2,"],
    ["locus", "V", "--values", "5e-324"],
    ["locus", "V", "--values", "1:2:1"],
    ["locus", "k", "--values", "nan"],
    ["locus", "w_c", "--values", "1e-300", "--gain", "1e-11"],
    # overflow of step counts and redraw epochs
    ["simulate", "gca-2d-head-on", "--set", "redraw_interval=1e-308", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "dt=1e-308", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "horizon=1e308", "--quiet"],
    # memory and time
    ["simulate", "gca-2d-head-on", "--set", "horizon=1e9", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "dt=1e-6", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "group1.size=100000", "--set",
     "neighbour_search=all-pairs", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "group1.size=100000", "--set",
     "group1.min_spacing=0", "--quiet"],
    ["simulate", "gca-2d-head-on", "--runs", "1000000", "--quiet"],  # about 90 GiB
    ["simulate", "gca-2d-head-on", "--runs", "1e9", "--quiet"],
    ["simulate", "gca-2d-head-on", "--runs", "-3", "--quiet"],
    # silently odd results, now refused
    ["simulate", "gca-2d-head-on", "--set", "horizon=10", "--set", "dt=1e6", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "dt=5", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "horizon=10.05", "--quiet"],
    ["simulate", "gca-3d", "--set", "group1.pitch_deg=70", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "dims=2.0", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "dims=4", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "seed=-1", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "name=", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "group1.name=", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "groups.name=X", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "record_every=0", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "theta_max_deg=95", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "rho_col=none", *SHORT],
    ["simulate", "gca-2d-head-on", "--set", "=3", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "group0.size=3", "--quiet"],
    ["simulate", "gca-2d-head-on", "--set", "weights.w_z=3", "--quiet"],
    ["simulate", "ica-3d", "--set", "d1=50", "--set", "d2=40", *SHORT],
    ["simulate", "no-such-preset"],
    ["validate", "radius", "--jobs", "0"],
    ["validate", "census", "--n", "5"],
    ["reproduce", "table1", "--seeds", "0"],
    ["report", "--jobs", "0"],
    ["report", "--check", "--quick"],
    ["bench", "--only", "nothing"],
]


@pytest.mark.parametrize("argv", CASES, ids=lambda a: " ".join(a)[:70])
def test_listed_cases(capsys, argv):
    code, out, err = _outcome(capsys, argv)
    _assert_clean(code, out, err, argv)


def test_missing_values_are_null_with_a_reason(capsys):
    argv = ["simulate", "gca-2d-head-on", "--set", "group2.size=1", "--json", *SHORT]
    code, out, _ = _outcome(capsys, argv)
    data = json.loads(out)
    assert code == 0 and data["d_min_within"][1] is None
    assert "one UAV" in data["missing"]["d_min_within[1]"]


def test_overrides_are_validated_together(capsys):
    # d1=50 alone is below the default d2=100; with d2=40 the final scenario is valid
    sc = apply_overrides(PRESETS["ica-3d"], ["d1=50", "d2=40"])
    assert (sc.d1, sc.d2) == (50.0, 40.0)


def test_gain_scale_of_the_stability_verdict(capsys):
    code, out, _ = _outcome(capsys, ["eigen", "--speed", "20", "--gain", "1e-11", "--json"])
    data = json.loads(out)
    assert code == 0 and data["stable"] and not data["marginal"]


@pytest.mark.parametrize("target", ["{ro}/x.png", "{file}/x.png", "/proc/swarmstab/x.png",
                                    "x.xyz", "noext", "", "{dir}"])
def test_bad_output_paths_before_any_work(tmp_path, capsys, target):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    (tmp_path / "afile").write_text("x")
    path = target.format(ro=ro, file=tmp_path / "afile", dir=tmp_path)
    if target.startswith("{ro}") and os.geteuid() == 0:
        path = "/proc/self/x.png"  # root writes through mode bits; /proc refuses everyone
    argv = ["simulate", "gca-3d", "--plot", path, "--save", str(tmp_path / "t.npz"), *SHORT]
    code, _, err = _outcome(capsys, argv)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "t.npz").exists()


def test_failed_plot_removes_the_saved_file(tmp_path, capsys, monkeypatch):
    from swarmstab.stability import plotting

    def broken(*_args, **_kwargs):
        raise InputError("plot failed on purpose")

    monkeypatch.setattr(plotting, "save_figure", broken)
    argv = ["simulate", "gca-3d", "--plot", str(tmp_path / "f.png"), "--save",
            str(tmp_path / "t.npz"), *SHORT]
    code, _, _ = _outcome(capsys, argv)
    assert code == 2 and list(tmp_path.iterdir()) == []


def _scenario_files(tmp_path: Path) -> dict[str, Path]:
    files = {}

    def put(name: str, data: bytes) -> None:
        files[name] = tmp_path / name
        files[name].write_bytes(data)

    put("bom.toml", b'\xef\xbb\xbfbase = "gca-3d"\nhorizon = 2.0\n')
    put("latin.toml", 'name = "café"\n'.encode("latin-1"))
    put("binary.toml", bytes(range(256)))
    put("groups-ints.toml", b"groups = [1, 2]\n")
    put("groups-strings.toml", b'groups = ["a"]\n')
    put("groups-arrays.toml", b"groups = [[1,2]]\n")
    put("base-array.toml", b'base = ["gca-3d"]\n')
    put("base-table.toml", b"[base]\nx = 1\n")
    put("deep.toml", b"x = " + b"[" * 5000 + b"]" * 5000 + b"\n")
    put("no-name.toml", b"[[groups]]\nsize = 3\n")
    put("name-array.toml", b'name = [1]\n[[groups]]\nname = "A"\nsize = 2\n')
    put("empty.toml", b"")
    put("weights-array.toml", b'base = "gca-3d"\nweights = [1]\n')
    put("bool-speed.toml", b'base = "gca-3d"\nV = true\n')
    put("huge.toml", b"# " + b"x" * (2 << 20) + b"\n")
    (tmp_path / "dir.toml").mkdir()
    files["dir.toml"] = tmp_path / "dir.toml"
    os.mkfifo(tmp_path / "fifo.toml")
    files["fifo.toml"] = tmp_path / "fifo.toml"
    files["missing.toml"] = tmp_path / "missing.toml"
    return files


def test_scenario_files(tmp_path, capsys):
    for name, path in _scenario_files(tmp_path).items():
        argv = ["simulate", str(path), "--json", "--quiet"]
        code, out, err = _outcome(capsys, argv)
        _assert_clean(code, out, err, argv)
        assert code == (0 if name == "bom.toml" else 2), (name, err)


def test_unreadable_scenario_file(tmp_path, capsys):
    """A file that cannot be read: mode 000 (which root reads through) and, for everyone,
    root included, the reading process's own memory at offset 0 (``/proc/self/mem``: EIO)."""
    path = tmp_path / "secret.toml"
    path.write_text('base = "gca-3d"\n')
    path.chmod(0)
    cases = [] if os.access(path, os.R_OK) else [path]
    if Path("/proc/self/mem").exists():
        link = tmp_path / "memory.toml"
        link.symlink_to("/proc/self/mem")
        cases.append(link)
    assert cases, "no unreadable file on this system"
    for case in cases:
        code, _, err = _outcome(capsys, ["simulate", str(case)])
        assert code == 2 and f"scenario file {str(case)!r} cannot be read" in err


def test_broken_pipe_is_quiet():
    proc = subprocess.run(f"{sys.executable} -m swarmstab.cli errata | head -1", shell=True,
                          capture_output=True, text=True, timeout=300)
    assert proc.stdout.strip().startswith("(")
    assert "Traceback" not in proc.stderr and "BrokenPipe" not in proc.stderr


# --- hypothesis: overrides and documents ------------------------------------------------------
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -1.0, 1e-308, 5e-324, 1e308, 1e200, 0.5, 2.0, 20.0, 600.0]),
    st.integers(-10**12, 10**12),
)
TEXT = st.one_of(st.text(max_size=8), st.sampled_from(["none", "true", "gca", "kdtree"]))
KEYS = st.one_of(
    st.sampled_from(sorted(k for k, v in TYPES[Scenario].items()
                           if v not in ("Weights", "groups"))),
    st.sampled_from(["weights.w_c", "alien_weights.w_av", "group1.size", "group2.x",
                     "groups.spread", "group1.min_spacing", "group2.pitch_deg", "bogus"]),
)


def _cheap(sc) -> bool:
    return sc.n_uavs * sc.steps <= 20_000 and sc.n_uavs <= 40


@settings(max_examples=120, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.tuples(KEYS, st.one_of(NUMBERS.map(repr), TEXT)), max_size=4),
       st.sampled_from(sorted(PRESETS)))
def test_drawn_overrides(capsys, items, preset):
    argv_set = [f"{k}={v}" for k, v in items]
    try:
        sc = apply_overrides(PRESETS[preset], argv_set)
    except InputError as exc:
        assert "\n" not in str(exc) and str(exc)
        return
    if _cheap(sc):
        argv = ["simulate", preset, "--json", "--quiet"]
        for a in argv_set:
            argv += ["--set", a]
        code, out, err = _outcome(capsys, argv)
        _assert_clean(code, out, err, argv)


VALUES = st.recursive(
    st.one_of(NUMBERS, TEXT, st.booleans()),
    lambda inner: st.one_of(st.lists(inner, max_size=3),
                            st.dictionaries(st.sampled_from(["name", "size", "x", "w_c", "V",
                                                             "q"]), inner, max_size=3)),
    max_leaves=8,
)
DOC_KEYS = st.sampled_from(["base", "name", "dims", "V", "k", "groups", "weights", "scheme",
                            "horizon", "dt", "sigma", "rho_col", "nonsense"])


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        if v != v:
            return "nan"
        if v in (float("inf"), float("-inf")):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + "}"


@settings(max_examples=150, deadline=None)
@given(st.dictionaries(DOC_KEYS, VALUES, max_size=5))
def test_drawn_documents(tmp_path_factory, doc):
    path = tmp_path_factory.mktemp("doc") / "drawn.toml"
    path.write_text("".join(f"{k} = {_toml_value(v)}\n" for k, v in doc.items()))
    try:
        load_scenario(str(path))
    except InputError as exc:
        assert "\n" not in str(exc).strip()
