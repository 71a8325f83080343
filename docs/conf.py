"""Sphinx configuration of the mrrsim docs site: ``sphinx-build -W docs docs/_build/html``.

Pages are Markdown (MyST), the API reference comes from the docstrings (NumPy convention,
through napoleon; parameter types come from the type hints), and the gallery's examples under
``examples/gallery/`` are executed at build time by sphinx-gallery.
"""

from __future__ import annotations

import re

import mrrsim

project = "mrrsim"
author = "the mrrsim developers"
copyright = "2026, the mrrsim developers"
release = version = mrrsim.__version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx_gallery.gen_gallery",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
exclude_patterns = ["_build", "auto_examples/*.ipynb", "auto_examples/*.py", "auto_examples/*.zip"]

# One docstring convention: NumPy's (``Parameters`` / ``Returns`` sections, names without types:
# the types are the signature's hints).
napoleon_google_docstring = False
napoleon_numpy_docstring = True
autodoc_typehints = "description"
autodoc_typehints_description_target = "documented"
autodoc_member_order = "bysource"
autodoc_default_options = {
    "members": True,
    "imported-members": True,
    "show-inheritance": False,
    "exclude-members": "model_config",  # pydantic's, on every config model
}
autodoc_type_aliases = {"ArrayLike": "numpy.typing.ArrayLike", "FloatArray": "mrrsim.fuzzy.membership.FloatArray"}

myst_heading_anchors = 3

html_theme = "furo"
html_title = f"mrrsim {release}"

sphinx_gallery_conf = {
    "examples_dirs": "../examples/gallery",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",  # plot_1_… to plot_7_…: from the fuzzy core up
    "abort_on_example_error": True,
    "download_all_examples": False,
    "remove_config_comments": True,
    "matplotlib_animations": False,
}


def _pydantic_fields(app, what, name, obj, options, lines):
    """A pydantic model's fields, with their descriptions, as its Parameters section."""
    from pydantic import BaseModel

    if what != "class" or not (isinstance(obj, type) and issubclass(obj, BaseModel)) or not obj.model_fields:
        return
    lines += ["", "Parameters", "----------"]
    for field, info in obj.model_fields.items():
        lines += [field, f"    {info.description or ''}"]


def _literal_bars(app, what, name, obj, options, lines):
    """Docstrings write |x| for absolute values and norms; reST would read a substitution."""
    for i, line in enumerate(lines):
        parts = re.split(r"(``.*?``)", line)
        lines[i] = "".join(part if part.startswith("``") else part.replace("|", r"\|") for part in parts)


def setup(app):
    app.connect("autodoc-process-docstring", _pydantic_fields, priority=400)  # before napoleon (500)
    app.connect("autodoc-process-docstring", _literal_bars, priority=600)
