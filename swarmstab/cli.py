"""The ``swarmstab`` command line: the composition root of the project.

Subcommands import what they need lazily. Every failure is one line on stderr and an exit
status, never a traceback: bad input 2, a failed internal check 3, worker processes lost to
the system (as to the out-of-memory killer) 71, a failure of the machine's files (a full disk,
a name too long, a directory where a file is due) 74, an interrupt (Ctrl-C, SIGTERM) 130; a
closed output pipe (``swarmstab errata | head``) ends quietly. 70 is left for bugs.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import signal
import sys
import textwrap
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from swarmstab.derivations.errors import CheckFailedError, InputError
from swarmstab.support.failures import (
    SchedulerUnavailableError,
    WorkersLostError,
    signal_received,
)

EXIT_USAGE = 2
EXIT_CHECK = 3
EXIT_INTERNAL = 70
EXIT_UNAVAILABLE = 69  # sysexits EX_UNAVAILABLE: the Dask scheduler did not answer
EXIT_OSERR = 71  # sysexits EX_OSERR: the system took the worker processes away
EXIT_IOERR = 74  # sysexits EX_IOERR: a file could not be written or read (disk full, ...)
EXIT_INTERRUPT = 130
EXIT_PIPE = 141

DESCRIPTION = """\
swarmstab checks the stability analysis of UAV swarms that pursue each other and the
collision avoidance between UAV clusters of the paper "Collision avoidance between UAV clusters
using swarm intelligence techniques": the exact derivation of its equations (derive, eigen,
locus, errata), a nonlinear simulator of N UAVs with the five swarm rules and group-wise (GCA)
or individual (ICA) collision avoidance (simulate, bench), experiments that hold the two
against each other and against the paper's tables (validate, reproduce), and the derivation
report built from all of it (report)."""


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _number(name: str, kind: str) -> Callable[[str], float]:
    """An argparse type: a number inside the documented range ``kind``."""
    from swarmstab.support.checks import check_number

    def parse(text: str) -> float:
        try:
            return check_number(name, text, kind)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = name
    return parse


def _count(name: str, lo: int = 1, hi: int = 10**6) -> Callable[[str], int]:
    """An argparse type: an integer in ``[lo, hi]``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"{name} must be within [{lo}, {hi}], got {value}")
        return value

    parse.__name__ = name
    return parse


def _print_json(payload: Any) -> None:
    """Strict JSON on stdout: non-finite numbers become null, listed under ``missing``."""
    from swarmstab.support.outputs import json_ready

    missing: dict[str, str] = {}
    plain = json_ready(payload, missing)
    if missing:
        if isinstance(plain, dict):
            plain.setdefault("missing", {}).update(
                {k: v for k, v in missing.items() if k not in plain.get("missing", {})})
        else:
            print("note: non-finite values written as null: " + ", ".join(
                f"{k} ({v})" for k, v in missing.items()), file=sys.stderr)
    print(json.dumps(plain, indent=1, allow_nan=False))


def _cmd_derive(args: argparse.Namespace) -> int:
    import sympy as sp

    from swarmstab.derivations.summary import derived_objects
    from swarmstab.derivations.symbols import to_latex

    section = None
    for obj in derived_objects():
        if obj.section != section:
            section = obj.section
            print(f"\n== {section} ==")
        if args.latex:
            print(f"{obj.name}: {to_latex(obj.expr)}")
        else:
            body = sp.pretty(obj.expr, use_unicode=False, wrap_line=False)
            if "\n" in body:
                print(f"{obj.name}:\n{textwrap.indent(body, '    ')}")
            else:
                print(f"{obj.name}: {body}")
    return 0


def _cmd_eigen(args: argparse.Namespace) -> int:
    from swarmstab.stability.eigen import EigenParams, evaluate_eigen

    result = evaluate_eigen(
        EigenParams(V=args.speed, k=args.gain, w_c=args.weight, eta_H_max=args.eta_max)
    )
    if args.json:
        _print_json(result.as_dict())
        return 0
    print(f"speed V = {result.speed:g} m/s, gain k = {result.gain:g}, weight w_c = "
          f"{result.weight:g} (effective gain {result.effective_gain:g})")
    if result.eta_max is not None:
        state = "saturated: load-limited family at Delta_phi = pi" if result.saturated else (
            "not active")
        print(f"load-factor limit eta_H_max = {result.eta_max:g} m/s^2 ({state})")
    print(f"separation R0     = {result.R0:.6g} m")
    print(f"circle radius     = {result.circle_radius:.6g} m")
    print(f"turn rate         = {result.turn_rate:.6g} rad/s")
    print(f"{'eigenvalue':>30}  {'damping':>9}  {'w_n (rad/s)':>12}")
    for (re, im), zeta, wn in zip(result.eigenvalues, result.damping, result.natural_frequency,
                                  strict=True):
        z = "-" if zeta is None else f"{zeta:.6f}"
        print(f"{re:>14.6g} {im:+14.6g}j  {z:>9}  {wn:>12.6g}")
    verdict = "asymptotically stable" if result.stable else (
        "marginal (linearisation undecided)" if result.marginal else "unstable")
    print(f"stability: {verdict}; |closed form - numpy.linalg.eig| <= {result.max_abs_error:.2e}")
    return 0


def _cmd_errata(args: argparse.Namespace) -> int:
    from swarmstab.derivations.errata import derive_errata
    from swarmstab.derivations.plaintext import latex_to_text

    items = (*derive_errata(), *_numerical_errata())
    if args.json:
        _print_json([e.as_dict() for e in items])
        return 0
    counts: dict[str, int] = {}
    show = (lambda t: t) if args.latex else latex_to_text
    for e in items:
        counts[e.verdict] = counts.get(e.verdict, 0) + 1
        print(f"({e.equation}) {e.verdict.upper()}")
        for label, text in (("printed", e.printed), ("derived", e.derived),
                            ("consequence", e.consequence), ("evidence", e.evidence)):
            print(textwrap.fill(show(text), width=96, initial_indent=f"    {label}: ",
                                subsequent_indent="        ", break_long_words=False,
                                break_on_hyphens=False))
    print("\n" + ", ".join(f"{v}: {c}" for v, c in sorted(counts.items())))
    return 0


def _numerical_errata() -> tuple:
    """Errata items whose evidence comes from simulation, when the committed report results
    for them are current (nothing is computed here)."""
    from swarmstab.validation import store
    from swarmstab.validation.evidence import settle_erratum

    census, orbit_rows = store.cached_rows("census"), store.cached_rows("orbits")
    if census is None or orbit_rows is None:
        return ()
    return (settle_erratum(census, orbit_rows),)


def _cmd_simulate(args: argparse.Namespace) -> int:
    import dataclasses

    import numpy as np

    from swarmstab.stability.scenario_io import apply_overrides, load_scenario
    from swarmstab.stability.simulate import simulate
    from swarmstab.support.describe import describe_batch, describe_run
    from swarmstab.support.outputs import PLOT_FORMATS, OutputSet, check_output_file
    from swarmstab.support.progress import Progress

    plot_path = check_output_file(args.plot, "--plot", PLOT_FORMATS) \
        if args.plot is not None else None
    save_path = check_output_file(args.save, "--save", ("npz",)) \
        if args.save is not None else None
    if plot_path is not None and save_path is not None and \
            plot_path.resolve() == save_path.resolve():
        raise InputError(f"--plot and --save name the same file {args.plot!r}")
    scenario = apply_overrides(load_scenario(args.scenario), args.set or [])
    if scenario.seed + args.runs - 1 > 2**63 - 1:
        raise InputError(f"seed + runs - 1 must be below 2^63, got seed {scenario.seed}")
    seeds = [scenario.seed + r for r in range(args.runs)]
    bar = Progress(f"simulate {scenario.name}", enabled=None if not args.quiet else False,
                   unit="step")
    result = simulate(scenario, seeds=seeds, progress=bar, backend=args.backend)
    summaries = [result.summary(r) for r in range(args.runs)]
    outputs = OutputSet()
    if save_path is not None:
        def save(tmp: Path) -> None:
            with open(tmp, "wb") as fh:
                np.savez_compressed(
                    fh, times=result.times, states=result.states, group=result.group,
                    seeds=np.array(result.seeds),
                    scenario=json.dumps(dataclasses.asdict(scenario)),
                )
        outputs.add(save_path, save)
    if plot_path is not None:
        from swarmstab.stability.plotting import save_figure, simulation_plot

        figure = simulation_plot(result)
        outputs.add(plot_path, lambda tmp: save_figure(figure, tmp))
    outputs.commit()
    if args.json:
        payload = dict(summaries[0])
        if args.runs > 1:
            payload["batch"] = summaries
        _print_json(payload)
        return 0
    groups = ", ".join(f"{g.name}: {g.size}" for g in scenario.groups)
    avoid = scenario.avoidance.upper() + (f" ({scenario.scheme} scheme)"
                                          if scenario.avoidance == "gca" else "")
    print(f"scenario {scenario.name}: {scenario.n_uavs} UAVs in {len(scenario.groups)} "
          f"group(s) ({groups}), {scenario.dims}D, V = {scenario.V:g} m/s, k = {scenario.k:g}, "
          f"avoidance {avoid}, noise sigma = {scenario.sigma:g} m, horizon {scenario.horizon:g} "
          f"s (dt {scenario.dt:g} s)")
    if args.runs > 1:
        print(f"{args.runs} runs, seeds {seeds[0]}..{seeds[-1]}:")
        for line in describe_batch(summaries):
            print(line)
        print(f"run 1 of {args.runs} in detail:")
    print(f"seed {seeds[0]}:")
    for line in describe_run(summaries[0]):
        print(line)
    for p in (save_path, plot_path):
        if p is not None:
            print(f"wrote {p}")
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from swarmstab.stability.bench import run_bench

    rows = run_bench(quick=args.quick, only=args.only,
                     cases=tuple(args.case) if args.case else None)
    if args.json:
        _print_json([r.as_dict() for r in rows])
        return 0
    width = max([26, *(len(r.case) for r in rows)])
    print(f"{'case':{width}s} {'ours':>12s} {'baseline':>12s} {'ratio':>9s}  unit; baseline")
    for r in rows:
        print(f"{r.case:{width}s} {r.value:12.4g} {r.baseline_value:12.4g} {r.speedup:9.1f}  "
              f"{r.unit}; {r.baseline_note}")
    return 0


def _experiment_dir(args: argparse.Namespace) -> Path | None:
    """Validate ``--out`` (a directory, created only once every argument is valid)."""
    if args.out is None:
        return None
    from swarmstab.support.outputs import check_output_dir

    return check_output_dir(args.out, "--out")


def _run_experiments(args: argparse.Namespace, names: list[str], options: dict[str, Any],
                     out: Path | None, extra: tuple[str, ...] = ()) -> dict[str, list[dict]]:
    """Run the registry's experiments ``names`` (their tasks at ``--quick``'s size, with the
    single-case ``options``) on the pool or the cluster; their summarised rows by name. With
    ``out``, each experiment's rows, extra files and (unless ``--no-figures``) figures are
    written there (``extra``: other names the command writes there, checked with them)."""
    from swarmstab.support.outputs import check_output_targets, write_text_atomic
    from swarmstab.validation import registry
    from swarmstab.validation.runner import run_tasks

    size = "quick" if args.quick else "full"
    tasks = {name: registry.get(name).tasks(size, **options) for name in names}
    if out is not None:  # every target of the wrong kind is refused before the work
        check_output_targets(out, [*(n for name in names
                                     for n in registry.get(name).outputs()), *extra])
    results = {}
    with _sweep_client(args) as client:
        if out is not None:  # once the scheduler answers
            out.mkdir(parents=True, exist_ok=True)
        for name in names:
            results[name] = run_tasks(name, tasks[name], out, jobs=args.jobs,
                                      progress=None if not args.quiet else False,
                                      client=client, estimate=registry.get(name).estimable)
    for name in names:
        exp = registry.get(name)
        blocks = results[name]
        results[name] = exp.summarise(blocks)
        if out is None:
            continue
        for filename, text in exp.files(results[name]).items():
            write_text_atomic(out / filename, text)
        if not getattr(args, "no_figures", False):
            exp.figures(blocks, out)
    return results


def _print_results(command: str, results: dict[str, list[dict]], out: Path | None) -> None:
    from swarmstab.validation import registry

    for name, rows in results.items():
        where = f", written to {out}" if out else ""
        print(f"== {command} {name}: {len(rows)} rows{where}")
        print(registry.get(name).text(rows), end="")


def _cmd_validate(args: argparse.Namespace) -> int:
    from swarmstab.validation import registry

    _use_backend(args)
    options = {"n": args.n, "speed": args.speed, "gain": args.gain, "seed": args.seed,
               "grid": args.grid, "slice": args.slice}
    names = [e.name for e in registry.experiments("validate", in_all=True)] \
        if args.experiment == "all" else [args.experiment]
    if args.experiment == "all" and any(v is not None for v in options.values()):
        raise InputError("--n, --speed, --gain, --seed, --grid and --slice apply to one "
                         "experiment, not to 'validate all'")
    for name in names:  # refuse an option that does not apply before any work
        registry.get(name).tasks("quick", **options)
    out = _experiment_dir(args)
    results = _run_experiments(args, names, options, out)
    if args.json:
        _print_json(results[names[0]] if len(names) == 1 else results)
        return 0
    _print_results("validate", results, out)
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from swarmstab.support.outputs import json_ready, write_text_atomic
    from swarmstab.validation import registry, reproduce
    from swarmstab.validation.reproduce_figures import curve_figures, trajectory_figures

    _use_backend(args)
    if args.what == "readings":
        return _cmd_readings(args)
    if args.budget is not None or args.factors is not None:
        raise InputError("--budget and --factors belong to 'reproduce readings'")
    out = _experiment_dir(args)
    if out is None and args.what == "figures":
        raise InputError("reproduce figures needs --out DIR")
    names = [e.name for e in registry.experiments("reproduce", in_all=True)] \
        if args.what == "all" else ([] if args.what == "figures" else [args.what])
    results = _run_experiments(args, names, {"seeds": args.seeds}, out,
                               extra=("claims.json", "figures/"))
    claims = reproduce.claims_summary(results)
    if out is not None:
        if claims:
            write_text_atomic(out / "claims.json",
                              json.dumps(json_ready(claims), indent=1, allow_nan=False))
        if args.what in ("figures", "all"):
            trajectory_figures(out / "figures", quick=args.quick)
        curve_figures(results, out / "figures")
    if args.json:
        _print_json(results[names[0]] if len(names) == 1 else {**results, "claims": claims})
        return 0
    for name, rows in results.items():
        title = f"== {name}" if name in ("table1", "table2") else f"== {name}: {len(rows)} rows"
        print(title)
        print(registry.get(name).text(rows), end="")
    for c in claims:
        print(f"claim {c['claim']}: {'holds' if c['holds'] else 'does not hold'} "
              f"(measured {c['measured']}; {c['criterion']})")
    return 0


def _cmd_readings(args: argparse.Namespace) -> int:
    """``reproduce readings``: the readings audit (:mod:`swarmstab.validation.readings`)."""
    from swarmstab.support.outputs import json_ready, write_text_atomic
    from swarmstab.validation import readings

    if args.seeds is not None:
        raise InputError("reproduce readings: --seeds is fixed by the audit (20, --quick 3)")
    out = _experiment_dir(args)
    if out is None:
        raise InputError("reproduce readings needs --out DIR (its journal makes it resumable)")
    factors = None
    if args.factors is not None:
        factors = [f.strip() for f in args.factors.split(",") if f.strip()]
        if not factors:
            raise InputError(f"--factors must name at least one factor, got {args.factors!r}")
        for name in factors:
            if name not in readings.BY_NAME:
                raise InputError(f"--factors: unknown factor {name!r}; factors: "
                                 f"{', '.join(readings.BY_NAME)}")
    budget = args.budget if args.budget is not None else (
        readings.QUICK_BUDGET if args.quick else readings.BUDGET)
    readings.screen_design(len(factors or readings.FACTORS), budget)  # refuse before any work
    with _sweep_client(args) as client:
        out.mkdir(parents=True, exist_ok=True)  # once the scheduler answers
        doc = readings.run_audit(budget=budget, quick=args.quick, out=out, jobs=args.jobs,
                                 factors=factors, progress=None if not args.quiet else False,
                                 client=client)
    write_text_atomic(out / "readings.json", json.dumps(json_ready(doc), indent=1,
                                                          allow_nan=False))
    from swarmstab.stability.plotting import save_figure
    from swarmstab.support.outputs import write_atomic
    from swarmstab.validation.plots import factor_effects_plot
    from swarmstab.validation.readings_text import summary_lines

    write_atomic(out / "readings_effects.png",
                 lambda p: save_figure(factor_effects_plot(doc["factors"]), p))
    if args.json:
        _print_json(doc)
        return 0
    for line in summary_lines(doc):
        print(line)
    print(f"written to {out}: readings.json, readings_effects.png, the journals")
    return 0


def _parse_values(text: str) -> list[float]:
    """``a,b,c`` or ``lo:hi:count`` (evenly spaced, count from 2 to 10000)."""
    import numpy as np

    bad = f"--values must be 'a,b,c' or 'lo:hi:count' with at least one value, got {text!r}"
    if ":" not in text and text.strip(" ,") and any(not v.strip() for v in text.split(",")):
        raise InputError(f"--values has an empty value, got {text!r}")  # "1,,2", "1,2,"
    try:
        if ":" in text:
            lo, hi, count = text.split(":")
            if not 2 <= int(count) <= 10_000:
                raise ValueError
            values = [float(v) for v in np.linspace(float(lo), float(hi), int(count))]
        else:
            values = [float(v) for v in text.split(",")]
    except ValueError:
        raise InputError(bad) from None
    if not values:
        raise InputError(bad)
    return values


#: Units of the locus parameters, for the text output.
_LOCUS_UNITS = {"V": "m/s", "V2": "m/s", "k": "m/s^2 per rad", "w_c": "", "eta_max": "m/s^2"}


def _cmd_safety(args: argparse.Namespace) -> int:
    from swarmstab.stability.reachability import EncounterParams, check_grid, unsafe_set
    from swarmstab.support.outputs import PLOT_FORMATS, OutputSet, check_output_file

    plot_path = check_output_file(args.plot, "--plot", PLOT_FORMATS) \
        if args.plot is not None else None
    params = EncounterParams(V=args.speed, eta_H_max=args.eta_max, R_c=args.radius,
                             V2=args.speed2)
    check_grid(args.grid, params.r_c, params.s, args.mode)
    note = None if args.json or args.quiet else (lambda text: print(text, file=sys.stderr))
    result = unsafe_set(params, args.mode, args.grid, args.accuracy, progress=note)
    if plot_path is not None:
        from swarmstab.stability.plotting import save_figure, unsafe_set_plot
        from swarmstab.stability.reachability import unsafe_slices

        title = (f"{args.mode} unsafe set (red): V = {args.speed:g} m/s, eta_max = "
                 f"{args.eta_max:g} m/s^2, R_c = {args.radius:g} m")
        fig = unsafe_set_plot(unsafe_slices(result), title, args.radius)
        outputs = OutputSet()
        outputs.add(plot_path, lambda tmp: save_figure(fig, tmp))
        outputs.commit()
    d = result.as_dict()
    if args.json:
        _print_json(d)
        return 0
    print(f"{d['mode']} encounter: V = {d['V']:g} m/s (UAV 2: {d['V'] * d['speed_ratio']:g} "
          f"m/s), eta_max = {d['eta_max']:g} m/s^2, collision radius {d['radius']:g} m, turn "
          f"radius {d['turn_radius']:.4g} m")
    exact = "" if d["head_on_exact"] is None else f" (exact {d['head_on_exact']:.4g} m)"
    print(f"head-on distance  {d['head_on_distance']:.4g} m{exact}")
    print(f"guaranteed range  {d['guaranteed_range']:.4g} m: from beyond it UAV 1 can always "
          f"avoid")
    print(f"grid error bound  {d['error_bound']:.3g} m (three grids "
          f"{' / '.join('x'.join(map(str, g)) for g in d['grid'])})")
    for name, fig in d["convergence"].items():
        order = "none" if fig["observed_order"] is None else f"{fig['observed_order']:.2f}"
        print(f"  {name}: " + ", ".join(f"{v:.4g}" for v in fig["values_m"])
              + f" m; observed order {order}")
    state = "stopped growing" if d["tube_converged"] else "still growing at the time limit"
    print(f"tube {state} after {d['tube_time']:.3g} s; solved in {d['solve_seconds']:.1f} s"
          + (" (cached)" if d["cached"] else ""))
    if plot_path is not None:
        print(f"wrote {plot_path}")
    return 0


def _cmd_locus(args: argparse.Namespace) -> int:
    from swarmstab.stability.linear import eigen_locus

    plot_path = None
    if args.plot is not None:
        from swarmstab.support.outputs import PLOT_FORMATS, check_output_file

        plot_path = check_output_file(args.plot, "--plot", PLOT_FORMATS)
    values = _parse_values(args.values)
    rows = eigen_locus(args.parameter, values, V=args.speed, k=args.gain,
                       w_c=args.weight, eta_max=args.eta_max)
    held = {"V": args.speed, "k": args.gain, "w_c": args.weight, "eta_max": args.eta_max}
    held = {n: v for n, v in held.items() if n != args.parameter and v is not None}
    if args.parameter == "V2":
        held = {"V1": held.pop("V"), **held}
    fixed = "held fixed: " + ", ".join(
        f"{n} = {v:g}" + (f" {_LOCUS_UNITS.get(n, 'm/s')}" if _LOCUS_UNITS.get(n, "m/s") else "")
        for n, v in held.items())
    if args.eta_max is None and args.parameter != "eta_max":
        fixed += ", no load-factor limit"
    if plot_path is not None:
        from swarmstab.stability.plotting import loci_plot, save_figure
        from swarmstab.support.outputs import write_atomic

        write_atomic(plot_path,
                     lambda tmp: save_figure(loci_plot({args.parameter: rows}, fixed), tmp))
    if args.json:
        _print_json([r.as_dict() for r in rows])
        return 0
    unit = _LOCUS_UNITS[args.parameter]
    print(f"eigenvalues (1/s) of the two-UAV circular equilibrium along {args.parameter}"
          f"{f' ({unit})' if unit else ''}; {fixed}")
    for r in rows:
        if not r.exists:
            print(f"{args.parameter} = {r.value:g}: {r.reason}")
            continue
        ev = ", ".join(f"{a:.4g}{b:+.4g}j" for a, b in r.eigenvalues)
        print(f"{args.parameter} = {r.value:g}: R0 = {r.R0:.6g} m, max Re = {r.max_real:.4g} "
              f"1/s; {ev}")
    if plot_path is not None:
        print(f"wrote {plot_path}")
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from swarmstab.report.build import build, check, default_out_dir
    from swarmstab.support.outputs import check_output_dir

    out = check_output_dir(args.out, "--out") if args.out is not None else default_out_dir()
    if args.check:
        diffs = check(quick=args.quick, committed_dir=out, jobs=args.jobs,
                      scheduler=_scheduler(args))
        if diffs:
            print(f"report in {out} is stale; differing files: " + ", ".join(diffs),
                  file=sys.stderr)
            return 1
        print(f"report in {out} is up to date")
        return 0
    for path in build(out, quick=args.quick, jobs=args.jobs, scheduler=_scheduler(args)):
        print(path)
    return 0


def _scheduler(args: argparse.Namespace) -> str | None:
    """``--scheduler`` or ``$SWARMSTAB_SCHEDULER``, checked (``None``: the local pool)."""
    from swarmstab.validation.runner import scheduler_address

    return scheduler_address(getattr(args, "scheduler", None))


@contextlib.contextmanager
def _sweep_client(args: argparse.Namespace) -> Iterator[Any]:
    """One Dask client for every experiment of a command (``None`` without a scheduler)."""
    address = _scheduler(args)
    if address is None:
        yield None
        return
    from swarmstab.validation.runner import dask_client

    with dask_client(address, args.jobs) as client:
        yield client


def _scheduler_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run the tasks on a Dask cluster: tcp://host:8786, or 'local' for a "
                   "LocalCluster of --jobs workers (default: $SWARMSTAB_SCHEDULER, else the "
                   "local process pool)")


def _backend_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--backend", choices=["auto", "compiled", "numpy"], default="auto",
                   help="simulator backend: compiled (numba), numpy (the reference), or auto "
                   "(compiled when numba imports)")


def _force_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--force", action="store_true",
                   help="run even when the work is estimated to exceed the time limit "
                   "($SWARMSTAB_TIME_LIMIT seconds, default 3600)")


def _forced(args: argparse.Namespace) -> contextlib.AbstractContextManager[None]:
    """``--force``: no time limit while the command runs, in this process and the workers of
    its sweeps (the environment is restored afterwards)."""
    if not getattr(args, "force", False):
        return contextlib.nullcontext()
    from swarmstab.stability.budget import no_time_limit

    return no_time_limit()


def _use_backend(args: argparse.Namespace) -> str:
    """Resolve ``--backend`` and export it for the worker processes of a sweep."""
    from swarmstab.stability.backends import ENV, resolve_backend

    name = resolve_backend(args.backend)
    os.environ[ENV] = name
    return name


def _add_derive(sub: Any) -> None:
    """The ``derive`` subcommand's options."""
    p = sub.add_parser("derive", help="print the derived equations, equilibrium and spectrum")
    p.add_argument("--latex", action="store_true", help="print LaTeX instead of text")
    p.set_defaults(run=_cmd_derive)


def _add_eigen(sub: Any) -> None:
    """The ``eigen`` subcommand's options."""
    p = sub.add_parser("eigen", help="equilibrium and eigenvalue/damping table at (V, k)")
    p.add_argument("--speed", type=_number("speed", "speed"), required=True,
                   help="speed V (m/s, 0.001 to 1e4)")
    p.add_argument("--gain", type=_number("gain", "gain"), required=True,
                   help="pursuit gain k (m/s^2 per rad, 1e-12 to 1e4)")
    p.add_argument("--weight", type=_number("weight", "positive_weight"), default=1.0,
                   help="cohesion rule weight w_c (effective gain w_c k; default 1)")
    p.add_argument("--eta-max", type=_number("eta_max", "acceleration"), default=None,
                   help="horizontal load-factor limit eta_H_max (m/s^2, 1e-6 to 1e6)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=_cmd_eigen)


def _add_simulate(sub: Any) -> None:
    """The ``simulate`` subcommand's options."""
    raw = argparse.RawDescriptionHelpFormatter
    from swarmstab.stability.scenario import PRESETS  # cheap: no SymPy
    from swarmstab.support.describe import metric_help
    p = sub.add_parser(
        "simulate", help="run the nonlinear swarm simulator on a preset or a TOML scenario",
        formatter_class=raw,
        epilog="presets: " + ", ".join(PRESETS) + "\n\nkeys for --set: any scenario field "
        "(scheme, avoidance, z_offset, sigma, seed, rho, k, dt, horizon, ...), weights.w_c,\n"
        "alien_weights.w_av, groupN.size (N from 1), groups.spread (every group).\n\n"
        "metrics:\n" + metric_help(),
    )
    p.add_argument("scenario", help="preset name or path of a .toml scenario")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a field")
    p.add_argument("--runs", type=_count("--runs"), default=1,
                   help="batch of runs with seeds seed, seed+1, ... (1 to 1e6)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write trajectories and D_min/C_max curves "
                   "(.png, .svg, .pdf ...)")
    p.add_argument("--save", metavar="FILE", help="write the trajectories (.npz)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    _backend_option(p)
    _force_option(p)
    p.set_defaults(run=_cmd_simulate)


def _experiment_list(experiments: Sequence[Any]) -> str:
    """The experiments of a command with their one-line help (the registry's)."""
    width = max(len(e.name) for e in experiments)
    return "experiments:\n" + "\n".join(f"  {e.name:{width}s}  {e.help}" for e in experiments)


def _add_validate(sub: Any) -> None:
    """The ``validate`` subcommand's options."""
    from swarmstab.validation import registry  # a table of names: imports no experiment

    p = sub.add_parser("validate", help="hold the derivation against the nonlinear simulator",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       epilog=_experiment_list(registry.experiments("validate"))
                       + "\n\nan interrupted run with --out resumes from the rows written")

    others = ", ".join(e.name for e in registry.experiments("validate", in_all=False))
    p.add_argument("experiment", choices=[*registry.names("validate"), "all"],
                   help=f"an experiment; 'all' runs every one but {others}")
    p.add_argument("--json", action="store_true", help="print the rows as JSON")
    p.add_argument("--out", metavar="DIR", help="write rows (jsonl, csv, json) to DIR")
    p.add_argument("--jobs", type=_count("--jobs", 1, 512), default=1,
                   help="parallel worker processes")
    p.add_argument("--quick", action="store_true", help="reduced sizes (the CI versions)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--no-figures", action="store_true", help="rows only, no figures")
    p.add_argument("--n", type=_count("--n", 2, 1000), default=None,
                   help="radius, orbits: one case with n UAVs (basins: 3)")
    p.add_argument("--speed", type=_number("speed", "speed"), default=None,
                   help="radius, orbits, basins: speed V (m/s, default 20)")
    p.add_argument("--gain", type=_number("gain", "gain"), default=None,
                   help="radius, orbits, basins: gain k (m/s^2 per rad, default 1)")
    p.add_argument("--seed", type=_count("--seed", 0, 2**63 - 1), default=None,
                   help="radius, orbits: seed of the initial state (orbits: default the first "
                   "seed whose run ends on a limit cycle)")
    p.add_argument("--grid", type=_count("--grid", 2, 1000), default=None,
                   help="basins: grid points per axis (default 60, --quick 8)")
    p.add_argument("--slice", action="append", choices=["headings", "position"],
                   help="basins: a slice to draw (repeatable; default both)")
    _backend_option(p)
    _force_option(p)
    _scheduler_option(p)
    p.set_defaults(run=_cmd_validate)


def _add_reproduce(sub: Any) -> None:
    """The ``reproduce`` subcommand's options."""
    from swarmstab.validation import registry  # a table of names: imports no experiment

    p = sub.add_parser("reproduce", help="the paper's section 5 experiments, side by side",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       epilog=_experiment_list(registry.experiments("reproduce"))
                       + "\n\nan interrupted run with --out resumes from the rows written")

    p.add_argument("what", choices=[*registry.names("reproduce"), "figures", "all"],
                   help="an experiment; 'readings' is the readings audit (screen and refine "
                   "every reading and unstated parameter; not part of 'all')")
    p.add_argument("--json", action="store_true", help="print the rows as JSON")
    p.add_argument("--out", metavar="DIR", help="write rows, side-by-side tables and figures")
    p.add_argument("--jobs", type=_count("--jobs", 1, 512), default=1,
                   help="parallel worker processes")
    p.add_argument("--seeds", type=_count("--seeds", 1, 100_000), default=None,
                   help="Monte Carlo runs per cell")
    p.add_argument("--quick", action="store_true", help="reduced sizes (the CI versions)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--budget", type=_count("--budget", 2, 100_000), default=None,
                   help="readings: most configurations to evaluate (default 64, --quick 24)")
    p.add_argument("--factors", metavar="A,B,...", default=None,
                   help="readings: screen only these factors (default all)")
    _backend_option(p)
    _force_option(p)
    _scheduler_option(p)
    p.set_defaults(run=_cmd_reproduce)


def _add_report(sub: Any) -> None:
    """The ``report`` subcommand's options."""
    p = sub.add_parser("report", help="build the derivation report (Markdown, HTML, figures)")
    p.add_argument("--out", metavar="DIR", help="output directory (default: report/ of the "
                   "source checkout, else ./swarmstab-report)")
    p.add_argument("--check", action="store_true",
                   help="rebuild in a temporary directory; exit 1 if the report in DIR differs")
    p.add_argument("--quick", action="store_true", help="reduced validation sizes")
    p.add_argument("--jobs", type=_count("--jobs", 1, 512), default=1,
                   help="parallel workers for stale results")
    _force_option(p)
    _scheduler_option(p)
    p.set_defaults(run=_cmd_report)


def _add_bench(sub: Any) -> None:
    """The ``bench`` subcommand's options."""
    p = sub.add_parser("bench", help="simulator speed and command start-up against baselines")
    p.add_argument("--quick", action="store_true", help="fewer steps (about a minute)")
    p.add_argument("--json", action="store_true", help="print a JSON list of rows")
    p.add_argument("--only", choices=["simulator", "startup", "model"], default=None,
                   help="measure one family of cases")
    from swarmstab.stability.bench_cases import CASES

    p.add_argument("--case", action="append", choices=CASES, metavar="CASE",
                   help="a simulator case to measure (repeatable): " + ", ".join(CASES))
    p.set_defaults(run=_cmd_bench)


def _add_locus(sub: Any) -> None:
    """The ``locus`` subcommand's options."""
    p = sub.add_parser("locus", help="two-UAV eigenvalues along a parameter (V, k, w_c, V2, "
                       "eta_max)")
    p.add_argument("parameter", choices=["V", "k", "w_c", "V2", "eta_max"])
    p.add_argument("--values", required=True, help="'a,b,c' or 'lo:hi:count'")
    p.add_argument("--speed", type=_number("speed", "speed"), default=20.0,
                   help="V (m/s, default 20)")
    p.add_argument("--gain", type=_number("gain", "gain"), default=1.0,
                   help="k (m/s^2 per rad, default 1)")
    p.add_argument("--weight", type=_number("weight", "positive_weight"), default=1.0,
                   help="w_c (default 1)")
    p.add_argument("--eta-max", type=_number("eta_max", "acceleration"), default=None,
                   help="horizontal load-factor limit (m/s^2)")
    p.add_argument("--json", action="store_true", help="print a JSON list of rows")
    p.add_argument("--plot", metavar="FILE", help="write the locus figure (.png, .svg ...)")
    p.set_defaults(run=_cmd_locus)


def _add_safety(sub: Any) -> None:
    """The ``safety`` subcommand's options."""
    from swarmstab.stability.reachability import ACCURACIES, DEFAULT_GRID, MODES

    p = sub.add_parser("safety", help="the pairwise unsafe set by Hamilton-Jacobi reachability: "
                       "head-on distance and guaranteed range")
    p.add_argument("--speed", type=_number("speed", "speed"), default=20.0,
                   help="speed V (m/s, default 20)")
    p.add_argument("--speed2", type=_number("speed2", "speed"), default=None,
                   help="speed of UAV 2 (m/s, default V; V2/V within [0.25, 4])")
    p.add_argument("--eta-max", type=_number("eta_max", "acceleration"), default=4.905,
                   help="horizontal load-factor limit (m/s^2, default 0.5 g)")
    p.add_argument("--radius", type=_number("radius", "range"), default=10.0,
                   help="collision radius R_c (m, default 10)")
    p.add_argument("--mode", choices=MODES, default="cooperative",
                   help="cooperative (both avoid), non-cooperative (UAV 2 holds its course) "
                   "or adversarial (UAV 2 steers to collide)")
    p.add_argument("--grid", type=_count("--grid", 1, 10**4), default=DEFAULT_GRID,
                   help=f"nodes per heading axis of the finest grid (even, 12-160; default "
                   f"{DEFAULT_GRID})")
    p.add_argument("--accuracy", choices=ACCURACIES, default="very_high",
                   help="hj_reachability's scheme (default very_high: WENO5, TVD-RK3)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write slices of the unsafe set (.svg, .png ...)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(run=_cmd_safety)


def _add_errata(sub: Any) -> None:
    """The ``errata`` subcommand's options."""
    p = sub.add_parser("errata", help="the paper's printed equations against the derivation")
    p.add_argument("--json", action="store_true", help="print a JSON list")
    p.add_argument("--latex", action="store_true", help="keep the expressions as LaTeX")
    p.set_defaults(run=_cmd_errata)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``swarmstab`` command: one builder per subcommand."""
    parser = _Parser(prog="swarmstab", description=DESCRIPTION,
                     formatter_class=argparse.RawDescriptionHelpFormatter,
                     epilog="Run 'swarmstab COMMAND --help' for the options of a command.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser,
                                metavar="COMMAND")
    for add in (
        _add_derive, _add_eigen, _add_simulate, _add_validate, _add_reproduce, _add_report,
        _add_bench, _add_locus, _add_safety, _add_errata):
        add(sub)
    return parser


def _quiet_stdout() -> None:
    """After a broken pipe: point stdout at /dev/null so the final flush cannot fail."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def _on_sigterm_interrupt() -> Any:
    """SIGTERM raises KeyboardInterrupt for the whole command (exit 130, as Ctrl-C), not only
    inside a sweep, and both SIGTERM and SIGINT are recorded
    (:func:`swarmstab.support.failures.note_signal`: one that lands in a callback from C is
    lost there, and ``sys.unraisablehook`` prints no traceback for it); the previous SIGTERM and
    SIGINT handlers and hook, to restore (``None`` off the main thread)."""
    import threading

    from swarmstab.support.failures import clear_signals, note_signal

    clear_signals()
    if threading.current_thread() is not threading.main_thread():
        return None

    def terminated(_signum: int, _frame: object) -> None:
        note_signal("terminated")
        raise KeyboardInterrupt("terminated")

    def interrupted(_signum: int, _frame: object) -> None:
        note_signal("interrupted")
        raise KeyboardInterrupt

    previous_hook = sys.unraisablehook

    def unraisable(info: Any) -> None:
        if isinstance(info.exc_value, KeyboardInterrupt):
            return  # an interrupt dropped in a callback from C: recorded, no traceback
        previous_hook(info)

    sys.unraisablehook = unraisable
    previous_int = signal.getsignal(signal.SIGINT)
    if previous_int is signal.default_int_handler:  # (not where SIGINT is ignored)
        signal.signal(signal.SIGINT, interrupted)
    return signal.signal(signal.SIGTERM, terminated), previous_int, previous_hook


def _lost_interrupt(name: str) -> bool:
    """Whether a failure followed an interrupt (one lost in a callback from C, which then broke
    the work); if so, says it was interrupted."""
    if signal_received() is None:
        return False
    _say(f"{name}: interrupted ({signal_received()})")
    return True


def _say(line: str) -> None:
    """One line on stderr; where stderr is closed, nowhere (never into stdout or --json)."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        print(line, file=sys.stderr)
        sys.stderr.flush()


def _os_error_text(exc: OSError) -> str:
    """An OSError as the line the user reads: what failed, and the path or paths it names."""
    what = exc.strerror or " ".join(str(exc).split())[:200] or type(exc).__name__
    paths = [p for p in (exc.filename, exc.filename2) if p is not None]
    return what + (f": {' -> '.join(repr(os.fsdecode(p)) for p in paths)}" if paths else "")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``swarmstab`` console script."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2, one line already printed)
        return int(exc.code) if isinstance(exc.code, int) else EXIT_USAGE
    name = f"swarmstab {args.command}"
    previous = _on_sigterm_interrupt()
    try:
        with _forced(args):
            code = int(args.run(args))
        sys.stdout.flush()
        return code
    except InputError as exc:
        print(f"{name}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except CheckFailedError as exc:
        if _lost_interrupt(name):
            return EXIT_INTERRUPT
        print(f"{name}: internal check failed: {exc}", file=sys.stderr)
        return EXIT_CHECK
    except BrokenPipeError:
        _quiet_stdout()
        return EXIT_PIPE
    except KeyboardInterrupt as exc:
        detail = str(exc)
        _say(f"{name}: interrupted" + (f" ({detail})" if detail else ""))
        return EXIT_INTERRUPT
    except WorkersLostError as exc:
        _say(f"{name}: error: {exc}")
        return EXIT_OSERR
    except SchedulerUnavailableError as exc:
        _say(f"{name}: error: {exc}")
        return EXIT_UNAVAILABLE
    except OSError as exc:  # the machine's files: disk full, name too long, wrong kind of path
        _say(f"{name}: error: {_os_error_text(exc)}")
        return EXIT_IOERR
    except MemoryError:
        _say(f"{name}: error: out of memory (see SWARMSTAB_MEMORY_LIMIT)")
        return EXIT_USAGE
    except Exception as exc:  # the one place a bug meets the user: one line, exit 70
        if _lost_interrupt(name):
            return EXIT_INTERRUPT
        text = " ".join(str(exc).split())[:300]
        _say(f"{name}: internal error ({type(exc).__name__}: {text}); this is a bug, please "
             f"report it")
        return EXIT_INTERNAL
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous[0])
            signal.signal(signal.SIGINT, previous[1])
            sys.unraisablehook = previous[2]


if __name__ == "__main__":
    sys.exit(main())
