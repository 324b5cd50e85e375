"""The exceptions of poroslide: one hierarchy rooted at :class:`PoroslideError`.

``PoroslideError`` is a ``ValueError``, so ``except ValueError`` also catches every
poroslide failure. Ctrl-C during long work raises the usual ``KeyboardInterrupt``.
"""

from __future__ import annotations

from typing import Any, Optional

__all__ = [
    "PoroslideError",
    "InvalidInputError",
    "NoAdmissibleShapeError",
    "ConvergenceError",
    "NotIdentifiableError",
    "DataFileError",
]


class PoroslideError(ValueError):
    """Base class of every poroslide error."""

    def __init__(self, message: str, **attributes: Any) -> None:
        super().__init__(message)
        for key, value in attributes.items():
            setattr(self, key, value)

    def __reduce__(self):  # pickle with the attributes
        attrs = {k: v for k, v in self.__dict__.items()}
        return (_rebuild, (type(self), self.args[0] if self.args else "", attrs))


def _rebuild(cls, message, attrs):
    return cls(message, **attrs)


class InvalidInputError(PoroslideError):
    """An argument is out of its domain, of the wrong kind or malformed.

    The message names the argument and what was expected (the CLI's exit code 2).
    """


class NoAdmissibleShapeError(PoroslideError):
    """The SI's contact-shape family has no admissible member (MODEL.md §7).

    Attributes ``pe0`` (Péclet number) and ``abar`` (reduced radius a/a0, or None
    for a steady state) say where.
    """

    pe0: float
    abar: Optional[float]

    def __init__(self, message: str, pe0: float = float("nan"), abar: Optional[float] = None, **kw: Any) -> None:
        super().__init__(message, pe0=pe0, abar=abar, **kw)


class ConvergenceError(PoroslideError):
    """A solver or a fit did not converge. ``state`` holds the last state reached
    (a dict for the solvers: pe0, abar, …; a text for the fits)."""

    state: Any

    def __init__(self, message: str, state: Any = None, **kw: Any) -> None:
        super().__init__(message, state=state, **kw)


class NotIdentifiableError(PoroslideError):
    """The data carry no information on some fitted parameter (flat data, a null
    direction of the Jacobian). ``state`` is the fit's last state."""

    state: Any

    def __init__(self, message: str, state: Any = None, **kw: Any) -> None:
        super().__init__(message, state=state, **kw)


class DataFileError(PoroslideError):
    """A data file cannot be used. ``file`` names it; ``line`` is the line (1-based,
    counting the header) where known, else None."""

    file: Optional[str]
    line: Optional[int]

    def __init__(self, message: str, file: Optional[str] = None, line: Optional[int] = None, **kw: Any) -> None:
        super().__init__(message, file=file, line=line, **kw)
