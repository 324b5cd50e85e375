"""Contact models compared on the same data (``poroslide fit sliding|campaign
--model si,free,approx``): :func:`compare_fits`."""

from __future__ import annotations

import inspect
from typing import Any, Iterable, Optional, Sequence

from ._fit import CampaignRun, _campaign, fit_campaign
from ._native import ModelComparison
from ._series import PathLike
from ._setup import ModelArg
from .errors import InvalidInputError

__all__ = ["compare_fits"]


def compare_fits(
    file: Optional[PathLike] = None,
    runs: Iterable[CampaignRun] = (),
    *,
    models: Sequence[ModelArg] = ("si", "approx"),
    **options: Any,
) -> ModelComparison:
    """Fit every model of ``models`` to the same runs and rank them by information
    criteria — ``poroslide fit campaign FILE --model si,free,approx`` (or ``fit
    sliding``, with one sliding :class:`CampaignRun`).

    Parameters
    ----------
    file : str or os.PathLike, optional
        A campaign TOML file (as :func:`fit_campaign` reads it).
    runs : iterable of CampaignRun
        Runs fitted after the file's (one sliding run: ``fit sliding``).
    models : sequence of str or ModelSpec
        Two or more models: names as the CLI's ``--model`` ("si", "free",
        "approx", "circular"; the free line and the approximate law's SI model
        take the SI settings' edge band and scope) or model objects
        (:class:`SIModel`, :class:`FreeModel`, …).
    ``**options``
        The keyword arguments of :func:`fit_campaign` (``fit_force``,
        ``thickness``, ``radius``, ``edge_band``, the friction law, …), the same
        for every model.

    Returns
    -------
    ModelComparison
        ``preferred`` (smallest AIC), ``points``, ``scores`` (per model: the
        parameters with 95 % intervals, χ², AIC, BIC, ΔAIC, Akaike weight, RMS
        residual per run), ``reports`` (each model's whole
        :class:`FitReport`: residuals, covariance, …), ``to_dict()``
        (``--json``'s document) and ``to_pandas()``; the numbers are those of
        the CLI, bit for bit.

    Raises
    ------
    InvalidInputError
        Fewer than two models, or a model that is not a name or a model object.
    ConvergenceError
        A model could not be fitted (the message names it).
    """
    models = list(models)
    if len(models) < 2:
        raise InvalidInputError(f"models: compare two or more (got {len(models)}); one model: fit_campaign(model=…)")
    if "model" in options:
        raise InvalidInputError("model: compare_fits fits the models of models=; one model: fit_campaign(model=…)")
    # fit_campaign's signature is the one list of the options (an unknown one is a
    # TypeError, as for fit_campaign itself)
    bound = inspect.signature(fit_campaign).bind(file, runs, **options)
    bound.apply_defaults()
    o = dict(bound.arguments)
    del o["model"]
    comparison, _ = _campaign(models, o)
    return comparison
