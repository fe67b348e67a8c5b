"""The experiment registry is the one list of experiments: the CLI's choices, the report's
experiments and the results store read it, and a new experiment is one entry."""

from __future__ import annotations

import dataclasses
import json

import pytest

from swarmstab.cli import build_parser, main
from swarmstab.derivations.errors import InputError
from swarmstab.report.build import EXPERIMENTS as REPORT_EXPERIMENTS
from swarmstab.validation import registry, store
from swarmstab.validation.runner import Task


def _choices(command: str) -> list[str]:
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    positional = next(a for a in sub.choices[command]._actions if a.dest in ("experiment",
                                                                             "what"))
    return list(positional.choices)


def test_the_cli_choices_are_the_registry() -> None:
    assert _choices("validate") == [*registry.names("validate"), "all"]
    assert _choices("reproduce") == [*registry.names("reproduce"), "figures", "all"]


def test_the_report_reads_the_registry() -> None:
    assert list(REPORT_EXPERIMENTS) == [e.name for e in registry.experiments() if e.in_report]
    assert {"safety", "neutral", "readings"} <= set(REPORT_EXPERIMENTS)


@pytest.mark.parametrize("name", list(registry.EXPERIMENTS))
def test_every_experiment_has_tasks_at_every_size(name: str) -> None:
    exp = registry.get(name)
    for size in registry.SIZES:
        tasks = exp.tasks(size)
        keys = [t.key for t in tasks]
        assert tasks and len(set(keys)) == len(keys), (name, size)
    # the report's sizes are the store's
    assert [t.key for t in store.experiment_tasks(name, True)] == \
        [t.key for t in exp.tasks("report-quick")]


def test_bad_sizes_and_options_are_refused() -> None:
    with pytest.raises(InputError, match="size must be one of"):
        registry.get("eigen").tasks("huge")
    with pytest.raises(InputError, match="--grid does not apply to 'validate radius'"):
        registry.get("radius").tasks("quick", grid=5)
    with pytest.raises(InputError, match="experiment must be one of"):
        registry.get("no-such")


def _toy_rows(level: int) -> list[dict]:
    return [{"level": level, "square": level * level}]


def test_a_new_experiment_is_one_entry(monkeypatch: pytest.MonkeyPatch, tmp_path, capsys
                                       ) -> None:
    """An entry added to the table is a choice of ``validate``, runs through the pool, writes
    its rows and files, and prints its columns: nothing else is edited."""
    toy = registry.Experiment(
        "toy", "validate", "registry", "squares of small numbers",
        lambda size: [Task(f"level={i}", _toy_rows, {"level": i})
                      for i in range(2 if size == "quick" else 4)],
        make_files=lambda rows: {"toy_total.txt": str(sum(r["square"] for r in rows))},
        file_names=("toy_total.txt",),
        columns=lambda: (("level", "level"), ("level^2", "square")))
    monkeypatch.setitem(registry.EXPERIMENTS, "toy", toy)  # type: ignore[index]
    assert "toy" in _choices("validate")
    assert main(["validate", "toy", "--quick", "--json", "--quiet", "--out",
                 str(tmp_path)]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["square"] for r in rows] == [0, 1]
    assert (tmp_path / "toy_total.txt").read_text() == "1"
    assert (tmp_path / "toy.csv").is_file()
    assert main(["validate", "toy", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "== validate toy: 4 rows" in text and "level^2" in text and " 9" in text
    undeclared = dataclasses.replace(toy, file_names=())  # a file it does not declare
    monkeypatch.setitem(registry.EXPERIMENTS, "toy", undeclared)  # type: ignore[index]
    assert main(["validate", "toy", "--quick", "--quiet", "--out", str(tmp_path / "b")]) == 3
    assert "toy: wrote ['toy_total.txt'], declared []" in capsys.readouterr().err
