"""Thin conveniences that build one classic move (PTP, LIN, CIRC) as a :class:`Trajectory`.

Each is the structured API in one call: the geometric path, the IK along it for Cartesian moves,
and a classic time law from :mod:`armtraj.timing.classic`. Chain them into a
:class:`~armtraj.trajectory.TrajectorySequence` by starting each move at ``previous.q_end``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from armtraj._typing import ArrayLike
from armtraj.path.cartesian import CartesianArc, CartesianLine, CartesianPath
from armtraj.path.ik_path import joint_path_from_cartesian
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
    from armtraj.robot.model import Robot

__all__ = ["circ_move", "lin_move", "ptp_move"]


def ptp_move(
    robot: Robot,
    q0: ArrayLike,
    q1: ArrayLike,
    limits: Limits,
    *,
    law: TimeLaw = TimeLaw.TRAPEZOID,
) -> Trajectory:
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
    ptp = SynchronizedPTP.from_limits(
        robot.check_q(q0, "q0"), robot.check_q(q1, "q1"), limits, law=law
    )
    return Trajectory(robot, ptp.path, ptp.scaling)


def _cartesian(
    robot: Robot,
    cpath: CartesianPath,
    q_start: ArrayLike,
    speed: float,
    acceleration: float,
    angular_speed: float,
    angular_acceleration: float,
    law: TimeLaw,
    g_p: float,
    g_r: float,
    move: int | None,
    arc_acceleration: ArcAcceleration = ArcAcceleration.TOTAL,
) -> Trajectory:
    path = joint_path_from_cartesian(robot, cpath, q_start, g_p=g_p, g_r=g_r, move=move)
    scaling = cartesian_scaling(
        cpath,
        speed=speed,
        acceleration=acceleration,
        angular_speed=angular_speed,
        angular_acceleration=angular_acceleration,
        law=law,
        arc_acceleration=arc_acceleration,
    )
    return Trajectory(robot, path, scaling)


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
) -> Trajectory:
    """A straight tool line from the tool pose of ``q_start`` to ``T_goal``.

    Args:
        robot: The robot.
        q_start: ``(dof,)`` start joints; its IK branch is kept.
        T_goal: ``(4, 4)`` goal pose ``T_base_tool``.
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
    q0 = robot.check_q(q_start, "q_start")
    cpath = CartesianLine(robot.fk(q0), np.asarray(T_goal, dtype=float))
    return _cartesian(
        robot,
        cpath,
        q0,
        speed,
        acceleration,
        angular_speed,
        angular_acceleration,
        law,
        g_p,
        g_r,
        move,
    )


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
) -> Trajectory:
    """A circular tool arc from the tool pose of ``q_start`` through ``via`` to ``T_goal``.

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
    q0 = robot.check_q(q_start, "q_start")
    cpath = CartesianArc.through(robot.fk(q0), via, T_goal, full_circle=full_circle)
    return _cartesian(
        robot,
        cpath,
        q0,
        speed,
        acceleration,
        angular_speed,
        angular_acceleration,
        law,
        g_p,
        g_r,
        move,
        arc_acceleration,
    )
