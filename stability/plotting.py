"""Figures of the model and the simulator: trajectories and D_min / C_max curves in the layout
of the paper's Figures 5-13, poles and loci, basin images, labelled curves, unsafe sets.

Every figure follows python-control's pattern: ``*_plot(data, ax=None, **kw)`` (or ``fig=None``
for a figure of several panels) draws into the axes or figure given, or into a new
:class:`matplotlib.figure.Figure`, and returns the Figure. No backend is chosen and nothing is
saved here, so every figure shows inline in Jupyter and composes into the caller's own; the
caller saves, and :func:`save_figure` writes deterministic bytes (a fixed SVG hash salt, no
timestamps). Every figure takes arrays and results of this layer, never experiment rows (those
are drawn by :mod:`swarmstab.validation.plots`).

Examples
--------
>>> import numpy as np
>>> fig = lines_plot({"a": (np.arange(3.0), np.ones(3))}, "x", "y", "title")
>>> fig.axes[0].get_title()
'title'
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from swarmstab.stability.simulate import SimulationResult

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def new_figure(figsize: tuple[float, float], fig: Figure | None = None) -> Figure:
    """``fig``, or a new figure (not registered with pyplot: no backend is chosen).

    Parameters
    ----------
    figsize
        Width and height of a new figure (inches).
    fig
        A figure to use instead.

    Returns
    -------
    matplotlib.figure.Figure
        ``fig`` or the new figure.
    """
    from matplotlib.figure import Figure

    return fig if fig is not None else Figure(figsize=figsize)


def figure_axes(ax: Axes | None, figsize: tuple[float, float]) -> tuple[Figure, Axes]:
    """The figure and axes to draw into.

    Parameters
    ----------
    ax
        Axes of the caller's, or ``None``.
    figsize
        Width and height of a new figure (inches), for ``ax`` ``None``.

    Returns
    -------
    tuple of (matplotlib.figure.Figure, matplotlib.axes.Axes)
        ``ax`` and its figure, or one new axes on a new figure.
    """
    if ax is not None:
        return ax.get_figure(), ax  # type: ignore[return-value]
    fig = new_figure(figsize)
    return fig, fig.subplots()


def colours() -> list[str]:
    """matplotlib's colour cycle.

    Returns
    -------
    list of str
        The colours of ``axes.prop_cycle``, in order.
    """
    import matplotlib

    return matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]


def save_figure(fig: Figure, path: Path | str, **kw: Any) -> None:
    """Save a figure by the suffix of ``path`` (PNG, SVG, PDF, ...) without timestamps and
    with a fixed SVG hash salt, so that the same figure gives the same bytes on every build.

    Parameters
    ----------
    fig
        The figure.
    path
        Where to write it; the suffix picks the format.
    **kw
        Further arguments of :meth:`matplotlib.figure.Figure.savefig`.

    Examples
    --------
    >>> import numpy as np, tempfile, pathlib
    >>> fig = lines_plot({"a": (np.arange(3.0), np.ones(3))}, "x", "y", "t")
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_figure(fig, pathlib.Path(d) / "a.svg")
    """
    import matplotlib

    fmt = Path(path).suffix.lstrip(".").lower() or "png"
    # the formats whose writers take metadata: without their dates (JPEG, TIFF and WebP take
    # none, and refuse the argument)
    stamp = {"svg": {"Date": None}, "pdf": {"CreationDate": None}, "png": {},
             "eps": {}, "ps": {}}.get(fmt)
    options: dict[str, Any] = {"format": fmt, "dpi": 110, **kw}
    if stamp is not None:
        options["metadata"] = stamp
    with matplotlib.rc_context({"svg.hashsalt": "swarmstab"}):
        fig.savefig(path, **options)


#: Axis labels with units of the swept parameters of :func:`plot_loci`.
PARAMETER_LABELS = {"V": "V (m/s)", "V2": "V2, speed of UAV 2 (m/s)",
                    "k": "k (m/s^2 per rad)", "w_c": "w_c (cohesion weight, -)",
                    "eta_max": "eta_H_max (m/s^2)"}


@dataclass(frozen=True)
class Track:
    """What a trajectory figure draws of one run (F frames, N UAVs).

    Parameters
    ----------
    times
        Recorded times (F,), s.
    positions
        Positions (F, N, dims), m.
    heading, pitch
        Each UAV's final heading and pitch (N,), rad.
    group
        Each UAV's group index (N,).
    c_max, d_min_within
        Per frame and group (F, groups), m; NaN where undefined.
    d_min_between
        Per frame (F,), m; NaN with one group.
    name
        The scenario's name.
    names
        The groups' names.
    collision_radius
        The scenario's collision radius, m.
    seed
        The run's seed.
    """

    times: np.ndarray
    positions: np.ndarray
    heading: np.ndarray
    pitch: np.ndarray
    group: np.ndarray
    c_max: np.ndarray
    d_min_within: np.ndarray
    d_min_between: np.ndarray
    name: str
    names: tuple[str, ...]
    collision_radius: float
    seed: int

    @classmethod
    def of(cls, result: SimulationResult, run: int = 0) -> Track:
        """Run ``run`` of a simulation."""
        sc, S = result.scenario, result.states[run]
        return cls(times=result.times, positions=S[:, :, :sc.dims], heading=S[-1, :, 3],
                   pitch=S[-1, :, 4], group=result.group,
                   c_max=result.series["c_max"][run],
                   d_min_within=result.series["d_min_within"][run],
                   d_min_between=result.series["d_min_between"][run], name=sc.name,
                   names=tuple(g.name for g in sc.groups),
                   collision_radius=sc.collision_radius, seed=result.seeds[run])

    @classmethod
    def from_row(cls, track: dict, name: str, names: tuple[str, ...], collision_radius: float,
                 seed: int) -> Track:
        """A stored track (the lists of :func:`swarmstab.validation.reproduce.track`)."""
        def arr(key: str) -> np.ndarray:
            return np.array(track[key], dtype=float)  # None -> nan

        return cls(times=arr("times"), positions=arr("positions"), heading=arr("heading"),
                   pitch=arr("pitch"), group=np.array(track["group"], dtype=int),
                   c_max=arr("c_max"), d_min_within=arr("d_min_within"),
                   d_min_between=arr("d_min_between"), name=name, names=names,
                   collision_radius=collision_radius, seed=seed)


def _trajectory_panel(ax, track: Track, vertical: bool, colours) -> None:
    """Paths of every UAV with start (circle) and end (arrow-head along the heading) markers."""
    P = track.positions
    c2 = 2 if vertical else 1
    for g_index, name in enumerate(track.names):
        members = np.nonzero(track.group == g_index)[0]
        c = colours[g_index % len(colours)]
        for n_i, i in enumerate(members):
            ax.plot(P[:, i, 0], P[:, i, c2], color=c, lw=0.8,
                    label=f"group {name}" if n_i == 0 else None)
        ax.plot(P[0, members, 0], P[0, members, c2], "o", ms=4, mfc="white", mec=c,
                label="start" if g_index == 0 else None)
        psi, theta = track.heading[members], track.pitch[members]
        u = np.cos(theta) * np.cos(psi)
        v = np.sin(theta) if vertical else np.cos(theta) * np.sin(psi)
        ax.quiver(P[-1, members, 0], P[-1, members, c2], u, v, color=c, angles="xy",
                  scale=25, width=0.006, headwidth=4, label="end, heading" if g_index == 0
                  else None)


#: The panels of a trajectory figure, in order (their letters are (a), (b), ...).
def track_panels(dims: int, groups: int) -> list[str]:
    """The titles of :func:`track_plot`'s panels, in the order of their letters.

    Parameters
    ----------
    dims
        2 or 3 (a 3D run gets an altitude panel).
    groups
        Number of groups (two or more get a between-group panel).

    Returns
    -------
    list of str
        One title per panel.
    """
    return (["trajectories, x-y"] + (["altitude, x-z"] if dims == 3 else [])
            + ["C_max of each group"]
            + (["D_min between groups"] if groups > 1 else []) + ["D_min within groups"])


def track_plot(track: Track, fig: Figure | None = None) -> Figure:
    """A trajectory figure in the layout of the paper's Figures 5-13, one panel each
    (:func:`track_panels`): the paths (x-y, and x-z in 3D) with start and end markers, each
    group's C_max, the closest approach between groups (when there are two), and the
    within-group D_min (logarithmic: it is metres where the others are hundreds of metres),
    each with the collision radius.

    Parameters
    ----------
    track
        One run (:meth:`Track.of` a simulation, or a stored track).
    fig
        An empty figure to draw the panels into (default: a new one).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (no backend chosen, nothing saved).
    """
    dims = track.positions.shape[2]
    titles = track_panels(dims, len(track.names))
    cols = 2 if len(titles) == 4 else min(3, len(titles))  # legible at a page's width
    rows = -(-len(titles) // cols)
    fig = new_figure((4.6 * cols, 4.1 * rows), fig)
    axes = list(fig.subplots(rows, cols, squeeze=False).ravel())
    for spare in axes[len(titles):]:
        spare.remove()
    palette = colours()
    letters = "abcdefgh"
    _trajectory_panel(axes[0], track, False, palette)
    axes[0].set(xlabel="x (m)", ylabel="y (m)")
    axes[0].set_aspect("equal", adjustable="datalim")
    k = 1
    if dims == 3:
        _trajectory_panel(axes[1], track, True, palette)
        axes[1].set(xlabel="x (m)", ylabel="z (m)")
        k = 2
    t = track.times
    ax = axes[k]
    for g_index, name in enumerate(track.names):
        ax.plot(t, track.c_max[:, g_index], color=palette[g_index % len(palette)],
                label=f"C_max {name}")
    ax.set(xlabel="t (s)", ylabel="C_max (m)")
    k += 1
    if len(track.names) > 1:
        ax = axes[k]
        ax.plot(t, track.d_min_between, color="k", label="D_min between groups")
        ax.axhline(track.collision_radius, color="r", lw=0.8, ls=":", label="collision radius")
        ax.set(xlabel="t (s)", ylabel="distance (m)")
        k += 1
    ax = axes[k]
    for g_index, name in enumerate(track.names):
        d = track.d_min_within[:, g_index]
        if np.all(np.isfinite(d)):
            ax.plot(t, np.maximum(d, 1e-3), color=palette[g_index % len(palette)],
                    label=f"D_min within {name}")
    ax.axhline(track.collision_radius, color="r", lw=0.8, ls=":", label="collision radius")
    ax.set(xlabel="t (s)", ylabel="distance (m)", yscale="log")
    for letter, title, ax in zip(letters, titles, axes, strict=False):
        ax.set_title(f"({letter}) {title}", fontsize=11)
        ax.legend(loc="best", fontsize=9, framealpha=0.85)
    fig.suptitle(f"{track.name} (seed {track.seed})", fontsize=11)
    # fixed margins (tight_layout would draw the figure once more only to measure it)
    fig.subplots_adjust(left=0.07, right=0.985, bottom=0.07, top=0.91, wspace=0.3,
                        hspace=0.32)
    return fig


def simulation_plot(result: SimulationResult, run: int = 0, fig: Figure | None = None
                    ) -> Figure:
    """:func:`track_plot` of one run of a simulation.

    Parameters
    ----------
    result
        The simulation (:func:`swarmstab.simulate`).
    run
        Which run of the batch.
    fig
        An empty figure to draw the panels into (default: a new one).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (no backend chosen, nothing saved).
    """
    return track_plot(Track.of(result, run), fig)


def pole_map_plot(spectra: dict[str, np.ndarray], title: str = "poles",
                  ax: Axes | None = None) -> Figure:
    """Eigenvalues in the complex plane, one marker set per label.

    Parameters
    ----------
    spectra
        Label to eigenvalues (complex).
    title
        The axes' title.
    ax
        Axes to draw into (default: one on a new figure); a figure of the caller's is not
        laid out again.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (no backend chosen, nothing saved).
    """
    own = ax is None  # lay out only a figure of our own
    fig, ax = figure_axes(ax, (5.5, 4.5))
    for label, ev in spectra.items():
        ev = np.asarray(ev, complex)
        ax.plot(ev.real, ev.imag, "x", ms=7, label=label)
    ax.axvline(0, color="k", lw=0.6)
    ax.axhline(0, color="k", lw=0.6)
    ax.set(xlabel="Re (1/s)", ylabel="Im (1/s)", title=title)
    ax.legend(fontsize=8)
    if own:
        fig.tight_layout()
    return fig


def loci_plot(loci: dict[str, list], fixed: str = "", fig: Figure | None = None) -> Figure:
    """Eigenvalue loci: real parts against the parameter, one panel per swept parameter.

    Real eigenvalues and complex pairs are drawn with their own markers (the legend names
    them); values where the equilibrium does not exist are marked by a dotted red line.

    Parameters
    ----------
    loci
        Parameter name to its :class:`~swarmstab.stability.linear.LocusRow` list
        (:func:`swarmstab.locus`).
    fixed
        The parameters held fixed, shown as the figure's title.
    fig
        An empty figure to draw the panels into (default: a new one).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (no backend chosen, nothing saved).
    """
    fig = new_figure((4.8 * len(loci), 4.2), fig)
    axes = fig.subplots(1, len(loci), squeeze=False)
    for ax, (name, rows) in zip(axes[0], loci.items(), strict=True):
        seen: set[str] = set()
        for r in rows:
            if not r.exists:
                label = "no equilibrium" if "none" not in seen else None
                seen.add("none")
                ax.axvline(r.value, color="r", lw=0.8, ls=":", label=label)
                continue
            ev = np.array([complex(*e) for e in r.eigenvalues])
            for kind, sel, style in (("real eigenvalue", np.abs(ev.imag) <= 1e-12, "ks"),
                                     ("complex pair (Re)", np.abs(ev.imag) > 1e-12, "b.")):
                if np.any(sel):
                    ax.plot([r.value] * int(sel.sum()), ev.real[sel], style, ms=4,
                            mfc="none" if style == "ks" else None,
                            label=kind if kind not in seen else None)
                    seen.add(kind)
        ax.set(xlabel=PARAMETER_LABELS.get(name, name), ylabel="Re(lambda) (1/s)",
               title=f"locus over {name}")
        ax.axhline(0, color="k", lw=0.6)
        ax.legend(fontsize=7, loc="best")
    if fixed:
        fig.suptitle(fixed, fontsize=9)
    fig.tight_layout()
    return fig


def overlay_plot(t: np.ndarray, nonlinear: np.ndarray, linear: np.ndarray, names: list[str],
                 fig: Figure | None = None) -> Figure:
    """Deviation from equilibrium: nonlinear simulation against the linear model, one
    panel per state.

    Parameters
    ----------
    t
        Times (s).
    nonlinear, linear
        Deviations ``(len(t), 6)`` of the simulation and of the linear model.
    names
        The six states' names.
    fig
        An empty figure to draw the panels into (default: a new one).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (no backend chosen, nothing saved).
    """
    fig = new_figure((12, 6), fig)
    axes = fig.subplots(2, 3, sharex=True)
    for i, ax in enumerate(axes.ravel()):
        ax.plot(t, nonlinear[:, i], label="nonlinear simulation")
        ax.plot(t, linear[:, i], "--", label="linearisation")
        ax.set(title=names[i], xlabel="t (s)")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    return fig


def basin_plot(image: np.ndarray, extent: tuple[float, float, float, float],
               outcomes: tuple[str, ...], xlabel: str, ylabel: str, title: str,
               ax: Axes | None = None) -> Figure:
    """A basin image: each grid point coloured by the index of its outcome.

    Parameters
    ----------
    image
        Outcome indices into ``outcomes``, one per grid point.
    extent
        ``(left, right, bottom, top)`` of the image in data units.
    outcomes
        The outcomes' names.
    xlabel, ylabel, title
        The axes' labels and title.
    ax
        Axes to draw into (default: one on a new figure); a figure of the caller's is not
        laid out again.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (no backend chosen, nothing saved).
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    palette = ["#1f77b4", "#9ecae1", "#d62728", "#ff7f0e", "#2ca02c", "#bbbbbb"]
    cmap = ListedColormap(palette[:len(outcomes)])
    own = ax is None  # lay out only a figure of our own
    fig, ax = figure_axes(ax, (6.4, 5.0))
    ax.imshow(image, origin="lower", extent=extent, cmap=cmap, vmin=-0.5,
              vmax=len(outcomes) - 0.5, interpolation="nearest", aspect="auto")
    ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    ax.legend(handles=[Patch(color=palette[i], label=o) for i, o in enumerate(outcomes)],
              fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    if own:
        fig.tight_layout()
    return fig


def lines_plot(series: dict[str, tuple[np.ndarray, np.ndarray]], xlabel: str, ylabel: str,
               title: str, bands: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
               ax: Axes | None = None) -> Figure:
    """Labelled curves, optionally with shaded bands.

    Parameters
    ----------
    series
        Label to ``(x, y)``.
    xlabel, ylabel, title
        The axes' labels and title.
    bands
        Label to ``(low, high)``, shaded about its curve.
    ax
        Axes to draw into (default: one on a new figure); a figure of the caller's is not
        laid out again.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (no backend chosen, nothing saved).

    Examples
    --------
    >>> import numpy as np
    >>> lines_plot({"a": (np.arange(3.0), np.ones(3))}, "x", "y", "t").axes[0].get_xlabel()
    'x'
    """
    own = ax is None  # lay out only a figure of our own
    fig, ax = figure_axes(ax, (6, 4.5))
    for label, (x, y) in series.items():
        line, = ax.plot(x, y, "o-", label=label)
        if bands and label in bands:
            lo, hi = bands[label]
            ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2)
    ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    ax.legend(fontsize=8)
    if own:
        fig.tight_layout()
    return fig


def root_locus_plot(loci: dict[str, list], fig: Figure | None = None) -> Figure:
    """The root locus: the eigenvalues of :func:`loci_plot`'s sweeps in the complex plane,
    one panel per swept parameter, coloured by its value, with an arrow from the first to the
    last value along each branch (branches matched by sorting the spectrum).

    Parameters
    ----------
    loci
        Parameter name to its :class:`~swarmstab.stability.linear.LocusRow` list.
    fig
        An empty figure to draw the panels into (default: a new one).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (no backend chosen, nothing saved).
    """
    fig = new_figure((4.8 * len(loci), 4.4), fig)
    axes = fig.subplots(1, len(loci), squeeze=False)
    for ax, (name, rows) in zip(axes[0], loci.items(), strict=True):
        rows = [r for r in rows if r.exists]
        if not rows:
            continue
        values = np.array([r.value for r in rows])
        spectra = [np.sort_complex(np.array([complex(*e) for e in r.eigenvalues])) for r in rows]
        width = min(len(e) for e in spectra)
        branches = np.array([e[:width] for e in spectra])  # (values, branch)
        for b in range(width):
            ax.plot(branches[:, b].real, branches[:, b].imag, color="0.75", lw=0.6, zorder=1)
        points = ax.scatter(branches.real.ravel(), branches.imag.ravel(),
                            c=np.repeat(values, width), cmap="viridis", s=12, zorder=2)
        for b in range(width):
            a, z = branches[0, b], branches[-1, b]
            if abs(z - a) > 1e-9:
                ax.annotate("", xy=(z.real, z.imag), xytext=(a.real, a.imag),
                            arrowprops={"arrowstyle": "->", "color": "0.4", "lw": 0.6})
        fig.colorbar(points, ax=ax, label=PARAMETER_LABELS.get(name, name))
        ax.axvline(0, color="k", lw=0.6)
        ax.axhline(0, color="k", lw=0.6)
        ax.set(xlabel="Re(lambda) (1/s)", ylabel="Im(lambda) (1/s)", title=f"root locus over "
               f"{name}")
    fig.tight_layout()
    return fig


def orbit_plot(t: np.ndarray, x: np.ndarray, y: np.ndarray, title: str,
               fig: Figure | None = None) -> Figure:
    """A periodic orbit of n UAVs: their paths in the plane over one period of the pair
    distances (start: circles), and every pair distance against time.

    Parameters
    ----------
    t
        Times (s).
    x, y
        Positions ``(len(t), n)`` (m).
    title
        The figure's title.
    fig
        An empty figure to draw the panels into (default: a new one).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (no backend chosen, nothing saved).
    """
    fig = new_figure((10, 4.4), fig)
    a, b = fig.subplots(1, 2)
    n = x.shape[1]
    for i in range(n):
        a.plot(x[:, i], y[:, i], lw=0.9, label=f"UAV {i + 1}")
        a.plot(x[0, i], y[0, i], "o", ms=4, mfc="white", color=a.lines[-1].get_color())
    a.set(xlabel="x (m)", ylabel="y (m)", title="(a) paths over one period")
    a.set_aspect("equal", adjustable="datalim")
    a.legend(fontsize=8)
    for i in range(n):
        for j in range(i + 1, n):
            b.plot(t, np.hypot(x[:, i] - x[:, j], y[:, i] - y[:, j]), lw=0.9,
                   label=f"UAVs {i + 1}-{j + 1}")
    b.set(xlabel="t (s)", ylabel="distance (m)", title="(b) pair distances")
    b.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def distributions_plot(groups: dict[str, np.ndarray], xlabel: str, ylabel: str, title: str,
                       ax: Axes | None = None) -> Figure:
    """Every value of each group as a point (a strip, jittered deterministically), with its
    median and quartiles: a bimodal outcome shows as two clusters, not as a mean and a
    standard deviation.

    Parameters
    ----------
    groups
        Label to its values.
    xlabel, ylabel, title
        The axes' labels and title.
    ax
        Axes to draw into (default: one on a new figure); a figure of the caller's is not
        laid out again.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (no backend chosen, nothing saved).
    """
    own = ax is None  # lay out only a figure of our own
    fig, ax = figure_axes(ax, (max(6.0, 0.42 * len(groups)), 4.4))
    for k, values in enumerate(groups.values()):
        v = np.asarray(values, float)
        jitter = (np.arange(len(v)) % 7 - 3) * 0.05
        ax.plot(k + jitter, v, ".", color="C0", ms=4, alpha=0.7)
        q1, med, q3 = np.percentile(v, [25, 50, 75])
        ax.plot([k - 0.3, k + 0.3], [med, med], color="C3", lw=1.6)
        ax.plot([k, k], [q1, q3], color="C3", lw=0.8)
    ax.set_xticks(range(len(groups)), list(groups), rotation=60, fontsize=7, ha="right")
    ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    if own:
        fig.tight_layout()
    return fig


def unsafe_set_plot(slices: list[dict], title: str, radius: float,
                    fig: Figure | None = None) -> Figure:
    """Slices of an unsafe set in UAV 1's body frame, in metres, one panel per relative
    heading, with the collision circle and UAV 1's heading.

    Parameters
    ----------
    slices
        :func:`swarmstab.stability.reachability.unsafe_slices` of an unsafe set.
    title
        The figure's title.
    radius
        The collision radius (m).
    fig
        A figure to draw into (default: a new one, laid out by constrained layout).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (no backend chosen, nothing saved).
    """
    from matplotlib.figure import Figure

    if fig is None:
        fig = Figure(figsize=(3.1 * len(slices), 3.5), layout="constrained")
    axes = fig.subplots(1, len(slices), squeeze=False)[0]
    circle = np.linspace(0.0, 2.0 * np.pi, 181)
    reach = max((abs(v) for sl in slices for seg in sl["lines"] for pt in seg for v in pt),
                default=radius)
    for ax, sl in zip(axes, slices, strict=True):
        for seg in sl["lines"]:
            pts = np.asarray(seg)
            ax.fill(pts[:, 0], pts[:, 1], color="#d62728", alpha=0.35, lw=0)
            ax.plot(pts[:, 0], pts[:, 1], color="#d62728", lw=1.0)
        ax.plot(radius * np.cos(circle), radius * np.sin(circle), "k-", lw=0.8)
        ax.annotate("", xy=(0.3 * reach, 0.0), xytext=(0.0, 0.0),
                    arrowprops={"arrowstyle": "->", "color": "k"})
        ax.set_xlim(-1.1 * reach, 1.1 * reach)
        ax.set_ylim(-1.1 * reach, 1.1 * reach)
        ax.set_title(f"psi_2 - psi_1 = {sl['heading_deg']:g} deg", fontsize=9)
        ax.set_xlabel("x along UAV 1's heading (m)", fontsize=8)
        ax.set_aspect("equal")
    axes[0].set_ylabel("y to UAV 1's left (m)", fontsize=8)
    fig.suptitle(title, fontsize=10)
    return fig


__all__ = ["PARAMETER_LABELS", "Track", "basin_plot", "colours", "distributions_plot",
           "figure_axes", "lines_plot", "loci_plot", "new_figure", "orbit_plot", "overlay_plot",
           "pole_map_plot", "root_locus_plot", "save_figure", "simulation_plot", "track_panels",
           "track_plot", "unsafe_set_plot"]
