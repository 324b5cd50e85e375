"""poroslide: friction of a rigid sphere sliding on a thin poroelastic hydrogel film.

Simulate the contact radius a(t) and the friction Ft(t) of a sphere pressed on a
micrometre-thick hydrogel film and slid (Ciapa et al., "Transient sliding of thin
hydrogel films: the role of poroelasticity"), fit measured curves for the film's
modulus and permeability, and make figures. The physics is specified in MODEL.md
(docs/model.md in the repository); every function names its section.

>>> import poroslide as ps
>>> contact = ps.Contact(ps.Film.pdma(), radius="25.9mm", load="200mN")
>>> round(contact.a0 * 1e6, 1), round(contact.tau, 2)
(138.0, 19.0)

Dimensional arguments take SI floats or strings with units ("45um/s", "200 mN",
"1.5µm"); results are objects with numpy arrays, ``to_dict()`` (the CLI's JSON/CSV
keys) and ``to_pandas()``. Errors derive from :class:`PoroslideError` (a ValueError).
"""

from . import _native
from ._compare import compare_fits
from ._fit import (
    CampaignRun,
    FitResult,
    fit_campaign,
    fit_indentation,
    fit_power_law,
    fit_sliding,
    fit_transient,
)
from ._images import OPTICS_DEFAULTS, ContactMeasurement, SyntheticStack, measure_contact, read_stack, synth_images
from ._maps import FieldResult, StictionMap, field, stiction_map
from ._native import (
    ApproximateModel,
    CircularModel,
    ContactState,
    FitReport,
    FreeModel,
    ModelComparison,
    ModelSpec,
    ProtocolReport,
    SIModel,
)
from ._series import Series, read_series
from ._setup import Contact, Film, ModelArg, NumericalConfig, Quantity, friction_args, quantity
from ._simulate import (
    Hold,
    IndentResult,
    LoadStep,
    Protocol,
    ProtocolRun,
    RunResult,
    Slide,
    SlideRun,
    describe,
    describe_warnings,
    figures,
    indent,
    run,
    slide,
)
from ._steady import FreeSteadyResult, SteadyResult, steady
from ._synth import SynthResult, synth_indentation, synth_sliding, synth_transient
from .errors import (
    ConvergenceError,
    DataFileError,
    InvalidInputError,
    NoAdmissibleShapeError,
    NotIdentifiableError,
    PoroslideError,
)

__version__: str = _native.__version__
"""The package version with the model specification's as its local label
(``0.1.0+spec1``): the string ``poroslide --version`` prints."""
MODEL_SPEC_VERSION: int = _native.MODEL_SPEC_VERSION
"""The version of the model specification (MODEL.md and the model settings) that the
results follow."""

__all__ = [
    # models (MODEL.md §5–§7, §10)
    "MODEL_SPEC_VERSION",
    "OPTICS_DEFAULTS",
    "ApproximateModel",
    "CircularModel",
    "ContactState",
    "FitReport",
    "FreeModel",
    "ModelArg",
    "ModelComparison",
    "ModelSpec",
    "ProtocolReport",
    "SIModel",
    "compare_fits",
    "CampaignRun",
    "Contact",
    "ConvergenceError",
    "DataFileError",
    "Film",
    "friction_args",
    "FitResult",
    "InvalidInputError",
    "NoAdmissibleShapeError",
    "NotIdentifiableError",
    "NumericalConfig",
    "PoroslideError",
    "Quantity",
    "Series",
    "SteadyResult",
    "FreeSteadyResult",
    "SynthResult",
    "fit_campaign",
    "fit_indentation",
    "fit_power_law",
    "fit_sliding",
    "fit_transient",
    "quantity",
    "read_series",
    "read_stack",
    "measure_contact",
    "ContactMeasurement",
    "synth_images",
    "SyntheticStack",
    "steady",
    "synth_indentation",
    "synth_sliding",
    "synth_transient",
    # simulations
    "FieldResult",
    "Hold",
    "IndentResult",
    "LoadStep",
    "Protocol",
    "ProtocolRun",
    "RunResult",
    "Slide",
    "SlideRun",
    "StictionMap",
    "describe",
    "describe_warnings",
    "field",
    "figures",
    "indent",
    "run",
    "slide",
    "stiction_map",
]
