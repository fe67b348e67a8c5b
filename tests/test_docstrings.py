"""Every public name (``swarmstab.__all__``, and the ``__all__`` of its public submodules
``ss.safety`` and ``ss.plotting``) has a numpydoc docstring that documents every parameter,
and a Returns section where it returns something; in the style of python-control's
``docstrings_test.py``."""

from __future__ import annotations

import inspect

import pytest

import swarmstab as ss

docscrape = pytest.importorskip("numpydoc.docscrape", reason="numpydoc is not installed")


def _public() -> dict[str, object]:
    out: dict[str, object] = {}
    for name in ss.__all__:
        if name.startswith("__"):
            continue
        obj = getattr(ss, name)
        if inspect.ismodule(obj):
            out.update({f"{name}.{sub}": getattr(obj, sub) for sub in obj.__all__})
        else:
            out[name] = obj
    callables: dict[str, object] = {}
    for name, obj in out.items():
        if inspect.isclass(obj):
            callables[name] = obj
            callables.update({f"{name}.{k}": v for k, v in vars(obj).items()
                              if not k.startswith("_") and inspect.isfunction(v)})
        elif callable(obj):
            callables[name] = obj
    return callables


PUBLIC = _public()


def test_the_public_api_is_what_the_issue_names():
    for name in ("preset", "simulate", "eigen", "relative_system", "errata", "results",
                 "to_frame", "Scenario.replace", "SimulationResult.to_frame",
                 "SimulationResult.plot", "safety.unsafe_set", "plotting.track_plot"):
        assert name in PUBLIC, name


@pytest.mark.parametrize("name", sorted(PUBLIC))
def test_every_parameter_of_a_public_name_is_documented(name):
    obj = PUBLIC[name]
    if inspect.isclass(obj) and issubclass(obj, BaseException):
        assert obj.__doc__
        return
    doc = docscrape.ClassDoc(obj) if inspect.isclass(obj) else docscrape.FunctionDoc(obj)
    assert "".join(doc["Summary"]), f"{name} has no summary line"
    try:
        signature = inspect.signature(obj)
    except (TypeError, ValueError):  # pragma: no cover - a builtin without a signature
        return
    documented = {part.strip().lstrip("*") for p in doc["Parameters"] for part in
                  p.name.split(",")}
    params = [p.name for p in signature.parameters.values() if p.name not in ("self", "cls")]
    missing = [p for p in params if p not in documented]
    assert not missing, f"{name}: undocumented parameters {missing}"
    unknown = sorted(documented - set(params))
    assert not unknown, f"{name}: documents parameters it does not take: {unknown}"
    returns = signature.return_annotation
    if not inspect.isclass(obj) and returns not in (None, "None", inspect.Signature.empty):
        assert doc["Returns"] or doc["Yields"], f"{name} returns {returns} but says not what"
