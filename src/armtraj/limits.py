"""The limits a motion must respect: joint, Cartesian (tool) and torque.

One frozen value shared by the time-optimal solver (which shapes s(t) to them), the dense check
(which re-verifies them) and the motion program (which reads them). ``inf`` means unset.
Joint bounds may be asymmetric: ``*_min`` defaults to ``-*_max``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from armtraj._typing import ArrayLike, FloatArray, frozen
from armtraj.errors import ArmtrajError
from armtraj.limit_registry import LIMITS, LimitKind, LimitSpec, limit_spec, unit_of

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.robot.model import Robot

__all__ = ["Limits", "WHERE_TO_SET_LIMITS", "unlimited_message"]

_JOINT = tuple(spec.name for spec in LIMITS if spec.kind is LimitKind.JOINT)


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
        joint_jerk: Upper joint jerk bound, rad/s³ (m/s³ for prismatic joints), > 0. The dense
            check verifies it (a step of the joint acceleration counts as its size over the
            check step); the second-order time-optimal solver refuses it (it cannot shape a
            motion to it).
        joint_jerk_min: Lower bound, < 0; default ``-joint_jerk``.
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
    joint_jerk: FloatArray | None = None
    joint_jerk_min: FloatArray | None = None

    def __post_init__(self) -> None:
        n = int(self.dof)
        if n < 1:
            raise ArmtrajError(f"limits: dof must be >= 1, got {self.dof}", field="dof")
        for spec in LIMITS:
            if spec.kind is LimitKind.JOINT:
                self._init_joint(spec, n)
            else:
                self._init_norm(spec)

    def _init_joint(self, spec: LimitSpec, n: int) -> None:
        name = spec.name
        hi = self._vec(name, getattr(self, name), n, math.inf)
        if np.any(hi <= 0):
            j = int(np.argmax(hi <= 0))
            raise ArmtrajError(
                f"limits.{name} (joint {j + 1}) must be > 0 {spec.unit} (or unset), got {hi[j]}",
                field=name,
                joint=j + 1,
                value=float(hi[j]),
            )
        lo_in = getattr(self, name + "_min")
        lo = -hi if lo_in is None else self._vec(name + "_min", lo_in, n, -math.inf)
        if np.any(lo >= 0):
            j = int(np.argmax(lo >= 0))
            raise ArmtrajError(
                f"limits.{name}_min (joint {j + 1}) must be < 0 {spec.unit} (or unset), "
                f"got {lo[j]}",
                field=name + "_min",
                joint=j + 1,
                value=float(lo[j]),
            )
        object.__setattr__(self, name, frozen(hi))
        object.__setattr__(self, name + "_min", frozen(lo))

    def _init_norm(self, spec: LimitSpec) -> None:
        name = spec.name
        v = getattr(self, name)
        if v is None:
            v = math.inf
        if isinstance(v, bool) or not isinstance(v, int | float) or math.isnan(v) or v <= 0:
            raise ArmtrajError(
                f"limits.{name} must be a number > 0 {spec.unit} (or unset), got {v!r}",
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
        base: dict[str, Any] = {spec.name: getattr(robot, spec.robot_attr) for spec in LIMITS
                                if spec.robot_attr is not None}
        base.update({k: v for k, v in overrides.items() if v is not None})
        return cls(dof=robot.dof, **base)

    @classmethod
    def tightest(cls, items: Any) -> Limits:
        """The limits that hold where each of ``items`` holds: bound by bound the tightest.

        Upper bounds take the smallest value, lower bounds (``*_min``) the largest, joint by
        joint; what none sets stays unset.

        Args:
            items: One or more :class:`Limits` of one dof.

        Raises:
            ArmtrajError: No limits, or different dofs.
        """
        lims = tuple(items)
        if not lims or any(x.dof != lims[0].dof for x in lims):
            raise ArmtrajError("limits: tightest() needs one or more limits of one dof",
                               field="limits")
        changes: dict[str, Any] = {}
        for spec in LIMITS:
            for fld in spec.fields:
                vals = [np.asarray(getattr(x, fld), dtype=float) for x in lims]
                lower = fld.endswith("_min")
                out = np.maximum.reduce(vals) if lower else np.minimum.reduce(vals)
                changes[fld] = float(out) if np.ndim(out) == 0 else out
        return dataclasses.replace(lims[0], **changes)

    def replace(self, **changes: Any) -> Limits:
        """A copy with fields changed (``*_min`` fields are kept unless given)."""
        return dataclasses.replace(self, **changes)

    def scaled(self, factor: float) -> Limits:
        """Every limit scaled as a uniform slow-down or speed-up in time would scale it.

        A quantity of time-derivative order ``k`` (``LimitSpec.order``: velocities 1,
        accelerations 2) is multiplied by ``factor ** k``; torque limits (order 0) are left
        unchanged. Used to shrink a profile uniformly in time.

        Args:
            factor: The speed factor, finite and > 0.

        Raises:
            ArmtrajError: The factor is not finite and > 0.
        """
        f = float(factor)
        if not (math.isfinite(f) and f > 0):
            raise ArmtrajError(f"limits: scale factor must be finite and > 0, got {factor}")
        return self._times({spec.name: f**spec.order for spec in LIMITS if spec.order})

    def scaled_all(self, factor: float) -> Limits:
        """Every bound (joint, tool and torque alike) multiplied by ``factor`` (> 0).

        The infeasibility report's probe of the smallest factor on every limit.
        """
        return self._times({spec.name: float(factor) for spec in LIMITS})

    def _times(self, factors: dict[str, float]) -> Limits:
        """A copy with the named limits (both bounds of joint limits) multiplied."""
        changes: dict[str, Any] = {}
        for name, k in factors.items():
            for fld in limit_spec(name).fields:
                changes[fld] = getattr(self, fld) * k
        return dataclasses.replace(self, **changes)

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
        return self.is_set("joint_torque")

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
        """The SI unit of a limit field (``'rad/s'``, ``'m/s^2'``, ...; the registry's)."""
        return unit_of(name)

    def is_set(self, name: str) -> bool:
        """Whether a limit has a finite bound (on either side, for a joint limit).

        Args:
            name: A limit of the registry (:data:`armtraj.limit_registry.LIMITS`).
        """
        return any(bool(np.any(np.isfinite(getattr(self, f)))) for f in limit_spec(name).fields)
