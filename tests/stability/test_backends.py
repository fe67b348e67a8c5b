"""The compiled backend against the NumPy reference: trajectories and metrics agree.

Differential tests: every preset and hypothesis-drawn scenarios, with and without noise, 200
steps or more; trajectories agree to 1e-9 relative (positions relative to the scene's size,
headings modulo 2 pi) and every metric agrees (event counts exactly).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, reject, settings
from hypothesis import strategies as st

from swarmstab.derivations import agent
from swarmstab.derivations.errors import CheckFailedError, InputError
from swarmstab.stability import backends, compiled
from swarmstab.stability.backends import make_backend
from swarmstab.stability.metrics import CollisionTracker
from swarmstab.stability.scenario import (
    ANGLE_MEANS,
    AVOIDANCE,
    AZIMUTHS,
    DISPERSIONS,
    EQ22_READINGS,
    PRESETS,
    SCHEMES,
    TURN_TABLES,
    Group,
    Scenario,
    Weights,
)
from swarmstab.stability.simulate import initial_states, simulate, step_draws
from swarmstab.stability.swarm import layout_of

pytestmark = pytest.mark.skipif(not backends.numba_available(), reason="numba does not import")
RTOL = 1e-9


def assert_same_runs(a, b) -> None:
    """Trajectories to RTOL and every metric; collision events exactly."""
    A, Bs = a.states, b.states
    scale = 1.0 + np.max(np.abs(Bs[..., :3]))
    np.testing.assert_array_less(np.abs(A[..., :3] - Bs[..., :3]), RTOL * scale + 1e-300)
    dpsi = np.abs(np.angle(np.exp(1j * (A[..., 3] - Bs[..., 3]))))
    assert np.all(dpsi <= RTOL * math.pi), float(dpsi.max())
    np.testing.assert_allclose(A[..., 4], Bs[..., 4], rtol=0, atol=RTOL)
    for name in ("collisions_within", "collisions_between"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    for name in ("min_separation", "min_separation_between", "safety"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.array_equal(np.isinf(x), np.isinf(y))
        fin = np.isfinite(y)
        np.testing.assert_allclose(x[fin], y[fin], rtol=RTOL, atol=RTOL * scale)
    for key, series in b.series.items():
        np.testing.assert_allclose(a.series[key], series, rtol=RTOL, atol=RTOL * scale,
                                   err_msg=key)


@pytest.mark.parametrize("sigma", [0.0, 25.0])
@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_preset_agrees(name, sigma):
    sc = replace(PRESETS[name], horizon=25.0, record_every=5)  # 250 steps
    if sigma:
        sc = replace(sc, sigma=sigma)
    seeds = [0, 3]
    assert_same_runs(simulate(sc, seeds=seeds, backend="compiled"),
                     simulate(sc, seeds=seeds, backend="numpy"))


@pytest.mark.parametrize("extra", [
    {"integrator": "sampled"},
    {"avoid_reference": "original", "scheme": "cohesion-enhancement"},
    {"scheme": "conflict-free", "cohesion_zone": "all"},
    {"neighbour_search": "kdtree", "sigma": 40.0},
    {"avoidance": "ica", "neighbour_search": "kdtree"},
    {"azimuth": "arctan", "eq22": "printed"},
    {"angle_mean": "arithmetic", "weights": Weights(w_c=0.4, w_h=0.7, w_d=0.5, w_f=0.1,
                                                    w_a=0.3)},
    {"dispersion": "nearest", "d_min": 250.0, "turn_table": "printed-first"},
    {"dispersion": "inverse-square", "avoidance": "ica", "d_min": 250.0,
     "turn_table": "printed-last", "avoid_reference": "original"},
])
def test_options_agree(extra):
    sc = replace(PRESETS["gca-3d"], horizon=20.0, record_every=4, **extra)
    sc = replace(sc, groups=tuple(replace(g, x=g.x * 0.3) for g in sc.groups))  # they meet
    assert_same_runs(simulate(sc, seeds=[1, 2], backend="compiled"),
                     simulate(sc, seeds=[1, 2], backend="numpy"))


@st.composite
def scenarios(draw) -> Scenario:
    dims = draw(st.sampled_from([2, 3]))
    groups = []
    for g in range(draw(st.integers(1, 3))):
        groups.append(Group(
            name=f"G{g}", size=draw(st.integers(1, 6)), x=draw(st.floats(-300, 300)) + 500 * g,
            y=draw(st.floats(-300, 300)), z=draw(st.floats(-40, 40)) if dims == 3 else 0.0,
            heading_deg=draw(st.floats(-180, 180)), spread=draw(st.floats(40, 250)),
            min_spacing=draw(st.floats(0, 15)), heading_spread_deg=draw(st.floats(0, 180))))
    weights = Weights(**{w: draw(st.floats(0, 1)) for w in ("w_c", "w_f", "w_h", "w_d", "w_a")})
    try:
        return Scenario(
            name="drawn", dims=dims, groups=tuple(groups), V=draw(st.floats(5, 30)),
            k=draw(st.floats(0.3, 3)), rho=draw(st.floats(150, 1200)),
            d_min=draw(st.floats(20, 150)), weights=weights,
            avoidance=draw(st.sampled_from(AVOIDANCE)) if len(groups) > 1 else "none",
            scheme=draw(st.sampled_from(SCHEMES)),
            avoid_reference=draw(st.sampled_from(["current", "original"])),
            cohesion_zone=draw(st.sampled_from(["beyond-d_min", "all"])),
            azimuth=draw(st.sampled_from(AZIMUTHS)), angle_mean=draw(st.sampled_from(ANGLE_MEANS)),
            eq22=draw(st.sampled_from(EQ22_READINGS)),
            dispersion=draw(st.sampled_from(DISPERSIONS)),
            turn_table=draw(st.sampled_from(TURN_TABLES)),
            sigma=draw(st.sampled_from([0.0, 10.0])),
            neighbour_search=draw(st.sampled_from(["all-pairs", "kdtree"])),
            integrator=draw(st.sampled_from(["rk4", "sampled"])),
            eta_H_max=draw(st.floats(1, 10)), eta_V_max=draw(st.floats(1, 10)),
            dt=0.1, horizon=20.0, record_every=10, seed=draw(st.integers(0, 10**6)))
    except InputError:
        reject()


@settings(max_examples=25, deadline=None)
@given(scenarios())
def test_drawn_scenarios_agree(sc):
    try:
        ref = simulate(sc, backend="numpy")
    except InputError:
        return
    assert_same_runs(simulate(sc, backend="compiled"), ref)


def test_crowded_contacts_and_candidates_grow_their_buffers():
    """A hundred UAVs within 8 m: thousands of pairs in contact (the first buffer holds 4 a
    UAV) and 99 candidates a UAV in the cell list (its first buffer holds 24): nothing is
    dropped."""
    sc = Scenario(name="crowd", dims=3, groups=(Group(name="A", size=100, spread=8.0,
                                                       min_spacing=0.0),),
                  weights=Weights(w_c=0.2, w_f=0.0, w_h=0.7, w_d=0.5, w_a=0.0),
                  neighbour_search="kdtree", horizon=3.0)
    a = simulate(sc, backend="compiled")
    b = simulate(sc, backend="numpy")
    assert a.collisions_within[0] > 400
    assert_same_runs(a, b)


def _assert_identical_runs(a, b) -> None:
    """The same bytes: trajectories, minima, contact events and counts."""
    assert a.states.tobytes() == b.states.tobytes()
    for name in ("min_separation", "min_separation_between", "collisions", "collisions_within",
                 "collisions_between", "safety"):
        assert np.asarray(getattr(a, name)).tobytes() == \
            np.asarray(getattr(b, name)).tobytes(), name
    assert len(a.collision_pairs) == len(b.collision_pairs)
    for x, y in zip(a.collision_pairs, b.collision_pairs, strict=True):
        assert np.asarray(x).tobytes() == np.asarray(y).tobytes()


@pytest.mark.parametrize("sigma", [0.0, 30.0])
def test_cell_order_changes_no_number(monkeypatch, sigma):
    """The compiled backend keeps a cell-list swarm in cell order; held in batch order
    instead (the reordering switched off) every number is the same, bit for bit: the sums,
    the random draws, the contacts and their keys follow the batch index, not the position.
    The scenario puts 80 UAVs of two groups into about 47 cells (3.4 UAVs within rho of each
    at the start), with contacts: the order is far from the identity and some sums have terms
    from several cells (sorting the candidates by position instead fails this test)."""
    from swarmstab.stability.backend_numba import CompiledBackend

    sc = Scenario(name="cells", dims=3, groups=(
        Group(name="A", size=40, x=-150.0, spread=450.0, min_spacing=0.0),
        Group(name="B", size=40, x=150.0, spread=450.0, min_spacing=0.0, heading_deg=180.0)),
        rho=180.0, d_min=60.0, avoidance="gca", neighbour_search="kdtree", sigma=sigma,
        collision_radius=40.0, horizon=12.0, record_every=10)
    orders = []
    reorder = CompiledBackend._reorder

    def recording(self):
        reorder(self)
        orders.append(self.orig.copy())

    monkeypatch.setattr(CompiledBackend, "_reorder", recording)
    sorted_run = simulate(sc, seeds=[4, 5], backend="compiled")
    assert any(np.count_nonzero(o != np.arange(o.size)) > o.size // 2 for o in orders)
    monkeypatch.setattr(CompiledBackend, "_reorder", lambda self: None)
    batch_order = simulate(sc, seeds=[4, 5], backend="compiled")
    assert sum(batch_order.collisions) > 0
    _assert_identical_runs(sorted_run, batch_order)
    assert_same_runs(sorted_run, simulate(sc, seeds=[4, 5], backend="numpy"))


def test_cell_order_is_the_stable_sort_by_cell(rng):
    """The backend's counting sort against NumPy's stable argsort of the same cell keys, run
    by run (three runs of 500 UAVs over a few hundred cells, one run flat in z)."""
    from swarmstab.stability import kernel

    B, N, side = 3, 500, 70.0
    S = np.zeros((5, B * N))
    S[:3] = rng.uniform(-400, 400, (3, B * N))
    S[2, :N] = 5.0  # one cell high
    perm = kernel.cell_order(S, B, N, side)
    for b in range(B):
        P = S[:3, b * N:(b + 1) * N]
        lo = P.min(axis=1, keepdims=True)
        width = ((P.max(axis=1) - lo[:, 0]) / side).astype(np.int64) + 1  # truncation, as int()
        cell = np.minimum(((P - lo) / side).astype(np.int64), width[:, None] - 1)
        key = (cell[0] * width[1] + cell[1]) * width[2] + cell[2]
        want = np.argsort(key, kind="stable") + b * N
        assert np.array_equal(perm[b * N:(b + 1) * N], want)
    assert len(np.unique(perm)) == B * N


@pytest.mark.parametrize("layout", ["5", "150", "260", "800", "far apart"])
def test_cell_list_candidates_are_every_uav_within_the_cutoff(rng, layout):
    """The cell list's candidates of every UAV against all pairs: the UAVs ``j != i`` with
    ``|P_j - P_i| <= cutoff + reach[j]``, in ascending batch index, for swarms one, two, three
    and several cells high (the scan joins the cells of a column when it holds them all), and
    for four clusters 1e6 m apart in 3D, whose grid at the cutoff's side would have 1e12 cells
    (the kernel takes larger cells: its grid stays within a factor 8 of the cap
    ``CELLS_PER_UAV * N + CELLS_EXTRA``, either way), on positions held in a shuffled order."""
    from numba import njit

    from swarmstab.stability import kernel

    @njit
    def build(S, N, cutoff, start, count, buf, room, reach, orig):
        return kernel._build_grid(S, 0, N, cutoff, start, count, buf, 0, room, reach, orig)

    @njit
    def cells(S, N, side):
        nxc, nyc, nzc = kernel._cell_sort(S, 0, N, side)[:3]
        return nxc * nyc * nzc

    N, cutoff = 400, 90.0
    S = np.zeros((5, N))
    S[0], S[1] = rng.uniform(-500, 500, (2, N))
    if layout == "far apart":
        S[2] = rng.uniform(-500, 500, N)
        corners = np.array([[0, 0, 0], [1e6, 0, 0], [0, 1e6, 0], [0, 0, 1e6]], float)
        S[:3] += corners[np.arange(N) % 4].T
    else:
        S[2] = rng.uniform(0.0, float(layout), N)
    reach = rng.uniform(0.0, 10.0, N)
    orig = rng.permutation(N).astype(np.int64)  # the batch index at each position
    start, count = np.zeros(N, np.int64), np.zeros(N, np.int64)
    buf = np.empty(N * N, np.int64)
    room = buf.shape[0] // ((N + kernel.CHUNK - 1) // kernel.CHUNK)  # per part of CHUNK UAVs
    assert build(S, N, cutoff, start, count, buf, room, reach, orig) <= room  # all lists fit
    side = cutoff + reach.max()
    uncapped = np.prod(np.floor(np.ptp(S[:3], axis=1) / side) + 1)
    n_cells = cells(S, N, side)
    # the kernel doubles the side until (floor(extent / side) + 1) per axis multiply to at
    # most the cap; its counts per axis (int(extent / side) + 1) are at most one more, so at
    # most 2x the factor; and one doubling fewer would have left more than the cap, and a
    # doubling divides each factor by at most 2
    cap = kernel.CELLS_PER_UAV * N + kernel.CELLS_EXTRA
    assert n_cells <= 8 * cap
    assert (n_cells < uncapped) == (layout == "far apart")
    if layout == "far apart":
        assert n_cells > cap / 8
    d = np.linalg.norm(S[:3, :, None] - S[:3, None, :], axis=0)  # d[i, j]
    for i in range(N):
        near = np.flatnonzero((d[i] <= cutoff + reach) & (np.arange(N) != i))
        want = near[np.argsort(orig[near])]
        assert np.array_equal(buf[start[i]:start[i] + count[i]], want), i


def test_a_position_that_is_not_finite_is_an_error_not_a_crash():
    """A NaN or infinite position has no cell: the cell list's kernel returns a code (it would
    otherwise index memory by a meaningless cell) and the backend raises. Real runs cannot get
    there (the initial state is checked finite, the rates are bounded); this holds the guard."""
    sc = replace(PRESETS["gca-3d"], groups=tuple(replace(g, size=300, spread=2000.0,
                                                         min_spacing=5.0)
                                                 for g in PRESETS["gca-3d"].groups))
    lay = layout_of(sc)
    X0 = initial_states(sc, [0], lay.n, None)
    _, keys = step_draws(sc, [0], lay.n, 0, 5)
    for bad in (np.nan, np.inf):
        tracker = CollisionTracker(1, lay.n, sc.collision_radius, lay.group)
        backend = make_backend("compiled", sc, X0, 1, tracker)
        assert not backend.dense
        backend.S[1, 17] = bad
        with pytest.raises(CheckFailedError, match="not finite within steps 0 to 5"):
            backend.advance(0, None, keys)


def test_generated_kinematics_module_is_current():
    from pathlib import Path

    path = Path(compiled.__file__).with_name("kernel_kinematics.py")
    assert path.read_text() == compiled.kinematics_module_source()


def test_kernel_kinematics_match_the_symbolic_agent_model(rng):
    from swarmstab.stability.kernel_kinematics import agent_rates

    psi, theta, V, eH, eV = sp.symbols("psi theta V eta_H eta_V", real=True)
    ref = agent.kinematics(psi, theta, V, eH, eV)
    for _ in range(20):
        x = dict(zip((psi, theta, V, eH, eV), (rng.uniform(-3, 3), rng.uniform(-1.2, 1.2),
                                               rng.uniform(1, 50), rng.normal(0, 5),
                                               rng.normal(0, 5)), strict=True))
        p, t = float(x[psi]), float(x[theta])
        got = agent_rates(math.cos(p), math.sin(p), math.cos(t), math.sin(t),
                          *(float(x[s]) for s in (V, eH, eV)))
        want = [float(e.subs(x).evalf(30)) for e in ref]
        np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-14)


def test_the_kernels_parameter_tuples_carry_every_entry(rng):
    """The rule stage reads the scalar parameters, the weight sets and the rules in use as
    tuples (``kernel._scalars``): each tuple holds every entry of the array the backend
    builds, in order (distinct random values, and each rule switched on alone, so that a
    dropped or swapped entry shows)."""
    from swarmstab.stability import kernel
    from swarmstab.stability.backend_numba import parameters
    from swarmstab.stability.swarm import rules_in_use, weight_vectors

    sc = PRESETS["gca-3d"]
    prm, iprm = parameters(sc, 2, 10, True)
    w_nom, w_alien = weight_vectors(sc)
    used = rules_in_use(sc, w_nom, w_alien)
    values = (rng.permutation(prm.size) + 0.5, rng.permutation(iprm.size),
              rng.permutation(w_nom.size) + 0.25, rng.permutation(w_alien.size) + 0.75)
    assert [a.size for a in values] == [len(kernel.PRM), len(kernel.IPRM), w_nom.size,
                                        w_alien.size]
    for alone in np.eye(used.size, dtype=bool):
        arrays = (*values, alone)
        for got, want in zip(kernel._scalars(*arrays), arrays, strict=True):
            assert np.array_equal(np.array(got), want)


def test_backend_selection(monkeypatch):
    monkeypatch.delenv(backends.ENV, raising=False)
    assert backends.resolve_backend("auto") == "compiled"
    monkeypatch.setenv(backends.ENV, "numpy")
    assert backends.resolve_backend("auto") == "numpy"
    monkeypatch.setattr(backends, "numba_available", lambda: False)
    monkeypatch.delenv(backends.ENV)
    assert backends.resolve_backend("auto") == "numpy"
    with pytest.raises(InputError, match="needs numba"):
        backends.resolve_backend("compiled")
    with pytest.raises(InputError, match="backend must be one of"):
        backends.resolve_backend("gpu")
