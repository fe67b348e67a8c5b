"""The one table of experiments: every experiment of ``swarmstab validate``, ``swarmstab
reproduce`` and the report, by name, in the spirit of SciPy's ``METHODS`` table.

An :class:`Experiment` names its module and says, for each size, which tasks it runs
(:data:`SIZES`: ``quick`` and ``full`` for the CLI, ``report-quick`` and ``report`` for the
report), how its rows are summarised, which columns print as text, which files and figures
it writes. The CLI's subcommands and their choices, the report's list of experiments and
their sizes, the figures and the results store (:mod:`swarmstab.validation.store`) all read
this table: a new experiment is its module plus one entry here.

The table itself imports nothing heavy: each entry's functions import its module when they
are called, so that building the CLI's parser stays cheap.

Examples
--------
>>> [e.name for e in experiments("validate")][:3]
['eigen', 'radius', 'census']
>>> get("table1").command
'reproduce'
>>> get("tabel1")
Traceback (most recent call last):
...
swarmstab.derivations.errors.InputError: experiment must be one of eigen, radius, ..., got 'tabel1'
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from swarmstab.derivations.errors import CheckFailedError, InputError

Size = Literal["quick", "full", "report-quick", "report"]
#: The sizes of every experiment: the CLI's ``--quick`` and default, the report's ``--quick``
#: and default (the full Monte Carlo: the CLI's full size unless an entry says otherwise).
SIZES: tuple[str, ...] = ("quick", "full", "report-quick", "report")
Rows = list[dict[str, Any]]
Columns = Sequence[tuple[str, str]]


def _module(name: str) -> Any:
    return importlib.import_module(f"swarmstab.validation.{name}")


@dataclass(frozen=True)
class Experiment:
    """One experiment: its name, the command that runs it and what it makes at each size.

    ``tasks(size, **options)`` returns the experiment's tasks at ``size``; ``options`` are the
    single-case options the command accepts for it (:attr:`options`, e.g. ``n`` and ``speed``
    for ``validate radius``). ``summarise(rows)`` turns the tasks' rows into the experiment's
    rows (by default the rows themselves); ``files(rows)`` the extra text files it writes
    beside its rows (name to text); ``figures(rows, out)`` draws its figures under ``out`` and
    returns their paths (from the tasks' rows, before ``summarise``); ``text(rows)`` is its
    rows as the text the command prints.
    ``in_report`` says whether the report reads its rows (from the results store,
    :mod:`swarmstab.validation.store`, at the sizes ``report-quick`` and ``report``);
    ``runs_own_sweep`` that its one task runs a sweep of its own (it gets the pool and a
    journal); ``estimable`` that each of its tasks reaches its simulation at once, so that the
    runner can estimate the sweep's time before it starts
    (:func:`~swarmstab.validation.runner.estimate_sweep`).
    """

    name: str
    command: Literal["validate", "reproduce", "report"]
    module: str
    help: str
    make_tasks: Callable[..., list[Any]]
    in_all: bool = True
    options: tuple[str, ...] = ()
    summarise_rows: Callable[[Rows], Rows] | None = None
    make_files: Callable[[Rows], dict[str, str]] | None = None
    draw: Callable[[Rows, Path], list[Path]] | None = None
    columns: Callable[[], Columns] | None = None
    render: Callable[[Rows], str] | None = None
    runs_own_sweep: bool = False
    in_report: bool = True
    file_names: tuple[str, ...] = ()
    estimable: bool = False

    def tasks(self, size: str = "full", **options: Any) -> list[Any]:
        """The tasks at ``size`` (:data:`SIZES`), with the single-case ``options``."""
        if size not in SIZES:
            raise InputError(f"size must be one of {', '.join(SIZES)}, got {size!r}")
        unknown = sorted(k for k, v in options.items() if v is not None and
                         k not in self.options)
        if unknown:
            verb = "does" if len(unknown) == 1 else "do"
            takers = [e.name for e in experiments(self.command)
                      if all(k in e.options for k in unknown)]
            where = f" (only to {', '.join(takers)})" if takers else ""
            raise InputError(f"{', '.join('--' + k for k in unknown)} {verb} not apply to "
                             f"'{self.command} {self.name}'{where}")
        return self.make_tasks(size, **{k: v for k, v in options.items() if v is not None})

    def outputs(self) -> list[str]:
        """What the experiment writes in an ``--out`` directory: its journal, its rows as JSON
        and CSV, its extra files (:attr:`file_names`) and, with figures, ``figures/``."""
        return [f"{self.name}.jsonl", f"{self.name}.json", f"{self.name}.csv",
                *self.file_names, *(["figures/"] if self.draw is not None else [])]

    def summarise(self, rows: Rows) -> Rows:
        """The experiment's rows from its tasks' rows."""
        return self.summarise_rows(rows) if self.summarise_rows is not None else rows

    def files(self, rows: Rows) -> dict[str, str]:
        """Extra text files (name to content, the names of :attr:`file_names`) written beside
        the rows."""
        files = self.make_files(rows) if self.make_files is not None else {}
        if set(files) != set(self.file_names):
            raise CheckFailedError(f"{self.name}: wrote {sorted(files)}, declared "
                                   f"{sorted(self.file_names)}")
        return files

    def figures(self, rows: Rows, out: Path) -> list[Path]:
        """Draw the experiment's figures under ``out``; their paths."""
        return self.draw(rows, out) if self.draw is not None and rows else []

    def text_columns(self) -> Columns:
        """The columns of the rows as text: (header with unit, row key); by default its
        module's ``TEXT_COLUMNS``."""
        if self.columns is not None:
            return self.columns()
        return getattr(_module(self.module), "TEXT_COLUMNS", ())

    def text(self, rows: Rows) -> str:
        """The rows as the text the command prints."""
        if self.render is not None:
            return self.render(rows)
        from swarmstab.support.describe import format_table

        return "\n".join(format_table(rows, self.text_columns())) + "\n"


def _quick(size: str) -> bool:
    return size in ("quick", "report-quick")


# ---------------------------------------------------------------- validate
def _eigen_tasks(size: str) -> list[Any]:
    tasks = _module("eigen_fit").tasks(quick=_quick(size))
    if size == "report-quick":
        return [t for t in tasks if t.kwargs["epsilon"] != 3e-2]
    return tasks


def _eigen_summary(rows: Rows) -> Rows:
    orders = _module("eigen_fit").observed_orders(rows)
    return [{**r, **orders} for r in rows]


def _eigen_files(rows: Rows) -> dict[str, str]:
    import json

    from swarmstab.support.outputs import json_ready

    summary = _module("eigen_fit").observed_orders(rows)
    return {"eigen_orders.json": json.dumps(json_ready(summary), indent=1, allow_nan=False)}


def _eigen_text(rows: Rows) -> str:
    from swarmstab.support.describe import format_table

    text = "\n".join(format_table(rows, _module("eigen_fit").TEXT_COLUMNS)) + "\n"
    if rows:
        text += (f"  observed order in epsilon {rows[0]['order_in_epsilon']:.3g}, in dt "
                 f"{rows[0]['order_in_dt']:.3g}\n")
    return text


def _figures(function: str) -> Callable[[Rows, Path], list[Path]]:
    """The figure function ``function`` of :mod:`swarmstab.validation.figures`, imported when
    drawn."""
    def draw(rows: Rows, out: Path) -> list[Path]:
        return getattr(_module("figures"), function)(rows, out)
    return draw


def _radius_tasks(size: str, n: int | None = None, speed: float | None = None,
                  gain: float | None = None, seed: int | None = None) -> list[Any]:
    radius = _module("radius")
    if any(v is not None for v in (n, speed, gain, seed)):  # one case: the named values, in 3D
        return [t for t in radius.tasks(quick=_quick(size), n_values=[n or 5],
                                        speed=speed or 20.0, gain=gain or 1.0, seed=seed or 0)
                if t.kwargs["dims"] == 3]
    tasks = radius.tasks(quick=_quick(size))
    if size == "report-quick":
        return [t for t in tasks if t.kwargs["dims"] == 2 and t.kwargs["n_uavs"] <= 3]
    return tasks


def _census_tasks(size: str) -> list[Any]:
    from swarmstab.validation.runner import Task

    census = _module("census")
    if size == "report-quick":
        return [Task(t.key + ",report-quick", t.fn, {**t.kwargs, "seeds": 6, "horizon": 300.0})
                for t in census.tasks(quick=True) if t.kwargs["n_uavs"] == 3]
    return census.tasks(quick=_quick(size))


def _nuav_tasks(size: str) -> list[Any]:
    return _module("nuav").tasks(quick=_quick(size))


def _orbit_tasks(size: str, n: int | None = None, speed: float | None = None,
                 gain: float | None = None, seed: int | None = None) -> list[Any]:
    return _module("orbits").tasks(quick=_quick(size), V=speed or 20.0, k=gain or 1.0, n=n,
                                   seed=seed)


def _neutral_tasks(size: str) -> list[Any]:
    return _module("orbits").neutral_tasks(quick=_quick(size))


def _basin_tasks(size: str, n: int | None = None, speed: float | None = None,
                 gain: float | None = None, grid: int | None = None,
                 slice: Sequence[str] | None = None) -> list[Any]:
    basins = _module("basins")
    if n not in (None, 3):
        raise InputError(f"basins are drawn for n = 3 UAVs, got --n {n}")
    slices = tuple(slice) if slice else (("headings",) if size == "report-quick"
                                         else basins.SLICES)
    return basins.tasks(quick=_quick(size), grid=grid, slices=slices, V=speed or 20.0,
                        k=gain or 1.0)


def _basin_summary(rows: Rows) -> Rows:
    return _module("basins").summarise(rows)


def _backend_tasks(size: str) -> list[Any]:
    return _module("backends").tasks(quick=_quick(size))


def _backend_summary(rows: Rows) -> Rows:
    return _module("backends").summarise(rows)


def _safety_tasks(size: str) -> list[Any]:
    return _module("safety").tasks(quick=_quick(size))


# ---------------------------------------------------------------- reproduce
def _reproduction(name: str) -> Callable[..., list[Any]]:
    def make(size: str, seeds: int | None = None) -> list[Any]:
        reproduce = _module("reproduce")
        if size != "report-quick":
            return reproduce.tasks(name, quick=_quick(size), seeds=seeds)
        keep = {"table1": lambda k: k.get("z_offset") == 25.0,
                "table2": lambda k: k.get("sigma") == 0.0,
                "sensor-range": lambda k: k.get("rho") == 600.0}.get(name, lambda k: True)
        return [t for t in reproduce.tasks(name, quick=True, seeds=seeds or 2)
                if keep(t.kwargs)]
    return make


def _side_by_side(name: str) -> Callable[[Rows], str]:
    return lambda rows: _module("reproduce").side_by_side(name, rows)


def _side_by_side_file(name: str) -> Callable[[Rows], dict[str, str]]:
    return lambda rows: {f"{name}_side_by_side.md": _module("reproduce").side_by_side(name, rows)}


def _reproduce_columns(name: str) -> Callable[[], Columns]:
    return lambda: _module("reproduce").TEXT_COLUMNS.get(name, ())


def _readings_tasks(size: str, budget: int | None = None,
                    factors: Sequence[str] | None = None) -> list[Any]:
    from swarmstab.validation.runner import Task

    readings = _module("readings")
    if size == "report-quick":
        kwargs: dict[str, Any] = {"budget": 10, "quick": True,
                                  "factors": list(readings.QUICK_REPORT_FACTORS)}
    else:
        quick = _quick(size)
        kwargs = {"budget": budget or (readings.QUICK_BUDGET if quick else readings.BUDGET),
                  "quick": quick, "factors": list(factors) if factors else None}
    return [Task("audit", readings.audit_rows, kwargs)]


def _entries() -> dict[str, Experiment]:
    one_case = ("n", "speed", "gain", "seed")
    table = [
        Experiment("eigen", "validate", "eigen_fit", "two-UAV eigenvalues fitted to simulation",
                   _eigen_tasks, summarise_rows=_eigen_summary, make_files=_eigen_files,
                   file_names=("eigen_orders.json",),
                   draw=_figures("eigen_figures"), render=_eigen_text),
        Experiment("radius", "validate", "radius", "steady circle radius against (61)",
                   _radius_tasks, options=one_case, draw=_figures("radius_figures")),
        Experiment("census", "validate", "census", "where random starts end, by outcome",
                   _census_tasks, draw=_figures("census_figures"), estimable=True),
        Experiment("nuav", "validate", "nuav", "n-UAV rotating-frame spectra", _nuav_tasks,
                   draw=_figures("nuav_figures")),
        Experiment("orbits", "validate", "orbits", "periodic orbits and their multipliers",
                   _orbit_tasks, options=one_case),
        Experiment("basins", "validate", "basins", "basins of attraction on two slices",
                   _basin_tasks, in_all=False, options=("n", "speed", "gain", "grid", "slice"),
                   summarise_rows=_basin_summary, draw=_figures("basin_figures"), estimable=True),
        Experiment("safety", "validate", "safety", "certified separation: unsafe sets, the "
                   "filter in simulation", _safety_tasks),
        Experiment("backends", "validate", "backends", "the two backends over the same 20 "
                   "seeds of every Table 1 and 2 cell", _backend_tasks,
                   summarise_rows=_backend_summary, estimable=True),
    ]
    for name, what in (("table1", "Table 1: GCA schemes against the altitude offset"),
                       ("table2", "Table 2: GCA and ICA against position noise"),
                       ("fig14", "Figure 14: flock size against the cohesion weight"),
                       ("sensor-range", "Figures 19-22: success against the sensor range"),
                       ("sensitivity", "Table 1 under the unstated parameters"),
                       ("encounters", "the trajectory figures' encounters")):
        tables = name in ("table1", "table2")
        table.append(Experiment(
            name, "reproduce", "reproduce", what, _reproduction(name), options=("seeds",),
            in_report=name != "sensitivity",
            make_files=_side_by_side_file(name) if tables else None,
            file_names=(f"{name}_side_by_side.md",) if tables else (),
            columns=_reproduce_columns(name), render=_side_by_side(name) if tables else None,
            estimable=True))
    table += [
        Experiment("readings", "reproduce", "readings", "the readings audit: every reading "
                   "and unstated parameter screened and refined", _readings_tasks,
                   in_all=False, options=("budget", "factors"), runs_own_sweep=True),
        Experiment("neutral", "report", "orbits", "the neutral direction of the orbits",
                   _neutral_tasks),
        Experiment("derivation", "report", "derived", "the derivation's expressions and "
                   "errata items, for the report", lambda size: _module("derived").tasks()),
        Experiment("loci", "report", "loci", "the two-UAV eigenvalue loci, for the report",
                   lambda size: _module("loci").tasks()),
    ]
    return {e.name: e for e in table}


#: Every experiment by name, in the order the commands and the report list them.
EXPERIMENTS: Mapping[str, Experiment] = _entries()


def get(name: str) -> Experiment:
    """The experiment called ``name``."""
    if name not in EXPERIMENTS:
        raise InputError(f"experiment must be one of {', '.join(EXPERIMENTS)}, got {name!r}")
    return EXPERIMENTS[name]


def experiments(command: str | None = None, in_all: bool | None = None) -> list[Experiment]:
    """The experiments a command runs (every one for ``None``); ``in_all`` keeps those that its
    ``all`` does (or does not) run."""
    return [e for e in EXPERIMENTS.values()
            if (command is None or e.command == command) and
            (in_all is None or e.in_all == in_all)]


def names(command: str | None = None) -> list[str]:
    """The names of :func:`experiments`."""
    return [e.name for e in experiments(command)]


__all__ = ["EXPERIMENTS", "SIZES", "Experiment", "experiments", "get", "names"]
