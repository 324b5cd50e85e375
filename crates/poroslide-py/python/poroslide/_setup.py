"""Film, probe and load (MODEL.md §1–§3) and the numerical model's options (§7):
the extension's classes over the library's types, the unit parser and the
friction-law arguments."""

from __future__ import annotations

from typing import Optional, Tuple, Union

from . import _native
from ._native import Contact, Film, ModelSpec, NumericalConfig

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

