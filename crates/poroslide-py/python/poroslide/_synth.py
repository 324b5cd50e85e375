"""Synthetic data (the CLI's ``poroslide synth …``): model curves of an
indentation, a sliding run or a transient with seeded noise, as :class:`SynthResult`.
"""

from __future__ import annotations

from typing import Any, Dict, Optional

import numpy as np

from . import _native
from ._fit import _opt, _solver
from ._results import Result
from ._series import PathLike, Series, _path
from ._setup import Contact, Film, NumericalConfig, Quantity, friction_args, quantity
from .errors import InvalidInputError

__all__ = ["SynthResult", "synth_indentation", "synth_sliding", "synth_transient"]

# ---- synthetic data --------------------------------------------------------------------------


class SynthResult(Result):
    """Synthetic measurements (the CLI's ``poroslide synth <kind>`` CSV): numpy
    columns under the CSV's headers — ``t_s``, ``a_m`` for an indentation;
    ``t_sli_s``, ``t_tot_s``, ``a_m``, ``ft_n`` for sliding and transient runs —
    and ``truth``, the parameters the data were made from (SI).

    ``series()`` gives a :class:`Series` to fit; ``to_csv(path)`` writes a file
    that the CLI and :func:`read_series` read back to the same numbers;
    ``to_pandas()`` the table.
    """

    @property
    def kind(self) -> str:
        """``indentation``, ``sliding`` or ``transient``."""
        return self.meta["kind"]

    @property
    def truth(self) -> Dict[str, Any]:
        """The model's parameters (SI): e.g. ``a0_m``, ``tau_s``, ``modulus_pa``, ``mobility_m4_per_n_s``."""
        return dict(self.meta["truth"])

    @property
    def settings(self) -> Dict[str, Any]:
        """Sampling and noise: ``duration_s``, ``points``, ``noise_m``, ``force_noise_n``, ``seed``, …"""
        return dict(self.meta["settings"])

    def __getattr__(self, name: str) -> Any:
        data = self.__dict__.get("data")
        if data is not None and name in data:
            return data[name]
        raise AttributeError(f"'SynthResult' has no attribute '{name}'")

    def __len__(self) -> int:
        return int(next(iter(self.data.values())).size)

    @property
    def t(self) -> np.ndarray:
        """The time column: ``t_s`` of an indentation, ``t_sli_s`` of a sliding run."""
        return self.data["t_s"] if "t_s" in self.data else self.data["t_sli_s"]

    @property
    def a(self) -> np.ndarray:
        """Contact radius, m."""
        return self.data["a_m"]

    @property
    def ft(self) -> Optional[np.ndarray]:
        """Friction force, N (None for an indentation)."""
        return self.data.get("ft_n")

    def series(self, name: Optional[str] = None) -> Series:
        """The data as a :class:`Series` (sliding time for sliding runs)."""
        default = f"synth-{self.kind}"
        series = Series(self.t, self.a, self.ft, name=name or default)
        # the header its CSV is read back by (a fit's context records it)
        series.meta["time_column"] = "t_sli_s" if "t_sli_s" in self.data else "t_s"
        return series

    def to_csv(self, path: PathLike) -> None:
        """Write the columns as CSV (``#`` comment lines with the truth, then the
        CSV header and rows; every float written with its shortest exact
        representation, so reading the file back gives the same numbers)."""
        cols = list(self.data)
        with open(_path(path, "path"), "w", encoding="utf-8") as out:
            out.write(f"# poroslide synth {self.kind} (Python {self.meta.get('version', '')})\n")
            out.write("# truth: " + ", ".join(f"{k} = {v!r}" for k, v in self.meta["truth"].items()) + "\n")
            out.write(",".join(cols) + "\n")
            for row in zip(*(self.data[c] for c in cols)):
                out.write(",".join(repr(float(v)) for v in row) + "\n")


def _contact(contact: Optional[Contact], film: Optional[Film], radius: Any, load: Any) -> Contact:
    """The contact of a synth: ``contact=``, or film/radius/load with the CLI's defaults."""
    if contact is not None:
        if film is not None or radius is not None or load is not None:
            raise InvalidInputError("give contact= or film=/radius=/load=, not both")
        if not isinstance(contact, Contact):
            raise InvalidInputError(f"contact: expected a poroslide.Contact, got {type(contact).__name__}")
        return contact
    return Contact(film, "25.9mm" if radius is None else radius, "200mN" if load is None else load)


def _points(points: Any) -> int:
    """A number of samples within the library's range (the CLI's ``--points``)."""
    low, high = _native.LIMITS["points"]
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)):
        raise InvalidInputError(f"points: expected a whole number of points (>= {low}), got {points!r}")
    if not low <= int(points) <= high:
        raise InvalidInputError(f"points: expected {low} to {high} points, got {points}")
    return int(points)


def _seed(seed: Any) -> int:
    """A noise seed (an unsigned 64-bit integer, the CLI's ``--seed``)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) < 2**64:
        raise InvalidInputError(f"seed: expected a whole number from 0 to 2^64 - 1, got {seed!r}")
    return int(seed)


def _synth(kind: str, data: Dict[str, Any], truth: Dict[str, Any], settings: Dict[str, Any]) -> SynthResult:
    """A SynthResult of the native columns (the library's rows, in their serde order:
    the CLI's CSV header)."""
    r = SynthResult.__new__(SynthResult)
    Result.__init__(r, data, {"kind": kind, "truth": truth, "settings": settings, "version": _native.__version__})
    return r


def _friction_truth(fr: Any) -> Dict[str, float]:
    """The friction law's parameters (defaults filled in) for ``truth``; empty
    without a law."""
    if fr is None:
        return {}
    c, t0, beta, v_ref = fr
    return {
        "friction_prefactor": 1.0 if c is None else c,
        "interfacial_stress_pa": 0.0 if t0 is None else t0,
        "interfacial_log_slope_pa": 0.0 if beta is None else beta,
        "interfacial_reference_velocity_m_per_s": 1e-6 if v_ref is None else v_ref,
    }


def synth_indentation(
    contact: Optional[Contact] = None,
    *,
    film: Optional[Film] = None,
    radius: Optional[Quantity] = None,
    load: Optional[Quantity] = None,
    duration: Quantity = "60s",
    points: int = 200,
    time_offset: Quantity = "0s",
    noise: Quantity = "0.5um",
    seed: int = 7,
) -> SynthResult:
    """A synthetic static indentation — ``poroslide synth indentation``.

    a(t) = a0 ā((t − t0)/τ) under the indentation law (MODEL.md §5, P30), sampled
    at t = duration·i/points for i = 1…points, first contact at ``time_offset``
    t0 (a = 0 before), plus white Gaussian noise of standard deviation ``noise``
    (m) from a ChaCha8 generator seeded by ``seed`` (the same seed gives the same
    data everywhere). Columns ``t_s``, ``a_m``.

    The contact: ``contact=`` (a :class:`Contact`), or ``film`` (default the
    PDMA film), ``radius`` (25.9 mm) and ``load`` (200 mN) as the CLI's options;
    ``Film.from_spec`` gives the CLI's film alternatives. ``truth`` holds a0, τ,
    E, κ and t0.
    """
    c = _contact(contact, film, radius, load)
    dur = quantity(duration, "time", "duration")
    n = _points(points)
    t0 = quantity(time_offset, "time", "time_offset", "non-negative")
    sd = quantity(noise, "length", "noise", "non-negative")
    s = _seed(seed)
    data = _native.synth_indentation(*c._args(), dur, n, t0, sd, s)
    truth = {
        "a0_m": c.a0,
        "tau_s": c.tau,
        "modulus_pa": c.film.modulus,
        "mobility_m4_per_n_s": c.film.mobility,
        "time_offset_s": t0,
        "thickness_m": c.film.thickness,
        "probe_radius_m": c.radius,
        "load_n": c.load,
    }
    settings = {"duration_s": dur, "points": n, "noise_m": sd, "seed": s}
    return _synth("indentation", dict(data), truth, settings)


def synth_sliding(
    contact: Optional[Contact] = None,
    *,
    film: Optional[Film] = None,
    radius: Optional[Quantity] = None,
    load: Optional[Quantity] = None,
    velocity: Quantity = "45um/s",
    static_time: Quantity = "5s",
    duration: Quantity = "60s",
    points: int = 200,
    noise: Quantity = "0.5um",
    force_noise: Quantity = "0N",
    seed: int = 7,
    edge_band: Optional[float] = None,
    edge_scope: Optional[str] = None,
    harmonics: Optional[int] = None,
    config: Optional[NumericalConfig] = None,
    interfacial_stress: Optional[Quantity] = None,
    interfacial_log_slope: Optional[Quantity] = None,
    interfacial_reference_velocity: Optional[Quantity] = None,
    friction_prefactor: Optional[Quantity] = None,
) -> SynthResult:
    """A synthetic static-then-slide run with the numerical model —
    ``poroslide synth sliding``.

    The friction-law arguments (:func:`friction_args`, MODEL.md §11) add
    ``A τ_i(v)`` to ``c`` times the poroelastic friction; ``truth`` then records
    them.

    A static hold of ``static_time``, then sliding at ``velocity`` (MODEL.md §8)
    with the SI's non-circular model (§7), sampled at ``points`` uniform sliding
    times from 0 to ``duration`` (both included), plus seeded Gaussian noise:
    ``noise`` (m) on a, ``force_noise`` (N) on Ft. Columns ``t_sli_s``,
    ``t_tot_s``, ``a_m``, ``ft_n`` (friction from P28 with prefactor 1).

    The contact as for :func:`synth_indentation`; the numerical model as the
    CLI's ``edge_band``, ``edge_scope``, ``harmonics`` or a
    :class:`NumericalConfig`. ``truth`` holds E, κ, a0, τ and Pe0.
    """
    c = _contact(contact, film, radius, load)
    v = quantity(velocity, "velocity", "velocity")
    ts = quantity(static_time, "time", "static_time", "non-negative")
    dur = quantity(duration, "time", "duration")
    n = _points(points)
    sd = quantity(noise, "length", "noise", "non-negative")
    fsd = quantity(force_noise, "force", "force_noise", "non-negative")
    s = _seed(seed)
    cfg, band = _solver(config, edge_band, edge_scope, harmonics)
    if band is not None:
        cfg = dict(cfg or NumericalConfig()._dict(), edge_band=band)
        NumericalConfig(**cfg)  # validated as the CLI's --edge-band
    if cfg is not None and cfg == NumericalConfig()._dict():
        cfg = None  # the default model, built once per process
    fr = friction_args(interfacial_stress, interfacial_log_slope, interfacial_reference_velocity, friction_prefactor)
    data = _native.synth_sliding(*c._args(), v, ts, dur, n, sd, fsd, s, cfg, fr)
    truth = {
        "modulus_pa": c.film.modulus,
        "mobility_m4_per_n_s": c.film.mobility,
        "a0_m": c.a0,
        "tau_s": c.tau,
        "pe0": c.peclet(v),
        "thickness_m": c.film.thickness,
        "probe_radius_m": c.radius,
        "load_n": c.load,
        "velocity_m_per_s": v,
        "static_time_s": ts,
    }
    truth.update(_friction_truth(fr))
    settings = {"duration_s": dur, "points": n, "noise_m": sd, "force_noise_n": fsd, "seed": s, "config": cfg}
    return _synth("sliding", dict(data), truth, settings)


def synth_transient(
    *,
    steady_radius: Quantity = "128um",
    relaxation_time: Quantity = "7s",
    initial_radius: Quantity = "110um",
    steady_force: Quantity = "30mN",
    duration: Quantity = "40s",
    points: int = 200,
    noise: Quantity = "0.5um",
    force_noise: Quantity = "0N",
    seed: int = 7,
    velocity: Optional[Quantity] = None,
    interfacial_stress: Optional[Quantity] = None,
    interfacial_log_slope: Optional[Quantity] = None,
    interfacial_reference_velocity: Optional[Quantity] = None,
    friction_prefactor: Optional[Quantity] = None,
) -> SynthResult:
    """A synthetic sliding transient under the relaxation law P34 —
    ``poroslide synth transient``.

    With the friction-law arguments (:func:`friction_args`, MODEL.md §11):
    Ft = c F_s (a/a_s)^(9/2) + π a² τ_i(v) at the sliding ``velocity`` (needed
    with ``interfacial_log_slope``; default v_ref).

    a = a_s ã(t/τ_s) from ã(0) = a_ini/a_s (MODEL.md §6) with ``steady_radius``
    a_s, ``relaxation_time`` τ_s and ``initial_radius`` a_ini (below a_s: an
    undershoot, above: an overshoot), and Ft = F_s (a/a_s)^(9/2) (P38–P39) with
    ``steady_force`` F_s, sampled at ``points`` uniform times from 0 to
    ``duration``, plus seeded Gaussian noise ``noise`` (m) on a and
    ``force_noise`` (N) on Ft. Columns ``t_sli_s``, ``t_tot_s`` (= t_sli_s),
    ``a_m``, ``ft_n``.
    """
    a_s = quantity(steady_radius, "length", "steady_radius")
    tau_s = quantity(relaxation_time, "time", "relaxation_time")
    a_i = quantity(initial_radius, "length", "initial_radius")
    f_s = quantity(steady_force, "force", "steady_force")
    dur = quantity(duration, "time", "duration")
    n = _points(points)
    sd = quantity(noise, "length", "noise", "non-negative")
    fsd = quantity(force_noise, "force", "force_noise", "non-negative")
    s = _seed(seed)
    fr = friction_args(interfacial_stress, interfacial_log_slope, interfacial_reference_velocity, friction_prefactor)
    v = _opt(velocity, "velocity", "velocity")
    data = _native.synth_transient(a_s, tau_s, a_i, f_s, dur, n, sd, fsd, s, fr, v)
    truth = {
        "steady_radius_m": a_s,
        "relaxation_time_s": tau_s,
        "initial_radius_m": a_i,
        "steady_force_n": f_s,
    }
    truth.update(_friction_truth(fr))
    settings = {"duration_s": dur, "points": n, "noise_m": sd, "force_noise_n": fsd, "seed": s}
    return _synth("transient", dict(data), truth, settings)
