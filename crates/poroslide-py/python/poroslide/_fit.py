"""Fitting measured curves (MODEL.md §2, §5–§8): the CLI's ``poroslide fit …``
(synthetic data, ``poroslide synth …``, are in ``_synth``).

Data come as numpy arrays in SI units (seconds, metres, newtons), as a
:class:`Series`, or as a data file read exactly as the CLI reads it
(:func:`read_series`, or ``file=`` with the CLI's column and unit options). Every
fit returns a :class:`FitResult` whose ``to_dict()`` is the CLI's ``--json``
object, key for key and digit for digit.
"""

from __future__ import annotations

import copy
import dataclasses
import os
import pathlib
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import FitReport
from ._results import Result
from ._series import PathLike, Series, _column_options, _path, _series, read_series
from ._setup import ModelArg, ModelSpec, NumericalConfig, Quantity, friction_args, quantity
from ._toml import toml_json
from .errors import DataFileError, InvalidInputError

__all__ = [
    "CampaignRun",
    "FitResult",
    "fit_campaign",
    "fit_indentation",
    "fit_power_law",
    "fit_sliding",
    "fit_transient",
]


# ---- results ---------------------------------------------------------------------------


class FitResult(Result):
    """The result of a fit (the CLI's ``poroslide fit <kind>``): the native
    :class:`FitReport` (``report``) with the fit's context.

    - ``kind``: ``"indentation"``, ``"transient"``, ``"power-law"``,
      ``"sliding"`` or ``"campaign"``;
    - ``params``: estimate name → value (SI) of every fitted and derived quantity,
      named by the stems of the CLI's JSON keys (``a0``, ``tau``,
      ``time_offset``, ``modulus``, ``mobility``, ``edge_band``,
      ``friction_prefactor``, ``steady_radius``, ``relaxation_time``,
      ``initial_radius``, ``exponent``); ``param_names`` their order;
      ``fitted`` the names that were fitted (the others are derived from them);
    - ``stderr`` (standard errors, from the covariance (JᵀJ)⁻¹ s² with
      s² = SSR/(n − p), delta method for derived quantities) and ``ci95``
      (name → (low, high), Student t with n − p degrees of freedom);
    - ``covariance`` and ``correlation``: 2-d numpy arrays over ``param_names``
      (derived quantities included, through the delta method);
    - ``summary``: ``rms_residual`` (in ``rms_unit``: m, or none for the power
      law's log residuals), ``r_squared``, ``points``, ``parameters``,
      ``degrees_of_freedom``, ``t_quantile_95``, ``iterations``,
      ``evaluations``, ``termination``, ``converged``;
    - ``residuals``: columns ``run``, ``quantity`` (``a_m``, ``ft_n``,
      ``ln_ft_over_fs``), ``x`` (time in s — sliding time for sliding runs — or
      ln(a/a_s) for the power law), ``observed``, ``fitted``, ``residual`` =
      observed − fitted (numpy arrays; ``run`` and ``quantity`` lists of str);
    - ``runs`` (per-run residual summaries of model fits), ``extra`` (the
      report's further fields), ``warnings``;
    - the fit's context: ``fixed`` (the inputs held fixed, SI, under the
      library's option names: ``thickness_m``, ``probe_radius_m``, ``load_n``,
      …), ``start`` (starting values of the fitted parameters), ``window``
      (per series: ``run``, ``first_s``, ``last_s``, ``points`` used, in the
      series' own clock), ``termination``, ``iterations``, ``evaluations``,
      ``version`` (``poroslide.__version__``); all of them in ``context``.

    ``to_dict()`` is exactly the CLI's ``--json`` object, whose ``context``
    records the fit's ``inputs`` (the options, under the library's names: for a
    sliding or campaign fit also the model settings, the friction law and the runs'
    loads and protocols), its ``data`` (per series: ``file``, ``time_column``,
    ``rows``) and its ``start`` values (by JSON key); ``to_pandas()`` the
    residual table. Results pickle and compare equal when all of this is equal.
    """

    @classmethod
    def _from_native(cls, report: Any, fixed: Dict[str, Any], fixed_keys: Sequence[str] = ()) -> "FitResult":
        json = report.to_dict()
        estimates = json["estimates"]
        keys = list(report.param_names)
        for k in fixed_keys:
            if k in keys:
                fixed[_fixed_name(estimates[keys.index(k)])] = estimates[keys.index(k)]["value"]
        keep = tuple(k for k in keys if k not in fixed_keys)
        meta = {
            "report": report,
            "param_names": keep,
            "fitted": tuple(k for k in report.fitted if k not in fixed_keys),
            "fixed": fixed,
            "version": _native.__version__,
        }
        r = cls.__new__(cls)
        Result.__init__(r, json, meta)
        return r

    @property
    def report(self) -> FitReport:
        """The native :class:`FitReport` (every estimate, fixed ones included)."""
        return self.meta["report"]

    def _square(self, matrix: np.ndarray) -> np.ndarray:
        """``matrix`` over the report's estimates, restricted to ``param_names``."""
        names = self.report.param_names
        if len(names) == len(self.param_names):
            return matrix
        keep = [names.index(k) for k in self.param_names]
        return matrix[np.ix_(keep, keep)]

    @property
    def kind(self) -> str:
        """Which fit: ``indentation``, ``transient``, ``power-law``, ``sliding``, ``campaign``."""
        return self.report.kind

    @property
    def param_names(self) -> Tuple[str, ...]:
        """Names of the estimates (fitted, then derived), the order of ``covariance``."""
        return self.meta["param_names"]

    @property
    def fitted(self) -> Tuple[str, ...]:
        """Names of the fitted parameters (the rest of ``param_names`` is derived)."""
        return self.meta["fitted"]

    def _named(self, values: Dict[str, Any]) -> Dict[str, Any]:
        return {k: values[k] for k in self.param_names}

    @property
    def params(self) -> Dict[str, float]:
        """Name → value (SI) of every estimate in ``param_names``."""
        return self._named(self.report.estimates)

    @property
    def stderr(self) -> Dict[str, float]:
        """Name → standard error (SI)."""
        return self._named(self.report.stderr)

    @property
    def ci95(self) -> Dict[str, Tuple[float, float]]:
        """Name → (low, high) 95 % confidence interval (Student t, n − p dof)."""
        return self._named(self.report.ci95)

    @property
    def units(self) -> Dict[str, str]:
        """Name → SI unit (``m``, ``s``, ``Pa``, ``m^4/(N s)``; empty for pure numbers)."""
        return self._named(self.report.units)

    @property
    def covariance(self) -> np.ndarray:
        """Covariance of the estimates (SI) in ``param_names`` order (a copy)."""
        return self._square(self.report.covariance)

    @property
    def correlation(self) -> np.ndarray:
        """Correlation matrix of the estimates in ``param_names`` order (0 beside a
        value of zero variance)."""
        return self._square(self.report.correlation)

    @property
    def summary(self) -> Dict[str, Any]:
        """rms residual, R², points, parameters, dof, t quantile, optimizer counts."""
        report = self.report
        out: Dict[str, Any] = {"rms_residual": report.rms_residual, "rms_unit": report.rms_unit}
        summary = report.summary
        for k in (
            "r_squared",
            "points",
            "parameters",
            "degrees_of_freedom",
            "t_quantile_95",
            "iterations",
            "evaluations",
            "termination",
            "converged",
        ):
            out[k] = summary[k]
        extra = report.extra
        if "rms_residual_force_n" in extra:
            out["rms_residual_force_n"] = extra["rms_residual_force_n"]
        return out

    @property
    def residuals(self) -> Dict[str, Any]:
        """The residual series: ``run``, ``quantity``, ``x``, ``observed``, ``fitted``, ``residual``."""
        return self.report.residuals

    @property
    def runs(self) -> List[dict]:
        """Per-run residual summaries of a model fit (empty for the closed-form fits)."""
        return self.report.runs

    @property
    def extra(self) -> Dict[str, Any]:
        """The report's further fields (``transient``, ``predicted_relaxation_time_s``,
        ``exponent_expected``, ``files``, ``runs_count``, ``rms_residual_force_n``, …)."""
        return self.report.extra

    @property
    def warnings(self) -> List[str]:
        """Where the inputs leave the model's assumptions."""
        return self.report.warnings

    @property
    def fixed(self) -> Dict[str, Any]:
        """The inputs held fixed (SI): geometry, loads, protocol, fixed parameters."""
        return copy.deepcopy(self.meta["fixed"])

    @property
    def start(self) -> Dict[str, float]:
        """Starting values (SI) of the fitted parameters."""
        return self.report.start

    @property
    def window(self) -> List[dict]:
        """Per series, the data used: ``run``, ``first_s``, ``last_s`` (its own clock; ``None`` where no point was used), ``points``."""
        return self.report.windows

    @property
    def termination(self) -> str:
        """Why the optimizer stopped."""
        return self.data["termination"]

    @property
    def iterations(self) -> int:
        """Optimizer iterations (Jacobian evaluations; both passes of a model fit)."""
        return self.data["iterations"]

    @property
    def evaluations(self) -> int:
        """Residual evaluations."""
        return self.data["evaluations"]

    @property
    def version(self) -> str:
        """The poroslide version that made the fit."""
        return self.meta["version"]

    @property
    def context(self) -> Dict[str, Any]:
        """What the fit was given and how it ran: ``kind``, ``fixed``, ``start``,
        ``window``, ``termination``, ``iterations``, ``evaluations``, ``version``."""
        return {
            "kind": self.kind,
            "fixed": self.fixed,
            "start": self.start,
            "window": self.window,
            "termination": self.termination,
            "iterations": self.iterations,
            "evaluations": self.evaluations,
            "version": self.version,
        }

    def to_dict(self) -> Dict[str, Any]:
        """The CLI's ``poroslide fit <kind> --json`` object (a deep copy)."""
        return copy.deepcopy(self.data)

    def to_pandas(self):
        """The residual table as a ``pandas.DataFrame`` (columns ``run``,
        ``quantity``, ``x``, ``observed``, ``fitted``, ``residual``: the CLI's
        ``--residuals`` CSV)."""
        try:
            import pandas as pd  # type: ignore[import-untyped,unused-ignore]
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame(self.report.residuals)

    def __repr__(self) -> str:
        params, stderr = self.params, self.stderr
        parts = [f"{k}={params[k]:.6g}±{stderr[k]:.2g}" for k in self.param_names]
        return f"FitResult({self.kind}: {', '.join(parts)}; rms {self.report.rms_residual:.3g}, {self.data['points']} points)"


def _fixed_name(estimate: dict) -> str:
    """The JSON key of an estimate held fixed (``initial_radius_m``)."""
    return f"{estimate['key']}_{estimate['unit_key']}" if estimate["unit_key"] else estimate["key"]


# ---- option helpers ---------------------------------------------------------------------


def _opt(value: Any, kind: str, name: str, sign: str = "positive") -> Optional[float]:
    """An optional quantity in SI (None stays None)."""
    return None if value is None else quantity(value, kind, name, sign)


def _flag(value: Any, name: str) -> bool:
    """A boolean option (no truthy strings or numbers)."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise InvalidInputError(f"{name}: expected True or False, got {value!r}")


def _solver(
    config: Optional[NumericalConfig],
    edge_band: Any,
    edge_scope: Optional[str],
    harmonics: Optional[int],
) -> Tuple[Optional[dict], Optional[float]]:
    """(config dict or None, edge band or None) from ``config=`` or the CLI's
    ``--edge-band``, ``--edge-scope``, ``--harmonics`` (N harmonics with 6(N+1)
    collocation points, as the CLI)."""
    if config is not None and not isinstance(config, NumericalConfig):
        raise InvalidInputError(f"config: expected a poroslide.NumericalConfig, got {type(config).__name__}")
    if config is not None and (edge_scope is not None or harmonics is not None):
        raise InvalidInputError("give config= or edge_scope=/harmonics=, not both")
    band = None
    if edge_band is not None:
        band = quantity(edge_band, "dimensionless", "edge_band", "non-negative")
        if band > 0.5:
            raise InvalidInputError(
                f"edge_band: the edge band is a fraction of a0 (default 0.01); {band} is larger than half the contact"
            )
    if config is None and edge_scope is None and harmonics is None:
        return None, band
    cfg = config if config is not None else NumericalConfig()
    changes: Dict[str, Any] = {}
    if harmonics is not None:
        if isinstance(harmonics, bool) or not isinstance(harmonics, (int, np.integer)):
            raise InvalidInputError(f"harmonics: expected a whole number, got {harmonics!r}")
        if not 1 <= int(harmonics) <= 100:
            raise InvalidInputError(f"harmonics: expected 1 to 100, got {harmonics}")
        changes.update(harmonics=int(harmonics), collocation_points=6 * (int(harmonics) + 1))
    if edge_scope is not None:
        changes["edge_scope"] = edge_scope
    if changes:
        cfg = NumericalConfig(**{**cfg.to_dict(), **changes})
    return cfg._dict(), band


# ---- closed-form fits -----------------------------------------------------------------


def fit_indentation(
    t: Any = None,
    a: Any = None,
    *,
    load: Quantity,
    radius: Quantity = "25.9mm",
    thickness: Quantity = "1.5um",
    fit_time_offset: bool = False,
    file: Optional[PathLike] = None,
    name: Optional[str] = None,
    time_column: Optional[str] = None,
    time_unit: Optional[str] = None,
    radius_column: Optional[str] = None,
    radius_unit: Optional[str] = None,
) -> FitResult:
    """Fit an indentation a(t) at zero velocity — ``poroslide fit indentation``.

    The model is the indentation law of MODEL.md §5: a(t) = a0 ā((t − t0)/τ) with
    ā the inverse of t̄ = artanh(ā²) − ā² (P29/P30). Fitted: the equilibrium
    radius ``a0`` (m) and the poroelastic time ``tau`` (s), and with
    ``fit_time_offset=True`` the instant of first contact ``time_offset`` t0 (s;
    else t0 = 0). Derived (§2 inverse relations, delta-method errors): the film's
    oedometric ``modulus`` E = 4 R e0 F/(π a0⁴) (Pa) and ``mobility``
    κ = a0²/(4 τ E) (m⁴/(N·s)).

    Data: arrays ``t`` (s) and ``a`` (m), a :class:`Series` as ``t``, or
    ``file=`` (a data file, with the CLI's ``time_column``, ``time_unit``,
    ``radius_column``, ``radius_unit``). ``name`` labels the series in the
    residuals (default: the file's path, or "data").

    ``load`` (required): the normal load F; ``radius``: the probe radius R
    (default 25.9 mm); ``thickness``: the swollen film thickness e0 (default
    1.5 µm) — floats in SI or strings with units.

    Raises :class:`NotIdentifiableError` when the data show no indentation
    transient (flat or pure noise: τ is not determined), :class:`DataFileError`
    for an unusable file, :class:`InvalidInputError` for bad arguments or arrays.
    """
    columns = _column_options(locals())
    series = _series(t, a, None, file, columns, need_force=False, name=name)
    e0 = quantity(thickness, "length", "thickness")
    r = quantity(radius, "length", "radius")
    f = quantity(load, "force", "load")
    offset = _flag(fit_time_offset, "fit_time_offset")
    d = _native.fit_indentation(series._native(), e0, r, f, offset)
    fixed = {"thickness_m": e0, "probe_radius_m": r, "load_n": f, "fit_time_offset": offset}
    return FitResult._from_native(d, fixed)


def fit_transient(
    t: Any = None,
    a: Any = None,
    *,
    initial_radius: Optional[Quantity] = None,
    tau: Optional[Quantity] = None,
    a0: Optional[Quantity] = None,
    file: Optional[PathLike] = None,
    name: Optional[str] = None,
    time_column: Optional[str] = None,
    time_unit: Optional[str] = None,
    radius_column: Optional[str] = None,
    radius_unit: Optional[str] = None,
) -> FitResult:
    """Fit a sliding transient a(t_sli) with the relaxation law P34 —
    ``poroslide fit transient``.

    MODEL.md §6: a = a_s ã(t/τ_s) with ã⁴(1 + 2ã dã/dt̃) = 1 from
    ã(0) = a_ini/a_s. Fitted: the steady radius ``steady_radius`` a_s (m), the
    relaxation time ``relaxation_time`` τ_s (s) and the initial radius
    ``initial_radius`` a_ini (m) — unless ``initial_radius`` is given, which
    fixes it (it then appears in ``fixed``, not in ``params``). Points before
    sliding starts (t < 0) are left out. ``extra["transient"]`` says
    ``undershoot`` or ``overshoot``; with ``tau`` (the poroelastic time τ) and
    ``a0`` (the equilibrium radius) at this load, also the prediction
    ``predicted_relaxation_time_s`` = τ a_s²/a0² of §6 and the ratio
    ``relaxation_time_over_predicted``.

    Data: arrays ``t`` (sliding time, s) and ``a`` (m), a :class:`Series`, or
    ``file=`` with the CLI's column options.
    """
    columns = _column_options(locals())
    series = _series(t, a, None, file, columns, need_force=False, name=name)
    if (tau is None) != (a0 is None):
        raise InvalidInputError("tau and a0 go together (the prediction tau a_s²/a0² needs both)")
    ai = _opt(initial_radius, "length", "initial_radius")
    tau_s = _opt(tau, "time", "tau")
    a0_m = _opt(a0, "length", "a0")
    d = _native.fit_transient(series._native(), ai, tau_s, a0_m)
    fixed: Dict[str, Any] = {}
    if tau_s is not None:
        fixed.update(tau_s=tau_s, a0_m=a0_m)
    return FitResult._from_native(d, fixed, ("initial_radius",) if ai is not None else ())


def fit_power_law(
    data: Union[Series, PathLike, Sequence[Union[Series, PathLike]]],
    *,
    steady_from: Optional[Quantity] = None,
    steady_radius: Optional[Quantity] = None,
    steady_force: Optional[Quantity] = None,
    time_column: Optional[str] = None,
    time_unit: Optional[str] = None,
    radius_column: Optional[str] = None,
    radius_unit: Optional[str] = None,
    force_column: Optional[str] = None,
    force_unit: Optional[str] = None,
    interfacial_share: Optional[float] = None,
    velocity: Optional[Quantity] = None,
    interfacial_stress: Optional[Quantity] = None,
    interfacial_log_slope: Optional[Quantity] = None,
    interfacial_reference_velocity: Optional[Quantity] = None,
) -> FitResult:
    """Fit Ft/F_s = (a/a_s)^n over pooled sliding series — ``poroslide fit power-law``.

    With ``interfacial_share`` s (e.g. a sliding fit's ``interfacial_share``), or
    ``interfacial_stress`` τ_0 (``interfacial_log_slope`` β,
    ``interfacial_reference_velocity`` v_ref, the runs' ``velocity``: s = π a_s²
    τ_i(v)/F_s per file), the report adds ``exponent_mixed_law``: the exponent the
    mixed law (1 − s)(a/a_s)^(9/2) + s (a/a_s)² of MODEL.md §11 predicts for the
    same data, with ``interfacial_share`` and ``exponent_shift_interfacial``.

    MODEL.md §6, P38–P39 (the approximate law predicts n = 9/2; the paper's
    Fig. 5). Each series is normalized by its steady values — the average from
    ``steady_from`` (a sliding time; default: the last 20 % of each series) on,
    or the given ``steady_radius`` a_s and ``steady_force`` F_s (the same for
    every series) — and ``exponent`` n is fitted on log-log axes. Points before
    sliding (t < 0) and with a ≤ 0 or Ft ≤ 0 are left out. The residuals are in
    ln(Ft/F_s) against x = ln(a/a_s).

    ``data``: one or several :class:`Series` with radius and force, or data
    file paths (read with the CLI's column options, which apply to every file).
    """
    columns = _column_options(locals())
    given: Dict[str, Any] = {k: v for k, v in columns.items() if v is not None}
    items = [data] if isinstance(data, (Series, str, os.PathLike)) else list(data)
    if not items:
        raise InvalidInputError("data: no series (give Series or data files)")
    series = []
    for item in items:
        if isinstance(item, Series):
            series.append(item)
        else:
            series.append(read_series(_path(item, "data"), need_force=True, **given))
    d = _native.fit_power_law(
        [s._native() for s in series],
        _opt(steady_from, "time", "steady_from", "non-negative"),
        _opt(steady_radius, "length", "steady_radius"),
        _opt(steady_force, "force", "steady_force"),
        _opt(interfacial_share, "dimensionless", "interfacial_share", "non-negative"),
        friction_args(interfacial_stress, interfacial_log_slope, interfacial_reference_velocity),
        _opt(velocity, "velocity", "velocity"),
    )
    fixed = {
        k: v
        for k, v in (
            ("steady_from_s", _opt(steady_from, "time", "steady_from", "non-negative")),
            ("steady_radius_m", _opt(steady_radius, "length", "steady_radius")),
            ("steady_force_n", _opt(steady_force, "force", "steady_force")),
        )
        if v is not None
    }
    return FitResult._from_native(d, fixed)


# ---- model fits ---------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class CampaignRun:
    """One run of a campaign (:func:`fit_campaign`): a data :class:`Series` (or a
    data file path, read with default columns), its ``kind`` —
    ``"indentation"`` (static, first contact at t = 0, MODEL.md §5) or
    ``"sliding"`` (a static hold of ``static_time``, then sliding at
    ``velocity``, §8) — and its normal ``load``. Quantities are SI floats or
    strings with units.

    ``use_force`` (sliding runs): also fit the friction force of this run with the
    campaign's free prefactor (default: the campaign's ``fit_force``). ``name``
    labels the run in reports (default: the series' file or name). The time of a
    sliding series is its sliding time t_sli, or the total time t_tot when its
    time column starts with ``t_tot`` (``Series(..., total_time=True)``).

    ``CampaignRun.indentation(data, load=…)`` and
    ``CampaignRun.sliding(data, load=…, velocity=…, static_time=…)`` spell the two
    kinds.
    """

    data: Union[Series, PathLike]
    kind: str
    load: Quantity
    velocity: Optional[Quantity] = None
    static_time: Optional[Quantity] = None
    use_force: Optional[bool] = None
    name: Optional[str] = None

    @classmethod
    def indentation(cls, data: Union[Series, PathLike], *, load: Quantity, name: Optional[str] = None) -> "CampaignRun":
        """An indentation run (first contact at t = 0)."""
        return cls(data, "indentation", load, name=name)

    @classmethod
    def sliding(
        cls,
        data: Union[Series, PathLike],
        *,
        load: Quantity,
        velocity: Quantity,
        static_time: Quantity,
        use_force: Optional[bool] = None,
        name: Optional[str] = None,
    ) -> "CampaignRun":
        """A static-then-slide run."""
        return cls(data, "sliding", load, velocity, static_time, use_force, name)

    def _native(self, fit_force: bool) -> Dict[str, Any]:
        kind = self.kind.strip().lower() if isinstance(self.kind, str) else self.kind
        if kind not in ("indentation", "sliding"):
            raise InvalidInputError(f"kind: expected 'indentation' or 'sliding', got {self.kind!r}")
        use_force = None if self.use_force is None else _flag(self.use_force, "use_force")
        if isinstance(self.data, Series):
            series = self.data
        else:
            wants_force = kind == "sliding" and (use_force if use_force is not None else fit_force)
            series = read_series(_path(self.data, "data"), need_force=bool(wants_force))
        d: Dict[str, Any] = {
            "name": self.name if self.name is not None else series.file,
            "series": series._native(),
            "load_n": quantity(self.load, "force", "load"),
            "kind": kind,
            "use_force": use_force,
        }
        if kind == "sliding":
            if self.velocity is None or self.static_time is None:
                raise InvalidInputError(f"run {d['name']}: a sliding run needs velocity and static_time")
            d["velocity_m_per_s"] = quantity(self.velocity, "velocity", "velocity")
            d["static_time_s"] = quantity(self.static_time, "time", "static_time", "non-negative")
            if use_force and series.ft is None:
                raise InvalidInputError(f"run {d['name']}: use_force needs a friction force (ft) in the series")
        return d


def _model_fit(
    file: Optional[str],
    runs: List[Dict[str, Any]],
    *,
    fit_force: bool,
    fit_edge_band: bool,
    thickness: Any,
    radius: Any,
    start_modulus: Any,
    start_mobility: Any,
    config: Optional[dict],
    edge_band: Optional[float],
    fit_interfacial: bool = False,
    friction: Any = None,
    models: Sequence[ModelArg] = ("numerical",),
) -> Any:
    """The native model fit (a campaign of the file's runs, then ``runs``): with one
    model its :class:`FitReport`, with several a :class:`ModelComparison`."""
    for m in models:
        if not isinstance(m, (str, ModelSpec)):
            raise InvalidInputError(f"model: expected a name or a model object, got {type(m).__name__}")
    return _native.fit_campaign(
        None if file is None else (file, _campaign_json(file)),
        runs,
        fit_force,
        fit_edge_band,
        _opt(thickness, "length", "thickness"),
        _opt(radius, "length", "radius"),
        _opt(start_modulus, "pressure", "start_modulus"),
        _opt(start_mobility, "mobility", "start_mobility"),
        config,
        edge_band,
        fit_interfacial,
        friction,
        list(models),
    )


def _campaign_json(path: str) -> str:
    """The JSON of a campaign file's TOML, for the library's schema; an unreadable
    file or a TOML syntax error is a :class:`DataFileError` naming it (and the line)."""
    try:
        return toml_json(path, None, pathlib.Path(path), lambda message, line: DataFileError(message, file=path, line=line))
    except FileNotFoundError:
        raise DataFileError(f"{path}: no such file", file=path) from None
    except OSError as e:
        raise DataFileError(f"{path}: cannot read: {e.strerror or e}", file=path) from None


def fit_sliding(
    t: Any = None,
    a: Any = None,
    ft: Any = None,
    *,
    load: Quantity,
    velocity: Quantity,
    static_time: Quantity,
    radius: Quantity = "25.9mm",
    thickness: Quantity = "1.5um",
    start_modulus: Optional[Quantity] = None,
    start_mobility: Optional[Quantity] = None,
    fit_force: bool = False,
    fit_edge_band: bool = False,
    edge_band: Optional[float] = None,
    edge_scope: Optional[str] = None,
    harmonics: Optional[int] = None,
    config: Optional[NumericalConfig] = None,
    total_time: bool = False,
    file: Optional[PathLike] = None,
    name: Optional[str] = None,
    time_column: Optional[str] = None,
    time_unit: Optional[str] = None,
    radius_column: Optional[str] = None,
    radius_unit: Optional[str] = None,
    force_column: Optional[str] = None,
    force_unit: Optional[str] = None,
    fit_interfacial: bool = False,
    interfacial_stress: Optional[Quantity] = None,
    interfacial_log_slope: Optional[Quantity] = None,
    interfacial_reference_velocity: Optional[Quantity] = None,
    friction_prefactor: Optional[Quantity] = None,
    model: ModelArg = "numerical",
) -> FitResult:
    """Fit the film's E and κ to one static-then-slide run with the numerical
    model — ``poroslide fit sliding``. ``model="free"`` simulates the run with
    the free contact line instead (MODEL.md §10, the CLI's ``--model free``;
    0.2–1 s per model run at high Pe0, so such a fit takes seconds to minutes);
    "approx", "circular" or a model object (:data:`ModelArg`) other models.
    Several models compared on the same data: :func:`compare_fits`.

    With ``fit_force=True`` and ``fit_interfacial=True`` also the interfacial
    shear stress ``interfacial_stress`` τ_0 of ``Ft = c · Ft_poro + A τ_i(v)``
    (MODEL.md §11; extra ``correlation_c_tau_0`` and ``interfacial_share``);
    the run must contain the sliding transient (a steady-state record raises
    :class:`NotIdentifiableError`). ``interfacial_stress`` and the other
    friction-law arguments (:func:`friction_args`) are the fixed values, or with
    ``fit_interfacial`` the starting values.

    The run (MODEL.md §8: a static hold of ``static_time``, then sliding at
    ``velocity`` under ``load``) is simulated with the SI's non-circular model
    (§7) and fitted to a(t) by Levenberg–Marquardt in two passes (residuals
    weighted by 1 % of the data's scale, then by the first pass's rms). Fitted:
    the oedometric ``modulus`` E (Pa) and the ``mobility`` κ (m⁴/(N·s)); with
    ``fit_edge_band=True`` also the ``edge_band`` w̄ (start: ``edge_band``,
    default 0.01); with ``fit_force=True`` also Ft(t) with a free
    ``friction_prefactor`` c of the friction law P28. Derived: ``a0`` and ``tau``
    at this load (§2).

    Data: arrays ``t`` (sliding time t_sli, s — negative during the hold — or the
    total time with ``total_time=True``), ``a`` (m) and ``ft`` (N, for
    ``fit_force``), a :class:`Series`, or ``file=`` with the CLI's column options.
    ``radius`` R (default 25.9 mm) and ``thickness`` e0 (1.5 µm) are held fixed;
    ``start_modulus``/``start_mobility`` default to the PDMA film's. The
    numerical model: the CLI's ``edge_band``, ``edge_scope``, ``harmonics`` (N
    harmonics and 6(N+1) collocation points), or a :class:`NumericalConfig`.

    Runs with the GIL released; Ctrl-C stops it within about one run simulation
    (``KeyboardInterrupt``). Raises :class:`ConvergenceError` where the model
    fails at the parameters the optimizer asks for (``state`` says where).
    """
    ff = _flag(fit_force, "fit_force")
    fe = _flag(fit_edge_band, "fit_edge_band")
    fi = _flag(fit_interfacial, "fit_interfacial")
    if fi and not ff:
        raise InvalidInputError("fit_interfacial: needs fit_force=True (the interfacial stress is fitted to Ft)")
    fr = friction_args(interfacial_stress, interfacial_log_slope, interfacial_reference_velocity, friction_prefactor)
    if fr is not None and fr[2] is not None:
        raise InvalidInputError("interfacial_log_slope: one sliding run has one velocity; fit beta with fit_campaign")
    columns = _column_options(locals())
    series = _series(t, a, ft, file, columns, need_force=ff, name=name, total_time=_flag(total_time, "total_time"))
    if ff and series.ft is None:
        raise InvalidInputError("fit_force: needs the friction force ft")
    run = CampaignRun.sliding(series, load=load, velocity=velocity, static_time=static_time, use_force=ff)
    cfg, band = _solver(config, edge_band, edge_scope, harmonics)
    native_run = run._native(ff)
    d = _model_fit(
        None,
        [native_run],
        fit_force=ff,
        fit_edge_band=fe,
        thickness=thickness,
        radius=radius,
        start_modulus=start_modulus,
        start_mobility=start_mobility,
        config=cfg,
        edge_band=band,
        fit_interfacial=fi,
        friction=fr,
        models=(model,),
    )
    fixed = {
        "thickness_m": quantity(thickness, "length", "thickness"),
        "probe_radius_m": quantity(radius, "length", "radius"),
        "load_n": native_run["load_n"],
        "velocity_m_per_s": native_run["velocity_m_per_s"],
        "static_time_s": native_run["static_time_s"],
    }
    if not fe:
        fixed["edge_band"] = band if band is not None else (cfg or NumericalConfig()._dict())["edge_band"]
    return FitResult._from_native(d, fixed)


def fit_campaign(
    file: Optional[PathLike] = None,
    runs: Iterable[CampaignRun] = (),
    *,
    fit_edge_band: bool = False,
    fit_force: bool = False,
    thickness: Optional[Quantity] = None,
    radius: Optional[Quantity] = None,
    start_modulus: Optional[Quantity] = None,
    start_mobility: Optional[Quantity] = None,
    edge_band: Optional[float] = None,
    edge_scope: Optional[str] = None,
    harmonics: Optional[int] = None,
    config: Optional[NumericalConfig] = None,
    fit_interfacial: bool = False,
    interfacial_stress: Optional[Quantity] = None,
    interfacial_log_slope: Optional[Quantity] = None,
    interfacial_reference_velocity: Optional[Quantity] = None,
    friction_prefactor: Optional[Quantity] = None,
    model: ModelArg = "numerical",
) -> FitResult:
    """Fit one set of film parameters to every run of a campaign —
    ``poroslide fit campaign``; ``model="free"`` simulates the sliding runs with
    the free contact line (MODEL.md §10, the CLI's ``--model free``), "approx",
    "circular" or a model object (:data:`ModelArg`) other models. Several models
    compared on the same data: :func:`compare_fits`.

    ``fit_interfacial=True`` (with force data) also fits the interfacial stress
    τ_0 of MODEL.md §11 and, with force data at two velocities or more and no
    ``interfacial_log_slope``, its slope β against ln v — the CLI's
    ``--fit-interfacial``; the friction-law arguments (:func:`friction_args`)
    are fixed or starting values.

    ``file``: a campaign TOML file, read by the CLI's own schema (film
    ``thickness``, probe ``radius``, ``start_modulus``, ``start_mobility``,
    ``fit_edge_band``, ``fit_force``, ``edge_band`` and one ``[[run]]`` table
    per data file, relative to the file; see ``examples/campaign/``), and/or
    ``runs``: :class:`CampaignRun` objects, fitted after the file's runs.

    Indentation runs follow the closed-form law (MODEL.md §5), sliding runs the
    numerical model (§7) under the static-then-slide protocol (§8). Fitted: the
    ``modulus`` E and ``mobility`` κ, with ``fit_edge_band`` the ``edge_band``
    w̄, with ``fit_force`` (for sliding runs with force data) one
    ``friction_prefactor`` shared by all; derived: ``a0`` and ``tau`` at the
    first run's load. The starting values come from an indentation run's own fit
    if there is one, else the PDMA film, unless given.

    Options given here override the file's (``fit_edge_band`` and ``fit_force``
    as the CLI's flags: they switch on, never off); without a file the defaults
    are the CLI's (e0 = 1.5 µm, R = 25.9 mm). ``config`` replaces the numerical
    configuration (the file's ``edge_band`` included); ``edge_band`` sets just
    the band; ``edge_scope``/``harmonics`` as the CLI's solver options.

    Runs with the GIL released; Ctrl-C stops it within about one run simulation.
    Raises :class:`DataFileError` for an unusable campaign or data file (with the
    TOML line of a syntax error), :class:`ConvergenceError` where the model fails.
    """
    options = dict(locals())
    d, fixed = _campaign((options.pop("model"),), options)
    return FitResult._from_native(d, fixed)


def _campaign(models: Sequence[ModelArg], o: Dict[str, Any]) -> Tuple[Any, Dict[str, Any]]:
    """A campaign fit of ``models`` with the other arguments ``o`` of
    :func:`fit_campaign`, each given (its signature is the one list of them,
    :func:`compare_fits` binds to it): the native result (a :class:`FitReport`, or
    a :class:`ModelComparison` of several models) and the fixed inputs it was
    fitted with."""
    ff = _flag(o["fit_force"], "fit_force")
    fe = _flag(o["fit_edge_band"], "fit_edge_band")
    file, thickness, radius = o["file"], o["thickness"], o["radius"]
    path = None if file is None else _path(file)
    runs = list(o["runs"])
    for r in runs:
        if not isinstance(r, CampaignRun):
            raise InvalidInputError(f"runs: expected poroslide.CampaignRun objects, got {type(r).__name__}")
    if path is None and not runs:
        raise InvalidInputError("no runs: give a campaign file or CampaignRun objects")
    cfg, band = _solver(o["config"], o["edge_band"], o["edge_scope"], o["harmonics"])
    native_runs = [r._native(ff) for r in runs]
    d = _model_fit(
        path,
        native_runs,
        fit_force=ff,
        fit_edge_band=fe,
        thickness=thickness,
        radius=radius,
        start_modulus=o["start_modulus"],
        start_mobility=o["start_mobility"],
        config=cfg,
        edge_band=band,
        fit_interfacial=_flag(o["fit_interfacial"], "fit_interfacial"),
        friction=friction_args(
            o["interfacial_stress"],
            o["interfacial_log_slope"],
            o["interfacial_reference_velocity"],
            o["friction_prefactor"],
        ),
        models=models,
    )
    fixed: Dict[str, Any] = {}
    if path is not None:
        fixed["campaign_file"] = path
    for key, value, kind in (("thickness_m", thickness, "length"), ("probe_radius_m", radius, "length")):
        if value is not None:
            fixed[key] = quantity(value, kind, key)
    fixed["runs"] = [
        {k: v for k, v in r.items() if k in ("name", "kind", "load_n", "velocity_m_per_s", "static_time_s")}
        for r in native_runs
    ]
    return d, fixed
