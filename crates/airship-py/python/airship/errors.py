"""The exceptions of the airship package.

Every error the package raises for bad input or an impossible request is an ``AirshipError``
carrying, where the message names them, the ``file`` (a path, ``built-in vehicle `x```, or the
``name`` given to ``from_toml``; ``"<string>"`` for text), the 1-based ``line`` and the dotted
``field`` (``mass.cg_m[2]``, ``fins[1].control.chord_ratio``), and the ``problem`` (the message
without them). Missing parts are ``None``. Bad arguments (a speed out of range, an unknown
control name) are ``ValueError`` / ``TypeError``.
"""

from typing import Optional


class AirshipError(Exception):
    """Base of the package's errors; ``str(e)`` is the CLI's message."""

    def __init__(
        self,
        message: str,
        file: Optional[str] = None,
        field: Optional[str] = None,
        line: Optional[int] = None,
        problem: Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.field = field
        self.line = line
        self.problem = problem if problem is not None else message

    def __reduce__(self):
        # Keep the location through pickling (a Dask worker's error re-raised on the client).
        return (type(self), (self.message, self.file, self.field, self.line, self.problem))


class VehicleError(AirshipError):
    """A vehicle file that cannot be read, parsed or validated."""


class ScenarioError(AirshipError):
    """A scenario that cannot be read, parsed or checked."""


class TrimError(AirshipError):
    """No trim (equilibrium) at the requested condition."""


class SimulationError(AirshipError):
    """A flight that could not go on (e.g. the state became non-finite)."""


class InternalError(AirshipError):
    """A bug in the package (a Rust panic, caught): please report it."""
