"""Contact images (RICM, MODEL.md §12): reading image stacks."""

from __future__ import annotations

import os
from typing import Union

import numpy as np

from . import _native
from ._fit import _path

PathLike = Union[str, "os.PathLike[str]"]

__all__ = ["read_stack"]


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
