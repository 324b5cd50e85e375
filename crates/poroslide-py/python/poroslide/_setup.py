"""Film, probe and load (MODEL.md §1–§3) and the numerical model's options (§7)."""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Dict, Optional, Tuple, Union

from . import _native
from ._native import ModelSpec

Quantity = Union[float, int, str]
"""A dimensional argument: an SI float, or a string with a unit ("25.9mm", "10 µm/s")."""

ModelArg = Union[str, ModelSpec]
"""A ``model=`` argument: a name as the CLI's ``--model`` spells it ("si" or
"numerical", "free", "approx", "circular"; the solver knobs then come from
``config``), or a model object (:class:`SIModel`, :class:`FreeModel`,
:class:`ApproximateModel`, :class:`CircularModel`) with its own settings."""

__all__ = ["Film", "Contact", "NumericalConfig", "quantity", "Quantity", "ModelArg"]


def quantity(value: Quantity, kind: str, name: str, sign: str = "positive") -> float:
    """An SI float from a float or a string with a unit, through the CLI's parser.

    ``kind`` is one of "length", "velocity", "force", "pressure", "time",
    "mobility", "permeability", "viscosity", "dimensionless"; ``sign`` is
    "positive", "non-negative" or "any". Raises :class:`InvalidInputError` naming
    ``name`` if the value is malformed, of the wrong kind, not finite or of the
    wrong sign.

    >>> quantity("45um/s", "velocity", "velocity")
    4.5e-05
    """
    return _native.quantity(value, kind, name, sign)


FrictionArgs = Tuple[Optional[float], Optional[float], Optional[float], Optional[float]]


def friction_args(
    interfacial_stress: Optional[Quantity] = None,
    interfacial_log_slope: Optional[Quantity] = None,
    interfacial_reference_velocity: Optional[Quantity] = None,
    friction_prefactor: Optional[Quantity] = None,
) -> Optional[FrictionArgs]:
    """The friction law of MODEL.md §11, ``Ft = c · Ft_poro + A τ_i(v)`` with
    ``τ_i(v) = τ_0 + β ln(v/v_ref)``, as the native functions take it:
    ``(c, τ_0, β, v_ref)`` in SI, each ``None`` where not given, or ``None``
    when no argument is given (the outputs are then exactly those without the
    law). ``interfacial_stress`` τ_0 and ``interfacial_log_slope`` β are
    pressures of either sign ("20kPa"), ``interfacial_reference_velocity`` v_ref
    a velocity (default 1 µm/s), ``friction_prefactor`` c a number >= 0
    (default 1) — the CLI's ``--interfacial-*`` and ``--friction-prefactor``.
    """
    given = (friction_prefactor, interfacial_stress, interfacial_log_slope, interfacial_reference_velocity)
    if all(v is None for v in given):
        return None
    return (
        None
        if friction_prefactor is None
        else quantity(friction_prefactor, "dimensionless", "friction_prefactor", "non-negative"),
        None if interfacial_stress is None else quantity(interfacial_stress, "pressure", "interfacial_stress", "any"),
        None
        if interfacial_log_slope is None
        else quantity(interfacial_log_slope, "pressure", "interfacial_log_slope", "any"),
        None
        if interfacial_reference_velocity is None
        else quantity(interfacial_reference_velocity, "velocity", "interfacial_reference_velocity"),
    )


class Film:
    """A thin poroelastic film (MODEL.md §1): thickness ``e0`` (m), drained
    oedometric modulus ``E`` (Pa) and hydraulic mobility ``κ = k/η`` (m⁴/(N·s)).

    ``Film(thickness, modulus, mobility)`` takes SI floats or strings with units.
    ``Film.pdma()`` is the paper's PDMA film (e0 = 1.5 µm, E ≈ 27.3 MPa,
    κ ≈ 9.19e-18 m⁴/(N·s), from a0 = 138 µm, τ = 19 s at 200 mN on R = 25.9 mm).
    :meth:`Film.from_spec` accepts the CLI's alternatives: a shear modulus and a
    Poisson ratio instead of E, a permeability and a viscosity instead of κ, and
    overrides of a preset.
    """

    __slots__ = ("thickness", "modulus", "mobility", "label")

    thickness: float
    modulus: float
    mobility: float
    label: str

    def __init__(self, thickness: Quantity, modulus: Quantity, mobility: Quantity, *, label: str = "custom") -> None:
        spec = {
            "thickness_m": quantity(thickness, "length", "thickness"),
            "modulus_pa": quantity(modulus, "pressure", "modulus"),
            "mobility_m4_per_n_s": quantity(mobility, "mobility", "mobility"),
        }
        e0, e, k = _native.film(spec)
        object.__setattr__(self, "thickness", e0)
        object.__setattr__(self, "modulus", e)
        object.__setattr__(self, "mobility", k)
        object.__setattr__(self, "label", label)

    @classmethod
    def pdma(cls) -> "Film":
        """The paper's PDMA film (the CLI's ``--film pdma``, the default)."""
        return cls.from_spec()

    @classmethod
    def from_spec(
        cls,
        preset: str = "pdma",
        *,
        thickness: Optional[Quantity] = None,
        modulus: Optional[Quantity] = None,
        shear_modulus: Optional[Quantity] = None,
        poisson_ratio: Optional[float] = None,
        mobility: Optional[Quantity] = None,
        permeability: Optional[Quantity] = None,
        viscosity: Optional[Quantity] = None,
    ) -> "Film":
        """A preset film with overrides, exactly as the CLI's ``--film``,
        ``--thickness``, ``--modulus``, ``--shear-modulus`` + ``--poisson-ratio``,
        ``--mobility``, ``--permeability`` + ``--viscosity``.

        E from a shear modulus G and a Poisson ratio ν is the oedometric modulus
        2G(1−ν)/(1−2ν); κ from a permeability k (m²) and viscosity η (Pa·s) is k/η.
        """
        spec: Dict[str, Any] = {"preset": preset}
        pairs = [
            ("thickness_m", thickness, "length", "thickness"),
            ("modulus_pa", modulus, "pressure", "modulus"),
            ("shear_modulus_pa", shear_modulus, "pressure", "shear_modulus"),
            ("mobility_m4_per_n_s", mobility, "mobility", "mobility"),
            ("permeability_m2", permeability, "permeability", "permeability"),
            ("viscosity_pa_s", viscosity, "viscosity", "viscosity"),
        ]
        for key, value, kind, name in pairs:
            if value is not None:
                spec[key] = quantity(value, kind, name)
        if poisson_ratio is not None:
            spec["poisson_ratio"] = quantity(poisson_ratio, "dimensionless", "poisson_ratio", "any")
        customised = len(spec) > 1
        e0, e, k = _native.film(spec)
        film = cls.__new__(cls)
        object.__setattr__(film, "thickness", e0)
        object.__setattr__(film, "modulus", e)
        object.__setattr__(film, "mobility", k)
        label = (
            f"custom (from {preset.upper()} with overrides)" if customised else f"{preset.upper()} (built-in)"
        )
        object.__setattr__(film, "label", label)
        return film

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Film is immutable; build a new one")

    def __reduce__(self):
        return (_film, (self.thickness, self.modulus, self.mobility, self.label))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Film) and (self.thickness, self.modulus, self.mobility) == (
            other.thickness,
            other.modulus,
            other.mobility,
        )

    def __hash__(self) -> int:
        return hash((self.thickness, self.modulus, self.mobility))

    def __repr__(self) -> str:
        return (
            f"Film(thickness={self.thickness!r}, modulus={self.modulus!r}, "
            f"mobility={self.mobility!r})  # {self.label}"
        )


def _film(thickness: float, modulus: float, mobility: float, label: str) -> Film:
    f = Film(thickness, modulus, mobility)
    object.__setattr__(f, "label", label)
    return f


class Contact:
    """A rigid sphere of radius ``R`` pressed with load ``F`` on a film (MODEL.md §2).

    ``Contact(film=Film.pdma(), radius="25.9mm", load="200mN")`` — the defaults are
    the paper's experiment. Attributes are SI floats: ``a0`` (equilibrium contact
    radius, m), ``tau`` (poroelastic time, s), ``pressure_scale`` (Pa), ``radius``,
    ``load``, ``film``.
    """

    __slots__ = ("film", "radius", "load", "a0", "tau", "pressure_scale")

    film: Film
    radius: float
    load: float
    a0: float
    tau: float
    pressure_scale: float

    def __init__(self, film: Optional[Film] = None, radius: Quantity = "25.9mm", load: Quantity = "200mN") -> None:
        if film is None:
            film = Film.pdma()
        if not isinstance(film, Film):
            raise _invalid(f"film: expected a poroslide.Film, got {type(film).__name__}")
        r = quantity(radius, "length", "radius")
        f = quantity(load, "force", "load")
        a0, tau, p = _native.scales(film.thickness, film.modulus, film.mobility, r, f)
        for k, v in (("film", film), ("radius", r), ("load", f), ("a0", a0), ("tau", tau), ("pressure_scale", p)):
            object.__setattr__(self, k, v)

    @classmethod
    def paper(cls) -> "Contact":
        """The paper's experiment: PDMA film, R = 25.9 mm, F = 200 mN."""
        return cls()

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Contact is immutable; use with_load() or build a new one")

    def __reduce__(self):
        return (Contact, (self.film, self.radius, self.load))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Contact) and (self.film, self.radius, self.load) == (
            other.film,
            other.radius,
            other.load,
        )

    def __hash__(self) -> int:
        return hash((self.film, self.radius, self.load))

    def __repr__(self) -> str:
        return (
            f"Contact(film={self.film!r}, radius={self.radius!r}, load={self.load!r})"
            f"  # a0 = {self.a0:.4g} m, tau = {self.tau:.4g} s"
        )

    def with_load(self, load: Quantity) -> "Contact":
        """The same film and probe under another load."""
        return Contact(self.film, self.radius, load)

    def peclet(self, velocity: Quantity) -> float:
        """The Péclet number Pe0 = τ v / a0 of sliding at ``velocity`` (MODEL.md §3)."""
        v = quantity(velocity, "velocity", "velocity", "non-negative")
        return self.tau * v / self.a0

    def velocity_for_peclet(self, pe0: float) -> float:
        """The sliding velocity (m/s) of Péclet number ``pe0``: v = Pe0 a0 / τ."""
        p = quantity(pe0, "dimensionless", "pe0", "non-negative")
        return p * self.a0 / self.tau

    def _args(self) -> Tuple[float, float, float, float, float]:
        return (self.film.thickness, self.film.modulus, self.film.mobility, self.radius, self.load)

    def warnings(self) -> list:
        """The CLI's warnings about this setup (a film not thin compared to a0)."""
        return list(_native.setup_warnings(*self._args()))

    def describe(self, velocity: Optional[Quantity] = None) -> Dict[str, Any]:
        """The scales, exactly as ``poroslide describe --json`` (MODEL.md §2–§3): see
        :func:`poroslide.describe`; with a ``velocity`` also ``pe0``."""
        return self._describe(velocity)[0]

    def _describe(self, velocity: Optional[Quantity]) -> Tuple[Dict[str, Any], list]:
        """The scales and the CLI's warnings of ``poroslide describe``."""
        v = None if velocity is None else quantity(velocity, "velocity", "velocity")
        d, w = _native.describe(self._args(), self.film.label, v)
        return dict(d), list(w)


def _invalid(message: str):
    from .errors import InvalidInputError

    return InvalidInputError(message)


@dataclasses.dataclass(frozen=True)
class NumericalConfig:
    """Solver knobs of the numerical (SI) model, MODEL.md §7 — not physics.

    - ``edge_band``: width w̄ of the band along the contact line, in units of a0,
      where the edge criterion is checked (default 0.01);
    - ``edge_scope``: where: ``"contour"`` (the whole line, default) or ``"axis"``
      (the front and rear points on the sliding axis only);
    - ``harmonics``: Fourier harmonics of the pressure series (default 24);
    - ``collocation_points``: collocation points of the series' least squares
      (default 6 (harmonics + 1), as the CLI's ``--harmonics`` sets it: 150 for 24);
    - ``theta_quadrature``, ``zeta_min``, ``zeta_tolerance``, ``contour_samples``,
      ``interpolate``: the rest of the discretization (defaults as in the CLI);
      ``interpolate=False`` solves every state without the Chebyshev ζ table.

    ``NumericalConfig(edge_band=…, edge_scope=…, harmonics=…)`` is the CLI's
    ``--edge-band``, ``--edge-scope``, ``--harmonics``: the same model, the same
    numbers.

    The default configuration's model is built once per process; other
    configurations build their own table (a second or so) and are cached too. The
    cache changes no result: models keep no state.
    """

    edge_band: float = 0.01
    edge_scope: str = "contour"
    harmonics: int = 24
    collocation_points: Optional[int] = None
    theta_quadrature: int = 48
    zeta_min: float = 0.2
    zeta_tolerance: float = 1e-11
    contour_samples: int = 16
    interpolate: bool = True

    def __post_init__(self) -> None:
        if self.collocation_points is None:
            h = self.harmonics
            if isinstance(h, int) and not isinstance(h, bool):
                object.__setattr__(self, "collocation_points", 6 * (h + 1))
        if self.edge_scope not in ("contour", "axis"):
            raise _invalid(f'edge_scope: unknown edge scope "{self.edge_scope}": expected "contour" or "axis"')
        for name in ("harmonics", "collocation_points", "theta_quadrature", "contour_samples"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int):
                raise _invalid(f"{name}: expected an integer, got {v!r}")
        for name in ("edge_band", "zeta_min", "zeta_tolerance"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise _invalid(f"{name}: expected a finite number, got {v!r}")
        # the library's own validation (ranges), once
        _native.check_config(self._dict())

    def _dict(self) -> Dict[str, Any]:
        return dataclasses.asdict(self)

    def _native(self) -> Optional[Dict[str, Any]]:
        """None for the default (the fast path), else the dict of fields."""
        return None if self == _DEFAULT_CONFIG else self._dict()


_DEFAULT_CONFIG = NumericalConfig.__new__(NumericalConfig)
for _f in dataclasses.fields(NumericalConfig):
    object.__setattr__(_DEFAULT_CONFIG, _f.name, _f.default)
object.__setattr__(_DEFAULT_CONFIG, "collocation_points", 150)
