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
    "fields": "List[str]",
    "film": "Tuple[float, float, float]",
    "scales": "Tuple[float, float, float]",
    "setup_warnings": "List[str]",
    "check_config": "None",
    "make_figures": "List[str]",
    "measure_contact": "str",
    "stack_frame_count": "int",
    "synth_images": "Tuple[Any, Dict[str, Any], List[str]]",
}

# return types of methods and properties, where not `Any`
METHOD_RETURNS = {
    "Contact._args": "Tuple[float, float, float, float, float]",
    **{f"Film.{n}": "float" for n in ("thickness", "modulus", "mobility")},
    "Film.label": "str",
    **{f"Contact.{n}": "float" for n in ("radius", "load", "a0", "tau", "pressure_scale", "peclet", "velocity_for_peclet")},
    "Contact.film": "Film",
    **{f"Film.{n}": "Film" for n in ("pdma", "from_spec", "from_dict")},
    **{f"Contact.{n}": "Contact" for n in ("paper", "with_load", "from_dict")},
    "NumericalConfig.from_dict": "NumericalConfig",
    "Contact.warnings": "List[str]",
    **{f"FitReport.{n}": "str" for n in ("kind", "rms_unit")},
    **{f"FitReport.{n}": "Tuple[str, ...]" for n in ("param_names", "fitted")},
    **{f"FitReport.{n}": "Dict[str, float]" for n in ("estimates", "stderr", "start")},
    "FitReport.units": "Dict[str, str]",
    "FitReport.ci95": "Dict[str, Tuple[float, float]]",
    "FitReport.rms_residual": "float",
    "FitReport.degrees_of_freedom": "int",
    "FitReport.warnings": "List[str]",
    "FitReport._from_state": "FitReport",
    "ModelComparison.reports": "List[FitReport]",
    "ProtocolReport.model": "str",
    "ProtocolReport.warnings": "List[str]",
    "ProtocolReport._from_state": "ProtocolReport",
}

lines = [
    "# Stub of the extension module poroslide._native (src/*.rs), written by",
    "# scripts/make_stub.py from the module itself; checked by mypy.stubtest.",
    "from typing import Any, Dict, List, Tuple, final",
    "",
    "from typing_extensions import disjoint_base",
    "",
    "",
    "__version__: str",
    "MODEL_SPEC_VERSION: int",
    "LIMITS: Dict[str, Tuple[Any, ...]]",
    "__all__ = [" + ", ".join(f'"{n}"' for n in native.__all__) + "]",
    "",
]

def parameters(function):
    """The parameters of a function or method as stub text (types `Any`)."""
    params = []
    for p in inspect.signature(function).parameters.values():
        if p.kind is p.KEYWORD_ONLY and "*" not in params:
            params.append("*")
        if p.kind is p.VAR_KEYWORD:
            params.append(f"**{p.name}: Any")
        elif p.default is inspect.Parameter.empty:
            params.append(f"{p.name}: Any")
        else:
            params.append(f"{p.name}: Any = ...")
        if p.kind is p.POSITIONAL_ONLY and p.name in ("self", "cls"):
            params[-1] = p.name
    return params


def class_stub(name, cls):
    """A class: its base among the module's classes, its constructor, methods,
    properties, and `__getattr__` (the settings and fields read from serde)."""
    bases = [b.__name__ for b in cls.__bases__ if b.__module__ == cls.__module__ and b is not object]
    # Py_TPFLAGS_BASETYPE: a base of the module's own classes (its own layout)
    out = ["@disjoint_base"] if cls.__flags__ & (1 << 10) else ["@final"]
    out.append(f"class {name}({', '.join(bases)}):" if bases else f"class {name}:")
    body = []
    if "__new__" in cls.__dict__:
        try:
            sig = inspect.signature(cls)
            params = ["cls"]
            for p in sig.parameters.values():
                if p.kind is p.KEYWORD_ONLY and "*" not in params:
                    params.append("*")
                prefix = "**" if p.kind is p.VAR_KEYWORD else ""
                default = "" if prefix or p.default is inspect.Parameter.empty else " = ..."
                params.append(f"{prefix}{p.name}: Any{default}")
            body.append(f"    def __new__({', '.join(params)}) -> {name}: ...")
        except (TypeError, ValueError):
            pass
    for attr, value in sorted(cls.__dict__.items()):
        ret = METHOD_RETURNS.get(f"{name}.{attr}", "Any")
        if attr == "__getattr__":
            body.append("    def __getattr__(self, name: str) -> Any: ...")
        if attr.startswith("__"):
            continue
        if type(value).__name__ == "getset_descriptor":
            body.append("    @property")
            body.append(f"    def {attr}(self) -> {ret}: ...")
        elif isinstance(value, classmethod) or type(value).__name__ == "classmethod_descriptor":
            params = ", ".join(["cls"] + parameters(getattr(cls, attr)))
            body.append("    @classmethod")
            body.append(f"    def {attr}({params}) -> {ret}: ...")
        elif callable(value):
            params = ", ".join(["self"] + parameters(value)[1:])
            body.append(f"    def {attr}({params}) -> {ret}: ...")
    return out + (body or ["    ..."])


classes = [n for n in native.__all__ if isinstance(getattr(native, n), type)]
# bases before their subclasses
classes.sort(key=lambda n: len(getattr(native, n).__mro__))
for name in classes:
    lines.extend(class_stub(name, getattr(native, name)))
for name in native.__all__:
    obj = getattr(native, name)
    if not callable(obj) or isinstance(obj, type):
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
