"""The library's exception types.

Every failure the user can cause is an :class:`ArmtrajError` (itself a ``ValueError``). Each
subclass carries the offending values as attributes, and its message names the quantity, the
joint or move, the value and the allowed range.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "ArmtrajError",
    "BudgetError",
    "InfeasibleError",
    "JointLimitError",
    "OutputError",
    "ProgramError",
    "SimulationError",
    "SingularityError",
    "UnlimitedMotionError",
    "UnreachableError",
]


class ArmtrajError(ValueError):
    """Base class of every error raised by armtraj on bad input or an impossible request.

    Args:
        message: The human-readable message (one line).
        **details: The offending values, kept as attributes and in :attr:`details`.
    """

    def __init__(self, message: str, **details: Any) -> None:
        super().__init__(message)
        self.message = message
        self.details: dict[str, Any] = dict(details)
        for key, value in details.items():
            setattr(self, key, value)


class UnreachableError(ArmtrajError):
    """A pose lies outside the robot's workspace.

    Attributes (when known): ``distance`` (m) by which the pose misses the workspace, ``s``
    (path parameter), ``position`` (m, base frame), ``move`` (index).
    """


class JointLimitError(ArmtrajError):
    """No solution lies within the joint limits.

    Attributes (when known): ``joint`` (1-based), ``value``, ``lower``, ``upper``.
    """


class SingularityError(ArmtrajError):
    """A configuration is singular where a unique solution is required.

    Attributes (when known): ``measure`` (singularity measure), ``s``, ``position``, ``move``.
    """


class InfeasibleError(ArmtrajError):
    """No time scaling satisfies the constraints.

    Attributes (when known): ``constraint`` (name), ``joint``, ``s``, ``pose``, ``scale`` (the
    largest scaling of the limits, or of the payload, that makes the problem feasible).
    """


class ProgramError(ArmtrajError):
    """A motion program is malformed.

    Attributes (when known): ``move`` (0-based index), ``field`` (dotted path), ``value``,
    ``expected``, ``line`` (1-based YAML line).
    """


class UnlimitedMotionError(ArmtrajError):
    """No finite limit shapes (part of) a motion, so its duration would be meaningless.

    Attributes (when known): ``joints`` (1-based joints that move without any velocity or
    acceleration limit), ``s`` (where along the path), ``move`` (index).
    """


class BudgetError(ArmtrajError):
    """A request would exceed the memory or time budget; refused before the work starts.

    Attributes: ``cause`` (the input that drives the cost: ``period``, ``duration``, ...),
    ``estimate_bytes``, ``estimate_seconds``, ``budget_bytes``, ``budget_seconds``.
    """


class SimulationError(ArmtrajError):
    """A tracking simulation diverged or the physics engine reported a fault.

    Attributes (when known): ``t`` (s, simulated time), ``controller``, ``reason``.
    """


class OutputError(ArmtrajError):
    """An output folder or file cannot be used (it holds a user's files, or is not writable).

    Attributes: ``path``.
    """
