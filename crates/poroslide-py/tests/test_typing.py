"""The stubs and inline annotations agree with the module (mypy.stubtest), and the
examples type-check against them."""

import subprocess
import sys
from pathlib import Path

import poroslide

ROOT = Path(__file__).resolve().parents[3]


def test_py_typed_ships_with_the_package():
    package = Path(poroslide.__file__).parent
    assert (package / "py.typed").exists()
    assert (package / "_native.pyi").exists()


def test_stubtest_finds_no_mismatch():
    p = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "poroslide", "--ignore-missing-stub"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0, p.stdout + p.stderr


def test_examples_type_check():
    examples = sorted(str(p) for p in (ROOT / "examples" / "python").glob("*.py"))
    assert examples, "no examples found"
    p = subprocess.run(
        [sys.executable, "-m", "mypy", "--ignore-missing-imports", "--no-incremental", *examples],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0, p.stdout + p.stderr


def test_every_public_name_has_a_docstring():
    for name in poroslide.__all__:
        obj = getattr(poroslide, name)
        if getattr(obj, "__module__", None) == "typing" or type(obj).__module__ == "typing":
            continue  # a type alias (Quantity), documented in the module
        if callable(obj) or isinstance(obj, type):
            assert (obj.__doc__ or "").strip(), name
