"""The exceptions and warnings of spinpaint.

Every failure of the core (a ``Status`` that is not ok) raises one of these, carrying the core's message and its
code. Bad arrays (a wrong shape or dtype, NaN, an index out of range) raise plain ``ValueError`` naming the
argument and the place; Ctrl+C during a long computation raises ``KeyboardInterrupt``.
"""

__all__ = ["SpinPaintError", "InputError", "MeshError", "SolveError", "WriteError", "SpinPaintWarning"]


class SpinPaintError(Exception):
    """Base class of spinpaint's errors.

    Attributes:
        code: the core's status code: ``"invalid_input"``, ``"io_error"``, ``"factorization_failed"``,
            ``"not_converged"``, ``"cancelled"`` or ``"internal_error"``.
    """

    def __init__(self, message, code=None):
        super().__init__(message)
        self.code = code


class InputError(SpinPaintError, ValueError):
    """A file, mesh, image or option that cannot be read or used (the CLI's exit code 3)."""

    def __init__(self, message, code="invalid_input"):
        super().__init__(message, code)


class MeshError(InputError):
    """A mesh whose problems stop the solve (repeated vertices, zero-area faces, non-manifold edges or vertices,
    inconsistent orientation); ``spinpaint.repair`` fixes them.

    Attributes:
        problems: a list of dicts, one per kind of problem: ``kind`` (``"zero_area"``, ...), ``title``, ``count``
            and ``examples`` (up to five: ``text``, ``line`` (of the file, or None), ``vertices`` (rows of V) and
            ``faces`` (rows of F)).
    """

    def __init__(self, message, problems=()):
        super().__init__(message, "invalid_input")
        self.problems = list(problems)


class SolveError(SpinPaintError, RuntimeError):
    """A solve that failed: a factorisation that failed, an eigen solve that did not converge, too little memory
    for the factor, an internal error (the CLI's exit code 4)."""


class WriteError(SpinPaintError, OSError):
    """An output that could not be written (the CLI's exit code 5). Nothing partial is left behind."""


class SpinPaintWarning(UserWarning):
    """What the CLI prints as a warning: a free boundary on an open mesh, a result far from conformal, a boundary
    that had to be compromised, a cache folder that cannot be made, a missing material or texture."""
