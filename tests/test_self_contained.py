"""Every reference a user sees resolves inside the repository (issue 10 item 18).

Docstrings, the README, docs/ and the examples must not cite the team's
internal notes (a design document, chapter notes under a spec folder, a
shared folder next to the repository); they cite the book, the paper or a
page of docs/ instead. The patterns are assembled from pieces so that this
file does not match itself.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

_PATTERNS = [
    "DESIGN" + r"\.md",
    "DESIGN" + " §",
    "spec" + r"/ch[0-9]",
    "spec" + " §",
    r"\.\./" + "shared",
    "design" + " notes",
]
_BAD = re.compile("|".join(_PATTERNS))
_SUFFIXES = {".py", ".md", ".txt", ".rst", ".toml", ".cfg", ".c", ".h"}
_SKIP_DIRS = {"_build", "api", "auto_examples", "__pycache__", ".ipynb_checkpoints"}


def _files() -> list[Path]:
    out = [ROOT / "README.md"]
    for top in ("src", "docs", "examples", "tests", "benchmarks"):
        for p in sorted((ROOT / top).rglob("*")):
            rel = p.relative_to(ROOT)
            if not p.is_file() or p.suffix not in _SUFFIXES:
                continue
            if any(part in _SKIP_DIRS or part.endswith(".egg-info") for part in rel.parts):
                continue
            out.append(p)
    return out


def test_no_reference_to_material_outside_the_repository() -> None:
    hits = []
    for p in _files():
        for i, line in enumerate(p.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
            if _BAD.search(line):
                hits.append(f"{p.relative_to(ROOT)}:{i}: {line.strip()[:100]}")
    assert hits == [], "references outside the repository:\n" + "\n".join(hits)


@pytest.mark.parametrize("page", ["errata.md", "conventions.md", "index.md"])
def test_cited_docs_pages_exist(page: str) -> None:
    assert (ROOT / "docs" / page).is_file()


def test_every_cited_erratum_exists() -> None:
    errata = (ROOT / "docs" / "errata.md").read_text(encoding="utf-8")
    defined = set(re.findall(r"^\*\*((?:E\d+\.\d+)|(?:P-\d+)) —", errata, flags=re.M))
    cited: set[str] = set()
    for p in _files():
        text = p.read_text(encoding="utf-8", errors="replace")
        for m in re.finditer(r"docs/errata\.md,?\s+([^\n]*)", text):
            for ident in re.findall(r"\b(E\d+\.\d+|P-\d+)\b", m.group(1)):
                cited.add(ident)
    missing = sorted(cited - defined)
    assert missing == [], f"docs/errata.md has no entry for {missing}"
