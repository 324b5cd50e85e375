"""Result objects: named attributes, numpy arrays, ``to_dict()`` with the CLI's
JSON/CSV keys, ``to_pandas()`` when pandas is installed, and pickling."""

from __future__ import annotations

from typing import Any, Dict, Iterable, Optional

import numpy as np

__all__ = ["Result"]


class Result:
    """Base of the result objects.

    ``data`` holds the values under the CLI's JSON/CSV names (``t_sli_s``, ``a_m``,
    ``ft_n``, ``abar``, …); attributes give them shorter names. ``to_dict()``
    returns a copy of ``data``; ``to_pandas()`` a ``pandas.DataFrame`` of the
    columns (``columns``) or, for a scalar result, of one row.
    """

    #: names of the column arrays in ``data`` (CSV header order)
    columns: tuple = ()
    #: columns that some results of the class have, listed after ``columns``
    _optional_columns: tuple = ()

    def __init__(self, data: Dict[str, Any], meta: Optional[Dict[str, Any]] = None) -> None:
        self.data = data
        self.meta = dict(meta or {})

    def to_dict(self) -> Dict[str, Any]:
        """The values under the CLI's JSON/CSV keys (a shallow copy)."""
        out = dict(self.data)
        return out

    def to_pandas(self):
        """A ``pandas.DataFrame`` of the columns (pandas is an optional dependency:
        ``pip install pandas``)."""
        try:
            import pandas as pd  # type: ignore[import-untyped,unused-ignore]
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        cols = self._columns() or tuple(self.data)
        frame = {k: self.data[k] for k in cols if k in self.data}
        if frame and all(np.ndim(v) == 0 for v in frame.values()):
            return pd.DataFrame({k: [v] for k, v in frame.items()})
        return pd.DataFrame(frame)

    def _columns(self) -> tuple:
        """The columns of this result: ``columns``, then those of
        ``_optional_columns`` that its values have."""
        return self.columns + tuple(k for k in self._optional_columns if k in self.data)

    def __getstate__(self):
        return {"data": self.data, "meta": self.meta}

    def __setstate__(self, state):
        self.data = state["data"]
        self.meta = state["meta"]

    def __eq__(self, other: object) -> bool:
        if type(self) is not type(other):
            return NotImplemented
        return _equal(self.data, other.data) and _equal(self.meta, other.meta)  # type: ignore[attr-defined]

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        parts = []
        for k, v in self.data.items():
            if isinstance(v, np.ndarray):
                parts.append(f"{k}=<{v.dtype} array, {v.size} values>")
            elif isinstance(v, (list, tuple)) and len(v) > 4:
                parts.append(f"{k}=<{len(v)} items>")
            elif isinstance(v, dict):
                parts.append(f"{k}={{…}}")
            else:
                parts.append(f"{k}={v!r}")
            if len(parts) >= 8:
                parts.append("…")
                break
        return f"{type(self).__name__}({', '.join(parts)})"


def _equal(a: Any, b: Any) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return bool(np.array_equal(np.asarray(a), np.asarray(b)))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b))
    return bool(a == b)


def as_float_array(values: Any, name: str) -> np.ndarray:
    """A 1-d contiguous float64 array from a scalar, list, 0-d or n-d array (any
    float or integer dtype); refuses non-numeric data with InvalidInputError.
    The result is always a new array (a copy), so later changes to the caller's
    array cannot reach a result."""
    if type(values) is np.ndarray and values.dtype.kind in "fiu":
        # the common case, without the generic conversion's overhead
        return np.array(values, dtype=np.float64, order="C").reshape(-1)
    from .errors import InvalidInputError

    try:
        arr = np.asarray(values)
    except Exception as e:  # ragged lists and the like
        raise InvalidInputError(f"{name}: expected an array of numbers ({e})") from None
    if arr.dtype.kind not in "fiu":
        raise InvalidInputError(f"{name}: expected numbers, got an array of {arr.dtype}")
    return np.array(arr, dtype=np.float64, order="C").reshape(-1)


def check_finite(arr: np.ndarray, name: str, low: Optional[float] = None) -> None:
    """Raise InvalidInputError naming the first non-finite element (or the first
    below ``low``)."""
    finite = bool(np.isfinite(arr).all())
    if finite and (low is None or not arr.size or arr.min() >= low):
        return
    from .errors import InvalidInputError

    bad = ~np.isfinite(arr)
    if bad.any():
        i = int(np.argmax(bad))
        raise InvalidInputError(f"{name}[{i}] = {arr[i]}: expected a finite number")
    i = int(np.argmin(arr))
    raise InvalidInputError(f"{name}[{i}] = {arr[i]}: expected >= {low}")


def keys(items: Iterable[str]) -> tuple:
    return tuple(items)
