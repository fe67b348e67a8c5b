"""The documented, stable Python API, re-exported by :mod:`swarmstab` (``import swarmstab as ss``).

Each name here is a thin, documented entry to the layers below (derivations, the simulator,
the linear analysis, the results store), in the style of python-control and SciPy: functions
that return result objects with their data as plain rows and, with pandas installed, as
DataFrames; ``*_plot`` functions that return matplotlib Figures. Everything not named in
:data:`swarmstab.__all__` is private and may change.

Examples
--------
>>> import swarmstab as ss
>>> sc = ss.preset("gca-2d-head-on").replace(sigma=5.0, horizon=20.0)
>>> res = ss.simulate(sc, seeds=range(2))
>>> [m["seed"] for m in res.metrics]
[0, 1]
>>> round(ss.eigen(V=20, k=1).circle_radius, 2)
254.65
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from swarmstab.derivations.errata import ErratumResult
    from swarmstab.derivations.relative import RelativeModelResult
    from swarmstab.stability.eigen import EigenResult
    from swarmstab.stability.linear import LocusRow
    from swarmstab.stability.scenario import Scenario


def presets() -> list[str]:
    """The names of the paper's cases shipped as scenarios.

    Returns
    -------
    list of str
        Preset names, for :func:`preset`.

    Examples
    --------
    >>> import swarmstab as ss
    >>> "gca-3d" in ss.presets()
    True
    """
    from swarmstab.stability.scenario import PRESETS

    return list(PRESETS)


def preset(name: str) -> Scenario:
    """One of the paper's cases (section 5) as a :class:`~swarmstab.stability.scenario.Scenario`.

    Parameters
    ----------
    name : str
        A name of :func:`presets` (``"gca-2d-head-on"``, ``"gca-3d"``, ...), or the path of a
        TOML scenario file.

    Returns
    -------
    Scenario
        The scenario; ``.replace(**fields)`` makes a validated variant.

    Raises
    ------
    InputError
        For an unknown name, naming the presets.

    Examples
    --------
    >>> import swarmstab as ss
    >>> ss.preset("gca-3d").replace(sigma=10.0).sigma
    10.0
    """
    from swarmstab.stability.scenario_io import load_scenario

    return load_scenario(name)


def simulate(scenario: Scenario, seeds: Iterable[int] | None = None,
             backend: str = "auto") -> Any:
    """Simulate ``scenario`` once per seed, as one batch (the nonlinear N-UAV model (1)-(31)).

    Parameters
    ----------
    scenario : Scenario
        What to simulate (:func:`preset`).
    seeds : iterable of int, optional
        One run per seed (default: the scenario's own seed).
    backend : {"auto", "compiled", "numpy"}
        The compiled (numba) kernel, the NumPy reference, or the compiled one when numba
        imports.

    Returns
    -------
    SimulationResult
        Trajectories, metric series and collisions; ``.metrics`` (rows), ``.to_frame()``
        (a DataFrame) and ``.plot()`` (a Figure).

    Examples
    --------
    >>> import swarmstab as ss
    >>> res = ss.simulate(ss.preset("gca-2d-head-on").replace(horizon=10.0))
    >>> res.states.shape[-1]  # x, y, z, psi, theta
    5
    """
    from swarmstab.stability.simulate import simulate as run

    return run(scenario, seeds=None if seeds is None else list(seeds), backend=backend)


def eigen(V: float = 20.0, k: float = 1.0, w_c: float = 1.0,
          eta_max: float | None = None) -> EigenResult:
    """The circular equilibrium of two UAVs pursuing each other and its spectrum (39)-(41).

    Parameters
    ----------
    V : float
        Speed (m/s).
    k : float
        Pursuit gain (m/s^2 per rad).
    w_c : float
        Cohesion rule weight; the gain becomes ``w_c k``.
    eta_max : float, optional
        Horizontal load-factor limit (m/s^2); none by default.

    Returns
    -------
    EigenResult
        Separation, circle radius, turn rate, eigenvalues, damping and stability, checked
        against the numeric eigenvalues of the lambdified Jacobian.

    Examples
    --------
    >>> import swarmstab as ss
    >>> ss.eigen(V=20, k=1).stable
    True
    """
    from swarmstab.stability.eigen import EigenParams, evaluate_eigen

    return evaluate_eigen(EigenParams(V=V, k=k, w_c=w_c, eta_H_max=eta_max))


def locus(parameter: str, values: Sequence[float], V: float = 20.0, k: float = 1.0,
          w_c: float = 1.0, eta_max: float | None = None) -> list[LocusRow]:
    """The two-UAV eigenvalues as one parameter sweeps ``values``.

    Parameters
    ----------
    parameter : {"V", "k", "w_c", "V2", "eta_max"}
        The parameter swept (``V2``: the speed of UAV 2).
    values : sequence of float
        Its values.
    V, k, w_c, eta_max : float
        The parameters held fixed.

    Returns
    -------
    list of LocusRow
        One spectrum per value (``exists`` is False where there is no equilibrium).

    Examples
    --------
    >>> import swarmstab as ss
    >>> [row.exists for row in ss.locus("V2", [10.0, 20.0])]
    [True, True]
    """
    from swarmstab.stability.linear import eigen_locus

    return eigen_locus(parameter, list(values), V=V, k=k, w_c=w_c, eta_max=eta_max)


def relative_system() -> RelativeModelResult:
    """The relative-coordinate equations (32)-(38) of two pursuing UAVs, derived by SymPy from
    the inertial kinematics (1)-(9), never typed in.

    Returns
    -------
    RelativeModelResult
        The states, the rates by name and the right-hand side as a SymPy matrix.

    Examples
    --------
    >>> import swarmstab as ss
    >>> sorted(ss.relative_system().rates)[:2]
    ['R_dot', 'psi1_dot']
    """
    from swarmstab.derivations.relative import derive_relative_model

    return derive_relative_model()


def errata() -> tuple[ErratumResult, ...]:
    """Every printed equation and claim of the paper held against the derivation.

    Returns
    -------
    tuple of ErratumResult
        One item per equation: its verdict (agrees, typo, error, ambiguous), what it rests on,
        the printed and the derived expression, the consequence and the evidence.

    Examples
    --------
    >>> import swarmstab as ss
    >>> {e.equation: e.verdict for e in ss.errata()}["34"]
    'typo'
    """
    from swarmstab.derivations.errata import derive_errata

    return derive_errata()


def results(experiment: str, quick: bool = False) -> list[dict[str, Any]]:
    """The rows of one experiment of the registry, from the results store (computed and stored
    first when the code they depend on has changed).

    Parameters
    ----------
    experiment : str
        An experiment's name (``"table1"``, ``"census"``, ``"encounters"``, ...;
        ``swarmstab validate --help`` and ``swarmstab reproduce --help`` list them).
    quick : bool
        The report's reduced sizes instead of the full Monte Carlo.

    Returns
    -------
    list of dict
        The rows, each repeating the parameters and seeds that produced it.

    Examples
    --------
    >>> import swarmstab as ss
    >>> rows = ss.results("table1")
    >>> {"z_offset", "scheme", "ours", "paper", "agree"} <= set(rows[0])
    True
    """
    from swarmstab.validation import registry, store

    registry.get(experiment)
    return store.load_or_compute(experiment, quick)[0]


def to_frame(rows: Iterable[dict[str, Any]]) -> Any:
    """Rows (of :func:`results`, ``SimulationResult.metrics`` or a sweep's ``.jsonl``) as a
    pandas DataFrame.

    Parameters
    ----------
    rows : iterable of dict
        The rows.

    Returns
    -------
    pandas.DataFrame
        One row per row; pandas (the ``frames`` extra) is imported only here.

    Examples
    --------
    >>> import swarmstab as ss
    >>> ss.to_frame([{"a": 1}, {"a": 2}])["a"].tolist()
    [1, 2]
    """
    from swarmstab.derivations.errors import InputError

    try:
        import pandas as pd
    except ImportError as exc:  # an optional dependency
        raise InputError("to_frame needs pandas: pip install 'swarmstab[frames]'") from exc
    return pd.DataFrame(list(rows))


__all__ = ["eigen", "errata", "locus", "preset", "presets", "relative_system", "results",
           "simulate", "to_frame"]
