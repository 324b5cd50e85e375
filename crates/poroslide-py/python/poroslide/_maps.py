"""Maps of the contact (MODEL.md §7, §8): the fields of one state (``field``) and
the stiction map over static times and velocities (``stiction_map``) — the CLI's
commands of the same names, with the same numbers."""

from __future__ import annotations

import copy
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from . import _native
from ._results import Result, as_float_array, check_finite
from ._setup import Contact, NumericalConfig, Quantity, friction_args, quantity
from ._simulate import MAX_PECLET, _config, _contact, _number, _pe0, _points, _rows
from .errors import InvalidInputError

__all__ = ["field", "stiction_map", "FieldResult", "StictionMap"]


# ----------------------------------------------------------------- field


class FieldResult(Result):
    """Pore pressure, contact stress and elastic stress of a state (MODEL.md §7,
    P22, P26), as ``poroslide field --json``: ``data`` has ``abar``, ``abar_dot``
    (dā/dt̄), ``pe0``, ``zeta`` and the arrays ``x`` (x̄ = x/a), ``pressure``
    (p̄ = p/P), ``stress`` (σ̄ = p̄ + ā²(1 − r̄²)), ``elastic`` (ā²(1 − r̄²)),
    reduced by the pressure scale P = 2F/(π a0²). ``context`` says what they are
    the answer to, as the CLI JSON's: ``units`` ("reduced", or "dimensional" with
    ``velocity=``, then with ``setup``, ``scales`` and ``velocity_m_per_s``) and
    ``model`` (name and settings).

    Along the axis y = 0 the arrays run from the trailing edge x̄ = −ζ to the
    leading edge x̄ = 1. On a grid they also have ``y`` (ȳ ∈ [−1, 1]) and
    ``inside`` (bool), and the field arrays are flat, row-major over (y, x):
    ``r.pressure.reshape(r.shape)`` is the (ny, nx) map; points outside the contact
    are 0 with ``inside`` False (never NaN). ``what`` says which state;
    ``warnings`` what the CLI prints; ``to_pandas()`` the CLI's CSV (``x_bar``,
    [``y_bar``, ``inside``,] ``p_bar``, ``sigma_bar``, ``elastic_bar``).
    """

    def __getattr__(self, name: str) -> Any:
        data = self.__dict__.get("data")
        if data is not None and name in data:
            return data[name]
        raise AttributeError(f"'FieldResult' has no attribute '{name}'")

    @property
    def is_grid(self) -> bool:
        return "y" in self.data

    @property
    def shape(self) -> Tuple[int, ...]:
        """(ny, nx) on a grid, (points,) along the axis."""
        if self.is_grid:
            return (len(self.data["y"]), len(self.data["x"]))
        return (len(self.data["x"]),)

    @property
    def what(self) -> str:
        return self.meta["what"]

    @property
    def warnings(self) -> List[str]:
        return list(self.meta["warnings"])

    def to_report(self) -> Dict[str, Any]:
        """The CLI's ``field --json`` document (plain Python values)."""
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in self.data.items()}

    def to_pandas(self):
        """The CLI's CSV as a DataFrame."""
        import pandas as pd  # type: ignore[import-untyped,unused-ignore]

        d = self.data
        if self.is_grid:
            xx, yy = np.meshgrid(d["x"], d["y"])
            return pd.DataFrame(
                {
                    "x_bar": xx.reshape(-1),
                    "y_bar": yy.reshape(-1),
                    "inside": d["inside"],
                    "p_bar": d["pressure"],
                    "sigma_bar": d["stress"],
                    "elastic_bar": d["elastic"],
                }
            )
        return pd.DataFrame(
            {"x_bar": d["x"], "p_bar": d["pressure"], "sigma_bar": d["stress"], "elastic_bar": d["elastic"]}
        )


def field(
    pe0: Optional[float] = None,
    *,
    velocity: Optional[Quantity] = None,
    contact: Optional[Contact] = None,
    abar: Optional[float] = None,
    abar_dot: Optional[float] = None,
    zeta: Optional[float] = None,
    points: int = 401,
    grid: Union[None, int, Tuple[int, int]] = None,
    config: Optional[NumericalConfig] = None,
) -> FieldResult:
    """Fields of a contact state of the numerical model (MODEL.md §7, SI Fig. 1) —
    the CLI's ``poroslide field``, with the same numbers.

    - ``pe0``: the Péclet number (0 <= Pe0 <= 100), or ``velocity`` (m/s or a string)
      on ``contact`` (default the paper's);
    - the state: by default the steady state; with ``abar`` (a/a0 in (0, 10]) the
      transient state at that radius (its rate and shape from the model); with
      ``abar``, ``abar_dot`` (dā/dt̄, a0/τ) and ``zeta`` (in (0, 1]) a fully given
      state, evaluated without solving;
    - ``points``: samples along the axis (>= 2, default 401);
    - ``grid``: N or (nx, ny) (each within the library's range, 2..2000) for a 2-D grid over the contact
      instead of the axis;
    - ``config``: the numerical model's knobs.

    Returns a :class:`FieldResult`. Runs with the GIL released.

    >>> f = field(6.0, points=5)
    >>> bool(f.x[0] == -f.zeta and f.x[-1] == 1.0)
    True
    """
    if (pe0 is None) == (velocity is None):
        raise InvalidInputError("give pe0 or velocity (one of them)")
    if pe0 is not None:
        p = _pe0(pe0)
    else:
        assert velocity is not None
        c = _contact(contact)
        v = quantity(velocity, "velocity", "velocity")
        p = c.tau * v / c.a0
        if p > MAX_PECLET:
            raise InvalidInputError(f"velocity: Pe0 = {p:.4f} on this film exceeds {MAX_PECLET}")
    a = None if abar is None else _number(abar, "abar")
    ad = None if abar_dot is None else _number(abar_dot, "abar_dot")
    z = None if zeta is None else _number(zeta, "zeta")
    if a is not None and not 0.0 < a <= 10.0:
        raise InvalidInputError(f"abar: the reduced radius a/a0 must be in (0, 10], got {a}")
    if (ad is None) != (z is None) or (ad is not None and a is None):
        raise InvalidInputError("abar_dot, zeta: a given state needs abar, abar_dot and zeta together")
    if z is not None and not 0.0 < z <= 1.0:
        raise InvalidInputError(f"zeta: the shape ratio must be in (0, 1], got {z}")
    n = _points(points)
    g = None
    if grid is not None:
        if isinstance(grid, (int, np.integer)) and not isinstance(grid, bool):
            g = (int(grid), int(grid))
        elif (
            isinstance(grid, (tuple, list))
            and len(grid) == 2
            and all(isinstance(k, (int, np.integer)) and not isinstance(k, bool) for k in grid)
        ):
            g = (int(grid[0]), int(grid[1]))
        else:
            raise InvalidInputError(f"grid: expected N or (nx, ny), got {grid!r}")
        low, high = _native.LIMITS["grid"]
        if not all(low <= k <= high for k in g):
            raise InvalidInputError(f"grid: sizes must be between {low} and {high}, got {g[0]} x {g[1]}")
    cfg = _config(config)
    native = _native.field(p, a, ad, z, n, g, cfg)
    data = dict(native["field"])
    # what the fields are the answer to (reduced unless a velocity was given)
    setup = None if velocity is None else c._args()
    data["context"] = _native.report_context(setup, "numerical", cfg, None, None if velocity is None else v)
    return FieldResult(data, {"what": native["what"], "warnings": list(native["warnings"])})


# ----------------------------------------------------------------- stiction map

#: the columns of ``poroslide stiction-map``: the fields of the library's
#: StictionRow, in its serde order
_STICTION_COLUMNS: Tuple[str, ...] = tuple(_native.fields("stiction"))
#: the columns ``stiction_map(..., cavitation=True)`` adds (``--cavitation``)
_CAVITATION: Tuple[str, ...] = tuple(_native.fields("cavitation"))


class StictionMap(Result):
    """Where friction peaks appear (MODEL.md §8), one row per Pe0, as
    ``poroslide stiction-map``: a peak iff t_sta > t_c = τ [artanh(ā_s²) − ā_s²].

    Numpy arrays (every point has them): ``pe0``, ``velocity_m_per_s``,
    ``steady_abar`` (a_s/a0), ``steady_radius_m``, ``zeta``,
    ``steady_friction_ratio``. Lists with None where a value does not exist
    (never NaN): ``critical_static_time_bar`` and ``critical_static_time_s`` (None:
    no peak possible, Pe0 <= 1), and with a ``static_time``: ``static_time_s``,
    ``initial_abar`` (ā(t_sta)), ``peak`` (bool), ``peak_over_steady``
    ((a/a_s)^(9/2), P38–P39), ``peak_over_steady_model`` (the numerical friction
    at a(t_sta) over the steady one; None where that state has no admissible
    shape). ``np.asarray(m.critical_static_time_s, dtype=float)`` gives NaN for None.
    With ``cavitation=True`` (MODEL.md §4), the tension of each steady state, as
    ``stiction-map --cavitation``: ``min_stress_bar`` (σ̄_min, the most tensile
    contact stress over P = 2F/(π a0²)) and ``min_pressure_bar`` (p̄_min, the lowest
    pore pressure), the same in MPa (``min_stress_mpa``, ``min_pressure_mpa``),
    where they sit (``*_x_bar``, ``*_y_bar`` in units of a, y ≥ 0) and whether on
    the contact line (``*_on_line``).
    ``context``: the film, probe, load, scales, model, friction law and static time
    the map is for (the CLI JSON's ``context``).
    """

    columns = _STICTION_COLUMNS
    _optional_columns = _CAVITATION

    def __getattr__(self, name: str) -> Any:
        data = self.__dict__.get("data")
        if data is not None and name in data:
            return data[name]
        raise AttributeError(f"'StictionMap' has no attribute '{name}'")

    def __len__(self) -> int:
        return int(np.size(self.data["pe0"]))

    @property
    def context(self) -> Dict[str, Any]:
        """What the map is the answer to (the CLI JSON's ``context``): ``units``,
        ``setup`` (film, ``radius_m``, ``load_n``), ``scales`` (``a0_m``, ``tau_s``,
        ``pressure_scale_pa``), ``model`` (name and settings), and ``friction`` and
        ``static_time_s`` where given."""
        return copy.deepcopy(self.meta["context"])

    def to_report(self) -> Dict[str, Any]:
        """The CLI's ``stiction-map --json`` document: ``context`` and ``points``
        (a list of row dicts)."""
        return {"context": self.context, "points": _rows(self.data, self._columns())}


def stiction_map(
    pe0: Any = None,
    *,
    static_time: Optional[Quantity] = None,
    contact: Optional[Contact] = None,
    config: Optional[NumericalConfig] = None,
    interfacial_stress: Optional[Quantity] = None,
    interfacial_log_slope: Optional[Quantity] = None,
    interfacial_reference_velocity: Optional[Quantity] = None,
    friction_prefactor: Optional[Quantity] = None,
    cavitation: bool = False,
) -> StictionMap:
    """The stiction map (MODEL.md §8): at each Pe0 the steady radius a_s of the
    numerical model (§7) and the critical static time t_c above which sliding starts
    with a friction peak — the CLI's ``poroslide stiction-map``, with the same numbers.

    - ``pe0``: Péclet numbers (an array, list or scalar; 0 <= Pe0 <= 100; default
      the CLI's 60 points over 0.5–15);
    - ``static_time``: t_sta (s or a string, >= 0): adds whether that hold gives a
      peak and its height;
    - ``contact``: film, probe and load for the dimensional columns (default the
      paper's); ``config``: the numerical model's knobs;
    - ``interfacial_stress``, ``interfacial_log_slope``,
      ``interfacial_reference_velocity``, ``friction_prefactor``: the friction law of
      MODEL.md §11 (see :func:`friction_args`): ``steady_friction_ratio`` and the
      peak heights then use the whole law.
    - ``cavitation``: also the tension of each steady state (the columns of
      ``poroslide stiction-map --cavitation``, see :class:`StictionMap`).

    Vectorized (points in parallel, GIL released) and interruptible with Ctrl-C.
    Returns a :class:`StictionMap` in the order of ``pe0``.

    >>> m = stiction_map([0.5, 6.0])
    >>> m.critical_static_time_s[0] is None, m.critical_static_time_s[1] > 0
    (True, True)
    """
    c = _contact(contact)
    if pe0 is None:
        values = np.array([0.5 + (15.0 - 0.5) * i / 59 for i in range(59)] + [15.0])
    else:
        values = as_float_array(pe0, "pe0")
    check_finite(values, "pe0", 0.0)
    if values.size and values.max() > MAX_PECLET:
        i = int(np.argmax(values))
        raise InvalidInputError(f"pe0[{i}] = {values[i]}: Pe0 must be <= {MAX_PECLET}")
    t = None if static_time is None else quantity(static_time, "time", "static_time", "non-negative")
    fr = friction_args(interfacial_stress, interfacial_log_slope, interfacial_reference_velocity, friction_prefactor)
    cfg = _config(config)
    if not isinstance(cavitation, bool):
        raise InvalidInputError(f"cavitation: expected True or False, got {cavitation!r}")
    native = _native.stiction(values, t, c._args(), cfg, fr, cavitation)
    data = {k: native[k] for k in _STICTION_COLUMNS + _CAVITATION if k in native}
    context = _native.report_context(c._args(), "numerical", cfg, fr, None, t)
    return StictionMap(data, {"static_time_s": t, "context": context})
