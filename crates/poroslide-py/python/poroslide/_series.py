"""Measured series (MODEL.md §5–§8 data): :class:`Series`, and data files read
exactly as the CLI reads them (:func:`read_series`)."""

from __future__ import annotations

import copy
import os
import warnings
from typing import Any, Dict, Optional, Union

import numpy as np

from . import _native
from ._results import Result, as_float_array, check_finite
from .errors import InvalidInputError

__all__ = ["Series", "read_series"]

PathLike = Union[str, "os.PathLike[str]"]

# ---- data series ---------------------------------------------------------------------


class Series(Result):
    """A measured series in SI units: time ``t`` (s, strictly increasing), contact
    radius ``a`` (m) and friction force ``ft`` (N), either of them possibly None.

    ``Series(t, a, ft=None, name="data", total_time=False)`` from arrays (lists,
    any float or integer dtype, non-contiguous arrays: all copied to float64), or
    :func:`read_series` from a file. ``file`` names the series in reports (the
    file's path, or ``name``); ``time_column`` is the header of the time column
    used — for sliding runs a header starting with ``t_tot`` means the time is the
    total contact time t_tot = t_sta + t_sli (MODEL.md §8), otherwise the sliding
    time t_sli (negative during the static hold). ``total_time=True`` marks arrays
    as total times.

    ``data`` holds the arrays under the library's names ``time_s``, ``radius_m``,
    ``force_n``; ``to_pandas()`` gives a table of them.
    """

    columns = ("time_s", "radius_m", "force_n")

    def __init__(
        self,
        t: Any,
        a: Any = None,
        ft: Any = None,
        *,
        name: str = "data",
        total_time: bool = False,
    ) -> None:
        time = as_float_array(t, "t")
        if time.size == 0:
            raise InvalidInputError("t: no data points (an empty array)")
        check_finite(time, "t")
        steps = np.diff(time)
        if steps.size and not (steps > 0).all():
            i = int(np.argmax(~(steps > 0))) + 1
            raise InvalidInputError(
                f"t[{i}] = {time[i]}: time is not strictly increasing ({time[i]} s after {time[i - 1]} s)"
            )
        data: Dict[str, Any] = {"time_s": time, "radius_m": None, "force_n": None}
        for key, values, label in (("radius_m", a, "a"), ("force_n", ft, "ft")):
            if values is None:
                continue
            arr = as_float_array(values, label)
            if arr.size != time.size:
                raise InvalidInputError(f"{label}: {arr.size} values for {time.size} times (the lengths must agree)")
            check_finite(arr, label)
            data[key] = arr
        if not isinstance(name, str) or not name:
            raise InvalidInputError(f"name: expected a non-empty string, got {name!r}")
        super().__init__(data, {"file": name, "time_column": "t_tot_s" if total_time else "t_s"})

    @classmethod
    def _from_native(cls, d: Dict[str, Any]) -> "Series":
        # values implausible in the unit they were read in (a radius column without a
        # unit above 1 cm, ...): the data are used as read, the user is told
        for w in d.get("warnings", ()):
            warnings.warn(w, UserWarning, stacklevel=3)
        s = cls.__new__(cls)
        Result.__init__(
            s,
            {"time_s": d["time_s"], "radius_m": d["radius_m"], "force_n": d["force_n"]},
            {"file": d["file"], "time_column": d["time_column"]},
        )
        return s

    @property
    def t(self) -> np.ndarray:
        """Time, s."""
        return self.data["time_s"]

    @property
    def a(self) -> Optional[np.ndarray]:
        """Contact radius, m (None if the series has none)."""
        return self.data["radius_m"]

    @property
    def ft(self) -> Optional[np.ndarray]:
        """Friction force, N (None if the series has none)."""
        return self.data["force_n"]

    @property
    def file(self) -> str:
        """The file the series came from, or its name."""
        return self.meta["file"]

    @property
    def time_column(self) -> str:
        """Header of the time column (``t_tot…``: total contact time)."""
        return self.meta["time_column"]

    def __len__(self) -> int:
        return int(self.data["time_s"].size)

    def to_pandas(self):
        """A ``pandas.DataFrame`` with the columns ``time_s``, ``radius_m``,
        ``force_n`` (those present)."""
        try:
            import pandas as pd  # type: ignore[import-untyped,unused-ignore]
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame({k: v for k, v in self.data.items() if v is not None})

    def _native(self) -> Dict[str, Any]:
        return {
            "file": self.file,
            "time_s": self.t,
            "radius_m": self.a,
            "force_n": self.ft,
            "time_column": self.time_column,
        }

    def __repr__(self) -> str:
        have = [k for k in ("radius_m", "force_n") if self.data[k] is not None]
        return f"Series({self.file!r}, {len(self)} points, time column {self.time_column!r}, {', '.join(have) or 'no data'})"


def _text(value: Optional[str], name: str) -> Optional[str]:
    """A column or unit option: None or a string."""
    if value is None or isinstance(value, str):
        return value
    raise InvalidInputError(f"{name}: expected a string, got {type(value).__name__}")


def _path(path: Any, name: str = "file") -> str:
    """A file path (str or os.PathLike) as a string."""
    if isinstance(path, (str, os.PathLike)):
        return os.fspath(path)
    raise InvalidInputError(f"{name}: expected a path (str or os.PathLike), got {type(path).__name__}")


def read_series(
    path: PathLike,
    *,
    time_column: Optional[str] = None,
    time_unit: Optional[str] = None,
    radius_column: Optional[str] = None,
    radius_unit: Optional[str] = None,
    force_column: Optional[str] = None,
    force_unit: Optional[str] = None,
    need_radius: bool = True,
    need_force: bool = False,
) -> Series:
    """Read a data file as the CLI does (its ``--time-column``, ``--time-unit``,
    ``--radius-column``, ``--radius-unit``, ``--force-column``, ``--force-unit``).

    A CSV-like file with one header row (commas, semicolons or tabs; ``#``
    comments and blank lines skipped; a decimal comma with semicolons). Columns are
    found by name, case-insensitively: poroslide's own ``t_s``, ``t_sli_s``,
    ``t_tot_s``, ``a_m``, ``ft_n`` and lab spellings with a unit (``t [s]``,
    ``time (min)``, ``a [um]``, ``Ft [mN]``); ``*_column`` picks a header,
    ``*_unit`` overrides its unit. Values are converted to SI (s, m, N).

    ``need_radius`` (default True) and ``need_force`` make a missing column an
    error. Raises :class:`DataFileError` with ``file`` and, where it applies, the
    1-based ``line`` (a cell that is not a number or not finite, time not strictly
    increasing, a malformed line); a missing file, a missing column or a unit of the
    wrong kind give ``line = None``.
    """
    series = Series._from_native(
        _native.read_series(
            _path(path, "path"),
            _text(time_column, "time_column"),
            _text(time_unit, "time_unit"),
            _text(radius_column, "radius_column"),
            _text(radius_unit, "radius_unit"),
            _text(force_column, "force_column"),
            _text(force_unit, "force_unit"),
            bool(need_radius),
            bool(need_force),
        )
    )
    return series


_COLUMN_OPTIONS = ("time_column", "time_unit", "radius_column", "radius_unit", "force_column", "force_unit")


def _column_options(arguments: Dict[str, Any]) -> Dict[str, Optional[str]]:
    """The column and unit options (the CLI's ``--time-column`` …) among a
    function's ``arguments`` (its ``locals()``), by name."""
    return {k: arguments[k] for k in _COLUMN_OPTIONS if k in arguments}


def _series(
    t: Any,
    a: Any,
    ft: Any,
    file: Any,
    columns: Dict[str, Optional[str]],
    *,
    need_force: bool,
    name: Optional[str] = None,
    total_time: bool = False,
) -> Series:
    """The series of a fit: a Series passed as ``t``, arrays, or ``file=``."""
    given_columns: Dict[str, Any] = {k: v for k, v in columns.items() if v is not None}
    if file is not None:
        if t is not None or a is not None or ft is not None:
            raise InvalidInputError("give the data as arrays or as file=, not both")
        if total_time:
            raise InvalidInputError("total_time: only for arrays; a file says it with its time column (t_tot_s)")
        s = read_series(file, need_force=need_force, **given_columns)
        if name is not None:
            s.meta["file"] = str(name)
        return s
    if given_columns:
        raise InvalidInputError(f"{', '.join(given_columns)}: column options apply only to file=")
    if isinstance(t, Series):
        if a is not None or ft is not None:
            raise InvalidInputError("give a Series alone, or arrays t, a (and ft)")
        if total_time:
            raise InvalidInputError("total_time: only for arrays; a Series carries its time column")
        s = t
        if name is not None:
            s = copy.copy(s)
            s.meta = dict(s.meta, file=str(name))
        return s
    if t is None:
        raise InvalidInputError("no data: give arrays t and a, a Series, or file=")
    if a is None:
        raise InvalidInputError("a: the contact radius (m) is needed")
    return Series(t, a, ft, name="data" if name is None else str(name), total_time=total_time)
