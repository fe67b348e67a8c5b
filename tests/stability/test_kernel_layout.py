"""The compiled kernel's parameter layout is the scenario's, and no scenario field is read by
one backend alone.

The kernel reads its scalars from two arrays by named slots (``kernel.P_*``, ``kernel.I_*``);
these tests hold every slot to its name's place in ``PRM`` / ``IPRM``, every choice code to
the option's place in ``Scenario.CHOICES``, and then watch which scenario fields each backend
reads while it is built and advanced over scenarios that set every option of every choice.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

import numpy as np
import pytest

from swarmstab.derivations.errors import InputError
from swarmstab.stability import kernel, rules
from swarmstab.stability.backends import make_backend
from swarmstab.stability.metrics import CollisionTracker
from swarmstab.stability.scenario import PRESETS, Scenario
from swarmstab.stability.simulate import initial_states, step_draws
from swarmstab.stability.swarm import layout_of

#: Fields that only the driver (:func:`swarmstab.stability.simulate.simulate`) or the scenario
#: itself reads: the initial states, the time grid, the random streams, the name. A backend is
#: handed their effect (states, noise, keys, the number of steps), never the field.
DRIVER_ONLY = {
    "name": "a label",
    "seed": "the driver's seeds",
    "horizon": "the number of steps (the driver's loop)",
    "record_every": "the recorded frames (the driver's loop)",
    "redraw_interval": "when the driver redraws the noise",
}
#: Fields that only the scenario's own checks read.
SCENARIO_ONLY = {"eq31": "whether (31)'s d1 > d2 is required (Scenario._check_avoidance)"}


def _slot_name(name: str) -> str:
    return name.upper()


@pytest.mark.parametrize(("names", "prefix"), [(kernel.PRM, "P_"), (kernel.IPRM, "I_")])
def test_every_slot_is_named_by_its_place(names: tuple[str, ...], prefix: str) -> None:
    for index, name in enumerate(names):
        assert getattr(kernel, prefix + _slot_name(name)) == index, name
    constants = {k for k in vars(kernel) if k.startswith(prefix) and k[len(prefix):].isupper()}
    assert constants == {prefix + _slot_name(n) for n in names}


def test_weight_slots_follow_the_weight_order() -> None:
    for name in rules.WEIGHT_ORDER:
        assert getattr(kernel, name.upper()) == rules.WEIGHT_INDEX[name]
    assert [r.weight for r in rules.RULES] == list(rules.WEIGHT_ORDER[:len(rules.RULES)])


def test_choice_codes_are_the_scenarios_option_indices() -> None:
    pairs = {"NO_AVOIDANCE": ("avoidance", "none"), "GCA": ("avoidance", "gca"),
             "ICA": ("avoidance", "ica"),
             "COHESION_ENHANCEMENT": ("scheme", "cohesion-enhancement"),
             "CONFLICT_FREE": ("scheme", "conflict-free"),
             "REFERENCE_ORIGINAL": ("avoid_reference", "original"),
             "COHESION_ALL": ("cohesion_zone", "all"), "SAMPLED": ("integrator", "sampled"),
             "ARCTAN": ("azimuth", "arctan"), "ARITHMETIC": ("angle_mean", "arithmetic"),
             "EQ22_PRINTED": ("eq22", "printed"), "CENTROID": ("dispersion", "centroid"),
             "NEAREST": ("dispersion", "nearest"),
             "INVERSE_SQUARE": ("dispersion", "inverse-square"),
             "TURN_PRINTED_LAST": ("turn_table", "printed-last"), "SAFETY_HJ": ("safety", "hj")}
    for constant, (field, option) in pairs.items():
        assert getattr(kernel, constant) == Scenario.CHOICES[field].index(option), constant
    # every integer slot that is not a count or flag is a choice field
    assert {n for n in kernel.IPRM if n not in Scenario.CHOICES} == \
        {"vertical", "N", "dense", "B", "reuse"}


def _variants() -> Iterator[Scenario]:
    """Every preset, and the first preset of each kind with every option of every choice and
    every optional number set."""
    yield from PRESETS.values()
    bases = [PRESETS["gca-2d-head-on"], PRESETS["gca-3d"], PRESETS["ica-2d-case2"]]
    for base in bases:
        for field, options in Scenario.CHOICES.items():
            for option in options:
                try:
                    yield dataclasses.replace(base, **{field: option})
                except InputError:  # not every option fits every base (ICA's d1 > d2)
                    continue
        for changes in ({"sigma": 5.0}, {"rho_col": 250.0, "rho_exp": 300.0},
                        {"dense_limit": 2}, {"w_c_boost": 0.0}):
            yield dataclasses.replace(base, **changes)


FIELDS = {f.name for f in dataclasses.fields(Scenario)}


def _reads(backend: str, scenarios: list[Scenario], monkeypatch: pytest.MonkeyPatch
           ) -> set[str]:
    """The scenario fields that ``backend`` reads while it is built and advances two steps."""
    prepared = []
    for sc in scenarios:
        n = layout_of(sc).n
        X0 = initial_states(sc, [0], n, None)
        noise, keys = step_draws(sc, [0], n, 0, 2)
        prepared.append((sc, n, X0, noise, keys))
    seen: set[str] = set()
    original = Scenario.__getattribute__

    def spy(self: Scenario, name: str) -> object:
        if name in FIELDS:
            seen.add(name)
        return original(self, name)

    with monkeypatch.context() as m:
        m.setattr(Scenario, "__getattribute__", spy)
        for sc, n, X0, noise, keys in prepared:
            group = np.asarray(layout_of(sc).group)
            engine = make_backend(backend, sc, X0, 1, CollisionTracker(
                1, n, sc.collision_radius, group))
            engine.advance(0, noise, keys)
    return seen


@pytest.mark.slow
def test_no_field_is_read_by_one_backend_alone(monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("numba")
    scenarios = list(_variants())
    numpy_reads = _reads("numpy", scenarios, monkeypatch)
    compiled_reads = _reads("compiled", scenarios, monkeypatch)
    one_alone = sorted(numpy_reads ^ compiled_reads)
    assert not one_alone, (
        f"read by one backend only: numpy alone {sorted(numpy_reads - compiled_reads)}, "
        f"compiled alone {sorted(compiled_reads - numpy_reads)}")
    both = FIELDS - set(DRIVER_ONLY) - set(SCENARIO_ONLY)
    assert sorted(both - numpy_reads) == [], "declared as read by both backends, read by none"
    assert sorted((set(DRIVER_ONLY) | set(SCENARIO_ONLY)) & numpy_reads) == [], \
        "declared driver-only or scenario-only, read by both backends"
