"""Sphinx configuration for the focontrol documentation site.

``make docs`` builds the full site (every example of the gallery executed);
``FOCONTROL_DOCS_GALLERY=light`` executes only the quick examples, which is what
the test suite builds with warnings as errors.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "src"))

import focontrol  # noqa: E402

# the examples write their figure files here instead of the repository's out/
os.environ.setdefault("FOCONTROL_OUT", str(ROOT / "docs" / "_build" / "example_out"))

project = "focontrol"
author = "focontrol developers"
copyright = "2026, focontrol developers"  # noqa: A001
release = focontrol.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "sg_execution_times.rst", "auto_examples/*.ipynb", "auto_examples/*.py", "**.zip"]
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3

autosummary_generate = True
autodoc_typehints = "none"
autodoc_default_options = {"members": False}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False


_light = os.environ.get("FOCONTROL_DOCS_GALLERY", "full") == "light"
#: examples cheap enough to execute in the light build (seconds each)
_LIGHT_EXAMPLES = r"(tour|paper_figures_sts|paper_figures_stability|paper_figures_phase)\.py$"

sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": _LIGHT_EXAMPLES if _light else r".*\.py$",
    "ignore_pattern": r"(^_|/_)",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "matplotlib_animations": False,
    "reset_modules": ("matplotlib",),
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
    "plot_gallery": "True",
}

html_theme = "pydata_sphinx_theme"
html_title = f"focontrol {release}"
html_static_path = ["_static"]
html_theme_options = {
    "navigation_depth": 2,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
}
html_show_sourcelink = False

# -- API reference: one page per subpackage, listing exactly its ``__all__`` --
_API_PACKAGES = (
    "special", "calculus", "fode", "lti", "analysis", "approx", "design",
    "ident", "sim", "realtime", "codegen", "cases", "plot", "sweep",
)


def _write_api_pages() -> None:
    """Write ``api/<package>.rst`` from each subpackage's ``__all__``."""
    import importlib

    api = Path(__file__).resolve().parent / "api"
    api.mkdir(exist_ok=True)
    written = []
    for name in _API_PACKAGES:
        try:
            mod = importlib.import_module(f"focontrol.{name}")
        except ImportError:
            continue
        public = sorted(getattr(mod, "__all__", []))
        if not public:
            continue
        title = f"focontrol.{name}"
        lines = [title, "=" * len(title), "", f".. automodule:: focontrol.{name}", "",
                 f".. currentmodule:: focontrol.{name}", "", ".. autosummary::",
                 "   :toctree: generated", ""]
        lines += [f"   {item}" for item in public]
        text = "\n".join(lines) + "\n"
        page = api / f"{name}.rst"
        if not page.exists() or page.read_text() != text:
            page.write_text(text)
        written.append(name)
    index = ["API reference", "=============", "",
             "Every public name of every subpackage, generated from the docstrings.",
             "The most used names are also importable from the top level",
             "(``import focontrol as foc``).", "", ".. toctree::", "   :maxdepth: 1", ""]
    index += [f"   {name}" for name in written]
    text = "\n".join(index) + "\n"
    page = api / "index.rst"
    if not page.exists() or page.read_text() != text:
        page.write_text(text)


_write_api_pages()


# -- |x| in docstrings means an absolute value, not a reST substitution ------
from docutils import nodes  # noqa: E402
from docutils.transforms import Transform  # noqa: E402


class _AbsoluteValueBars(Transform):
    """Render an undefined ``|name|`` substitution as the literal text ``|name|``.

    The docstrings write magnitudes the way engineers do (``|S(jw)| <= 2``);
    reST would read them as substitution references. Sphinx's own
    substitutions (``|version|``) are resolved before this runs.
    """

    default_priority = 215

    def apply(self) -> None:
        defined = set(self.document.substitution_defs)
        for ref in list(self.document.findall(nodes.substitution_reference)):
            if ref["refname"] not in defined:
                ref.replace_self(nodes.Text(f"|{ref.astext()}|"))


def _bars_as_math_text(app, what, name, obj, options, lines):  # type: ignore[no-untyped-def]
    """Keep the docstrings' plain-text math readable as reST.

    ``||G||`` (a norm) becomes ``‖G‖``, and a closing bar followed by an
    exponent (``|G(jw)|^2``) gets an escaped space so reST ends the
    reference there; :class:`_AbsoluteValueBars` then prints the bars.
    """
    lines[:] = [
        re.sub(r"(?<=\S)\|(?=\^)", r"|\\ ", line.replace("||", "\u2016")) for line in lines
    ]


def setup(app):  # type: ignore[no-untyped-def]
    app.add_transform(_AbsoluteValueBars)
    app.connect("autodoc-process-docstring", _bars_as_math_text)
    return {"parallel_read_safe": True}
