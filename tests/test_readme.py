"""The README promises only what the package delivers (issue 10 item 19)."""

from __future__ import annotations

import importlib
import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"

#: packages that are entry points, not library APIs (no public names by design)
_NO_API = {"cli"}


def _listed_subpackages(text: str) -> list[str]:
    m = re.search(r"one subpackage per\s+concern \(([^)]*)\)", text)
    assert m is not None, "README lost its subpackage list"
    return re.findall(r"`([a-z_]+)`", m.group(1))


def test_readme_lists_only_subpackages_with_a_public_api() -> None:
    text = README.read_text(encoding="utf-8")
    listed = _listed_subpackages(text)
    assert {"special", "lti", "approx", "realtime"} <= set(listed)
    empty = [
        name
        for name in listed
        if name not in _NO_API and not importlib.import_module(f"focontrol.{name}").__all__
    ]
    assert empty == [], f"README lists subpackages with no public API: {empty}"


def test_identification_is_not_promised_until_it_lands() -> None:
    text = README.read_text(encoding="utf-8")
    ident = importlib.import_module("focontrol.ident")
    if not ident.__all__:
        assert "System identification is not implemented yet" in " ".join(text.split())
