"""A trajectory is a path composed with a time scaling: ``q(t) = q(s(t))``.

With ``ṡ`` and ``s̈`` from the scaling and ``q'``, ``q''`` from the path, the chain rule gives
``q̇ = q' ṡ`` and ``q̈ = q' s̈ + q'' ṡ²``. The tool pose, twist and acceleration come from the
robot's forward kinematics of the composed joint motion (so they describe what the joints
actually do, not the geometric path they approximate).
"""

from __future__ import annotations

import abc
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple, cast

import numpy as np

from armtraj._typing import ArrayLike, FloatArray
from armtraj.errors import ArmtrajError
from armtraj.path.base import JointPath
from armtraj.timing.base import TimeScaling
from armtraj.tolerances import CHECK_DT

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.budget import Budget
    from armtraj.limits import Limits
    from armtraj.robot.model import Robot
    from armtraj.trajectory.check import CheckReport
    from armtraj.trajectory.sequence import TrajectorySequence

__all__ = [
    "JointSample",
    "SETPOINT_SECONDS",
    "Trajectory",
    "TrajectorySample",
    "sample_bytes",
    "time_grid",
    "time_grid_count",
    "time_grid_size",
]

#: Estimated time to sample one setpoint (joint states and tool kinematics), s; measured
#: about 0.6 µs on this project's 2-core machines, kept with a margin.
SETPOINT_SECONDS: float = 2e-6


def sample_bytes(dof: int) -> int:
    """Estimated peak memory of one row of a :class:`TrajectorySample`, bytes.

    A row holds ``q``, ``qd``, ``qdd`` (``3 dof`` floats), the tool pose (16), twist and
    acceleration (12), ``t``, ``s`` and ``move`` (3); the factor 2.5 covers the temporaries of
    the sampling (per-move pieces, the kinematics).

    Args:
        dof: Number of joints.
    """
    return int(8 * (3 * dof + 31) * 2.5)


def time_grid_size(duration: float, step: float, extra: int = 0) -> float:
    """The number of times :func:`time_grid` returns, computed without making them.

    Args:
        duration: End time, s.
        step: Spacing, s, > 0.
        extra: Number of extra times.

    Returns:
        The count (``inf`` for a non-finite duration or step); a float, as it may not fit an
        allocation.
    """
    h = float(step)
    if not math.isfinite(h) or h <= 0:
        raise ArmtrajError(
            f"time step must be finite and > 0 s, got {step}", field="period", value=step
        )
    n = float(duration) / h
    return n + 2.0 + extra if math.isfinite(n) else math.inf



class JointSample(NamedTuple):
    """Joint states at ``N`` times: ``q`` (rad or m), ``qd`` (/s), ``qdd`` (/s²), each (N, dof)."""

    q: FloatArray
    qd: FloatArray
    qdd: FloatArray


class TrajectorySample(NamedTuple):
    """A trajectory sampled at ``N`` times.

    Attributes:
        q: ``(N, dof)`` joint positions, rad (m for prismatic joints).
        qd: ``(N, dof)`` joint velocities, rad/s.
        qdd: ``(N, dof)`` joint accelerations, rad/s².
        T_base_tool: ``(N, 4, 4)`` tool poses.
        twist: ``(N, 6)`` tool ``[v; ω]`` in the base frame, m/s and rad/s.
        accel: ``(N, 6)`` tool ``[a; α]`` (classical acceleration of the tool point), m/s² and
            rad/s².
        t: ``(N,)`` times, s (from the start of the trajectory or sequence).
        s: ``(N,)`` path parameter of the move at each time.
        move: ``(N,)`` int, index of the move (0 for a single trajectory).
    """

    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    T_base_tool: FloatArray
    twist: FloatArray
    accel: FloatArray
    t: FloatArray
    s: FloatArray
    move: np.ndarray


def _times(t: ArrayLike) -> FloatArray:
    ta = np.atleast_1d(np.asarray(t, dtype=float))
    if ta.ndim != 1 or not np.all(np.isfinite(ta)):
        raise ArmtrajError(
            f"time t must be a finite scalar or 1-D array, got shape {ta.shape}", field="t"
        )
    return ta


def time_grid_count(duration: float, step: float) -> int:
    """``time_grid(duration, step).size`` exactly, without making the grid.

    Args:
        duration: End time, s, finite and >= 0.
        step: Spacing, s, finite and > 0.

    Returns:
        The number of times (a Python int: it may be far larger than any array).
    """
    h = float(step)
    if not (math.isfinite(h) and h > 0 and math.isfinite(duration)):
        raise ArmtrajError(
            f"time step must be finite and > 0 s, got {step}", field="period", value=step
        )
    n = int(math.floor(duration / h + 1e-9))
    thr = duration - 1e-12 * max(1.0, duration)
    m = min(n + 1, max(0, math.ceil(thr / h)))  # k = 0 ... m - 1 have k h < thr
    while m > 0 and (m - 1) * h >= thr:
        m -= 1
    while m < n + 1 and m * h < thr:
        m += 1
    return m + 1


def time_grid(duration: float, step: float, extra: ArrayLike = ()) -> FloatArray:
    """Times ``0, step, 2 step, ...`` up to and including ``duration`` exactly, plus ``extra``.

    Args:
        duration: End time, s.
        step: Spacing, s, > 0.
        extra: Further times in ``[0, duration]`` to include (e.g. phase switches).

    Returns:
        ``(N,)`` sorted unique times, the last one equal to ``duration``.
    """
    h = float(step)
    if not math.isfinite(h) or h <= 0:
        raise ArmtrajError(
            f"time step must be finite and > 0 s, got {step}", field="period", value=step
        )
    n = int(math.floor(duration / h + 1e-9))
    t = np.arange(n + 1) * h
    t = t[t < duration - 1e-12 * max(1.0, duration)]
    ex = np.asarray(extra, dtype=float).ravel()
    ex = ex[(ex >= 0.0) & (ex <= duration)]
    return np.unique(np.concatenate([t, ex, [duration]]))


class _TimedMotion(abc.ABC):
    """What :class:`Trajectory` and :class:`TrajectorySequence` share.

    A subclass gives ``robot``, ``duration`` and ``sample``; the joint count, the interpolation
    grid and the dense check follow from them the same way for one move or many.
    """

    robot: Robot

    @property
    @abc.abstractmethod
    def duration(self) -> float:
        """Total time, s."""

    @abc.abstractmethod
    def sample(self, t: ArrayLike) -> TrajectorySample:
        """Sample joint and tool states at times ``t``, s."""

    @property
    def dof(self) -> int:
        """Number of joints."""
        return self.robot.dof

    def setpoints(self, period: float, *, budget: Budget | None = None) -> TrajectorySample:
        """Samples at the interpolation period, including ``t = duration`` exactly.

        Args:
            period: Interpolation period, s (the paper uses 0.1 s; controllers 1-12 ms).
            budget: Memory and time budget (default :class:`~armtraj.budget.Budget()`); the
                count ``duration / period`` is checked before anything is sampled.

        Raises:
            ArmtrajError: The period is not finite and > 0.
            BudgetError: The setpoints would exceed the budget.
        """
        from armtraj.budget import Budget

        n = time_grid_size(self.duration, float(period))
        (Budget() if budget is None else budget).require(
            f"setpoints at the {period:g} s period over {self.duration:.6g} s", n,
            bytes_per_sample=sample_bytes(self.dof), seconds_per_sample=SETPOINT_SECONDS,
            cause="period",
            hint="raise the period, or shorten the motion (its speed and limits set its duration)",
        )
        return self.sample(time_grid(self.duration, period))

    def check(
        self,
        limits: Limits | Sequence[Limits],
        *,
        dt: float = CHECK_DT,
        robot: Robot | None = None,
        budget: Budget | None = None,
    ) -> CheckReport:
        """Independent dense check of every limit; see :func:`armtraj.trajectory.check.check`."""
        from armtraj.trajectory.check import check

        # Only the two concrete motions derive from this class; check() takes either.
        motion = cast("Trajectory | TrajectorySequence", self)
        return check(motion, limits, dt=dt, robot=robot, budget=budget)


class Trajectory(_TimedMotion):
    """A joint path timed by a scaling: ``q(t) = path(scaling(t))``.

    Args:
        robot: The robot (for forward kinematics and the dense check).
        path: A :class:`~armtraj.path.base.JointPath` (for a Cartesian move, the
            :class:`~armtraj.path.ik_path.CartesianJointPath` from the IK along the path).
        scaling: A :class:`~armtraj.timing.base.TimeScaling` from 0 to ``path.s_end``.

    Raises:
        ArmtrajError: The path and scaling do not span the same s, or the dofs differ.
    """

    def __init__(self, robot: Robot, path: JointPath, scaling: TimeScaling) -> None:
        if path.dof != robot.dof:
            raise ArmtrajError(
                f"trajectory: path has {path.dof} joints but robot {robot.name} has {robot.dof}",
                field="path",
            )
        if not math.isclose(path.s_end, scaling.s_end, rel_tol=1e-9, abs_tol=1e-12):
            raise ArmtrajError(
                f"trajectory: the scaling ends at s = {scaling.s_end} but the path at "
                f"s = {path.s_end}; they must match",
                field="scaling",
                value=scaling.s_end,
            )
        self.robot = robot
        self.path = path
        self.scaling = scaling

    @property
    def duration(self) -> float:
        """Total time, s."""
        return float(self.scaling.duration)

    @property
    def durations(self) -> tuple[float, ...]:
        """Per-move durations (one move), s."""
        return (self.duration,)

    @property
    def moves(self) -> tuple[Trajectory, ...]:
        """The moves (this one)."""
        return (self,)

    @property
    def q_start(self) -> FloatArray:
        """``(dof,)`` joints at t = 0."""
        return self.joint_sample(0.0).q[0]

    @property
    def q_end(self) -> FloatArray:
        """``(dof,)`` joints at t = duration."""
        return self.joint_sample(self.duration).q[0]

    def _joint(self, ta: FloatArray) -> tuple[FloatArray, JointSample]:
        sc = self.scaling.evaluate(ta)
        s = np.clip(sc.s, 0.0, self.path.s_end)
        ps = self.path.evaluate(s)
        sd, sdd = sc.sd[:, None], sc.sdd[:, None]
        return s, JointSample(ps.q, ps.dq * sd, ps.dq * sdd + ps.ddq * sd * sd)

    def joint_sample(self, t: ArrayLike) -> JointSample:
        """Joint states only (no kinematics), for fast reference generation.

        Args:
            t: ``(N,)`` or scalar times, s (clipped to ``[0, duration]``).

        Returns:
            A :class:`JointSample` of ``(N, dof)`` arrays.
        """
        return self._joint(_times(t))[1]

    def sample(self, t: ArrayLike) -> TrajectorySample:
        """Sample joint and tool states.

        Args:
            t: ``(N,)`` or scalar times, s; outside ``[0, duration]`` the end states are held.

        Returns:
            A :class:`TrajectorySample` with ``N`` rows.
        """
        ta = _times(t)
        s, js = self._joint(ta)
        return _with_tool(
            self.robot, js, np.clip(ta, 0.0, self.duration), s, np.zeros(ta.size, dtype=int)
        )

    def __repr__(self) -> str:
        return (
            f"Trajectory({type(self.path).__name__}, {type(self.scaling).__name__}, "
            f"duration={self.duration:.6g} s)"
        )


def _with_tool(
    robot: Robot, js: JointSample, t: FloatArray, s: FloatArray, move: np.ndarray
) -> TrajectorySample:
    from armtraj.robot.kinematics import tool_state

    T, twist, accel = tool_state(robot, js.q, js.qd, js.qdd)
    return TrajectorySample(js.q, js.qd, js.qdd, T, twist, accel, t, s, move)
