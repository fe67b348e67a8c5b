"""The figures follow python-control's pattern: ``*_plot(data, ax=None)`` draws into the axes
given or into a new Figure, returns the Figure, chooses no backend and saves nothing; saving is
the caller's, with the same bytes every time."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from swarmstab.stability import plotting


def _single_axes_plots():
    x = np.arange(4.0)
    return {
        "lines": lambda ax: plotting.lines_plot({"a": (x, x ** 2)}, "x", "y", "t", ax=ax),
        "poles": lambda ax: plotting.pole_map_plot({"p": np.array([-1 + 1j, -1 - 1j])}, ax=ax),
        "basin": lambda ax: plotting.basin_plot(np.zeros((3, 3), int), (0, 1, 0, 1), ("a", "b"),
                                                "u", "v", "t", ax=ax),
        "distributions": lambda ax: plotting.distributions_plot({"g": x}, "g", "v", "t", ax=ax),
    }


@pytest.mark.parametrize("name", sorted(_single_axes_plots()))
def test_a_plot_draws_into_the_axes_it_is_given(name):
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.subplots()
    out = _single_axes_plots()[name](ax)
    assert out is fig and (ax.has_data() or len(ax.images) > 0)
    new = _single_axes_plots()[name](None)
    assert isinstance(new, Figure) and new is not fig and len(new.axes) >= 1


def test_plotting_chooses_no_backend():
    """Drawing touches neither pyplot nor the backend a notebook or the user has chosen."""
    code = ("import matplotlib, sys; matplotlib.use('svg'); "
            "from swarmstab.stability import plotting; import numpy as np;"
            "fig = plotting.lines_plot({'a': (np.arange(3.0), np.ones(3))}, 'x', 'y', 't');"
            "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported';"
            "assert fig.canvas.figure is fig;"
            "assert matplotlib.get_backend() == 'svg', matplotlib.get_backend()")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_saving_a_figure_twice_gives_the_same_bytes(tmp_path):
    fig = plotting.lines_plot({"a": (np.arange(3.0), np.ones(3))}, "x", "y", "t")
    for suffix in ("svg", "png", "pdf"):
        a, b = tmp_path / f"a.{suffix}", tmp_path / f"b.{suffix}"
        plotting.save_figure(fig, a)
        plotting.save_figure(fig, b)
        assert a.read_bytes() == b.read_bytes(), suffix


def test_a_simulation_result_carries_its_metrics_frame_and_plot():
    pd = pytest.importorskip("pandas")
    from matplotlib.figure import Figure

    from swarmstab.stability.scenario import PRESETS
    from swarmstab.stability.simulate import simulate

    res = simulate(PRESETS["gca-2d-head-on"].replace(horizon=10.0), seeds=range(2))
    assert [m["seed"] for m in res.metrics] == [0, 1]
    assert res.metrics[1] == res.summary(1)
    frame = res.to_frame()
    assert isinstance(frame, pd.DataFrame) and list(frame["seed"]) == [0, 1]
    assert isinstance(res.plot(run=1), Figure)
