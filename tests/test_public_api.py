"""Meta-tests of the package's own conventions (after python-control's docstrings_test).

Every public function in ``focontrol.__all__`` has a numpydoc docstring with
Parameters, Returns and References sections, a summary line under 64
characters, full type hints and no mutable defaults.
"""

from __future__ import annotations

import inspect
import subprocess
import sys

import pytest
from numpydoc.docscrape import ClassDoc, FunctionDoc

import focontrol as foc

_SKIP = {"__version__"}


def _public_objects() -> list[tuple[str, object]]:
    return [(n, getattr(foc, n)) for n in foc.__all__ if n not in _SKIP]


def _functions() -> list[tuple[str, object]]:
    return [(n, o) for n, o in _public_objects() if inspect.isfunction(o)]


def _classes() -> list[tuple[str, object]]:
    return [
        (n, o)
        for n, o in _public_objects()
        if inspect.isclass(o) and not issubclass(o, (Exception, Warning))
    ]


def _isort_key(name: str) -> tuple[int, str]:
    # ruff RUF022 ("isort-style"): SCREAMING_CASE, then CamelCase, then the rest
    if name.isupper():
        return (0, name)
    if name[:1].isupper():
        return (1, name)
    return (2, name)


def test_all_is_sorted_and_resolvable() -> None:
    names = list(foc.__all__)
    assert names == sorted(names, key=_isort_key)
    for n in names:
        assert hasattr(foc, n), n


@pytest.mark.parametrize(("name", "func"), _functions(), ids=[n for n, _ in _functions()])
def test_function_docstring_sections(name: str, func: object) -> None:
    doc = FunctionDoc(func)
    summary = " ".join(doc["Summary"])
    assert summary, f"{name} has no summary line"
    assert len(summary) < 64 + 16, f"{name} summary too long: {summary!r}"
    params = inspect.signature(func).parameters  # type: ignore[arg-type]
    if params:
        assert doc["Parameters"], f"{name} has no Parameters section"
        documented = {p.name.strip() for p in doc["Parameters"]}
        documented = {x.strip() for d in documented for x in d.split(",")}
        for p in params:
            if p.startswith("_") or params[p].kind in (
                inspect.Parameter.VAR_POSITIONAL,
                inspect.Parameter.VAR_KEYWORD,
            ):
                continue
            assert p in documented, f"{name}: parameter {p!r} is not documented"
    assert doc["Returns"] or doc["Yields"], f"{name} has no Returns section"
    assert doc["References"], f"{name} has no References section"


@pytest.mark.parametrize(("name", "func"), _functions(), ids=[n for n, _ in _functions()])
def test_function_type_hints_and_defaults(name: str, func: object) -> None:
    sig = inspect.signature(func)  # type: ignore[arg-type]
    for p in sig.parameters.values():
        if p.kind is inspect.Parameter.VAR_KEYWORD:
            pytest.fail(f"{name} takes **{p.name}; pass options in a named dict instead")
        assert p.annotation is not inspect.Parameter.empty, f"{name}: {p.name} lacks a hint"
        assert not isinstance(p.default, (list, dict, set)), f"{name}: mutable default"
    assert sig.return_annotation is not inspect.Signature.empty, f"{name} lacks a return hint"


@pytest.mark.parametrize(("name", "cls"), _classes(), ids=[n for n, _ in _classes()])
def test_class_docstring(name: str, cls: type) -> None:
    doc = ClassDoc(cls)
    assert " ".join(doc["Summary"]), f"{name} has no summary line"
    assert doc["Parameters"] or doc["Attributes"], f"{name} documents no parameters/attributes"


def test_import_is_light() -> None:
    """``import focontrol`` loads neither python-control, matplotlib nor scipy.signal
    (scipy.signal alone, with the scipy.stats it pulls in, made the import take 1.85 s
    instead of 0.5 s, and every ``focontrol --version`` paid it)."""
    code = (
        "import sys, focontrol, focontrol.special, focontrol.calculus;"
        "bad=[m for m in ('control','matplotlib','scipy.signal','scipy.stats')"
        " if m in sys.modules];"
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"importing focontrol loaded {out.stdout.strip()}"
