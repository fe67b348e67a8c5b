"""The ``swarmstab`` command: the one composition root of the project.

Subcommands import what they need lazily, so ``swarmstab --help`` is instant. Bad input gets
one error line on stderr and exit status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
import textwrap
from collections.abc import Sequence
from pathlib import Path

from swarmstab.stability.errors import InputError, require_positive_finite

EXIT_USAGE = 2


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _positive(name: str):
    def parse(text: str) -> float:
        try:
            return require_positive_finite(name, text)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = name
    return parse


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
        print(json.dumps(result.as_dict(), indent=2, allow_nan=False))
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

    items = derive_errata()
    if args.json:
        print(json.dumps([e.as_dict() for e in items], indent=2))
        return 0
    counts: dict[str, int] = {}
    for e in items:
        counts[e.verdict] = counts.get(e.verdict, 0) + 1
        print(f"({e.equation}) {e.verdict.upper()}")
        for label, text in (("consequence", e.consequence), ("evidence", e.evidence)):
            wrapped = textwrap.fill(text, width=96, initial_indent=f"    {label}: ",
                                    subsequent_indent="        ")
            print(wrapped)
    print("\n" + ", ".join(f"{v}: {c}" for v, c in sorted(counts.items())))
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    import dataclasses

    import numpy as np

    from swarmstab.stability.outputs import check_writable, write_atomic
    from swarmstab.stability.progress import ProgressBar
    from swarmstab.stability.scenario import apply_overrides, load_scenario
    from swarmstab.stability.simulate import simulate

    scenario = apply_overrides(load_scenario(args.scenario), args.set or [])
    plot_path = check_writable(args.plot, "--plot") if args.plot else None
    save_path = check_writable(args.save, "--save") if args.save else None
    if args.runs < 1:
        raise InputError(f"--runs must be at least 1, got {args.runs!r}")
    seeds = [scenario.seed + r for r in range(args.runs)]
    bar = ProgressBar(f"simulate {scenario.name}", enabled=None if not args.quiet else False)
    result = simulate(scenario, seeds=seeds, progress=bar)
    summary = result.summary(0)
    if args.runs > 1:
        summary["batch"] = [result.summary(r) for r in range(args.runs)]
    if save_path is not None:
        def save(tmp):
            with open(tmp, "wb") as fh:
                np.savez_compressed(
                    fh, times=result.times, states=result.states, group=result.group,
                    seeds=np.array(result.seeds),
                    scenario=json.dumps(dataclasses.asdict(scenario)),
                )
        write_atomic(save_path, save)
    if plot_path is not None:
        from swarmstab.stability.plotting import plot_simulation

        write_atomic(plot_path, lambda tmp: plot_simulation(result, tmp))
    if args.json:
        print(json.dumps(summary, indent=2, allow_nan=False, default=_json_default))
        return 0
    print(f"scenario {scenario.name}: {scenario.n_uavs} UAVs in {len(scenario.groups)} groups, "
          f"{scenario.dims}D, avoidance={scenario.avoidance}, scheme={scenario.scheme}, "
          f"horizon {scenario.horizon:g} s, seed {scenario.seed}")
    for key, value in summary.items():
        if key not in ("batch", "scenario"):
            print(f"  {key:28s} {value}")
    return 0


def _json_default(value: object) -> object:
    import numpy as np

    if isinstance(value, np.generic):
        value = value.item()
        return None if value == float("inf") else value
    if value == float("inf"):
        return None
    raise TypeError(f"not JSON serialisable: {value!r}")


def _cmd_bench(args: argparse.Namespace) -> int:
    from swarmstab.stability.bench import run_bench

    rows = run_bench(quick=args.quick)
    if args.json:
        print(json.dumps([r.as_dict() for r in rows], indent=2))
        return 0
    print(f"{'case':22s} {'agent-steps/s':>14s} {'baseline':>12s} {'ratio':>9s}  note")
    for r in rows:
        print(f"{r.case:22s} {r.agent_steps_per_s:14.4g} {r.baseline_agent_steps_per_s:12.4g} "
              f"{r.speedup:9.1f}  {r.baseline_note}")
    return 0


def _check_experiment_args(args: argparse.Namespace) -> Path | None:
    """Validate ``--jobs`` and ``--out`` (a directory, created later) of validate/reproduce."""
    if args.jobs < 1:
        raise InputError(f"--jobs must be at least 1, got {args.jobs!r}")
    if args.out is None:
        return None
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out must be a directory, got the file {args.out!r}")
    return out


def _cmd_validate(args: argparse.Namespace) -> int:

    from swarmstab.validation import census, eigen_fit, nuav, radius
    from swarmstab.validation.runner import run_tasks

    out = _check_experiment_args(args)
    single = any(v is not None for v in (args.n, args.speed, args.gain, args.seed))
    if single and args.experiment != "radius":
        raise InputError("--n, --speed, --gain and --seed apply to 'validate radius' only")
    if args.n is not None and args.n < 2:
        raise InputError(f"--n must be at least 2, got {args.n!r}")
    if args.seed is not None and args.seed < 0:
        raise InputError(f"--seed must be non-negative, got {args.seed!r}")
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    if single:  # one case: the named values, in 3D
        radius_tasks = [t for t in radius.tasks(
            quick=args.quick, n_values=[args.n or 5], speed=args.speed or 20.0,
            gain=args.gain or 1.0, seed=args.seed or 0) if t.kwargs["dims"] == 3]
    else:
        radius_tasks = radius.tasks(quick=args.quick)
    makers = {
        "eigen": lambda: eigen_fit.tasks(quick=args.quick),
        "radius": lambda: radius_tasks,
        "census": lambda: census.tasks(quick=args.quick),
        "nuav": lambda: nuav.tasks(quick=args.quick),
    }
    names = list(makers) if args.experiment == "all" else [args.experiment]
    results = {}
    for name in names:
        rows = run_tasks(name, makers[name](), out, jobs=args.jobs,
                         progress=None if not args.quiet else False)
        if name == "eigen":
            summary = eigen_fit.observed_orders(rows)
            for r in rows:
                r.update(summary)
            if out is not None:
                from swarmstab.stability.outputs import write_atomic

                write_atomic(out / "eigen_orders.json", lambda p, v=summary: p.write_text(
                    json.dumps(v, indent=1, allow_nan=False, default=_json_default)))
        if out is not None and rows and not args.no_figures:
            from swarmstab.validation.figures import experiment_figures

            experiment_figures(name, rows, out)
        results[name] = rows
    if args.json:
        payload = results[names[0]] if len(names) == 1 else results
        print(json.dumps(payload, indent=1, allow_nan=False, default=_json_default))
        return 0
    for name, rows in results.items():
        print(f"== validate {name}: {len(rows)} rows" + (f" (written to {out})" if out else ""))
        for r in rows:
            shown = {k: v for k, v in r.items() if not isinstance(v, (list, dict))
                     and k not in ("key", "settling_criterion")}
            print("  " + ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                                   for k, v in shown.items()))
    return 0


def _side_by_side(name: str, rows: list[dict]) -> str:
    """A Markdown table of ours against the paper for table1 / table2."""
    if name == "table1":
        lines = ["| Z_D (m) | scheme | ours | paper | agree | fractions C / CA / GCA |",
                 "|---|---|---|---|---|---|"]
        for r in rows:
            lines.append(f"| {r['z_offset']:g} | {r['scheme']} | {r['ours']} | {r['paper']} | "
                         f"{'yes' if r['agree'] else 'no'} | {r['fraction_C']:.2f} / "
                         f"{r['fraction_CA']:.2f} / {r['fraction_GCA']:.2f} |")
    else:
        lines = ["| method | sigma (m) | success fraction [95% CI] | ours | paper | agree |",
                 "|---|---|---|---|---|---|"]
        for r in rows:
            lines.append(f"| {r['method']} | {r['sigma']:g} | {r['success_fraction']:.2f} "
                         f"[{r['ci_low']:.2f}, {r['ci_high']:.2f}] | {r['ours']} | "
                         f"{r['paper']} | {'yes' if r['agree'] else 'no'} |")
    return "\n".join(lines) + "\n"


def _cmd_reproduce(args: argparse.Namespace) -> int:

    from swarmstab.stability.outputs import write_atomic
    from swarmstab.validation import reproduce
    from swarmstab.validation.reproduce_figures import curve_figures, trajectory_figures
    from swarmstab.validation.runner import run_tasks

    if args.seeds is not None and args.seeds < 1:
        raise InputError(f"--seeds must be at least 1, got {args.seeds!r}")
    out = _check_experiment_args(args)
    if out is None and args.what == "figures":
        raise InputError("reproduce figures needs --out DIR")
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    names = list(reproduce.NAMES) if args.what == "all" else (
        [] if args.what == "figures" else [args.what])
    results = {}
    for name in names:
        results[name] = run_tasks(name, reproduce.tasks(name, args.quick, args.seeds), out,
                                  jobs=args.jobs, progress=None if not args.quiet else False)
    claims = reproduce.claims_summary(results)
    if out is not None:
        for name in ("table1", "table2"):
            if name in results:
                write_atomic(out / f"{name}_side_by_side.md",
                             lambda p, n=name: p.write_text(_side_by_side(n, results[n])))
        if claims:
            write_atomic(out / "claims.json", lambda p: p.write_text(
                json.dumps(claims, indent=1, default=_json_default)))
        if args.what in ("figures", "all"):
            trajectory_figures(out / "figures", quick=args.quick)
        curve_figures(results, out / "figures")
    if args.json:
        payload = results[names[0]] if len(names) == 1 else {**results, "claims": claims}
        print(json.dumps(payload, indent=1, allow_nan=False, default=_json_default))
        return 0
    for name, rows in results.items():
        if name in ("table1", "table2"):
            print(f"== {name}\n" + _side_by_side(name, rows))
        else:
            print(f"== {name}: {len(rows)} rows")
    for c in claims:
        print(f"claim {c['claim']}: {'holds' if c['holds'] else 'does not hold'} "
              f"(measured {c['measured']}; {c['criterion']})")
    return 0


def _parse_values(text: str) -> list[float]:
    """``a,b,c`` or ``lo:hi:count`` (evenly spaced, count >= 2)."""
    import numpy as np

    try:
        if ":" in text:
            lo, hi, count = text.split(":")
            if int(count) < 2:
                raise ValueError
            return [float(v) for v in np.linspace(float(lo), float(hi), int(count))]
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise InputError(f"--values must be 'a,b,c' or 'lo:hi:count', got {text!r}") from None


def _cmd_locus(args: argparse.Namespace) -> int:
    from swarmstab.stability.linear import eigen_locus

    plot_path = None
    if args.plot:
        from swarmstab.stability.outputs import check_writable

        plot_path = check_writable(args.plot, "--plot")
    rows = eigen_locus(args.parameter, _parse_values(args.values), V=args.speed, k=args.gain,
                       w_c=args.weight, eta_max=args.eta_max)
    if plot_path is not None:
        from swarmstab.stability.outputs import write_atomic
        from swarmstab.stability.plotting import plot_loci

        write_atomic(plot_path, lambda tmp: plot_loci(tmp, {args.parameter: rows}))
    if args.json:
        print(json.dumps([r.as_dict() for r in rows], indent=1, allow_nan=False))
        return 0
    for r in rows:
        if not r.exists:
            print(f"{args.parameter} = {r.value:g}: {r.reason}")
            continue
        ev = ", ".join(f"{a:.4g}{b:+.4g}j" for a, b in r.eigenvalues)
        print(f"{args.parameter} = {r.value:g}: R0 = {r.R0:.6g} m, max Re = {r.max_real:.4g};"
              f" {ev}")
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from swarmstab.report.build import REPORT_DIR, build, check

    if args.check:
        diffs = check(quick=args.quick)
        if diffs:
            print("report is stale; differing files: " + ", ".join(diffs), file=sys.stderr)
            return 1
        print("report is up to date")
        return 0
    out = Path(args.out) if args.out else REPORT_DIR
    if out.exists() and not out.is_dir():
        raise InputError(f"--out must be a directory, got the file {args.out!r}")
    for path in build(out, quick=args.quick, jobs=args.jobs):
        print(path)
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``swarmstab`` command."""
    parser = _Parser(prog="swarmstab", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("derive", help="print the derived objects (relative model ... stability)")
    p.add_argument("--latex", action="store_true", help="print LaTeX instead of text")
    p.set_defaults(run=_cmd_derive)

    p = sub.add_parser("eigen", help="equilibrium and eigenvalue/damping table at (V, k)")
    p.add_argument("--speed", type=_positive("speed"), required=True, help="speed V (m/s)")
    p.add_argument("--gain", type=_positive("gain"), required=True, help="pursuit gain k")
    p.add_argument("--weight", type=_positive("weight"), default=1.0,
                   help="cohesion rule weight w_c (effective gain w_c k; default 1)")
    p.add_argument("--eta-max", type=_positive("eta_max"), default=None,
                   help="horizontal load-factor limit eta_H_max (m/s^2)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=_cmd_eigen)

    from swarmstab.stability.scenario import PRESETS  # cheap: no SymPy

    p = sub.add_parser(
        "simulate", help="run the nonlinear swarm simulator on a preset or a TOML scenario",
        epilog="presets: " + ", ".join(PRESETS) + ". Keys for --set: any scenario field "
        "(scheme, avoidance, z_offset, sigma, seed, rho, k, ...), weights.w_c, "
        "alien_weights.w_av, groupN.size (N from 1), groups.spread (all groups).",
    )
    p.add_argument("scenario", help="preset name or path of a .toml scenario")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a field")
    p.add_argument("--runs", type=int, default=1, help="batch of runs with seeds seed, seed+1, ...")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write trajectories and D_min/C_max curves")
    p.add_argument("--save", metavar="FILE", help="write the trajectories (npz)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=_cmd_simulate)

    p = sub.add_parser("validate", help="hold the derivation against the nonlinear simulator",
                       epilog="an interrupted run with --out resumes from the rows written")
    p.add_argument("experiment", choices=["eigen", "radius", "census", "nuav", "all"])
    p.add_argument("--json", action="store_true", help="print the rows as JSON")
    p.add_argument("--out", metavar="DIR", help="write rows (jsonl, csv, json) to DIR")
    p.add_argument("--jobs", type=int, default=1, help="parallel worker processes")
    p.add_argument("--quick", action="store_true", help="reduced sizes (the CI versions)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--no-figures", action="store_true", help="rows only, no figures")
    p.add_argument("--n", type=int, default=None, help="radius: one case with n UAVs")
    p.add_argument("--speed", type=_positive("speed"), default=None, help="radius: speed V")
    p.add_argument("--gain", type=_positive("gain"), default=None, help="radius: gain k")
    p.add_argument("--seed", type=int, default=None, help="radius: seed of the initial state")
    p.set_defaults(run=_cmd_validate)

    p = sub.add_parser("reproduce", help="the paper's section 5 experiments, side by side",
                       epilog="an interrupted run with --out resumes from the rows written")
    p.add_argument("what", choices=["table1", "table2", "fig14", "sensor-range", "sensitivity",
                                    "figures", "all"])
    p.add_argument("--json", action="store_true", help="print the rows as JSON")
    p.add_argument("--out", metavar="DIR", help="write rows, side-by-side tables and figures")
    p.add_argument("--jobs", type=int, default=1, help="parallel worker processes")
    p.add_argument("--seeds", type=int, default=None, help="Monte Carlo runs per cell")
    p.add_argument("--quick", action="store_true", help="reduced sizes (the CI versions)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=_cmd_reproduce)

    p = sub.add_parser("report", help="build the derivation report (Markdown, HTML, figures)")
    p.add_argument("--out", metavar="DIR", help="output directory (default: report/)")
    p.add_argument("--check", action="store_true",
                   help="rebuild in a temporary directory; exit 1 if the committed report differs")
    p.add_argument("--quick", action="store_true", help="reduced validation sizes")
    p.add_argument("--jobs", type=int, default=1, help="parallel workers for stale results")
    p.set_defaults(run=_cmd_report)

    p = sub.add_parser("bench", help="simulator agent-steps/s against the Python-loop baseline")
    p.add_argument("--quick", action="store_true", help="fewer steps (about 10 s)")
    p.add_argument("--json", action="store_true", help="print a JSON list of rows")
    p.set_defaults(run=_cmd_bench)

    p = sub.add_parser("locus", help="two-UAV eigenvalues along a parameter (V, k, w_c, V2, "
                       "eta_max)")
    p.add_argument("parameter", choices=["V", "k", "w_c", "V2", "eta_max"])
    p.add_argument("--values", required=True, help="'a,b,c' or 'lo:hi:count'")
    p.add_argument("--speed", type=_positive("speed"), default=20.0, help="V (default 20)")
    p.add_argument("--gain", type=_positive("gain"), default=1.0, help="k (default 1)")
    p.add_argument("--weight", type=_positive("weight"), default=1.0, help="w_c (default 1)")
    p.add_argument("--eta-max", type=_positive("eta_max"), default=None,
                   help="horizontal load-factor limit")
    p.add_argument("--json", action="store_true", help="print a JSON list of rows")
    p.add_argument("--plot", metavar="FILE", help="write the locus figure")
    p.set_defaults(run=_cmd_locus)

    p = sub.add_parser("errata", help="the paper's printed equations against the derivation")
    p.add_argument("--json", action="store_true", help="print a JSON list")
    p.set_defaults(run=_cmd_errata)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``swarmstab`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.run(args))
    except InputError as exc:
        print(f"swarmstab {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("swarmstab: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
