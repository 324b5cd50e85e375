"""Sphinx configuration of the poroslide documentation site (built by scripts/docs).

Pages are Markdown (MyST); tutorials are MyST-Markdown notebooks executed at build time
(myst-nb), so their numbers and figures come from the code of this checkout. The CLI
reference is generated from the binary (`poroslide cli-reference`), the Python
reference by autodoc from the installed package. MathJax is served from the site
itself (POROSLIDE_MATHJAX_DIR, installed by scripts/docs), so math renders offline.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path

import poroslide

here = Path(__file__).resolve().parent
repo = here.parent

project = "poroslide"
author = "the poroslide developers"
copyright = "2026, the poroslide developers"
release = poroslide.__version__
version = release

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
]

# --- sources -----------------------------------------------------------------------
exclude_patterns = ["_build", "_generated", "tools", "requirements.txt"]
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist", "substitution"]
myst_heading_anchors = 3
suppress_warnings = ["myst.header"]
# "--load" stays two hyphens (no typographic dashes or quotes on a command-line site)
smartquotes = False

# --- numbers quoted in the prose: computed by the CLI of this checkout at build time --
def _cli() -> str:
    return os.environ.get("POROSLIDE_CLI", "poroslide")


def _json(*args: str) -> dict:
    out = subprocess.run([_cli(), *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def _numbers() -> dict:
    """The values the guide pages quote (`{{ name }}`), from the code, so that they
    cannot drift from it."""
    si = _json("steady", "--pe0", "6")
    free = _json("steady", "--pe0", "6", "--model", "free")

    def peak(*model: str) -> float:
        states = _json("steady", "--pe0", "2:12", "--points", "41", *model)["states"]
        return max(states, key=lambda s: s["friction_ratio"])["pe0"]

    return {
        "si_abar_pe6": f"{si['abar']:.4f}",
        "free_abar_pe6": f"{free['abar']:.4f}",
        "si_zeta_pe6": f"{si['zeta']:.3f}",
        "free_rear_over_front_pe6": f"{free['rear_radius_bar'] / free['front_radius_bar']:.3f}",
        "si_friction_pe6": f"{si['friction_ratio']:.3f}",
        "free_friction_pe6": f"{free['friction_ratio']:.3f}",
        "free_detachment_pe6": f"{free['detachment_angle_deg']:.0f}",
        "si_friction_peak_pe0": f"{peak():.1f}",
        "free_friction_peak_pe0": f"{peak('--model', 'free'):.1f}",
        "pe0_90um_s": f"{_json('describe', '--velocity', '90um/s')['pe0']:.1f}",
    }


myst_substitutions = _numbers()

# --- notebooks (tutorials): executed on every build, a failing cell fails the build --
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_timeout = 600
nb_execution_in_temp = True
nb_merge_streams = True
nb_execution_show_tb = True

# --- Python API --------------------------------------------------------------------
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_default_options = {"members": True, "undoc-members": False}
nitpicky = True
# Types autodoc prints that live outside this site (no network for intersphinx).
nitpick_ignore_regex = [
    (r"py:class", r"(numpy|np)\..*"),
    (r"py:class", r"(typing|collections\.abc|os|pathlib|pandas|matplotlib)\..*"),
    (r"py:class", r"(NDArray|ArrayLike|Path|PathLike|Sequence|Mapping|Iterable|Callable)"),
    (r"py:class", r"poroslide\._.*"),
    (r"py:class", r"_.*"),
    # the alias is documented as data (reference/python.md); string annotations
    # (`Sequence[ModelArg]`) refer to it with the class role
    (r"py:class", r"ModelArg"),
]

# --- HTML ----------------------------------------------------------------------------
html_theme = "furo"
html_title = f"poroslide {release}"
html_static_path = ["_static"]
html_js_files = ["page-check.js"]
mathjax_dir = os.environ.get("POROSLIDE_MATHJAX_DIR")
if mathjax_dir:
    html_static_path.append(mathjax_dir)
    mathjax_path = "mathjax/tex-svg-full.js"
html_show_sourcelink = False
# the Rust API (cargo doc), copied by scripts/docs into the site's rust/ folder
if os.environ.get("POROSLIDE_DOCS_EXTRA"):
    html_extra_path = [os.environ["POROSLIDE_DOCS_EXTRA"]]


# --- generated pages -------------------------------------------------------------------
def _generate(app) -> None:
    """Pages whose text the code writes: the CLI reference (clap introspection)."""
    out = here / "_generated"
    out.mkdir(exist_ok=True)
    text = subprocess.run(
        [_cli(), "cli-reference"], check=True, capture_output=True, text=True
    ).stdout
    (out / "cli.md").write_text(text, encoding="utf-8")
    # pages that another part of the project may or may not have written yet: the
    # table of the CLI's option ranges (`poroslide option-ranges`, docs/option-ranges.md)
    optional = [name for name in ("option-ranges",) if (here / f"{name}.md").exists()]
    toc = "".join(f"/{name}\n" for name in optional)
    (out / "optional-pages.md").write_text(
        f"```{{toctree}}\n:hidden:\n:caption: Option ranges\n\n{toc}```\n" if optional else "", encoding="utf-8"
    )


_SECTION = re.compile(r"(MODEL\.md )?§(\d+)")


def _link_model_sections(app, what, name, obj, options, lines) -> None:
    """An API entry that names a section of MODEL.md ("MODEL.md §7", "§5") links to it
    on the theory page; literals (``…``) are left as they are."""
    for i, line in enumerate(lines):
        parts = line.split("``")
        for j in range(0, len(parts), 2):  # outside double-backtick literals
            parts[j] = _SECTION.sub(
                lambda m: f":ref:`{m.group(0)} <model-s{m.group(2)}>`", parts[j]
            )
        lines[i] = "``".join(parts)


def setup(app):
    app.connect("builder-inited", _generate)
    app.connect("autodoc-process-docstring", _link_model_sections)
