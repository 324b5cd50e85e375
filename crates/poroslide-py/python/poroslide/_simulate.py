"""Simulations (MODEL.md §2–§8): ``describe``, ``indent``, ``slide``, ``run`` (protocols
of :class:`Hold`, :class:`Slide` and :class:`LoadStep` segments, or experiment TOML
files) and ``figures`` — the CLI's commands of the same names, with the same numbers
(``field`` and ``stiction_map``: ``_maps``).
"""

from __future__ import annotations

import dataclasses
import os
import pathlib
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import ProtocolReport
from ._results import Result
from ._setup import Contact, ModelArg, ModelSpec, NumericalConfig, Quantity, friction_args, quantity
from ._toml import toml_json
from .errors import InvalidInputError

__all__ = [
    "describe",
    "describe_warnings",
    "indent",
    "slide",
    "run",
    "figures",
    "Hold",
    "Slide",
    "LoadStep",
    "Protocol",
    "IndentResult",
    "ProtocolRun",
    "SlideRun",
    "RunResult",
]

#: the columns of a protocol's time series (``poroslide slide`` CSV header): the
#: fields of the library's Sample, in its serde order
SAMPLE_COLUMNS: Tuple[str, ...] = tuple(_native.fields("sample"))

#: short attribute names of the sample columns
_SAMPLE_ALIASES = {
    "t_sli": "t_sli_s",
    "t_tot": "t_tot_s",
    "a": "a_m",
    "ft": "ft_n",
    "load": "load_n",
    "velocity": "velocity_m_per_s",
}

MODELS = ("auto", "numerical", "free", "circular", "approx")
#: the library's ranges (``poroslide::limits``), the CLI's too
MAX_PECLET = _native.LIMITS["pe0"][1]
MAX_POINTS = _native.LIMITS["points"][1]


# ----------------------------------------------------------------- helpers


def _contact(contact: Optional[Contact], name: str = "contact") -> Contact:
    if contact is None:
        return Contact()
    if not isinstance(contact, Contact):
        raise InvalidInputError(f"{name}: expected a poroslide.Contact, got {type(contact).__name__}")
    return contact


def _config(config: Any) -> Optional[dict]:
    if config is None:
        return None
    if not isinstance(config, NumericalConfig):
        raise InvalidInputError(f"config: expected a poroslide.NumericalConfig, got {type(config).__name__}")
    return config._native()


def _points(points: Any, name: str = "points") -> int:
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)):
        raise InvalidInputError(f"{name}: expected a whole number of points (>= 2), got {points!r}")
    n = int(points)
    if not 2 <= n <= MAX_POINTS:
        raise InvalidInputError(f"{name}: between 2 and {MAX_POINTS} points, got {n}")
    return n


def _model(model: Any) -> Union[str, ModelSpec]:
    """A ``model=`` argument: a model object as it is, a name in lower case."""
    if isinstance(model, ModelSpec):
        return model
    if not isinstance(model, str) or model.lower() not in MODELS:
        raise InvalidInputError(
            f"model: unknown model {model!r}; expected 'auto', 'numerical', 'free', 'circular' or 'approx',"
            " or a model object (poroslide.SIModel, …)"
        )
    return model.lower()


def _pe0(value: Any, name: str = "pe0") -> float:
    p = quantity(value, "dimensionless", name, "non-negative")
    if p > MAX_PECLET:
        raise InvalidInputError(
            f"{name}: Pe0 must be <= {MAX_PECLET} (the model's validated range; "
            f"the paper saw cavitation above 10), got {p}"
        )
    return p


def _number(value: Any, name: str) -> float:
    return quantity(value, "dimensionless", name, "any")


#: the columns of a time series with a friction law (MODEL.md §11), in the CSV order
_SAMPLE_FRICTION_COLUMNS: Tuple[str, ...] = tuple(_native.fields("sample_friction"))
#: The columns a friction law (MODEL.md §11) adds beside ``ft_n``.
FRICTION_COLUMNS: Tuple[str, ...] = tuple(k for k in _SAMPLE_FRICTION_COLUMNS if k not in SAMPLE_COLUMNS)


def _sample_keys(cols: Mapping[str, Any]) -> Tuple[str, ...]:
    """The CSV header: :data:`SAMPLE_COLUMNS`, with the friction-law columns after
    ``ft_n`` when the samples have them."""
    if not all(k in cols for k in FRICTION_COLUMNS):
        return SAMPLE_COLUMNS
    return _SAMPLE_FRICTION_COLUMNS


def _rows(cols: Mapping[str, Any], keys: Sequence[str]) -> List[Dict[str, Any]]:
    """Columns back into the CLI JSON's list of row dicts (Python scalars)."""
    lists = {k: (cols[k].tolist() if isinstance(cols[k], np.ndarray) else list(cols[k])) for k in keys}
    n = len(lists[keys[0]]) if keys else 0
    return [{k: lists[k][i] for k in keys} for i in range(n)]


# ----------------------------------------------------------------- describe


def describe(contact: Optional[Contact] = None, velocity: Optional[Quantity] = None) -> Dict[str, Any]:
    """The scales of a film, probe and load (MODEL.md §2–§3), exactly as
    ``poroslide describe --json``: a dict with ``film`` (its label), ``a0_m``
    (equilibrium contact radius, P13), ``tau_s`` (poroelastic time, P14),
    ``pressure_scale_pa`` (2F/(π a0²)), ``modulus_pa``, ``mobility_m4_per_n_s``,
    ``thickness_m``, ``radius_m``, ``load_n``, ``thickness_over_a0`` and, with a
    ``velocity`` (m/s or a string such as "45um/s", > 0), ``velocity_m_per_s`` and
    ``pe0`` = τ v / a0.

    ``contact`` defaults to the paper's (PDMA film, R = 25.9 mm, F = 200 mN). The
    CLI's warnings (film not thin, Pe0 above the cavitation threshold 10) are in
    :func:`describe_warnings`; also available as ``Contact.describe(velocity)``.

    >>> round(describe(velocity="45um/s")["pe0"], 3)
    6.196
    """
    return _contact(contact)._describe(velocity)[0]


def describe_warnings(contact: Optional[Contact] = None, velocity: Optional[Quantity] = None) -> List[str]:
    """The warnings ``poroslide describe`` prints on stderr for these inputs."""
    return _contact(contact)._describe(velocity)[1]


# ----------------------------------------------------------------- results


class _Report(Result):
    """Shared by the protocol results: ``meta`` holds the native
    :class:`ProtocolReport` (``report``) and the warnings the CLI prints; the
    columns are attributes by their name or a short alias (``_aliases``), the
    length is that of the time column ``_time_column``."""

    _aliases: Dict[str, str] = {}
    _time_column = "t_tot_s"

    def __getattr__(self, name: str) -> Any:
        data = self.__dict__.get("data")
        key = self._aliases.get(name, name)
        if data is not None and key in data:
            return data[key]
        raise AttributeError(f"'{type(self).__name__}' has no attribute '{name}'")

    def __len__(self) -> int:
        return int(np.size(self.data[self._time_column]))

    @property
    def report(self) -> ProtocolReport:
        """The native :class:`ProtocolReport` of the simulation."""
        return self.meta["report"]

    @property
    def model(self) -> str:
        """The contact model that produced it (``numerical``, ``circular``, ``approx``)."""
        return self.report.model

    @property
    def transients(self) -> List[Dict[str, Any]]:
        """One summary per sliding segment, with the CLI's JSON keys: ``segment``,
        ``pe0``, ``initial_radius_m``, ``steady_radius_m``, ``kind`` ("overshoot":
        a friction peak, "undershoot" or "steady"), ``steady_friction_ratio`` (Ft/F),
        ``initial_over_steady_friction`` and ``relaxation_time_s`` (τ a_s²/a0², P34)."""
        return self.report.transients

    @property
    def stats(self) -> Dict[str, int]:
        """Integration counters (``rhs_evaluations``, ``closed_form_samples``,
        ``integrated_samples``, ``quadrature_panels``: panels of the relaxation
        quadrature, 0 where Runge–Kutta integrated)."""
        return self.report.stats

    def to_report(self) -> Dict[str, Any]:
        """The CLI's ``--json`` document: ``model``, ``protocol`` (film, probe, load,
        initial radius, segments), ``scales`` (a0, τ, …), ``samples`` (a list of row
        dicts), ``transients``, ``warnings``, ``stats`` — plain Python values."""
        return self.report.to_dict()


def _meta(report: ProtocolReport, warnings: Sequence[str]) -> Dict[str, Any]:
    return {"report": report, "warnings": list(warnings)}


class ProtocolRun(_Report):
    """The time series of one protocol (MODEL.md §8) and its summary.

    ``data`` holds the columns of the CLI's CSV (numpy arrays): ``t_sli_s``
    (sliding time, negative before sliding starts), ``t_tot_s`` (total contact
    time), ``a_m`` (contact radius), ``abar`` (a/a0 of the current load), ``ft_n``
    (friction, N; scaling law P28/P36 with an unknown prefactor), ``ft_over_f``,
    ``pe0``, ``zeta`` (shape ratio, 1 = circle), ``lift`` and ``elastic_load``
    (normalized by 2F/π), ``segment`` (index, integers), ``load_n``,
    ``velocity_m_per_s``. Short attribute names: ``t_sli``, ``t_tot``, ``a``,
    ``ft``, ``load``, ``velocity``; the others by their column name.

    ``warnings``: where the inputs leave the model's assumptions (what the CLI
    prints on stderr); ``transients``, ``model``, ``stats``; ``report`` the
    native :class:`ProtocolReport`; ``to_report()`` the CLI's ``--json``
    document; ``to_pandas()`` the CSV as a DataFrame.
    """

    columns = SAMPLE_COLUMNS
    _aliases = _SAMPLE_ALIASES

    def _columns(self) -> tuple:
        return _sample_keys(self.data)

    t_sli: np.ndarray
    t_tot: np.ndarray
    a: np.ndarray
    ft: np.ndarray

    @property
    def warnings(self) -> List[str]:
        """The warnings the CLI prints on stderr (without its ``warning:`` prefix)."""
        return list(self.meta["warnings"])


class SlideRun(ProtocolRun):
    """The paper's experiment, a static hold then sliding (MODEL.md §5–§8): the
    time series of :class:`ProtocolRun` with ``t_sli`` on the exact uniform grid
    from 0 to the sliding duration and ``t_tot = t_sli + t_sta`` (with
    ``initial_radius``, the equivalent static time), plus ``summary``.

    ``summary`` (a dict) describes the transient: the CLI's transient keys
    (``kind``: "overshoot" = a static friction peak, "undershoot", or "steady";
    ``pe0``, ``initial_radius_m``, ``steady_radius_m``, ``steady_friction_ratio``,
    ``initial_over_steady_friction``, ``relaxation_time_s``, ``segment``) and
    ``initial_over_steady_radius`` (a_ini/a_s), ``steady_friction_n``, ``peak``
    (bool), ``static_time_s`` (t_sta or the equivalent static time),
    ``equivalent_static_time`` (bool: from ``initial_radius``), ``model``.
    """

    @property
    def summary(self) -> Dict[str, Any]:
        """The sliding transient (see the class docstring)."""
        t = dict(self.transients[0])
        load = float(self.data["load_n"][0]) if len(self) else float("nan")
        t["initial_over_steady_radius"] = t["initial_radius_m"] / t["steady_radius_m"]
        t["steady_friction_n"] = t["steady_friction_ratio"] * load
        t["peak"] = t["kind"] == "overshoot"
        t["static_time_s"] = self.meta["static_time_s"]
        t["equivalent_static_time"] = self.meta["equivalent"]
        t["model"] = self.model
        return t

    @property
    def static_time(self) -> float:
        """t_sta (s): the static time, or the equivalent static time of the given
        starting radius (0 for a radius >= a0)."""
        return self.meta["static_time_s"]


class IndentResult(_Report):
    """Static indentation from first contact (MODEL.md §5, law P29/P30), the CLI's
    ``poroslide indent``.

    ``data`` holds its CSV columns: ``t_s`` (time, s), ``a_m`` (contact radius),
    ``abar`` (a/a0), ``elastic_load`` (normalized by 2F/π, = π/2 ā⁴). Attributes
    ``t``, ``a``, ``abar``, ``elastic_load``; ``warnings`` (the setup warnings the
    CLI prints); ``report`` the native :class:`ProtocolReport`; ``to_report()``
    the CLI's ``--json`` document (the whole protocol report, samples with every
    column).
    """

    columns = ("t_s", "a_m", "abar", "elastic_load")
    _aliases = {"t": "t_s", "a": "a_m"}
    _time_column = "t_s"

    t: np.ndarray
    a: np.ndarray
    abar: np.ndarray
    elastic_load: np.ndarray

    @property
    def warnings(self) -> List[str]:
        """The warnings the CLI prints on stderr (film not thin compared to a0)."""
        return list(self.meta["warnings"])


class RunResult(Result):
    """The runs of :func:`run`: a mapping from run name to :class:`ProtocolRun`, in
    the file's order (``result["fast"]``, ``result[0]``, ``result.runs``, iteration
    over names, ``len``). ``title`` (or None), ``warnings`` (each prefixed
    ``run 'name': `` as the CLI prints them), ``to_report()`` (the CLI's
    ``run --json`` document) and ``to_pandas()`` (its CSV: a ``run`` column, then
    the sample columns).
    """

    def __init__(self, title: Optional[str], runs: Dict[str, ProtocolRun], meta: Optional[Dict[str, Any]] = None):
        super().__init__({"title": title, "runs": dict(runs)}, meta)

    @property
    def title(self) -> Optional[str]:
        return self.data["title"]

    @property
    def runs(self) -> Dict[str, ProtocolRun]:
        return self.data["runs"]

    def __getitem__(self, key: Union[str, int]) -> ProtocolRun:
        if isinstance(key, str):
            return self.runs[key]
        if isinstance(key, (int, np.integer)) and not isinstance(key, bool):
            return list(self.runs.values())[key]
        raise KeyError(key)

    def __iter__(self) -> Iterator[str]:
        return iter(self.runs)

    def __len__(self) -> int:
        return len(self.runs)

    def keys(self):
        return self.runs.keys()

    def values(self):
        return self.runs.values()

    def items(self):
        return self.runs.items()

    @property
    def warnings(self) -> List[str]:
        """Every run's warnings, as the CLI prints them (``run 'name': …``)."""
        return [f"run '{n}': {w}" for n, r in self.runs.items() for w in r.warnings]

    def to_report(self) -> Dict[str, Any]:
        """The CLI's ``run FILE --json`` document: ``title`` and ``runs`` (a list of
        ``{"run": name, "report": …}``)."""
        return {
            "title": self.title,
            "runs": [{"run": n, "report": r.to_report()} for n, r in self.runs.items()],
        }

    def to_pandas(self):
        """The CLI's CSV as a DataFrame: the sample columns, preceded by a ``run``
        column when there are several runs to tell apart."""
        import pandas as pd  # type: ignore[import-untyped,unused-ignore]

        if len(self.runs) == 1:
            return next(iter(self.runs.values())).to_pandas()
        frames = []
        for n, r in self.runs.items():
            f = r.to_pandas()
            f.insert(0, "run", n)
            frames.append(f)
        if not frames:
            return pd.DataFrame(columns=("run",) + SAMPLE_COLUMNS)
        return pd.concat(frames, ignore_index=True)

    def __repr__(self) -> str:
        names = ", ".join(repr(n) for n in self.runs)
        return f"RunResult(title={self.title!r}, runs=[{names}])"


# ----------------------------------------------------------------- indent


def indent(
    contact: Optional[Contact] = None,
    *,
    duration: Quantity = "60s",
    points: int = 301,
    initial_radius: Optional[Quantity] = None,
) -> IndentResult:
    """Static indentation (MODEL.md §5): the contact radius a(t) under the
    indentation law P29, ā⁴(1 + 2ā dā/dt̄) = 1, from first contact (P30:
    t̄ = artanh(ā²) − ā²) or from ``initial_radius`` — the CLI's ``poroslide indent``.

    - ``contact``: film, probe and load (default the paper's);
    - ``duration``: s or a string with a unit (> 0, default "60s");
    - ``points``: samples, both ends included (>= 2, default 301), uniform in t;
    - ``initial_radius``: m or a string (>= 0, default 0: first contact).

    Returns an :class:`IndentResult` (``t``, ``a``, ``abar``, ``elastic_load``).

    >>> r = indent(duration="19s", points=3)
    >>> round(float(r.abar[-1]), 4)
    0.9804
    """
    c = _contact(contact)
    d = quantity(duration, "time", "duration")
    n = _points(points)
    a_i = None if initial_radius is None else quantity(initial_radius, "length", "initial_radius", "non-negative")
    report = _native.indent(c._args(), d, n, a_i)
    cols = report.columns
    data = {"t_s": cols["t_tot_s"], "a_m": cols["a_m"], "abar": cols["abar"], "elastic_load": cols["elastic_load"]}
    return IndentResult(data, _meta(report, c.warnings()))


# ----------------------------------------------------------------- slide


def slide(
    contact: Optional[Contact] = None,
    *,
    velocity: Quantity = "10um/s",
    static_time: Optional[Quantity] = None,
    initial_radius: Optional[Quantity] = None,
    duration: Quantity = "60s",
    points: int = 301,
    model: ModelArg = "auto",
    steady_radius: Optional[Quantity] = None,
    config: Optional[NumericalConfig] = None,
    interfacial_stress: Optional[Quantity] = None,
    interfacial_log_slope: Optional[Quantity] = None,
    interfacial_reference_velocity: Optional[Quantity] = None,
    friction_prefactor: Optional[Quantity] = None,
) -> SlideRun:
    """The paper's experiment (MODEL.md §8): a static hold of ``static_time``, then
    sliding at ``velocity`` for ``duration`` — the CLI's ``poroslide slide``, with
    the same numbers.

    - ``contact``: film, probe and load (default the paper's: PDMA, 25.9 mm, 200 mN);
    - ``velocity``: sliding velocity v, m/s or a string ("45um/s"; > 0, default
      "10um/s"); Pe0 = τ v / a0 (§3);
    - ``static_time``: t_sta, s (>= 0): indentation from first contact before
      sliding; with neither it nor ``initial_radius``, sliding starts at first
      contact (a = 0), and ``warnings`` says so;
    - ``initial_radius``: instead of ``static_time``, slide at once from this
      radius (m, > 0); ``t_tot`` then counts the equivalent static time (P30);
    - ``duration``: sliding duration, s (> 0, default "60s");
    - ``points``: samples over the sliding, both ends included (>= 2, default 301);
    - ``model``: "auto" (default) or "numerical" — the SI's non-circular model
      (§7); "free" — the free contact line (§10: no failure domain, but ~10 s per
      transient at high Pe0; edge band and scope from ``config``); "circular" —
      the indentation law (§5, valid for Pe0 <= 1);
      "approx" — the approximate law P34 (§6) relaxing to ``steady_radius`` (m, e.g.
      a measured "128um") or, by default, to the numerical model's a_s; or a
      model object (:class:`SIModel`, :class:`FreeModel`, …, see :data:`ModelArg`)
      with its own settings;
    - ``config``: the numerical model's knobs (:class:`NumericalConfig`);
    - ``interfacial_stress``, ``interfacial_log_slope``, ``interfacial_reference_velocity``,
      ``friction_prefactor``: the friction law of MODEL.md §11,
      ``Ft = c · Ft_poro + A τ_i(v)``, ``τ_i = τ_0 + β ln(v/v_ref)`` (see
      :func:`friction_args`); with any of them the samples gain ``ft_poro_n`` and
      ``ft_interfacial_n`` beside ``ft_n``;

    Returns a :class:`SlideRun`: ``t_sli``, ``t_tot``, ``a``, ``ft`` and every CSV
    column, ``summary`` (overshoot or undershoot, a_ini/a_s, steady a_s and Ft, …)
    and ``warnings``. Raises :class:`InvalidInputError` (bad argument, named),
    :class:`NoAdmissibleShapeError` (the shape family has no admissible member at
    that state: try ``NumericalConfig(edge_scope="axis")`` or ``model="approx"``) or
    :class:`ConvergenceError`.

    >>> r = slide(velocity="45um/s", static_time="51.9s", points=31)
    >>> r.summary["kind"], float(r.t_sli[-1]), round(float(r.t_tot[0]), 1)
    ('overshoot', 60.0, 51.9)
    """
    c = _contact(contact)
    v = quantity(velocity, "velocity", "velocity")
    if static_time is not None and initial_radius is not None:
        raise InvalidInputError("static_time, initial_radius: give one or the other, not both")
    t = None if static_time is None else quantity(static_time, "time", "static_time", "non-negative")
    a_i = None if initial_radius is None else quantity(initial_radius, "length", "initial_radius")
    d = quantity(duration, "time", "duration")
    n = _points(points)
    m = _model(model)
    a_s = None if steady_radius is None else quantity(steady_radius, "length", "steady_radius")
    if a_s is not None and m != "approx":
        raise InvalidInputError(f"steady_radius: only used by model='approx', not model={m!r}")
    fr = friction_args(interfacial_stress, interfacial_log_slope, interfacial_reference_velocity, friction_prefactor)
    native = _native.slide(c._args(), v, t, a_i, d, n, m, a_s, _config(config), fr)
    report = native["report"]
    notes = report.warnings
    if t is None and a_i is None:
        # as the CLI says: a = 0 at the start is a choice the caller did not make
        notes.append(
            "start: no static time or initial radius given, so sliding starts at first contact (t_sta = 0, a = 0 at t = 0)"
        )
    meta = _meta(report, notes)
    meta["static_time_s"] = native["static_time_s"]
    meta["equivalent"] = native["equivalent"]
    meta["initial_radius_m"] = native["initial_radius_m"]
    return SlideRun(report.columns, meta)


# ----------------------------------------------------------------- protocols


def _opt(value: Optional[Quantity]) -> Optional[float]:
    return None if value is None else float(value)


@dataclasses.dataclass(frozen=True)
class Hold:
    """A static hold (v = 0) of ``duration`` (s or a string, > 0), with an
    optional new normal ``load`` (N or a string, > 0) from its start on
    (MODEL.md §8). Attributes in SI."""

    duration: Quantity
    load: Optional[Quantity] = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "duration", quantity(self.duration, "time", "Hold.duration"))
        object.__setattr__(self, "load", None if self.load is None else quantity(self.load, "force", "Hold.load"))

    def _native(self) -> Tuple[str, float, float, Optional[float]]:
        return ("hold", float(self.duration), 0.0, _opt(self.load))


@dataclasses.dataclass(frozen=True)
class Slide:
    """Sliding at constant ``velocity`` (m/s or a string, > 0) for ``duration``
    (s or a string, > 0), with an optional new normal ``load`` (N) from its start on
    (MODEL.md §8). Attributes in SI."""

    duration: Quantity
    velocity: Quantity
    load: Optional[Quantity] = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "duration", quantity(self.duration, "time", "Slide.duration"))
        object.__setattr__(self, "velocity", quantity(self.velocity, "velocity", "Slide.velocity"))
        object.__setattr__(self, "load", None if self.load is None else quantity(self.load, "force", "Slide.load"))

    def _native(self) -> Tuple[str, float, float, Optional[float]]:
        return ("slide", float(self.duration), float(self.velocity), _opt(self.load))


@dataclasses.dataclass(frozen=True)
class LoadStep:
    """An instantaneous change of the normal load to ``load`` (N or a string,
    > 0; MODEL.md §8, "general protocols": the radius is continuous, ā jumps with
    a0(F))."""

    load: Quantity

    def __post_init__(self) -> None:
        object.__setattr__(self, "load", quantity(self.load, "force", "LoadStep.load"))

    def _native(self) -> Tuple[str, float, float, Optional[float]]:
        return ("load", 0.0, 0.0, float(self.load))


Segment = Union[Hold, Slide, LoadStep]


@dataclasses.dataclass(frozen=True)
class Protocol:
    """A sequence of segments (:class:`Hold`, :class:`Slide`, :class:`LoadStep`)
    applied to one ``contact`` (default the paper's) from ``initial_radius`` (m or a
    string, >= 0; default 0 = first contact) — MODEL.md §8. Run it with :func:`run`.

    >>> p = Protocol([Hold("20s"), Slide("60s", "45um/s"), LoadStep("300mN"), Slide("30s", "45um/s")])
    >>> p.duration
    110.0
    """

    segments: Tuple[Segment, ...]
    contact: Contact = dataclasses.field(default_factory=Contact)
    initial_radius: Quantity = 0.0

    def __post_init__(self) -> None:
        segs = self.segments
        if isinstance(segs, (Hold, Slide, LoadStep)):
            segs = (segs,)
        try:
            segs = tuple(segs)
        except TypeError:
            raise InvalidInputError(
                f"segments: expected a list of Hold, Slide and LoadStep, got {type(self.segments).__name__}"
            ) from None
        for i, s in enumerate(segs):
            if not isinstance(s, (Hold, Slide, LoadStep)):
                raise InvalidInputError(
                    f"segments[{i}]: expected a Hold, Slide or LoadStep, got {type(s).__name__}"
                )
        if not any(isinstance(s, (Hold, Slide)) for s in segs):
            raise InvalidInputError("segments: the protocol needs at least one Hold or Slide")
        object.__setattr__(self, "segments", segs)
        object.__setattr__(self, "contact", _contact(self.contact))
        object.__setattr__(
            self, "initial_radius", quantity(self.initial_radius, "length", "initial_radius", "non-negative")
        )

    @property
    def duration(self) -> float:
        """Total duration, s."""
        return sum(float(s.duration) for s in self.segments if not isinstance(s, LoadStep))

    def _native(self, name: str):
        return (name, self.contact._args(), float(self.initial_radius), [s._native() for s in self.segments])


def _looks_like_toml(text: str) -> bool:
    """TOML text rather than a path: a newline, or ``=``/``[`` in a string that
    names no existing file."""
    if "\n" in text:
        return True
    return ("=" in text or "[" in text) and not os.path.isfile(text)


def run(
    protocol: Any = None,
    *,
    toml: Optional[str] = None,
    contact: Optional[Contact] = None,
    initial_radius: Optional[Quantity] = None,
    points: Optional[int] = None,
    model: Optional[ModelArg] = None,
    steady_radius: Optional[Quantity] = None,
    config: Optional[NumericalConfig] = None,
    interfacial_stress: Optional[Quantity] = None,
    interfacial_log_slope: Optional[Quantity] = None,
    interfacial_reference_velocity: Optional[Quantity] = None,
    friction_prefactor: Optional[Quantity] = None,
) -> RunResult:
    """Run protocols of holds, slides and load changes (MODEL.md §8) — the CLI's
    ``poroslide run``, with the same numbers.

    ``protocol`` is one of:

    - a :class:`Protocol`, or a list of segments (:class:`Hold`, :class:`Slide`,
      :class:`LoadStep`; then ``contact`` and ``initial_radius`` apply) — one run
      named "run";
    - a dict ``{name: Protocol or list of segments}`` — several named runs;
    - an experiment file: a ``pathlib.Path`` or a ``str`` path (the CLI's TOML
      schema, see ``examples/``), or its TOML text (``toml="..."``, or a ``str``
      holding a newline, or ``=`` and naming no file).

    - ``points``: samples per run, uniform over the whole protocol, both ends
      included (>= 2; default the file's ``points``, else 301);
    - ``model``: "auto" (default, or the file's ``model``), "numerical",
      "circular" or "approx", or a model object (as in :func:`slide`); ``steady_radius`` (m) for
      "approx" (default the file's, else the numerical model's a_s);
    - ``config``: the numerical model's knobs (:class:`NumericalConfig`);
    - the friction-law arguments as for :func:`slide` (MODEL.md §11); an
      experiment file's keys of the same names apply unless given here.

    Returns a :class:`RunResult` (run name → :class:`ProtocolRun`). Errors in a
    file raise :class:`InvalidInputError` naming the file, line and key.

    >>> r = run([Hold("20s"), Slide("60s", "45um/s")], points=41)
    >>> r["run"].transients[0]["kind"]
    'overshoot'
    """
    cfg = _config(config)
    fr = friction_args(interfacial_stress, interfacial_log_slope, interfacial_reference_velocity, friction_prefactor)
    m = None if model is None else _model(model)
    n = None if points is None else _points(points)
    a_s = None if steady_radius is None else quantity(steady_radius, "length", "steady_radius")
    if toml is not None:
        if protocol is not None:
            raise InvalidInputError("give a protocol or toml=, not both")
        if not isinstance(toml, str):
            raise InvalidInputError(f"toml: expected the text of an experiment file, got {type(toml).__name__}")
        return _experiment(None, toml, n, m, a_s, (cfg, fr), contact, initial_radius)
    if isinstance(protocol, (str, os.PathLike)) and not isinstance(protocol, (Protocol,)):
        if isinstance(protocol, str) and _looks_like_toml(protocol):
            return _experiment(None, protocol, n, m, a_s, (cfg, fr), contact, initial_radius)
        path = pathlib.Path(protocol)
        if not path.is_file():
            raise InvalidInputError(f"protocol: no experiment file '{path}'")
        return _experiment(path, None, n, m, a_s, (cfg, fr), contact, initial_radius)
    if protocol is None:
        raise InvalidInputError("protocol: give a Protocol, a list of segments, a dict of them, or an experiment file")
    if isinstance(protocol, Mapping):
        named = list(protocol.items())
        if not named:
            raise InvalidInputError("protocol: the dict of runs is empty")
    else:
        named = [("run", protocol)]
    runs = []
    for name, p in named:
        if not isinstance(name, str):
            raise InvalidInputError(f"protocol: run names must be strings, got {name!r}")
        if isinstance(p, Protocol):
            if contact is not None or initial_radius is not None:
                raise InvalidInputError(
                    "contact, initial_radius: only with a list of segments (a Protocol has its own)"
                )
        else:
            p = Protocol(p, _contact(contact), 0.0 if initial_radius is None else initial_radius)
        runs.append(p._native(name))
    reports = _native.run_protocols(runs, 301 if n is None else n, m or "auto", a_s, cfg, fr)
    return _run_result(None, reports)


def _experiment(path, text, n, m, a_s, cfg_friction, contact, initial_radius) -> RunResult:
    if contact is not None or initial_radius is not None:
        raise InvalidInputError("contact, initial_radius: an experiment file gives its own")
    cfg, fr = cfg_friction
    name = "<toml>" if path is None else str(path)
    try:
        document = toml_json(name, text, path, lambda message, line: InvalidInputError(message))
    except OSError as e:
        raise OSError(f"cannot read '{name}': {e.strerror or e}") from e
    native = _native.run_experiment(name, document, n, m, a_s, cfg, fr)
    return _run_result(native["title"], native["runs"], {"model_choice": native["model"], "points": native["points"]})


def _run_result(title, reports, meta=None) -> RunResult:
    runs: Dict[str, ProtocolRun] = {}
    for name, report in reports:
        runs[name] = ProtocolRun(report.columns, _meta(report, report.warnings))
    return RunResult(title, runs, meta)


# ----------------------------------------------------------------- figures


def figures(
    out_dir: Union[str, os.PathLike] = "figures",
    quick: bool = False,
    data: bool = False,
    dpi: int = 200,
) -> List[pathlib.Path]:
    """Regenerate the model side of the paper's figures (and three more) as PNG + SVG
    with an ``index.md`` of captions, into ``out_dir`` (created if missing) — the
    CLI's ``poroslide figures`` (MODEL.md §9 parameters). ``data=True`` also writes
    the plotted numbers as CSV; ``quick=True`` makes small runs (previews, tests);
    ``dpi`` is the PNG resolution (50 to 600, as ``--dpi``).
    Returns the paths written. Runs with the GIL released.
    """
    if not isinstance(out_dir, (str, os.PathLike)):
        raise InvalidInputError(f"out_dir: expected a path, got {type(out_dir).__name__}")
    for name, flag in (("quick", quick), ("data", data)):
        if not isinstance(flag, (bool, np.bool_)):
            raise InvalidInputError(f"{name}: expected True or False, got {flag!r}")
    if isinstance(dpi, (bool, np.bool_)) or not isinstance(dpi, (int, np.integer)) or not 50 <= dpi <= 600:
        raise InvalidInputError(f"dpi: expected a whole number of dots per inch from 50 to 600, got {dpi!r}")
    paths = _native.make_figures(os.fspath(out_dir), bool(quick), bool(data), int(dpi))
    return [pathlib.Path(p) for p in paths]
