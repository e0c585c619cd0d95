"""The Python snippets of the user guide run as shown.

Every ```` ```python ```` block of a page runs, in order, in one namespace;
a ```` ```{code-block} python ```` block (one that starts a cluster or writes
files, say) is shown but not run.
"""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

DOCS = Path(__file__).resolve().parents[2] / "docs"
PAGES = sorted([DOCS / "getting_started.md", *(DOCS / "guide").glob("*.md")])


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_snippets_run(page: Path) -> None:
    blocks = re.findall(r"```python\n(.*?)```", page.read_text(encoding="utf-8"), re.S)
    if not blocks:
        pytest.skip(f"{page.name} has no Python snippet")
    namespace: dict[str, object] = {}
    exec(compile("\n".join(blocks), str(page), "exec"), namespace)
