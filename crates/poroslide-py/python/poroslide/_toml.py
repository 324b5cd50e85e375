"""Experiment and campaign files read from TOML in Python (``tomllib``, or
``tomli`` before Python 3.11) and handed to the library's schema as JSON: the
validation, and its messages naming the file and the key, are the library's
(``poroslide::schema``), the same as the CLI's."""
from __future__ import annotations

import json
import math
import re
import sys
from pathlib import Path
from typing import Any, Callable, Optional, Tuple

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.9 and 3.10
    import tomli as tomllib

__all__ = ["toml_json"]

_LINE = re.compile(r"\(at line (\d+), column \d+\)")


def toml_json(
    name: str,
    text: Optional[str],
    path: Optional[Path],
    error: Callable[[str, Optional[int]], Exception],
) -> str:
    """The JSON of the TOML document ``text`` (or of the file ``path``), named
    ``name`` in errors. A syntax error raises ``error(message, line)`` with the
    message ``name:line: what`` (the line where the parser stopped)."""
    if text is None:
        assert path is not None
        text = path.read_text(encoding="utf-8")
    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        message, line = _located(str(e))
        where = name if line is None else f"{name}:{line}"
        raise error(f"{where}: {message}", line) from None
    # TOML dates and times have no JSON form: as text they are refused by the schema
    return json.dumps(_finite(document), default=str, allow_nan=False)


def _finite(value: Any) -> Any:
    """``value`` with its non-finite floats (TOML's ``inf``, ``nan``) as text, which
    JSON cannot hold: the schema refuses them naming their key."""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return value


def _located(message: str) -> Tuple[str, Optional[int]]:
    """The parser's message without its position, and the line of the position."""
    m = _LINE.search(message)
    if m is None:
        return message, None
    return (message[: m.start()] + message[m.end() :]).strip(), int(m.group(1))
