"""The limits a motion must respect: joint, Cartesian (tool) and torque.

One frozen value shared by the time-optimal solver (which shapes s(t) to them), the dense check
(which re-verifies them) and the motion program (which reads them). ``inf`` means unset.
Joint bounds may be asymmetric: ``*_min`` defaults to ``-*_max``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from armtraj._typing import ArrayLike, FloatArray, frozen
from armtraj.errors import ArmtrajError

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.robot.model import Robot

__all__ = ["Limits", "WHERE_TO_SET_LIMITS", "unlimited_message"]

_JOINT = ("joint_velocity", "joint_acceleration", "joint_torque")
_SCALAR = ("tool_speed", "tool_acceleration", "tool_angular_speed", "tool_angular_acceleration")
_UNITS = {
    "joint_velocity": "rad/s",
    "joint_acceleration": "rad/s^2",
    "joint_torque": "N*m",
    "tool_speed": "m/s",
    "tool_acceleration": "m/s^2",
    "tool_angular_speed": "rad/s",
    "tool_angular_acceleration": "rad/s^2",
}


#: Where a user gives the limits a motion lacks, for the messages of
#: :class:`~armtraj.errors.UnlimitedMotionError`.
WHERE_TO_SET_LIMITS = (
    "give them in the program's limits (joint_velocity / joint_acceleration, or their _deg_s / "
    "_deg_s2 forms, or tool_speed / tool_acceleration), in the robot file's per-joint velocity "
    "/ acceleration, or in Python as Limits(joint_velocity=..., joint_acceleration=...)"
)


def _joint_list(joints: tuple[int, ...]) -> str:
    if not joints:
        return ""
    if len(joints) == 1:
        return f"joint {joints[0]}"
    return "joints " + ", ".join(str(j) for j in joints)


def unlimited_message(what: str, joints: tuple[int, ...], where: str, missing: str) -> str:
    """The one-line message of an :class:`~armtraj.errors.UnlimitedMotionError`.

    Args:
        what: The stage that found it (``"time-optimal"``, ``"trapezoid profile"``, ...).
        joints: 1-based joints that move without the missing limits (may be empty).
        where: Where along the path (``"over s = [0, 1] (the whole path)"``).
        missing: The kind of limit missing (``"a velocity or acceleration limit"``).

    Returns:
        The message.
    """
    who = _joint_list(joints)
    moving = (f"{who} move{'s' if len(joints) == 1 else ''} without {missing}" if who
              else f"nothing bounds the path speed (no {missing} applies)")
    return (f"{what}: no finite limit sets the duration {where}: {moving}, so the motion would "
            f"take no time; {WHERE_TO_SET_LIMITS}")


@dataclass(frozen=True)
class Limits:
    """Limits on a motion; every array is ``(dof,)`` and ``inf`` (or ``-inf``) means unset.

    Args:
        dof: Number of joints.
        joint_velocity: Upper joint velocity bound, rad/s (m/s for prismatic joints), > 0.
        joint_velocity_min: Lower bound, < 0; default ``-joint_velocity``.
        joint_acceleration: Upper joint acceleration bound, rad/s², > 0.
        joint_acceleration_min: Lower bound, < 0; default ``-joint_acceleration``.
        joint_torque: Upper joint torque bound, N·m, > 0.
        joint_torque_min: Lower bound, < 0; default ``-joint_torque``.
        tool_speed: Bound on the Euclidean norm of the tool-point velocity, m/s.
        tool_acceleration: Bound on the norm of the tool-point acceleration, m/s².
        tool_angular_speed: Bound on the norm of the tool angular velocity, rad/s.
        tool_angular_acceleration: Bound on the norm of the tool angular acceleration, rad/s².
    """

    dof: int
    joint_velocity: FloatArray | None = None
    joint_velocity_min: FloatArray | None = None
    joint_acceleration: FloatArray | None = None
    joint_acceleration_min: FloatArray | None = None
    joint_torque: FloatArray | None = None
    joint_torque_min: FloatArray | None = None
    tool_speed: float = math.inf
    tool_acceleration: float = math.inf
    tool_angular_speed: float = math.inf
    tool_angular_acceleration: float = math.inf

    def __post_init__(self) -> None:
        n = int(self.dof)
        if n < 1:
            raise ArmtrajError(f"limits: dof must be >= 1, got {self.dof}", field="dof")
        for name in _JOINT:
            hi = self._vec(name, getattr(self, name), n, math.inf)
            if np.any(hi <= 0):
                j = int(np.argmax(hi <= 0))
                raise ArmtrajError(
                    f"limits.{name} (joint {j + 1}) must be > 0 {_UNITS[name]} (or unset), "
                    f"got {hi[j]}",
                    field=name,
                    joint=j + 1,
                    value=float(hi[j]),
                )
            lo_in = getattr(self, name + "_min")
            lo = -hi if lo_in is None else self._vec(name + "_min", lo_in, n, -math.inf)
            if np.any(lo >= 0):
                j = int(np.argmax(lo >= 0))
                raise ArmtrajError(
                    f"limits.{name}_min (joint {j + 1}) must be < 0 {_UNITS[name]} (or unset), "
                    f"got {lo[j]}",
                    field=name + "_min",
                    joint=j + 1,
                    value=float(lo[j]),
                )
            object.__setattr__(self, name, frozen(hi))
            object.__setattr__(self, name + "_min", frozen(lo))
        for name in _SCALAR:
            v = getattr(self, name)
            if v is None:
                v = math.inf
            if isinstance(v, bool) or not isinstance(v, int | float) or math.isnan(v) or v <= 0:
                raise ArmtrajError(
                    f"limits.{name} must be a number > 0 {_UNITS[name]} (or unset), got {v!r}",
                    field=name,
                    value=v,
                )
            object.__setattr__(self, name, float(v))

    @staticmethod
    def _vec(name: str, v: ArrayLike | None, n: int, default: float) -> FloatArray:
        if v is None:
            return np.full(n, default)
        arr = np.asarray(v, dtype=float)
        if arr.ndim == 0:
            arr = np.full(n, float(arr))
        if arr.shape != (n,):
            raise ArmtrajError(
                f"limits.{name} must have {n} values (one per joint), got shape {arr.shape}",
                field=name,
            )
        arr = np.where(np.isnan(arr), default, arr)
        return arr

    @classmethod
    def from_robot(cls, robot: Robot, **overrides: Any) -> Limits:
        """The robot's own joint limits (velocity, acceleration, torque), with overrides.

        Args:
            robot: Source of the default joint limits.
            **overrides: Any field of :class:`Limits`; a given field replaces the robot's.
        """
        base: dict[str, Any] = {
            "joint_velocity": robot.velocity_limit,
            "joint_acceleration": robot.acceleration_limit,
            "joint_torque": robot.torque_limit,
        }
        base.update({k: v for k, v in overrides.items() if v is not None})
        return cls(dof=robot.dof, **base)

    def replace(self, **changes: Any) -> Limits:
        """A copy with fields changed (``*_min`` fields are kept unless given)."""
        return dataclasses.replace(self, **changes)

    def scaled(self, factor: float) -> Limits:
        """All velocity-type limits scaled by ``factor`` and acceleration-type by ``factor²``.

        Torque limits are left unchanged. Used to shrink a profile uniformly in time.
        """
        f, f2 = float(factor), float(factor) ** 2
        if not (math.isfinite(f) and f > 0):
            raise ArmtrajError(f"limits: scale factor must be finite and > 0, got {factor}")
        v_hi, v_lo = self.bounds("joint_velocity")
        a_hi, a_lo = self.bounds("joint_acceleration")
        return dataclasses.replace(
            self,
            joint_velocity=v_hi * f,
            joint_velocity_min=v_lo * f,
            joint_acceleration=a_hi * f2,
            joint_acceleration_min=a_lo * f2,
            tool_speed=self.tool_speed * f,
            tool_acceleration=self.tool_acceleration * f2,
            tool_angular_speed=self.tool_angular_speed * f,
            tool_angular_acceleration=self.tool_angular_acceleration * f2,
        )

    @cached_property
    def _derived(self) -> dict[str, Any]:
        """Data other layers derive from these limits alone, kept with them (private).

        The limits are immutable (read-only array copies), so what is derived from them stays
        valid for the object's life; the time-optimal solver keeps its constraint set here
        (``armtraj.timing.topp._static_of``). Not a field: equality and ``replace`` ignore it.
        """
        return {}

    def unlimited_joints(self, kind: str = "any") -> tuple[int, ...]:
        """1-based joints without a finite limit of a kind.

        Args:
            kind: ``"any"``: no finite velocity, acceleration or torque bound in either
                direction; ``"acceleration"``: no finite acceleration bound in either direction.

        Returns:
            The joints, in order.
        """
        names = ("joint_acceleration",) if kind == "acceleration" else _JOINT
        free = np.ones(self.dof, dtype=bool)
        for name in names:
            hi, lo = self.bounds(name)
            free &= ~(np.isfinite(hi) | np.isfinite(lo))
        return tuple(int(j) + 1 for j in np.flatnonzero(free))

    @property
    def has_torque(self) -> bool:
        """Whether any torque bound is set."""
        hi, lo = self.bounds("joint_torque")
        return bool(np.any(np.isfinite(hi)) or np.any(np.isfinite(lo)))

    def bounds(self, name: str) -> tuple[FloatArray, FloatArray]:
        """The ``(upper, lower)`` arrays of a joint limit, each (dof,).

        Args:
            name: ``"joint_velocity"``, ``"joint_acceleration"`` or ``"joint_torque"``.
        """
        if name not in _JOINT:
            raise ArmtrajError(f"limits: no joint limit named {name!r}; use one of {_JOINT}")
        hi, lo = getattr(self, name), getattr(self, name + "_min")
        if hi is None or lo is None:  # unreachable after __post_init__, kept for the type checker
            raise ArmtrajError(f"limits.{name} is not initialised")
        return hi, lo

    @staticmethod
    def unit(name: str) -> str:
        """The SI unit of a limit field (``'rad/s'``, ``'m/s^2'``, ...)."""
        return _UNITS[name.removesuffix("_min")]
