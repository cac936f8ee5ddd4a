"""Retime joint waypoints time-optimally, the way planners' outputs are retimed.

:func:`retime` builds the clamped C2 cubic spline through the waypoints over uniformly spaced
``s`` in ``[0, 1]`` (the same path as toppra's ``SplineInterpolator(ss, qs, bc_type="clamped")``)
and returns the time-optimal trajectory along it under the given limits: a
:class:`~armtraj.trajectory.moves.MoveTrajectory` (``traj.at_time(t)``, ``traj(t)``,
``traj.path``, ``traj.scaling``), the solver's result on ``traj.result``. It works without a
robot for joint limits alone.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from armtraj._typing import ArrayLike
from armtraj.errors import ArmtrajError
from armtraj.limits import Limits
from armtraj.motion.kinds import Profile
from armtraj.path.joint import JointSpline, SplineEnd
from armtraj.timing.topp import Backend, solve_time_optimal
from armtraj.tolerances import ZERO_MOTION_TOL
from armtraj.trajectory.moves import MoveTrajectory

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.robot.model import Robot

__all__ = ["retime"]


def retime(
    waypoints: ArrayLike,
    *,
    joint_velocity: ArrayLike,
    joint_acceleration: ArrayLike,
    joint_torque: ArrayLike | None = None,
    robot: Robot | None = None,
    joint_velocity_min: ArrayLike | None = None,
    joint_acceleration_min: ArrayLike | None = None,
    joint_torque_min: ArrayLike | None = None,
    limits: Limits | None = None,
    end: SplineEnd = SplineEnd.CLAMPED,
    sd_start: float = 0.0,
    sd_end: float = 0.0,
    grid_points: int | None = None,
    backend: Backend = Backend.NUMBA,
) -> MoveTrajectory:
    """Time-optimal retiming of joint waypoints through a cubic spline.

    Args:
        waypoints: ``(n, dof)`` joint positions, rad (m for prismatic joints), ``n >= 2``.
        joint_velocity: ``(dof,)`` or scalar upper joint velocity bound, rad/s.
        joint_acceleration: ``(dof,)`` or scalar upper joint acceleration bound, rad/s².
        joint_torque: ``(dof,)`` or scalar torque bound, N·m (needs ``robot``).
        robot: The robot model, needed for torque (and for ``limits`` with tool limits).
        joint_velocity_min: Lower velocity bound (default ``-joint_velocity``).
        joint_acceleration_min: Lower acceleration bound (default ``-joint_acceleration``).
        joint_torque_min: Lower torque bound (default ``-joint_torque``).
        limits: Further limits (tool speed, ...); the joint arguments above replace its joint
            fields.
        end: End condition of the spline (clamped: zero dq/ds at both ends).
        sd_start: Path speed at the start, 1/s (s runs from 0 to 1).
        sd_end: Path speed at the end, 1/s.
        grid_points: Initial grid size (default: the solver's).
        backend: Kernel or plain-Python reference.

    Returns:
        The :class:`~armtraj.trajectory.moves.MoveTrajectory` along the spline: ``.path`` is
        the :class:`~armtraj.path.joint.JointSpline`, ``.scaling`` the time-optimal scaling,
        ``.result`` the solver's :class:`~armtraj.timing.topp.TimeOptimalResult` (``grid``,
        ``active``, ``max_ratio``), ``.at_time(t)`` / ``traj(t)`` the joint states; with a
        ``robot``, also the tool quantities and the dense ``check``.

    Raises:
        ArmtrajError: Bad waypoints or limits; all waypoints equal ("nothing to move").
        InfeasibleError: No time scaling satisfies the limits.
        UnlimitedMotionError: A moving joint is bounded by no finite limit somewhere along the
            spline (infinite limits), so the duration would be meaningless.
    """
    q = np.asarray(waypoints, dtype=float)
    if q.ndim != 2 or q.shape[0] < 2 or q.shape[1] < 1:
        raise ArmtrajError(
            f"retime: waypoints must be (n, dof) with n >= 2, got shape {q.shape}",
            field="waypoints", value=q.shape,
        )
    if not np.all(np.isfinite(q)):
        bad = np.argwhere(~np.isfinite(q))[0]
        raise ArmtrajError(
            f"retime: waypoint {int(bad[0]) + 1} joint {int(bad[1]) + 1} is not finite",
            field="waypoints", value=float(q[tuple(bad)]),
        )
    dof = q.shape[1]
    if np.max(np.abs(q - q[0])) <= ZERO_MOTION_TOL:
        raise ArmtrajError(
            f"retime: all {q.shape[0]} waypoints are the same configuration: nothing to move",
            field="waypoints", reason="nothing to move",
        )
    if robot is not None and robot.dof != dof:
        raise ArmtrajError(
            f"retime: waypoints have {dof} joints but robot {robot.name} has {robot.dof}",
            field="waypoints", value=dof,
        )
    if joint_torque is not None and robot is None:
        raise ArmtrajError("retime: joint_torque needs robot=...", field="robot")
    base = limits if limits is not None else Limits(dof=dof)
    if base.dof != dof:
        raise ArmtrajError(f"retime: limits have dof {base.dof}, waypoints {dof}",
                           field="limits.dof", value=base.dof)
    changes: dict[str, Any] = {
        "joint_velocity": joint_velocity,
        "joint_velocity_min": joint_velocity_min,
        "joint_acceleration": joint_acceleration,
        "joint_acceleration_min": joint_acceleration_min,
    }
    if joint_torque is not None:
        changes["joint_torque"] = joint_torque
        changes["joint_torque_min"] = joint_torque_min
    lim = Limits(
        dof=dof,
        **{
            "joint_velocity": base.joint_velocity,
            "joint_acceleration": base.joint_acceleration,
            "joint_torque": base.joint_torque,
            "joint_torque_min": base.joint_torque_min,
            "tool_speed": base.tool_speed,
            "tool_acceleration": base.tool_acceleration,
            "tool_angular_speed": base.tool_angular_speed,
            "tool_angular_acceleration": base.tool_angular_acceleration,
            **changes,
        },
    )
    s_knots = np.linspace(0.0, 1.0, q.shape[0])
    if end is SplineEnd.GIVEN:
        raise ArmtrajError("retime: end=GIVEN is not supported (use CLAMPED, NATURAL or "
                           "NOT_A_KNOT)", field="end", value=end)
    path = JointSpline(s_knots, q, end=end)
    res = solve_time_optimal(robot, path, lim, sd_start=sd_start, sd_end=sd_end,
                             grid_points=grid_points, backend=backend)
    if not math.isfinite(res.duration):  # pragma: no cover - the solver refuses these
        raise ArmtrajError("retime: internal error: non-finite duration")
    return MoveTrajectory(robot, path, res.scaling, profile=Profile.OPTIMAL, result=res)
