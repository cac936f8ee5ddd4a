"""The limit registry: every limited quantity declared once, and every layer iterates over it.

One :class:`LimitSpec` per limited quantity names it and says where it lives in each layer:

* :class:`armtraj.limits.Limits`: the field (``name``; joint bounds also ``name + "_min"``),
  its validation, its unit, its scaling in :meth:`~armtraj.limits.Limits.scaled`;
* the motion program (``armtraj.program.reader``): the keys ``name`` (SI) and ``deg_key`` (the
  degree variant, converted with :func:`math.radians`);
* the robot model: ``robot_attr``, the :class:`~armtraj.robot.model.Robot` property giving the
  default, which the robot file spells per joint as ``joint_key`` (the joint's ``velocity`` is
  the limits' ``joint_velocity``, its ``acceleration`` is ``joint_acceleration``, its
  ``torque`` (URDF ``effort``) is ``joint_torque``: one quantity, the prefix says where it sits);
* the time-optimal solver (``armtraj.timing.constraint_set``): ``constraint``, the
  :class:`~armtraj.timing.constraints.StageConstraint` that enforces it, built by its
  ``from_limits(spec, limits)``; ``None`` for a limit the (second-order) solver cannot shape
  the motion to, which it then refuses by name when the limit is set (the joint jerk);
* the dense check (``armtraj.trajectory.check``): ``sample``, the attribute of the check's
  samples the bound applies to (``qd``, ``qdd``, ``jerk``, ``tau``, ``tool_speed``, ...);
* the figures and the report: ``label``.

:data:`LIMITS` is in the order of the fields of :class:`~armtraj.limits.Limits` (and of the
program keys); :data:`SOLVER_ORDER` sorts it for the solver: velocity-type limits first (their
bound feeds the torque rows' chord), then accelerations, then torques. Adding a limit is one
entry here, one field of :class:`~armtraj.limits.Limits` (a typed attribute; a test asserts
the two agree) and one constraint class (``docs/developer-notes.md`` shows it worked through).
"""

from __future__ import annotations

import enum
import importlib
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from armtraj.errors import ArmtrajError

__all__ = [
    "LIMITS",
    "SOLVER_ORDER",
    "LimitKind",
    "LimitSpec",
    "limit_spec",
    "program_keys",
    "unit_of",
]


class LimitKind(enum.Enum):
    """How a limit bounds its quantity."""

    #: Per joint, ``(dof,)`` arrays, asymmetric: ``name_min < x < name`` (the ``_min`` twin
    #: defaults to ``-name``).
    JOINT = "joint"
    #: One scalar bound on a Euclidean norm (tool quantities): ``‖x‖ <= name``.
    NORM = "norm"


@dataclass(frozen=True)
class LimitSpec:
    """The declaration of one limited quantity.

    Attributes:
        name: The quantity, the :class:`~armtraj.limits.Limits` field, the program key in SI and
            the dense check's entry (``"joint_velocity"``).
        kind: :class:`LimitKind`.
        unit: SI unit (revolute joints for joint limits): ``"rad/s"``.
        prismatic_unit: The unit on a prismatic joint (joint limits), else ``None``.
        order: Time-derivative order of the quantity (1 velocity, 2 acceleration, 3 jerk; 0 for
            a quantity that does not scale with time, the torque). ``Limits.scaled(f)`` multiplies
            the bound by ``f ** order``.
        deg_key: Program key of the degree variant (``"joint_velocity_deg_s"``), or ``None``.
        deg_unit: Its unit (``"deg/s"``), or ``None``.
        robot_attr: The :class:`~armtraj.robot.model.Robot` property with the robot's own bound
            (``"velocity_limit"``), or ``None``.
        joint_key: The per-joint key of the robot file for it (``"velocity"``), or ``None``.
        constraint: ``"module:Class"`` of the stage constraint that enforces it in the
            time-optimal solver (resolved on first use, so this module imports no solver code),
            the class itself, or ``None`` when the solver cannot enforce it (it refuses the
            limit by name when it is set).
        sample: Attribute of the dense check's samples the bound applies to (``"qd"``:
            ``(N, dof)`` for a joint limit, ``(N,)`` norms for a norm limit).
        label: Plot and report label, without unit (``"joint velocity"``).
        always_checked: Whether the dense check reports the quantity when no move limits it
            (with its peak and ratio 0); ``False`` for quantities costly to form (the torques,
            by inverse dynamics), reported only when some move sets the limit.
    """

    name: str
    kind: LimitKind
    unit: str
    order: int
    constraint: str | type | None
    sample: str
    label: str
    prismatic_unit: str | None = None
    deg_key: str | None = None
    deg_unit: str | None = None
    robot_attr: str | None = None
    joint_key: str | None = None
    always_checked: bool = True

    @property
    def fields(self) -> tuple[str, ...]:
        """The :class:`~armtraj.limits.Limits` fields: ``(name, name_min)`` or ``(name,)``."""
        return (self.name, self.name + "_min") if self.kind is LimitKind.JOINT else (self.name,)

    @property
    def keys(self) -> tuple[str, ...]:
        """The program keys: the SI key and the degree variant if any."""
        return (self.name,) if self.deg_key is None else (self.name, self.deg_key)

    def constraint_class(self) -> Any:
        """The stage-constraint class (``constraint`` resolved, once per entry), or ``None``."""
        return self._constraint_class

    @cached_property
    def _constraint_class(self) -> Any:
        if self.constraint is None or isinstance(self.constraint, type):
            return self.constraint
        mod, _, cls = self.constraint.partition(":")
        return getattr(importlib.import_module(mod), cls)


_C = "armtraj.timing.constraints:"

#: Every limited quantity, in the order of the fields of :class:`~armtraj.limits.Limits`.
LIMITS: tuple[LimitSpec, ...] = (
    LimitSpec("joint_velocity", LimitKind.JOINT, "rad/s", 1, _C + "JointVelocityConstraint",
              "qd", "joint velocity", prismatic_unit="m/s", deg_key="joint_velocity_deg_s",
              deg_unit="deg/s", robot_attr="velocity_limit", joint_key="velocity"),
    LimitSpec("joint_acceleration", LimitKind.JOINT, "rad/s^2", 2,
              _C + "JointAccelerationConstraint", "qdd", "joint acceleration",
              prismatic_unit="m/s^2", deg_key="joint_acceleration_deg_s2", deg_unit="deg/s^2",
              robot_attr="acceleration_limit", joint_key="acceleration"),
    LimitSpec("joint_torque", LimitKind.JOINT, "N*m", 0, _C + "JointTorqueConstraint", "tau",
              "joint torque", prismatic_unit="N", robot_attr="torque_limit", joint_key="torque",
              always_checked=False),
    LimitSpec("tool_speed", LimitKind.NORM, "m/s", 1, _C + "ToolSpeedConstraint",
              "tool_speed", "tool speed"),
    LimitSpec("tool_acceleration", LimitKind.NORM, "m/s^2", 2,
              _C + "ToolAccelerationConstraint", "tool_acceleration", "tool acceleration"),
    LimitSpec("tool_angular_speed", LimitKind.NORM, "rad/s", 1, _C + "ToolSpeedConstraint",
              "tool_angular_speed", "tool angular speed", deg_key="tool_angular_speed_deg_s",
              deg_unit="deg/s"),
    LimitSpec("tool_angular_acceleration", LimitKind.NORM, "rad/s^2", 2,
              _C + "ToolAccelerationConstraint", "tool_angular_acceleration",
              "tool angular acceleration", deg_key="tool_angular_acceleration_deg_s2",
              deg_unit="deg/s^2"),
    # Checked everywhere; the second-order solver cannot shape a motion to it (constraint None).
    LimitSpec("joint_jerk", LimitKind.JOINT, "rad/s^3", 3, None, "jerk", "joint jerk",
              prismatic_unit="m/s^3", deg_key="joint_jerk_deg_s3", deg_unit="deg/s^3",
              robot_attr="jerk_limit", joint_key="jerk"),
)


def _solver_rank(spec: LimitSpec) -> int:
    # velocity-type limits first (their bound feeds the torque rows' chord), then higher
    # derivatives, then the quantities that do not scale with time (torque) last
    return spec.order if spec.order > 0 else 1 << 20


#: The registry in the solver's order: by time-derivative order, torque last.
SOLVER_ORDER: tuple[LimitSpec, ...] = tuple(sorted(LIMITS, key=_solver_rank))

_BY_NAME = {spec.name: spec for spec in LIMITS}


def limit_spec(name: str) -> LimitSpec:
    """The declaration of a limit by name (a ``_min`` field names its limit).

    Raises:
        ArmtrajError: No such limit (the message lists them).
    """
    spec = _BY_NAME.get(name.removesuffix("_min"))
    if spec is None:
        raise ArmtrajError(f"limits: no limit named {name!r}; the limits are "
                           f"{', '.join(_BY_NAME)}", field="limit", value=name)
    return spec


def unit_of(name: str, *, prismatic: bool = False) -> str:
    """The SI unit of a limit or ``_min`` field (``'rad/s'``, ``'m/s^2'``, ...).

    Args:
        name: The limit's name or field.
        prismatic: The unit on a prismatic joint (joint limits only).
    """
    spec = limit_spec(name)
    return spec.prismatic_unit or spec.unit if prismatic else spec.unit


def program_keys() -> tuple[str, ...]:
    """Every key of a program's ``limits:`` mapping, in registry order."""
    return tuple(k for spec in LIMITS for k in spec.keys)
