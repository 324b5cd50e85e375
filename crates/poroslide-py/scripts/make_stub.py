"""Write python/poroslide/_native.pyi from the installed extension module.

    python crates/poroslide-py/scripts/make_stub.py

The extension is private (the public, annotated API is the pure-Python layer); its
stub records every function's parameters and defaults so that mypy checks the Python
layer's calls and `mypy.stubtest` (tests/test_typing.py) fails when a native function
changes without the stub being regenerated. Parameter types are `Any`; return types
are given below where they are not a dict of results.
"""

import inspect
from pathlib import Path

import poroslide._native as native

RETURNS = {
    "quantity": "float",
    "film": "Tuple[float, float, float]",
    "scales": "Tuple[float, float, float]",
    "setup_warnings": "List[str]",
    "check_config": "None",
    "make_figures": "List[str]",
    "measure_contact": "str",
    "stack_frame_count": "int",
    "synth_images": "Tuple[Any, Dict[str, Any], List[str]]",
}

lines = [
    "# Stub of the extension module poroslide._native (src/*.rs), written by",
    "# scripts/make_stub.py from the module itself; checked by mypy.stubtest.",
    "from typing import Any, Dict, List, Tuple",
    "",
    "__version__: str",
    "__all__ = [" + ", ".join(f'"{n}"' for n in native.__all__) + "]",
    "",
]
for name in native.__all__:
    obj = getattr(native, name)
    if not callable(obj):
        continue
    params = []
    for p in inspect.signature(obj).parameters.values():
        if p.default is inspect.Parameter.empty:
            params.append(f"{p.name}: Any")
        else:
            params.append(f"{p.name}: Any = ...")
    ret = RETURNS.get(name, "Any")
    lines.append(f"def {name}({', '.join(params)}) -> {ret}: ...")
out = Path(__file__).resolve().parents[1] / "python" / "poroslide" / "_native.pyi"
out.write_text("\n".join(lines) + "\n")
print(f"wrote {out}")
