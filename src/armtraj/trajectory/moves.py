"""One move as a :class:`Trajectory`: the move pipeline every planner goes through.

:func:`plan_move` takes a move type of :mod:`armtraj.motion` (``Ptp``, ``Lin``, ``Circ``,
``Spline``), builds its joint path from a start configuration and times it with a
:class:`~armtraj.motion.Profile` (time-optimal or a classic law) under limits, from a start to
an end path speed. Motion programs (:func:`armtraj.program.plan_program`) plan each of their
moves with it, and the builders :func:`ptp`, :func:`lin`, :func:`circ` and :func:`spline`
(also ``armtraj.ptp``, ...) are it in one call. Chain moves into a
:class:`~armtraj.trajectory.TrajectorySequence` by starting each at ``previous.q_end``.

:func:`ptp_move`, :func:`lin_move` and :func:`circ_move` are the classic moves timed by
explicit speeds instead of limits: a synchronised PTP (:class:`SynchronizedPTP`) and the
Cartesian profiles of :func:`~armtraj.timing.classic.cartesian_scaling` on the same paths.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from armtraj._typing import ArrayLike
from armtraj.errors import ArmtrajError
from armtraj.motion.kinds import Circ, Lin, MoveType, Profile, Ptp, Spline
from armtraj.timing.classic import (
    ArcAcceleration,
    SynchronizedPTP,
    TimeLaw,
    cartesian_scaling,
)
from armtraj.tolerances import G_P, G_R
from armtraj.trajectory.trajectory import Trajectory

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.limits import Limits
    from armtraj.path.base import JointPath
    from armtraj.robot.model import Robot
    from armtraj.timing.base import TimeScaling
    from armtraj.timing.topp import TimeOptimalResult

__all__ = [
    "MoveTrajectory",
    "circ",
    "circ_move",
    "lin",
    "lin_move",
    "plan_move",
    "ptp",
    "ptp_move",
    "spline",
]


class MoveTrajectory(Trajectory):
    """A :class:`Trajectory` of one move, with how it was timed.

    Args:
        robot: The robot (``None`` for joint-only work, where :class:`Trajectory` allows it).
        path: The move's joint path.
        scaling: Its time scaling, from 0 to ``path.s_end``.
        profile: The time law that made ``scaling`` (``None`` for a law given by speeds).
        result: The solver's :class:`~armtraj.timing.topp.TimeOptimalResult` for an
            ``OPTIMAL`` move (its ``grid`` and ``active`` name the binding constraint along
            s, ``max_ratio`` its own dense check), else ``None``.
    """

    def __init__(
        self,
        robot: Robot | None,
        path: JointPath,
        scaling: TimeScaling,
        *,
        profile: Profile | None = None,
        result: TimeOptimalResult | None = None,
    ) -> None:
        super().__init__(robot, path, scaling)
        self.profile = profile
        self.result = result


def plan_move(
    robot: Robot,
    move: MoveType,
    q_start: ArrayLike,
    limits: Limits | None = None,
    *,
    profile: Profile = Profile.OPTIMAL,
    sd_start: float = 0.0,
    sd_end: float = 0.0,
    g_p: float = G_P,
    g_r: float = G_R,
) -> MoveTrajectory:
    """Build a move's joint path from ``q_start`` and time it: the one move pipeline.

    Args:
        robot: The robot.
        move: The move (:class:`~armtraj.motion.Ptp`, ``Lin``, ``Circ`` or ``Spline``).
        q_start: ``(dof,)`` start configuration, rad (m for prismatic joints); Cartesian
            moves start at its tool pose and keep its IK branch.
        limits: The limits that hold during the move (default the robot's own,
            :meth:`Limits.from_robot`).
        profile: The time law (see :func:`armtraj.motion.time_law`).
        sd_start: Path speed at the start, (unit of s)/s (s in ``[0, 1]`` for PTP and
            spline, the tool's arc length in m for LIN and CIRC); ``OPTIMAL`` only.
        sd_end: Path speed at the end, same unit; ``OPTIMAL`` only.
        g_p: Cartesian position tolerance of the IK along LIN and CIRC paths, m.
        g_r: Cartesian orientation tolerance, rad.

    Returns:
        The :class:`MoveTrajectory` (``.path``, ``.scaling``, ``.profile``, ``.result``).

    Raises:
        ArmtrajError: Bad input, a move that does not move ("nothing to move"), end speeds
            with a classic profile; ``UnreachableError``, ``JointLimitError``,
            ``SingularityError`` from the IK; ``InfeasibleError`` when no time law meets the
            limits; ``UnlimitedMotionError`` when no finite limit sets the duration.
    """
    if not isinstance(move, MoveType):
        raise ArmtrajError(f"move must be a move type (Ptp, Lin, Circ, Spline), got "
                           f"{type(move).__name__}", field="move")
    if limits is None:
        from armtraj.limits import Limits

        limits = Limits.from_robot(robot)
    path = move.joint_path(robot, q_start, g_p=g_p, g_r=g_r)
    scaling, result = move.time_law(robot, path, limits, profile, sd_start=sd_start,
                                    sd_end=sd_end)
    return MoveTrajectory(robot, path, scaling, profile=profile, result=result)


def ptp(
    robot: Robot,
    q_start: ArrayLike,
    target: ArrayLike,
    limits: Limits | None = None,
    *,
    profile: Profile = Profile.OPTIMAL,
    sd_start: float = 0.0,
    sd_end: float = 0.0,
) -> MoveTrajectory:
    """A joint-space move to joints or to a pose (:class:`~armtraj.motion.Ptp`).

    Args:
        robot: The robot.
        q_start: ``(dof,)`` start joints, rad.
        target: ``(dof,)`` target joints, rad, or a ``(4, 4)`` tool pose (IK nearest
            ``q_start``).
        limits: The move's limits (default the robot's own).
        profile: The time law.
        sd_start: Start path speed, 1/s (s runs over [0, 1]).
        sd_end: End path speed, 1/s.

    Returns:
        The move (see :func:`plan_move`, which also lists the errors).
    """
    t = np.asarray(target, dtype=float)
    move = Ptp(pose=t) if t.shape == (4, 4) else Ptp(joints=t)
    return plan_move(robot, move, q_start, limits, profile=profile, sd_start=sd_start,
                     sd_end=sd_end)


def lin(
    robot: Robot,
    q_start: ArrayLike,
    pose: ArrayLike,
    limits: Limits | None = None,
    *,
    profile: Profile = Profile.OPTIMAL,
    sd_start: float = 0.0,
    sd_end: float = 0.0,
    g_p: float = G_P,
    g_r: float = G_R,
) -> MoveTrajectory:
    """A straight tool line from the tool pose of ``q_start`` (:class:`~armtraj.motion.Lin`).

    Args:
        robot: The robot.
        q_start: ``(dof,)`` start joints; its IK branch is kept.
        pose: ``(4, 4)`` goal pose ``T_world_tool``.
        limits: The move's limits (default the robot's own).
        profile: The time law.
        sd_start: Start tool speed along the line, m/s.
        sd_end: End tool speed, m/s.
        g_p: Path position tolerance, m.
        g_r: Path orientation tolerance, rad.

    Returns:
        The move (see :func:`plan_move`, which also lists the errors).
    """
    return plan_move(robot, Lin(pose=np.asarray(pose, dtype=float)), q_start, limits,
                     profile=profile, sd_start=sd_start, sd_end=sd_end, g_p=g_p, g_r=g_r)


def circ(
    robot: Robot,
    q_start: ArrayLike,
    via: ArrayLike,
    pose: ArrayLike,
    limits: Limits | None = None,
    *,
    full_circle: bool = False,
    profile: Profile = Profile.OPTIMAL,
    sd_start: float = 0.0,
    sd_end: float = 0.0,
    g_p: float = G_P,
    g_r: float = G_R,
) -> MoveTrajectory:
    """A circular tool arc through ``via`` to ``pose`` (:class:`~armtraj.motion.Circ`).

    For a turn about an axis, use ``plan_move(robot, Circ(centre=..., normal=..., angle=...),
    q_start, limits)``.

    Args:
        robot: The robot.
        q_start: ``(dof,)`` start joints; the arc starts at its tool pose.
        via: ``(3,)`` via point, m.
        pose: ``(4, 4)`` goal pose.
        limits: The move's limits (default the robot's own).
        full_circle: Go on past the goal back to the start.
        profile: The time law.
        sd_start: Start tool speed along the arc, m/s.
        sd_end: End tool speed, m/s.
        g_p: Path position tolerance, m.
        g_r: Path orientation tolerance, rad.

    Returns:
        The move (see :func:`plan_move`, which also lists the errors).
    """
    move = Circ(via=np.asarray(via, dtype=float), pose=np.asarray(pose, dtype=float),
                full_circle=full_circle)
    return plan_move(robot, move, q_start, limits, profile=profile, sd_start=sd_start,
                     sd_end=sd_end, g_p=g_p, g_r=g_r)


def spline(
    robot: Robot,
    q_start: ArrayLike,
    via: ArrayLike,
    limits: Limits | None = None,
    *,
    profile: Profile = Profile.OPTIMAL,
    sd_start: float = 0.0,
    sd_end: float = 0.0,
) -> MoveTrajectory:
    """A clamped joint spline through via points (:class:`~armtraj.motion.Spline`).

    Args:
        robot: The robot.
        q_start: ``(dof,)`` start joints, rad.
        via: ``(n, dof)`` via joints (the last is the end), rad, or ``(n, 4, 4)`` via poses
            (each solved by IK continuously from the previous one).
        limits: The move's limits (default the robot's own).
        profile: The time law.
        sd_start: Start path speed, 1/s (s runs over [0, 1]).
        sd_end: End path speed, 1/s.

    Returns:
        The move (see :func:`plan_move`, which also lists the errors).
    """
    v = np.asarray(via, dtype=float)
    move = Spline(poses=v) if v.ndim == 3 else Spline(joints=v)
    return plan_move(robot, move, q_start, limits, profile=profile, sd_start=sd_start,
                     sd_end=sd_end)


def ptp_move(
    robot: Robot,
    q0: ArrayLike,
    q1: ArrayLike,
    limits: Limits,
    *,
    law: TimeLaw = TimeLaw.TRAPEZOID,
) -> MoveTrajectory:
    """A synchronised joint-space move within the joint velocity and acceleration limits.

    Args:
        robot: The robot.
        q0: ``(dof,)`` start joints, rad.
        q1: ``(dof,)`` end joints, rad.
        limits: Joint velocity and acceleration limits (asymmetric bounds honoured).
        law: Time law.

    Returns:
        The trajectory (its scaling is :attr:`SynchronizedPTP.scaling`).

    Raises:
        ArmtrajError: No motion, or no finite acceleration limit on a moving joint.
    """
    sync = SynchronizedPTP.from_limits(
        robot.check_q(q0, "q0"), robot.check_q(q1, "q1"), limits, law=law
    )
    return MoveTrajectory(robot, sync.path, sync.scaling)


def _cartesian(
    robot: Robot,
    move: Lin | Circ,
    q_start: ArrayLike,
    speed: float,
    acceleration: float,
    angular_speed: float,
    angular_acceleration: float,
    law: TimeLaw,
    g_p: float,
    g_r: float,
    number: int | None,
    arc_acceleration: ArcAcceleration = ArcAcceleration.TOTAL,
) -> MoveTrajectory:
    path = move.joint_path(robot, q_start, g_p=g_p, g_r=g_r, move=number)
    scaling = cartesian_scaling(
        path.cartesian,  # type: ignore[attr-defined]
        speed=speed,
        acceleration=acceleration,
        angular_speed=angular_speed,
        angular_acceleration=angular_acceleration,
        law=law,
        arc_acceleration=arc_acceleration,
    )
    return MoveTrajectory(robot, path, scaling)


def lin_move(
    robot: Robot,
    q_start: ArrayLike,
    T_goal: ArrayLike,
    *,
    speed: float,
    acceleration: float,
    angular_speed: float = math.inf,
    angular_acceleration: float = math.inf,
    law: TimeLaw = TimeLaw.TRAPEZOID,
    g_p: float = G_P,
    g_r: float = G_R,
    move: int | None = None,
) -> MoveTrajectory:
    """A straight tool line from the tool pose of ``q_start`` to ``T_goal``, timed by speeds.

    The path is :class:`~armtraj.motion.Lin`'s; the time law is
    :func:`~armtraj.timing.classic.cartesian_scaling` on the line.

    Args:
        robot: The robot.
        q_start: ``(dof,)`` start joints; its IK branch is kept.
        T_goal: ``(4, 4)`` goal pose ``T_world_tool``.
        speed: Tool speed limit, m/s.
        acceleration: Tool acceleration limit, m/s².
        angular_speed: Tool angular speed limit, rad/s.
        angular_acceleration: Tool angular acceleration limit, rad/s².
        law: Time law.
        g_p: Path position tolerance, m.
        g_r: Path orientation tolerance, rad.
        move: Move number (counted from 1) for messages.

    Raises:
        ArmtrajError: Bad input; ``UnreachableError``, ``JointLimitError``,
            ``SingularityError`` from the IK along the line, with where.
    """
    return _cartesian(robot, Lin(pose=np.asarray(T_goal, dtype=float)), q_start, speed,
                      acceleration, angular_speed, angular_acceleration, law, g_p, g_r, move)


def circ_move(
    robot: Robot,
    q_start: ArrayLike,
    via: ArrayLike,
    T_goal: ArrayLike,
    *,
    speed: float,
    acceleration: float,
    angular_speed: float = math.inf,
    angular_acceleration: float = math.inf,
    law: TimeLaw = TimeLaw.TRAPEZOID,
    arc_acceleration: ArcAcceleration = ArcAcceleration.TOTAL,
    full_circle: bool = False,
    g_p: float = G_P,
    g_r: float = G_R,
    move: int | None = None,
) -> MoveTrajectory:
    """A circular tool arc from the tool pose of ``q_start`` through ``via``, timed by speeds.

    The path is :class:`~armtraj.motion.Circ`'s; the time law is
    :func:`~armtraj.timing.classic.cartesian_scaling` on the arc.

    Args:
        robot: The robot.
        q_start: ``(dof,)`` start joints; its IK branch is kept.
        via: ``(3,)`` via point (or a (4, 4) pose whose position is used), m.
        T_goal: ``(4, 4)`` goal pose.
        speed: Tool speed limit, m/s.
        acceleration: Tool acceleration limit, m/s² (see ``arc_acceleration``).
        angular_speed: Tool angular speed limit, rad/s.
        angular_acceleration: Tool angular acceleration limit, rad/s².
        law: Time law.
        arc_acceleration: Whether ``acceleration`` bounds the total or the tangential part.
        full_circle: Go on past the goal back to the start (a full circle).
        g_p: Path position tolerance, m.
        g_r: Path orientation tolerance, rad.
        move: Move number (counted from 1) for messages.

    Raises:
        ArmtrajError: Collinear or coincident points (named), bad input; IK errors with where.
    """
    v = np.asarray(via, dtype=float)
    v = v[:3, 3] if v.shape == (4, 4) else v
    m = Circ(via=v, pose=np.asarray(T_goal, dtype=float), full_circle=full_circle)
    return _cartesian(robot, m, q_start, speed, acceleration, angular_speed,
                      angular_acceleration, law, g_p, g_r, move, arc_acceleration)
