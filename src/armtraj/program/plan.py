"""Turning a validated program into timed trajectories with the path, timing and IK layers.

For each move, in order, from the configuration the previous move ended in:

* ``ptp`` to joints: a straight joint line; to a pose: the IK solution within the joint limits
  nearest the current configuration (:func:`armtraj.robot.ik.ik`), then a straight joint line;
* ``lin``: :class:`~armtraj.path.cartesian.CartesianLine` from the current tool pose, followed
  by IK along the path (``joint_path_from_cartesian``);
* ``circ``: :class:`~armtraj.path.cartesian.CartesianArc` through the via point, or about the
  centre;
* ``spline``: a clamped :class:`~armtraj.path.joint.JointSpline` through the via joints (or
  through IK solutions of the via poses, each continuous from the previous one), knots placed by
  cumulative chord length in joint space.

An omitted target orientation is the current tool orientation. The move is then timed by its
profile: ``optimal`` with :func:`armtraj.timing.topp.solve_time_optimal` under the move's
limits; ``trapezoid``, ``cubic`` and ``quintic`` with the classic law of
:mod:`armtraj.timing.classic` whose speed and acceleration bounds on s keep every joint and tool
limit (see :func:`classic_bounds`).

Every error raised on the way is re-raised with the move named (``move N``, counted from 1, its
kind and YAML line) and, in its details, ``move`` (the 0-based index into ``program.moves``)
and ``move_number`` (the 1-based number the message shows), keeping its type
(``UnreachableError`` keeps ``distance``).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from armtraj._typing import FloatArray, frozen
from armtraj.errors import ArmtrajError, InfeasibleError, UnlimitedMotionError, UnreachableError
from armtraj.limits import Limits, unlimited_message
from armtraj.program.model import (
    CircMove,
    LinMove,
    Move,
    PoseTarget,
    Profile,
    Program,
    PtpMove,
    SplineMove,
)
from armtraj.robot.model import Robot
from armtraj.tolerances import ZERO_MOTION_TOL

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.budget import Budget
    from armtraj.path.base import JointPath
    from armtraj.timing.base import TimeScaling

__all__ = ["PlannedMove", "Plan", "Progress", "classic_bounds", "plan_program"]

#: A progress callback: fraction done in [0, 1] and a short label of the current stage.
Progress = Callable[[float, str], None]

log = logging.getLogger(__name__)

#: The reader's default interpolation period, s: a plan whose setpoints fit at this period but
#: not at the program's is refused with cause ``period``.
DEFAULT_PERIOD = 0.01

#: Samples of s used to bound a path's derivatives for the classic laws.
CLASSIC_SAMPLES = 2001


@dataclass(frozen=True)
class PlannedMove:
    """One planned move.

    Args:
        move: The program's move.
        path: The joint path (a ``CartesianJointPath`` for lin/circ, whose ``.cartesian`` is the
            geometric path).
        scaling: The time scaling.
        trajectory: ``Trajectory(robot, path, scaling)``.
        optimal: The :class:`~armtraj.timing.topp.TimeOptimalResult` for ``optimal`` moves (its
            ``grid`` and ``active`` name the binding constraint along s), else ``None``.
        t_start: Start time within the program, s.
        compute_time: Wall time spent planning this move, s.
    """

    move: Move
    path: JointPath
    scaling: TimeScaling
    trajectory: Any
    optimal: Any
    t_start: float
    compute_time: float

    @property
    def duration(self) -> float:
        """Duration of the move, s."""
        return float(self.trajectory.duration)

    @property
    def cartesian(self) -> Any:
        """The geometric Cartesian path of a lin/circ move, else ``None``."""
        return getattr(self.path, "cartesian", None)


@dataclass(frozen=True)
class Plan:
    """A planned program: the moves and the whole motion as one trajectory sequence.

    Args:
        program: The program.
        moves: The planned moves, in order.
        trajectory: The :class:`~armtraj.trajectory.TrajectorySequence` of all moves.
        compute_time: Wall time of the planning, s.
    """

    program: Program
    moves: tuple[PlannedMove, ...]
    trajectory: Any
    compute_time: float

    @property
    def robot(self) -> Robot:
        """The program's robot."""
        return self.program.robot

    @property
    def duration(self) -> float:
        """Total duration, s."""
        return float(self.trajectory.duration)

    def setpoint_count(self, period: float | None = None) -> int:
        """How many setpoints the whole plan has at the interpolation period.

        ``Trajectory.setpoints`` of :attr:`trajectory` returns this many rows: the times
        ``0, period, 2 period, ...`` and the end time, exactly. Computed without sampling (so
        it may be huge: compare it with a budget before sampling); use it (with
        :meth:`setpoint_bytes`) to refuse outputs that would not fit before making them.

        Args:
            period: Interpolation period, s (default the program's ``period``).

        Returns:
            The count.
        """
        from armtraj.trajectory.trajectory import time_grid_count

        p = self.program.period if period is None else float(period)
        return time_grid_count(self.duration, p)

    def setpoint_bytes(self, period: float | None = None) -> int:
        """Estimated memory of the sampled setpoints of the whole plan, bytes.

        Args:
            period: Interpolation period, s (default the program's ``period``).
        """
        from armtraj.trajectory.trajectory import sample_bytes

        return self.setpoint_count(period) * sample_bytes(self.robot.dof)

    def check(self, *, dt: float | None = None, budget: Budget | None = None) -> list[Any]:
        """The trajectory layer's dense check of each move under that move's limits.

        Args:
            dt: Check step, s (default :data:`armtraj.tolerances.CHECK_DT`).
            budget: Memory and time budget (default :class:`~armtraj.budget.Budget()`): the
                samples of the whole check are counted and refused before any is made.

        Returns:
            One ``CheckReport`` per move.

        Raises:
            BudgetError: The check would exceed the budget (cause ``check step`` or
                ``duration``).
        """
        from armtraj.budget import Budget
        from armtraj.tolerances import CHECK_DT
        from armtraj.trajectory.check import require_check

        step = CHECK_DT if dt is None else dt
        if not (isinstance(step, int | float) and math.isfinite(step) and step > 0):
            raise ArmtrajError(f"check: dt must be finite and > 0 s, got {dt}", field="dt",
                               value=dt)
        b = Budget() if budget is None else budget
        # the moves are checked one at a time: the memory is that of the longest move, the
        # time that of all of them
        longest = max(m.duration for m in self.moves)
        require_check(longest, step, self.robot.dof, b, what="dense check of the longest move")
        require_check(self.duration, step, self.robot.dof,
                      Budget(memory_bytes=math.inf, seconds=b.seconds))
        out = []
        for m in self.moves:
            out.append(m.trajectory.check(m.move.limits, dt=step, budget=b))
            if log.isEnabledFor(logging.DEBUG):
                log.debug("checked %s: %s", m.move.label, out[-1].summary())
        return out


def _reraise(exc: ArmtrajError, move: Move) -> ArmtrajError:
    """The same error type, its message prefixed with the move, ``move`` added to its details."""
    details = dict(exc.details)
    details["move"] = move.index
    details["move_number"] = move.number
    details.setdefault("line", move.line or None)
    msg = f"{move.label}: {exc.message}"
    try:
        new = type(exc)(msg, **details)
    except TypeError:  # pragma: no cover - subclasses keep the base signature
        new = ArmtrajError(msg, **details)
    return new


def _pose(robot: Robot, target: PoseTarget, T_prev: FloatArray) -> FloatArray:
    T = np.eye(4)
    T[:3, 3] = target.xyz
    T[:3, :3] = T_prev[:3, :3] if target.R is None else target.R
    return T


def _chord_knots(q: FloatArray) -> FloatArray:
    """Knots in [0, 1] by cumulative chord length of ``(n, dof)`` points."""
    d = np.linalg.norm(np.diff(q, axis=0), axis=1)
    if np.any(d <= 0):
        k = int(np.argmax(d <= 0))  # knot 0 is the start, knot k is via point k (from 1)
        first = "the start" if k == 0 else f"via point {k}"
        raise ArmtrajError(
            f"spline: {first} and via point {k + 1} are the same configuration; remove one"
            + ("; nothing to move" if np.all(d <= 0) else ""),
            field="via",
            value=k + 1,
        )
    s = np.concatenate([[0.0], np.cumsum(d)])
    return s / s[-1]


def classic_bounds(robot: Robot, path: JointPath, limits: Limits) -> tuple[float, float]:
    """Bounds ``(V, A)`` on ṡ and |s̈| under which every joint and tool limit holds.

    Along a path ``x(s)`` (a joint, or the tool point), ``ẋ = x' ṡ`` and
    ``ẍ = x' s̈ + x'' ṡ²``. With ``m1 = max |x'|`` and ``m2 = max |x''|`` over the path, and a
    limit ``L``, ``|ẋ| <= L`` holds for ``ṡ <= L / m1``, and ``|ẍ| <= m1 A + m2 V² <= L`` holds
    when ``V² <= L / (2 m2)`` and ``A = (L - m2 V²) / m1``. The tightest bound over all
    quantities is returned. Maxima are taken over :data:`CLASSIC_SAMPLES` samples of s; the
    dense check re-verifies the result. Asymmetric joint bounds use the smaller magnitude.

    Args:
        robot: The robot (for the tool derivatives).
        path: The joint path.
        limits: The move's limits.

    Returns:
        ``(V, A)`` in (unit of s)/s and (unit of s)/s².

    Raises:
        UnlimitedMotionError: No acceleration-type limit applies to the moving joints or the
            tool (``V`` may be ``inf``: acceleration limits alone are enough).
        ArmtrajError: The path does not move ("nothing to move").
    """
    from armtraj.robot.kinematics import tool_velocity_acceleration

    s = np.linspace(0.0, path.s_end, CLASSIC_SAMPLES)
    ps = path.evaluate(s)
    d1, d2 = tool_velocity_acceleration(robot, ps.q, ps.dq, ps.ddq)
    jv = np.minimum(np.asarray(limits.joint_velocity), -np.asarray(limits.joint_velocity_min))
    ja = np.minimum(
        np.asarray(limits.joint_acceleration), -np.asarray(limits.joint_acceleration_min)
    )
    rows: list[tuple[float, float, float, float]] = []  # (m1, m2, velocity limit, accel limit)
    m1j, m2j = np.max(np.abs(ps.dq), axis=0), np.max(np.abs(ps.ddq), axis=0)
    for j in range(robot.dof):
        rows.append((float(m1j[j]), float(m2j[j]), float(jv[j]), float(ja[j])))
    for sl, vname, aname in (
        (slice(0, 3), "tool_speed", "tool_acceleration"),
        (slice(3, 6), "tool_angular_speed", "tool_angular_acceleration"),
    ):
        m1 = float(np.max(np.linalg.norm(d1[:, sl], axis=1)))
        m2 = float(np.max(np.linalg.norm(d2[:, sl], axis=1)))
        rows.append((m1, m2, float(getattr(limits, vname)), float(getattr(limits, aname))))
    V = math.inf
    for m1, m2, lv, la in rows:
        if m1 > 0 and math.isfinite(lv):
            V = min(V, lv / m1)
        if m2 > 0 and math.isfinite(la):
            V = min(V, math.sqrt(la / (2.0 * m2)))
    A = math.inf
    for m1, m2, _lv, la in rows:
        if m1 > 0 and math.isfinite(la):
            A = min(A, (la - m2 * V * V) / m1 if math.isfinite(V) else la / m1)
    if not math.isfinite(A):
        # no acceleration-type limit on anything that moves: a classic law would start and
        # stop in no time (with a speed limit alone, a step in speed); acceleration alone is
        # enough (V = inf: the law never cruises)
        moved = m1j * path.s_end
        moving = [j + 1 for j in range(robot.dof) if moved[j] > ZERO_MOTION_TOL]
        if not moving:
            raise ArmtrajError("the path does not move: nothing to move", field="path",
                               reason="nothing to move")
        joints = tuple(j for j in moving if not math.isfinite(float(ja[j - 1]))) or tuple(moving)
        raise UnlimitedMotionError(
            unlimited_message("classic profile", joints, "over the whole move",
                              "an acceleration limit (a classic time law needs one)"),
            joints=joints, s=(0.0, float(path.s_end)), constraint="joint_acceleration",
        )
    if A <= 0 or V <= 0:  # pragma: no cover - every bound above is a positive ratio
        raise InfeasibleError(f"classic profile: the bounds V = {V:.6g}, A = {A:.6g} on the "
                              "path speed are not positive", constraint="limits")
    return V, A


def _time(robot: Robot, path: JointPath, move: Move) -> tuple[TimeScaling, Any]:
    if move.profile is Profile.OPTIMAL:
        from armtraj.timing.topp import solve_time_optimal

        result = solve_time_optimal(robot, path, move.limits)
        return result.scaling, result
    from armtraj.timing.classic import TimeLaw, fastest_scaling

    V, A = classic_bounds(robot, path, move.limits)
    return fastest_scaling(TimeLaw(move.profile.value), path.s_end, V, A), None


def _joint_path(robot: Robot, move: Move, q0: FloatArray, T0: FloatArray, g_p: float) -> JointPath:
    from armtraj.path.joint import JointLine, JointSpline, SplineEnd

    if isinstance(move, PtpMove):
        if move.joints is not None:
            q1 = np.asarray(move.joints)
        elif move.pose is not None:
            from armtraj.robot.ik import ik

            q1 = np.asarray(ik(robot, _pose(robot, move.pose, T0), q0), dtype=float)
        else:  # pragma: no cover - the reader sets exactly one of joints and pose
            raise ArmtrajError("a ptp move needs joints or a pose")
        if np.max(np.abs(q1 - q0)) <= ZERO_MOTION_TOL:
            raise ArmtrajError("the target equals the current configuration; nothing to move",
                               field="target", reason="nothing to move")
        return JointLine(q0, q1)
    if isinstance(move, SplineMove):
        if move.joints is not None:
            knots = np.vstack([q0, np.asarray(move.joints)])
        else:
            from armtraj.robot.ik import ik

            rows = [q0]
            T_prev = T0
            for k, target in enumerate(move.poses):
                T = _pose(robot, target, T_prev)
                try:
                    rows.append(np.asarray(ik(robot, T, rows[-1]), dtype=float))
                except ArmtrajError as exc:
                    raise type(exc)(f"via pose {k + 1}: {exc.message}", **exc.details) from None
                T_prev = T
            knots = np.vstack(rows)
        return JointSpline(_chord_knots(knots), knots, end=SplineEnd.CLAMPED)
    from armtraj.path.cartesian import CartesianArc, CartesianLine
    from armtraj.path.ik_path import joint_path_from_cartesian
    from armtraj.robot.ik import ik

    if isinstance(move, LinMove):
        T1 = _pose(robot, move.pose, T0)
        ik(robot, T1, q0)  # an unreachable end is named as such, before the path is built
        cpath: Any = CartesianLine(T0, T1)
    elif isinstance(move, CircMove):
        if move.via is not None and move.pose is not None:
            T_via = _pose(robot, move.via, T0)
            T1 = _pose(robot, move.pose, T0)
            ik(robot, T1, q0)
            try:  # the via orientation is the slerp's, not known here: check its reach only
                ik(robot, T_via, q0)
            except UnreachableError as exc:
                raise UnreachableError(f"via point: {exc.message}", **exc.details) from None
            except ArmtrajError:
                pass
            cpath = CartesianArc.through(T0, T_via[:3, 3], T1)
        elif move.centre is not None and move.normal is not None:
            cpath = CartesianArc.about_centre(T0, move.centre, move.normal, move.angle)
        else:  # pragma: no cover - the reader sets via + pose or centre + normal
            raise ArmtrajError("a circ move needs via and to, or centre, normal and angle")
    else:  # pragma: no cover - the reader only builds the four kinds
        raise ArmtrajError(f"unknown move kind {move.kind}")
    return joint_path_from_cartesian(robot, cpath, q0, g_p=g_p)


def _require_setpoints(program: Program, out: list[PlannedMove], duration: float,
                       budget: Budget) -> None:
    """Refuse a plan whose setpoints (``duration / period``) would exceed the budget."""
    from armtraj.trajectory.trajectory import SETPOINT_SECONDS, sample_bytes, time_grid_size

    period = program.period
    n = time_grid_size(duration, period)
    per = sample_bytes(program.robot.dof)
    if n * per <= budget.memory_bytes and n * SETPOINT_SECONDS <= budget.seconds:
        return
    slowest = max(out, key=lambda m: m.duration)
    # the period is to blame when the same motion at the default period would fit
    at_default = time_grid_size(duration, max(period, DEFAULT_PERIOD))
    if period < DEFAULT_PERIOD and at_default * per <= budget.memory_bytes \
            and at_default * SETPOINT_SECONDS <= budget.seconds:
        cause, hint = "period", f"raise the program's period (now {period:g} s)"
    else:
        cause = "duration"
        hint = (f"the plan lasts {duration:.3g} s ({slowest.move.label} alone "
                f"{slowest.duration:.3g} s): raise the speed or limits that make it this slow")
    budget.require(f"setpoints at the {period:g} s period", n, bytes_per_sample=per,
                   seconds_per_sample=SETPOINT_SECONDS, cause=cause, hint=hint)


def plan_program(program: Program, *, progress: Progress | None = None,
                 budget: Budget | None = None) -> Plan:
    """Plan every move of a program.

    Right after each move is timed, the setpoints of the plan so far (``duration / period``)
    are counted against ``budget``, so a plan whose setpoints could not be made is refused
    before anything is sampled.

    Args:
        program: A validated program.
        progress: Called with (fraction done, label) after each move.
        budget: Memory and time budget (default :class:`~armtraj.budget.Budget()`).

    Returns:
        The :class:`Plan`.

    Raises:
        ArmtrajError: A target is unreachable (``UnreachableError`` with ``distance``), outside
            the joint limits, singular, or the move cannot be timed (``InfeasibleError``,
            ``UnlimitedMotionError`` when no finite limit sets its duration); the message
            names the move.
        BudgetError: The setpoints would exceed the budget (cause ``period`` or
            ``duration``).
    """
    from armtraj.budget import Budget
    from armtraj.trajectory import Trajectory, TrajectorySequence

    budget = Budget() if budget is None else budget
    robot = program.robot
    t_all = time.perf_counter()
    q = np.asarray(program.q_start, dtype=float)
    out: list[PlannedMove] = []
    t_start = 0.0
    n = len(program.moves)
    for move in program.moves:
        t0 = time.perf_counter()
        T0 = np.asarray(robot.fk(q))
        try:
            path = _joint_path(robot, move, q, T0, program.g_p)
            scaling, optimal = _time(robot, path, move)
            traj = Trajectory(robot, path, scaling)
        except ArmtrajError as exc:
            raise _reraise(exc, move) from None
        out.append(
            PlannedMove(
                move=move,
                path=path,
                scaling=scaling,
                trajectory=traj,
                optimal=optimal,
                t_start=t_start,
                compute_time=time.perf_counter() - t0,
            )
        )
        t_start += float(traj.duration)
        if log.isEnabledFor(logging.DEBUG):
            log.debug("planned %s: %s path, %s time law, %.6g s (%.3g ms)", move.label,
                      type(path).__name__, move.profile.value, traj.duration,
                      1e3 * out[-1].compute_time)
        _require_setpoints(program, out, t_start, budget)
        q = np.asarray(path.evaluate(path.s_end).q[0], dtype=float)
        if progress is not None:
            progress(len(out) / n, f"planned {move.label}")
    seq = TrajectorySequence([m.trajectory for m in out])
    return Plan(
        program=program,
        moves=tuple(out),
        trajectory=seq,
        compute_time=time.perf_counter() - t_all,
    )


def end_configuration(plan: Plan) -> FloatArray:
    """``(dof,)`` the configuration the plan ends in, rad."""
    last = plan.moves[-1].path
    return frozen(last.evaluate(last.s_end).q[0])
