"""Steady sliding with any contact model (MODEL.md §5–§7, §10): ``steady``."""

from __future__ import annotations

from typing import Any, Dict, Optional, Tuple

import numpy as np

from . import _native
from ._results import Result, as_float_array, check_finite
from ._setup import Contact, ModelArg, ModelSpec, NumericalConfig, Quantity, friction_args, quantity

__all__ = ["steady", "SteadyResult", "FreeSteadyResult"]

#: the fields of the library's ContactState, in its serde order (the CSV header)
_FIELDS: Tuple[str, ...] = tuple(_native.fields("state"))
#: the columns with ``velocity=``: the fields of the library's SteadyOnSetup
_DIMENSIONAL: Tuple[str, ...] = tuple(_native.fields("steady_on_setup"))
#: the columns ``steady(..., cavitation=True)`` adds (``poroslide steady --cavitation``):
#: the fields of the library's CavitationReport, in its serde order
_CAVITATION: Tuple[str, ...] = tuple(_native.fields("cavitation"))
PREFACTOR_NOTE = (
    "friction from the scaling law P28: its Pe0, radius and shape dependence is "
    "predicted, its prefactor is not"
)


class SteadyResult(Result):
    """Steady sliding states (MODEL.md §7), scalars for a scalar Pe0, else numpy
    arrays in the order of the input.

    Reduced quantities: ``pe0``; ``abar`` = a_s/a0; ``zeta`` (shape: rear semi-axis
    over front radius); ``friction_ratio`` = Ft/F from the scaling law P28 (its
    prefactor is unknown); ``dissipation_integral`` I; ``area_ratio`` A/A0;
    ``lift`` and ``elastic_load`` in units of 2F/π (they sum to π/2);
    ``binding_angle`` (rad) and ``margin_slope`` of the edge criterion;
    ``evaluations``; ``disconnected_branch`` (True where the shape lies on a ζ
    range not connected to the circle: poorly converged, see docs/validation.md).
    With ``velocity=``: also ``velocity_m_per_s``, ``steady_radius_m``, ``a0_m``,
    ``tau_s``, ``friction_n``, ``relaxation_time_s`` (τ a_s²/a0²).
    ``context`` (the CLI JSON's): ``units`` ("reduced" for Pe0 input without a
    friction law, with ``setup`` and ``scales`` None; else "dimensional", with the
    film, ``radius_m``, ``load_n`` and ``a0_m``, ``tau_s``, ``pressure_scale_pa``),
    ``model`` (name and settings), ``friction`` and ``velocity_m_per_s`` where given.
    With ``cavitation=True`` (MODEL.md §4): ``min_stress_bar`` (the most tensile
    contact stress σ_min/P) and ``min_pressure_bar`` (the lowest pore pressure
    p_min/P) over the contact, the same in MPa (``min_stress_mpa``,
    ``min_pressure_mpa``, on ``contact``'s pressure scale P = 2F/(π a0²)), where they
    sit (``*_x_bar``, ``*_y_bar`` in units of a, y ≥ 0) and whether on the contact
    line (``*_on_line``: no lower value inside).
    """

    columns: Tuple[str, ...] = _FIELDS + _DIMENSIONAL
    _optional_columns = _CAVITATION

    pe0: Any
    abar: Any
    zeta: Any
    friction_ratio: Any
    dissipation_integral: Any
    area_ratio: Any
    lift: Any
    elastic_load: Any
    evaluations: Any
    binding_angle: Any
    margin_slope: Any
    disconnected_branch: Any
    #: the :class:`ContactState` of each Pe0, in the input's order
    states: Tuple[Any, ...] = ()

    def __getattr__(self, name: str) -> Any:
        data = self.__dict__.get("data")
        if data is not None and name in data:
            return data[name]
        raise AttributeError(f"'SteadyResult' has no attribute '{name}'")

    def __len__(self) -> int:
        return int(np.size(self.data["pe0"]))


class FreeSteadyResult(SteadyResult):
    """Steady states of the free contact line (MODEL.md §10), from
    ``steady(..., model="free")``: the columns of :class:`SteadyResult` (every model
    has the same; ``zeta`` is the rear radius over the front one, ρ̄(π); no
    ``margin_slope``: the free line has no single shape parameter). For one Pe0 also
    the line: ``contour_theta_deg``, ``contour_rho_bar`` (181 angles).
    """


def steady(
    pe0: Any = None,
    *,
    velocity: Any = None,
    contact: Optional[Contact] = None,
    config: Optional[NumericalConfig] = None,
    model: ModelArg = "numerical",
    interfacial_stress: Optional[Quantity] = None,
    interfacial_log_slope: Optional[Quantity] = None,
    interfacial_reference_velocity: Optional[Quantity] = None,
    friction_prefactor: Optional[Quantity] = None,
    cavitation: bool = False,
) -> SteadyResult:
    """Steady sliding states of the numerical model (MODEL.md §7) — the CLI's
    ``poroslide steady``.

    ``pe0``: a Péclet number (0 ≤ Pe0 ≤ 100) or an array of them (any shape is
    flattened; lists, float32 and non-contiguous arrays are fine). Or give
    ``velocity`` (SI float, string with a unit, or an array of m/s) and a
    ``contact`` (default: the paper's) to get dimensional values too.
    ``config``: the solver knobs (:class:`NumericalConfig`, default the CLI's).
    ``model``: "numerical" (the SI's, default) or "free" — the free contact line
    (MODEL.md §10), a :class:`FreeSteadyResult`, edge band and scope from
    ``config``, the CLI's parallel deterministic sweep — or "approx", "circular",
    or a model object (:class:`SIModel`, :class:`FreeModel`, … : its own
    settings, no ``config``). ``states``: the :class:`ContactState` of each
    Pe0 (a tuple, in the input's order).
    ``interfacial_stress``, ``interfacial_log_slope``,
    ``interfacial_reference_velocity``, ``friction_prefactor``: the friction law
    ``Ft = c Ft_poro + A τ_i(v)`` of MODEL.md §11 (see :func:`friction_args`), on
    ``contact`` (default the paper's): adds ``contact_area_m2``, ``ft_n``,
    ``ft_poro_n``, ``ft_interfacial_n``, ``ft_over_f`` and ``interfacial_share``,
    as ``poroslide steady --interfacial-stress …`` does.
    ``cavitation``: also the tension of each state (the columns of
    ``poroslide steady --cavitation``, see :class:`SteadyResult`), in MPa on
    ``contact`` (default the paper's).

    A scalar input gives scalar fields, an array input arrays in the input's order.
    Sweeps run in parallel with the GIL released; Ctrl-C stops them within a
    fraction of a second. Raises :class:`NoAdmissibleShapeError` (with ``pe0``)
    where the SI shape family has no admissible member, :class:`InvalidInputError`
    for a Pe0 outside its domain.

    >>> s = steady(6.0)
    >>> round(s.abar, 4), round(s.lift + s.elastic_load, 12)
    (0.9418, 1.570796326795)
    """
    if not isinstance(model, (str, ModelSpec)):
        from .errors import InvalidInputError

        raise InvalidInputError(f"model: expected a name or a model object, got {type(model).__name__}")
    kind = model.kind if isinstance(model, ModelSpec) else model.strip().lower()
    free = kind == "free"
    friction = friction_args(interfacial_stress, interfacial_log_slope, interfacial_reference_velocity, friction_prefactor)
    cfg = None if config is None else _config(config)
    if pe0 is not None and velocity is not None:
        from .errors import InvalidInputError

        raise InvalidInputError("give pe0 or velocity, not both")
    dimensional: Optional[Tuple[Contact, np.ndarray]] = None
    if pe0 is None:
        if velocity is None:
            from .errors import InvalidInputError

            raise InvalidInputError("give pe0 or velocity")
        c = contact if contact is not None else Contact()
        if isinstance(velocity, str) or np.ndim(velocity) == 0:
            v = quantity(velocity, "velocity", "velocity", "non-negative")
            scalar = True
            values = np.array([c.tau * v / c.a0])
            velocities = np.array([v])
        else:
            velocities = as_float_array(velocity, "velocity")
            check_finite(velocities, "velocity", 0.0)
            values = c.tau * velocities / c.a0
            scalar = False
        dimensional = (c, velocities)
    else:
        scalar = np.ndim(pe0) == 0 and not isinstance(pe0, (list, tuple))
        values = as_float_array(pe0, "pe0")
    result = FreeSteadyResult if free else SteadyResult
    # on the contact with a velocity or a friction law, else reduced units
    on = dimensional[0] if dimensional is not None else (contact or Contact()) if friction is not None else None
    velocity_input = float(dimensional[1][0]) if dimensional is not None and scalar else None
    context = _context(on, model, cfg, friction, velocity_input)
    if values.size == 0:
        empty: Dict[str, Any] = {k: np.empty(0, dtype=bool if k == "disconnected_branch" else np.float64) for k in _FIELDS}
        empty["context"] = context
        out = result(empty)
        out.states = ()
        return out
    check_finite(values, "pe0")
    if not isinstance(cavitation, bool):
        from .errors import InvalidInputError

        raise InvalidInputError(f"cavitation: expected True or False, got {cavitation!r}")
    scale = (dimensional[0] if dimensional is not None else contact or Contact()).pressure_scale
    velocities_on = None if dimensional is None else (dimensional[0]._args(), dimensional[1])
    data: Dict[str, Any] = dict(
        _native.steady_states(
            np.ascontiguousarray(values, dtype=np.float64), model, cfg, cavitation, scale, velocities_on
        )
    )
    states = tuple(data.pop("states"))
    columns_on_setup = data.pop("dimensional", None)
    spec = data.pop("model")
    if scalar:
        data = {k: (np.asarray(v).tolist() if k.startswith("contour_") else _item(v[0])) for k, v in data.items()}
        # a one-state report names its model and scales, as `steady --json` does
        c = dimensional[0] if dimensional is not None else contact or Contact()
        data["a0_m"] = c.a0
        data["tau_s"] = c.tau
        data["model"] = spec["kind"]
        data["note"] = PREFACTOR_NOTE
    if columns_on_setup is not None:
        for k in _DIMENSIONAL:
            data[k] = _item(columns_on_setup[k][0]) if scalar else columns_on_setup[k]
    if friction is not None:
        c = contact if contact is not None else Contact()
        cols = _native.steady_friction(
            np.atleast_1d(np.asarray(data["pe0"], dtype=np.float64)),
            np.atleast_1d(np.asarray(data["friction_ratio"], dtype=np.float64)),
            np.atleast_1d(np.asarray(data["area_ratio"], dtype=np.float64)),
            c._args(),
            friction,
        )
        for k, v in cols.items():
            data[k] = v[0].item() if scalar else v
    data["context"] = context
    out = result(data)
    out.states = states
    return out


def _item(value: Any) -> Any:
    """A numpy scalar as a Python number (None and bools stay)."""
    return value.item() if isinstance(value, np.generic) else value


def _context(
    contact: Optional[Contact], model: ModelArg, cfg: Optional[dict], friction: Any, velocity: Optional[float]
) -> dict:
    """The CLI JSON's ``context`` of a steady result."""
    setup = None if contact is None else contact._args()
    return _native.report_context(setup, model, cfg, friction, velocity)


def _config(config: Any) -> Optional[dict]:
    if not isinstance(config, NumericalConfig):
        from .errors import InvalidInputError

        raise InvalidInputError(f"config: expected a poroslide.NumericalConfig, got {type(config).__name__}")
    return config._native()
