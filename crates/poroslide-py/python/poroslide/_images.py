"""Contact images (RICM, MODEL.md §12): reading image stacks, measuring the contact
in them, and rendering synthetic ones."""

from __future__ import annotations

import json
import math
import os
from types import MappingProxyType
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._fit import _opt, _path
from ._setup import Contact, NumericalConfig, Quantity, quantity
from .errors import InvalidInputError

PathLike = Union[str, "os.PathLike[str]"]

__all__ = ["OPTICS_DEFAULTS", "ContactMeasurement", "SyntheticStack", "measure_contact", "read_stack", "synth_images"]


def read_stack(path: PathLike) -> np.ndarray:
    """Every frame of an image stack as a ``(frames, height, width)`` float32 array
    of camera counts, as ``poroslide images measure`` reads it.

    ``path`` is a multi-page TIFF, a PNG, a folder of ``.tif``/``.tiff``/``.png``
    files or a glob (``"frames/img_*.png"``); files are taken in natural order of
    their names (``frame_2`` before ``frame_10``). Pixels must be 8- or 16-bit
    unsigned grey (12-bit data in 16-bit containers are read as they are); colour,
    alpha, float or signed images are refused with the advice to convert them.

    Raises :class:`DataFileError` with ``file`` and ``frame`` (0-based, or None): a
    missing file, an empty folder, a glob without a match, a truncated or corrupt
    file, an unsupported pixel format, frames of different sizes.
    """
    return _native.read_stack(_path(path, "path"))


OPTICS_DEFAULTS: Mapping[str, float] = MappingProxyType(dict(_native.optics_defaults()))
"""The optics options of :func:`measure_contact` and :func:`synth_images` (the
``--wavelength``, ``--bandwidth``, ``--illumination-na``, ``--n-glass``, ``--n-gel``,
``--n-water``, ``--n-sphere`` of ``poroslide images``) with the values used when one
is not given, in SI: the library's default optics (MODEL.md §12), read from it
(read-only)."""


class ContactMeasurement:
    """The contact per frame, as the rows of ``poroslide images measure``.

    Every column is an attribute: ``frame`` (int array), ``flags`` (a list of
    strings, flag names joined by ``|``) and float arrays ``t_s``, ``a_m``,
    ``a_stderr_m``, ``rear_radius_m``, ``rear_radius_stderr_m``, ``zeta``,
    ``zeta_stderr``, ``center_x_px``, ``center_y_px``, ``sliding_direction_deg`` (the
    leading edge's direction in the image, given or estimated), ``area_m2``,
    ``fringe_contrast``, ``residual`` (NaN where a frame has no value; ``to_dict()``
    has None there, as the CLI's JSON). ``contours`` holds the contact lines as arrays
    ``frame``, ``theta_deg``, ``rho_m``, ``rho_stderr_m``; ``warnings`` the frames
    that could not be measured.
    """

    def __init__(self, report: Dict[str, Any]) -> None:
        self._rows: List[Dict[str, Any]] = report["measurements"]
        self._contours: List[Dict[str, Any]] = report["contours"]
        self.warnings: List[str] = list(report["warnings"])
        # the columns of the library's FrameMeasurement, in its serde order (the CSV's)
        self._columns: Tuple[str, ...] = tuple(self._rows[0]) if self._rows else ()
        for key in self._columns:
            values = [row[key] for row in self._rows]
            if key == "frame":
                setattr(self, key, np.array(values, dtype=np.int64))
            elif key == "flags":
                setattr(self, key, values)
            else:
                setattr(self, key, np.array([np.nan if v is None else v for v in values], dtype=float))
        self.contours: Dict[str, np.ndarray] = {
            "frame": np.array([c["frame"] for c in self._contours], dtype=np.int64),
            **{
                k: np.array([np.nan if c[k] is None else c[k] for c in self._contours], dtype=float)
                for k in (tuple(self._contours[0]) if self._contours else ())
                if k != "frame"
            },
        }

    def __len__(self) -> int:
        return len(self._rows)

    def to_dict(self) -> Dict[str, Any]:
        """The rows and contact lines with the CLI's JSON keys (None where empty)."""
        return {"measurements": [dict(r) for r in self._rows],
                "contours": [dict(c) for c in self._contours],
                "warnings": list(self.warnings)}

    def to_pandas(self) -> Any:
        """The rows as a pandas DataFrame, one column per CSV column."""
        import pandas as pd  # type: ignore[import-untyped,unused-ignore]

        return pd.DataFrame({k: getattr(self, k) for k in self._columns})

    def __repr__(self) -> str:
        return f"ContactMeasurement({len(self)} frames)"


def measure_contact(
    frames_or_path: Union[PathLike, np.ndarray],
    *,
    pixel_size: Quantity,
    frame_interval: Optional[Quantity] = None,
    frame_times: Optional[Sequence[float]] = None,
    start_time: Quantity = 0.0,
    radius: Quantity = "25.9mm",
    thickness: Quantity = "1.5um",
    sliding_direction: Union[str, float] = "auto",
    roi: Optional[Tuple[int, int, int, int]] = None,
    method: str = "model",
    level: float = 0.5,
    dark: Optional[PathLike] = None,
    flat: Optional[PathLike] = None,
    **optics: Quantity,
) -> ContactMeasurement:
    """Measure the contact in every frame (RICM, MODEL.md §12), as ``poroslide images
    measure`` does, with the same numbers to the last digit.

    ``frames_or_path`` is a stack path (multi-page TIFF, folder or glob of TIFF/PNG)
    or a 2-D (one frame) or 3-D ``(frames, height, width)`` array of camera counts.
    Frame ``i`` is at ``start_time + i·frame_interval``, or at ``frame_times[i]``.
    ``sliding_direction`` is degrees from +x (columns) towards +y (rows), or "auto";
    ``roi`` is ``(x, y, w, h)`` pixels; ``method`` "model" or "threshold" (biased
    outwards by several µm; ``level`` between the contact's 0 and the first bright
    fringe's 1). ``dark`` and ``flat`` are stacks averaged into the correction
    ``(raw − dark)·mean(flat − dark)/(flat − dark)``. The optics options
    ``wavelength``, ``bandwidth`` (floats in m or strings with units),
    ``illumination_na``, ``n_glass``, ``n_gel``, ``n_water``, ``n_sphere`` default to
    the library's values, :data:`OPTICS_DEFAULTS`; another name is refused. Raises :class:`DataFileError`
    (``file``, ``frame``) for bad stacks, :class:`InvalidInputError` for bad options.
    """
    path: Optional[str] = None
    array: Optional[np.ndarray] = None
    if isinstance(frames_or_path, np.ndarray):
        array = np.asarray(frames_or_path, dtype=np.float32)
        if array.ndim == 2:
            array = array[np.newaxis]
        if array.ndim != 3 or array.shape[0] == 0:
            raise InvalidInputError(f"frames: expected a 2-D or 3-D array of counts, got shape {array.shape}")
        if not np.isfinite(array).all():
            raise InvalidInputError("frames: every count must be finite")
        array = np.ascontiguousarray(array)
        count = array.shape[0]
    else:
        path = _path(frames_or_path, "frames_or_path")
        count = _native.stack_frame_count(path)
    if frame_times is not None:
        if frame_interval is not None:
            raise InvalidInputError("give frame_interval or frame_times, not both")
        times = [float(t) for t in frame_times]
        if len(times) != count:
            raise InvalidInputError(f"frame_times: {len(times)} times for a stack of {count} frames; give one time per frame")
    elif frame_interval is not None:
        dt = quantity(frame_interval, "time", "frame_interval")
        t0 = quantity(start_time, "time", "start_time", "non-negative")
        times = [t0 + dt * i for i in range(count)]
    else:
        raise InvalidInputError("give frame_interval or frame_times")
    if isinstance(sliding_direction, str):
        if sliding_direction.strip().lower() != "auto":
            raise InvalidInputError(f"sliding_direction: expected degrees or 'auto', got {sliding_direction!r}")
        direction = None
    else:
        direction = math.radians(float(sliding_direction))
    text = _native.measure_contact(
        path, array, times,
        quantity(pixel_size, "length", "pixel_size"),
        quantity(radius, "length", "radius"),
        quantity(thickness, "length", "thickness"),
        direction,
        None if roi is None else tuple(int(v) for v in roi),
        method, float(level), optics or None,
        None if dark is None else _path(dark, "dark"),
        None if flat is None else _path(flat, "flat"),
    )
    return ContactMeasurement(json.loads(text))


class SyntheticStack:
    """A synthetic stack of :func:`synth_images`: ``frames``, a ``(n, height, width)``
    float32 array of whole camera counts (the pages of ``poroslide images synth``'s
    TIFF, to the bit), ``truth``, the ground truth per frame as numpy arrays under the
    ``--truth`` CSV's headers (``frame``, ``t_s``, ``a_m``, ``rear_radius_m``,
    ``zeta``, ``center_x_px``, ``center_y_px``, ``area_m2``), and ``warnings`` of the
    simulation. ``to_pandas()`` gives the truth table.
    """

    def __init__(self, frames: np.ndarray, truth: Dict[str, Any], warnings: List[str]) -> None:
        self.frames: np.ndarray = frames
        # the library's ground-truth rows as columns, in their serde order (the CSV's)
        self.truth: Dict[str, np.ndarray] = {
            k: np.asarray(v, dtype=np.int64 if k == "frame" else float) for k, v in truth.items()
        }
        self.warnings: List[str] = list(warnings)

    def __len__(self) -> int:
        return int(self.frames.shape[0])

    def to_pandas(self) -> Any:
        """The ground truth as a pandas DataFrame, one column per ``--truth`` column."""
        import pandas as pd  # type: ignore[import-untyped,unused-ignore]

        return pd.DataFrame(dict(self.truth))

    def __repr__(self) -> str:
        n, h, w = self.frames.shape
        return f"SyntheticStack({n} frames of {w} x {h} px)"


def _count(value: Any, name: str, low: int, high: int) -> int:
    """A whole number from ``low`` to ``high`` (no bools)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not low <= int(value) <= high:
        raise InvalidInputError(f"{name}: expected a whole number from {low} to {high}, got {value!r}")
    return int(value)


def synth_images(
    contact: Optional[Contact] = None,
    *,
    velocity: Optional[Quantity] = None,
    static_time: Optional[Quantity] = None,
    initial_radius: Optional[Quantity] = None,
    duration: Quantity = "60s",
    frames: int = 61,
    model: str = "si",
    config: Optional[NumericalConfig] = None,
    pixel_size: Quantity = "0.95um",
    frame_size: Union[int, Tuple[int, int]] = 600,
    apex: Optional[Tuple[float, float]] = None,
    sliding_direction: float = 0.0,
    psf_sigma: float = 1.0,
    background_counts: float = 900.0,
    dark_offset: float = 100.0,
    read_noise: float = 2.0,
    gain: float = 0.25,
    gradient: float = 0.05,
    dust: int = 6,
    seed: int = 1,
    **optics: Quantity,
) -> SyntheticStack:
    """A synthetic RICM stack of a simulated run, rendered through the optics of
    MODEL.md §12 as ``poroslide images synth`` renders it (the same library
    renderer: the same counts to the bit for the same options).

    - ``contact``: film, probe and load (default the paper's: PDMA, 25.9 mm, 200 mN);
    - without ``velocity``: a static indentation from first contact, frame ``i`` at
      ``duration·i/frames`` (i = 1..frames); with it, sliding at ``velocity`` after
      ``static_time`` (or from ``initial_radius``), frames uniform from the onset of
      sliding to ``duration``, the contact line of ``model`` "si" (§7) or "free"
      (§10; edge band and scope from ``config``);
    - the camera: ``pixel_size``, ``frame_size`` (N or (width, height) px),
      ``apex`` (x, y px; default the frame's centre), ``sliding_direction`` (degrees
      from +x towards +y), ``psf_sigma`` (px), ``background_counts``,
      ``dark_offset``, ``read_noise`` (counts), ``gain`` (counts per photo-electron),
      ``gradient`` (illumination change across the frame), ``dust`` (specks),
      ``seed``;
    - the optics: ``wavelength``, ``bandwidth``, ``illumination_na`` and the indices
      ``n_glass``, ``n_gel``, ``n_water``, ``n_sphere``, as in :func:`measure_contact`
      (defaults :data:`OPTICS_DEFAULTS`).

    Returns a :class:`SyntheticStack`. Raises :class:`InvalidInputError` for a bad
    option (named), the simulation's errors as :func:`slide` does.
    """
    c = Contact() if contact is None else contact
    if not isinstance(c, Contact):
        raise InvalidInputError(f"contact: expected a poroslide.Contact, got {type(c).__name__}")
    if config is not None and not isinstance(config, NumericalConfig):
        raise InvalidInputError(f"config: expected a poroslide.NumericalConfig, got {type(config).__name__}")
    if isinstance(frame_size, tuple):
        if len(frame_size) != 2:
            raise InvalidInputError(f"frame_size: expected N or (width, height), got {frame_size!r}")
        width, height = (_count(v, "frame_size", 16, 8192) for v in frame_size)
    else:
        width = height = _count(frame_size, "frame_size", 16, 8192)
    if apex is not None:
        if len(apex) != 2:
            raise InvalidInputError(f"apex: expected (x, y) in pixels, got {apex!r}")
        apex = (float(apex[0]), float(apex[1]))
    camera = (
        float(psf_sigma), float(background_counts), float(dark_offset), float(read_noise),
        float(gain), float(gradient), _count(dust, "dust", 0, 10_000),
    )
    array, truth, warnings = _native.synth_images(
        c._args(),
        quantity(duration, "time", "duration"),
        _count(frames, "frames", 2, 100_000),
        _opt(velocity, "velocity", "velocity"),
        _opt(static_time, "time", "static_time", "non-negative"),
        _opt(initial_radius, "length", "initial_radius"),
        str(model),
        None if config is None else config._native(),
        quantity(pixel_size, "length", "pixel_size"),
        width,
        height,
        apex,
        math.radians(float(sliding_direction)),
        camera,
        _count(seed, "seed", 0, 2**64 - 1),
        optics or None,
    )
    return SyntheticStack(array, truth, warnings)
