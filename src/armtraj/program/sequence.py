"""A sequence of moves with zones, from Python: the motion program's pipeline without YAML.

:func:`plan_moves` takes the move types of :mod:`armtraj.motion` (``Ptp``, ``Lin``, ``Circ``,
``Spline``), each in a :class:`Step` with its zone and options, and plans them exactly as
:func:`armtraj.program.plan_program` plans a program's moves: moves joined by zones become one
path timed as one (``Plan.zones`` says what each zone became), the others stop::

    plan = armtraj.plan_moves(robot, q0, [
        armtraj.Step(armtraj.Lin(pose=T1), zone=0.05),       # 50 mm
        armtraj.Step(armtraj.Circ(via=p, pose=T2), zone="z10"),
        armtraj.Step(armtraj.Ptp(joints=q3)),                 # the last: a stop
    ], limits)
    plan.trajectory.setpoints(0.004)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from armtraj._typing import ArrayLike, frozen
from armtraj.errors import ArmtrajError
from armtraj.motion.kinds import Circ, Lin, MoveType, Profile, Ptp, Spline
from armtraj.program.model import (
    ZONE_NAMES,
    CircMove,
    LinMove,
    Move,
    PoseTarget,
    Program,
    PtpMove,
    SplineMove,
    Zone,
)
from armtraj.tolerances import G_P, G_V

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.budget import Budget
    from armtraj.limits import Limits
    from armtraj.program.plan import Plan
    from armtraj.robot.model import Robot

__all__ = ["Step", "plan_moves", "zone_of"]


@dataclass(frozen=True)
class Step:
    """One move of a sequence, with its zone and options.

    Args:
        move: The move type (:class:`~armtraj.motion.Ptp`, ``Lin``, ``Circ``, ``Spline``).
        zone: The zone at its end: a radius in m, an ABB zone name (``"z10"``), ``"fine"`` or
            ``None`` (a stop), or a :class:`~armtraj.program.model.Zone` (with an orientation
            or joint zone).
        limits: This move's limits (default the sequence's).
        profile: This move's time law (default the sequence's).
        name: A label for messages and reports.
    """

    move: MoveType
    zone: float | str | Zone | None = None
    limits: Limits | None = None
    profile: Profile | None = None
    name: str = ""


def zone_of(value: float | str | Zone | None, field: str = "zone") -> Zone | None:
    """A zone from a radius (m), a zone name, ``"fine"``, a :class:`Zone` or ``None``.

    Raises:
        ArmtrajError: A negative or non-finite radius, an unknown name (naming ``field``).
    """
    if value is None or isinstance(value, Zone):
        return value
    if isinstance(value, str):
        key = value.strip().lower()
        if key == "fine":
            return None
        if key not in ZONE_NAMES:
            raise ArmtrajError(f"{field}: unknown zone {value!r}; expected a radius in m or "
                               f"one of fine, {', '.join(ZONE_NAMES)}", field=field, value=value)
        return Zone(radius=ZONE_NAMES[key], name=key)
    if isinstance(value, bool) or not isinstance(value, int | float) \
            or not math.isfinite(value) or value < 0:
        raise ArmtrajError(f"{field}: expected a finite radius >= 0 m or a zone name, got "
                           f"{value!r}", field=field, value=value)
    return None if value == 0 else Zone(radius=float(value), name=f"{float(value):g}")


def _target(T: ArrayLike) -> PoseTarget:
    a = np.asarray(T, dtype=float)
    return PoseTarget(xyz=frozen(a[:3, 3]), R=frozen(a[:3, :3]))


def _move(step: Step, k: int, limits: Limits, profile: Profile, zone: Zone | None) -> Move:
    """The program move of a step (the move type's targets, already checked)."""
    common: dict[str, Any] = {"index": k, "line": 0, "profile": step.profile or profile,
                              "limits": step.limits or limits, "name": step.name, "zone": zone}
    m = step.move
    if isinstance(m, Ptp):
        if m.joints is not None:
            return PtpMove(joints=frozen(np.asarray(m.joints)), **common)
        return PtpMove(pose=_target(m.pose), **common)  # type: ignore[arg-type]
    if isinstance(m, Lin):
        return LinMove(pose=_target(m.pose), **common)
    if isinstance(m, Circ):
        if m.full_circle:
            raise ArmtrajError(f"steps[{k}]: a full circle in a sequence: give Circ(centre=, "
                               "normal=, angle=2π) instead", field=f"steps[{k}].move")
        if m.via is not None:
            return CircMove(via=PoseTarget(xyz=frozen(np.asarray(m.via))),
                            pose=_target(m.pose), **common)  # type: ignore[arg-type]
        return CircMove(centre=frozen(np.asarray(m.centre)), normal=frozen(np.asarray(m.normal)),
                        angle=float(m.angle), **common)
    if isinstance(m, Spline):
        if m.joints is not None:
            return SplineMove(joints=frozen(np.asarray(m.joints)), **common)
        return SplineMove(poses=tuple(_target(T) for T in np.asarray(m.poses)), **common)
    raise ArmtrajError(f"steps[{k}].move must be a Ptp, Lin, Circ or Spline, got "
                       f"{type(m).__name__}", field=f"steps[{k}].move")


def plan_moves(
    robot: Robot,
    q_start: ArrayLike,
    steps: Sequence[Step | MoveType],
    limits: Limits | None = None,
    *,
    profile: Profile = Profile.OPTIMAL,
    period: float = 0.01,
    g_p: float = G_P,
    budget: Budget | None = None,
) -> Plan:
    """Plan a sequence of moves with zones (see the module docstring).

    Args:
        robot: The robot.
        q_start: ``(dof,)`` start configuration, rad.
        steps: The moves, each a :class:`Step` (or a bare move type: a stop at its end).
        limits: The limits of every move without its own (default the robot's own).
        profile: The time law of every move without its own.
        period: The setpoint period of the plan, s.
        g_p: Cartesian path tolerance of the IK along LIN, CIRC and zones, m.
        budget: Memory and time budget of the planning.

    Returns:
        The :class:`~armtraj.program.Plan` (``.trajectory`` the whole motion, ``.zones``).

    Raises:
        ArmtrajError: No steps, a zone on the last step, a zone between steps of different
            profiles, a bad zone; the planner's errors, naming the move (``move N``).
    """
    from armtraj.limits import Limits as _Limits
    from armtraj.program.plan import plan_program

    items = [s if isinstance(s, Step) else Step(s) for s in steps]
    if not items:
        raise ArmtrajError("plan_moves: steps must hold at least one move", field="steps")
    lim = _Limits.from_robot(robot) if limits is None else limits
    q0 = frozen(robot.check_q(q_start, "q_start").reshape(robot.dof))
    moves = []
    for k, st in enumerate(items):
        zone = zone_of(st.zone, f"steps[{k}].zone")
        if zone is not None and k == len(items) - 1:
            raise ArmtrajError(f"steps[{k}].zone: a zone on the last move: the sequence ends "
                               "there at rest", field=f"steps[{k}].zone", value=st.zone)
        moves.append(_move(st, k, lim, profile, zone))
    for a, b in zip(moves[:-1], moves[1:], strict=True):
        if a.zone is not None and a.profile is not b.profile:
            raise ArmtrajError(f"steps[{a.index}].zone: cannot blend into move {b.number}: "
                               f"move {a.number} is {a.profile.value} and move {b.number} "
                               f"{b.profile.value}; a chain is timed as one, with one profile",
                               field=f"steps[{a.index}].zone")
    program = Program(robot=robot, robot_name=robot.name, limits=lim, profile=profile,
                      period=float(period), g_p=float(g_p), g_v=G_V, q_start=q0,
                      moves=tuple(moves), source="<python>", name="plan_moves")
    return plan_program(program, budget=budget)
