"""Jerk-limited double-S (7-phase S-curve) time laws, and the synchronised PTP built on them.

The time-optimal rest-to-rest motion under ``|ṡ| <= v``, ``|s̈| <= a``, ``|s⃛| <= j`` is the
double-S of Biagiotti & Melchiorri, "Trajectory Planning for Automatic Machines and Robots",
Springer 2008, section 3.4: jerk ``+j, 0, -j``, a cruise at ``v``, then ``-j, 0, +j``; the
constant-acceleration phases drop out when ``a`` is not reached, the cruise when ``v`` is not.
The formulas live in :mod:`armtraj.timing._scurve_nb` (compiled).

* :class:`ScurveScaling`: the law as a :class:`~armtraj.timing.base.TimeScaling`, fastest or
  (:meth:`ScurveScaling.with_duration`) stretched to a given duration;
* :class:`SynchronizedScurvePTP`: a multi-joint rest-to-rest move with per-joint speed,
  acceleration and jerk limits in which all joints start and stop together: each joint re-timed
  to the slowest joint's duration (time synchronisation), or, with ``phase_sync=True``, one
  common scaling on the straight joint line;
* :func:`scurve_ptp_durations`: the synchronised durations of many moves at once.

The stretched profile (the one a non-limiting joint gets) is the one Ruckig's time
synchronisation picks for a rest-to-rest move: the same jerk and acceleration with a lower
cruise speed, and, when even that is too fast, a lower peak acceleration too. ``tests/
test_scurve.py`` checks durations and states against Ruckig.
"""

from __future__ import annotations

import math
from typing import NoReturn

import numpy as np

from armtraj._typing import ArrayLike, FloatArray, kernel_input
from armtraj.errors import ArmtrajError
from armtraj.timing import _scurve_nb as nb
from armtraj.timing.base import ScalingSample, TimeScaling, positive

__all__ = ["ScurveScaling", "SynchronizedScurvePTP", "scurve_ptp_durations"]

#: Relative slack with which a requested duration may fall short of the fastest one (rounding).
_DURATION_RTOL = 1e-12

_ZERO = np.zeros(1)
_ZERO.setflags(write=False)


def _breakpoints(tj: float, ta: float, tv: float) -> tuple[float, ...]:
    """The distinct phase switch times strictly inside ``(0, T)``."""
    cuts = np.cumsum([tj, ta, tj, tv, tj, ta])
    T = 4.0 * tj + 2.0 * ta + tv
    out: list[float] = []
    for c in cuts:
        c = float(c)
        if 0.0 < c < T and (not out or c > out[-1]):
            out.append(c)
    return tuple(out)


class ScurveScaling(TimeScaling):
    """Rest-to-rest double-S from ``s = 0`` to ``s_end`` (jerk-limited, 7 phases).

    The fastest profile under ``ṡ <= v``, ``|s̈| <= a``, ``|s⃛| <= j`` (Biagiotti & Melchiorri
    2008, section 3.4, eqs 3.30-3.33): with ``tj`` each jerk phase, ``ta`` each
    constant-acceleration phase and ``tv`` the cruise, the phases are
    ``tj, ta, tj, tv, tj, ta, tj``; the peak acceleration is ``j tj``, the peak speed
    ``j tj (tj + ta)`` and the duration ``4 tj + 2 ta + tv``. Outside ``[0, duration]`` it is at
    rest at its ends.

    Args:
        s_end: Distance L, (unit of s), > 0.
        v: Speed limit, (unit of s)/s, > 0 (``inf``: no speed limit).
        a: Acceleration limit, (unit of s)/s², finite and > 0.
        j: Jerk limit, (unit of s)/s³, finite and > 0.

    Attributes:
        t_jerk: ``tj``, each of the four jerk phases, s.
        t_accel: ``ta``, each of the two constant-acceleration phases (0 when the peak
            acceleration is below ``a``), s.
        t_cruise: ``tv``, the cruise (0 when ``v`` is not reached), s.
        a_peak: Peak |s̈| reached.
        v_peak: Peak ṡ reached.
        breakpoints: The distinct phase switch times inside ``(0, duration)``, s.

    Raises:
        ArmtrajError: A bad argument (named, with its value).
    """

    def __init__(self, s_end: float, v: float, a: float, j: float) -> None:
        L = positive("scurve s_end", s_end, "(unit of s)")
        self.v = positive("scurve speed v", v, "(unit of s)/s", allow_inf=True)
        self.a = positive("scurve acceleration a", a, "(unit of s)/s^2")
        self.j = positive("scurve jerk j", j, "(unit of s)/s^3")
        tj, ta, tv = nb.fastest_times(L, self.v, self.a, self.j)
        self._set(L, tj, ta, tv)

    def _set(self, L: float, tj: float, ta: float, tv: float) -> None:
        self.s_end = L
        self.t_jerk, self.t_accel, self.t_cruise = float(tj), float(ta), float(tv)
        self.duration = 4.0 * self.t_jerk + 2.0 * self.t_accel + self.t_cruise
        self.a_peak = self.j * self.t_jerk
        self.v_peak = self.a_peak * (self.t_jerk + self.t_accel)
        self.breakpoints = _breakpoints(self.t_jerk, self.t_accel, self.t_cruise)
        plan = np.array([[L], [self.t_jerk], [self.t_accel], [self.t_cruise], [self.j],
                         [self.duration]])
        plan.setflags(write=False)
        self._plan = plan

    @classmethod
    def with_duration(
        cls, s_end: float, duration: float, a: float, j: float, *, v: float = math.inf
    ) -> ScurveScaling:
        """The double-S over ``s_end`` taking exactly ``duration``, with jerk ``j``.

        Of the profiles that do, the one Ruckig's time synchronisation picks: the acceleration
        ``a`` still reached and the cruise speed lowered, ``a (D - tj)(T - D) = s_end`` with
        ``tj = a / j`` and ``D = 2 tj + ta`` (smaller root); when that leaves no room
        (``ta < 0``), the acceleration lowered too: ``ta = 0`` and ``j tj² (T - 2 tj) = s_end``,
        ``tj <= T / 4``.

        Args:
            s_end: Distance, > 0.
            duration: T, s, at least the fastest duration under ``v``, ``a``, ``j``.
            a: Acceleration limit, finite > 0.
            j: Jerk limit, finite > 0.
            v: Speed limit, > 0 (``inf`` allowed); only checked against.

        Raises:
            ArmtrajError: A bad argument, or ``duration`` shorter than the fastest profile.
        """
        self = cls(s_end, v, a, j)
        T = positive("scurve duration", duration, "s")
        if T < self.duration * (1.0 - _DURATION_RTOL):
            raise ArmtrajError(
                f"scurve duration must be >= {self.duration:.9g} s (the fastest profile over "
                f"{self.s_end:.6g} with v = {self.v:.6g}, a = {self.a:.6g}, j = {self.j:.6g}), "
                f"got {duration}",
                field="duration",
                value=duration,
            )
        if T > self.duration:
            tj, ta, tv = nb.timed_times(self.s_end, T, self.a, self.j)
            self._set(self.s_end, tj, ta, tv)
            self.duration = T
        return self

    def _evaluate(self, t: FloatArray) -> ScalingSample:
        n = t.size
        q = np.empty((n, 1))
        qd = np.empty((n, 1))
        qdd = np.empty((n, 1))
        qddd = np.empty((n, 1))
        nb.ptp_eval_kernel(_ZERO, self._plan, self.duration, kernel_input(t), q, qd, qdd, qddd)
        return ScalingSample(q[:, 0], qd[:, 0], qdd[:, 0], qddd[:, 0])


_FIELDS = {
    nb.ERR_Q0: ("q0", "start joint", "finite", "rad"),
    nb.ERR_Q1: ("q1", "end joint", "finite", "rad"),
    nb.ERR_V: ("velocity limit", "velocity limit", "> 0 (inf allowed)", "rad/s"),
    nb.ERR_A: ("acceleration limit", "acceleration limit", "finite and > 0", "rad/s^2"),
    nb.ERR_J: ("jerk limit", "jerk limit", "finite and > 0", "rad/s^3"),
}


def _raise(code: int, joint: int, values: dict[int, FloatArray], what: str,
           move: int | None = None) -> NoReturn:
    field, label, rng, unit = _FIELDS[code]
    value = float(values[code].reshape(-1, values[code].shape[-1])[move or 0, joint])
    where = f"move {move + 1}, " if move is not None else ""
    details = {"field": field, "joint": joint + 1, "value": value}
    if move is not None:
        details["move"] = move + 1
    raise ArmtrajError(
        f"{what} {label} [{where}joint {joint + 1}] must be {rng} {unit}, got {value}", **details
    )


def _stack_inputs(
    q0: ArrayLike, q1: ArrayLike, v: ArrayLike, a: ArrayLike, j: ArrayLike
) -> FloatArray:
    """The ``(5, dof)`` rows ``q0, q1, v, a, j``, a scalar limit filling its row.

    Raises:
        ArmtrajError: Wrong shapes (the field named).
    """
    qa = np.asarray(q0, dtype=float)
    qb = np.asarray(q1, dtype=float)
    if qa.ndim != 1 or qa.shape != qb.shape or qa.size == 0:
        raise ArmtrajError(
            f"S-curve PTP q0 and q1 must be two joint vectors of one size, got shapes "
            f"{qa.shape} and {qb.shape}",
            field="q0" if qa.ndim != 1 or qa.size == 0 else "q1",
        )
    n = qa.size
    inp = np.empty((5, n))
    inp[0] = qa
    inp[1] = qb
    for row, name, value in ((2, "velocity limit", v), (3, "acceleration limit", a),
                             (4, "jerk limit", j)):
        arr = np.asarray(value, dtype=float)
        if arr.ndim != 0 and arr.shape != (n,):
            raise ArmtrajError(
                f"S-curve PTP {name} must have {n} values (one per joint) or be a scalar, "
                f"got shape {arr.shape}",
                field=name,
            )
        inp[row] = arr
    return inp


class SynchronizedScurvePTP:
    """A jerk-limited rest-to-rest PTP move in which all joints start and stop together.

    Joint ``k`` moves ``Δ_k = q1_k - q0_k`` under ``|q̇_k| <= v_k``, ``|q̈_k| <= a_k``,
    ``|q⃛_k| <= j_k``. Its own fastest move is the double-S of :class:`ScurveScaling`; the
    common duration is the longest of these (the :attr:`limiting_joint`'s), and every other
    joint is re-timed to it with :meth:`ScurveScaling.with_duration` (time synchronisation, as
    Ruckig's ``Synchronization.Time`` does for rest-to-rest moves). The joints do not stay on
    the straight joint line.

    With ``phase_sync=True`` the move follows the straight joint line
    ``q0 + s (q1 - q0)`` under one scaling ``s(t)`` from 0 to 1, the fastest double-S with
    bounds ``min_k v_k / |Δ_k|``, ``min_k a_k / |Δ_k|``, ``min_k j_k / |Δ_k|``. When the limiting
    joint's own profile, scaled to the other joints, keeps within their limits, this is that
    profile and its duration is the time-synchronised one (and Ruckig's
    ``Synchronization.Phase``); otherwise it is longer: Ruckig then gives up the straight line
    (falls back to time synchronisation), this class keeps it.

    A joint that does not move (``q1_k == q0_k``) stays still.

    Args:
        q0: ``(dof,)`` start joints, rad (m for prismatic joints).
        q1: ``(dof,)`` end joints.
        v: ``(dof,)`` (or scalar) joint speed limits, rad/s, > 0 (``inf`` allowed).
        a: ``(dof,)`` (or scalar) joint acceleration limits, rad/s², finite and > 0.
        j: ``(dof,)`` (or scalar) joint jerk limits, rad/s³, finite and > 0.
        phase_sync: Straight joint line with one common scaling (see above).

    Attributes:
        q0, q1: ``(dof,)`` read-only start and end joints.
        dof: Number of joints.
        duration: Common duration, s.
        joint_durations: ``(dof,)`` each joint's own fastest duration (0 for a still joint), s.
        limiting_joint: 1-based joint with the longest own duration.
        phase_sync: Whether the move is on the straight joint line.
        breakpoints: The distinct phase switch times of all joints inside ``(0, duration)``, s.

    Raises:
        ArmtrajError: A non-finite joint, a limit out of range (named with the 1-based joint and
            its value), wrong shapes, or ``q0 == q1`` (nothing to move).
    """

    def __init__(
        self,
        q0: ArrayLike,
        q1: ArrayLike,
        v: ArrayLike,
        a: ArrayLike,
        j: ArrayLike,
        *,
        phase_sync: bool = False,
    ) -> None:
        # one (5, dof) kernel input: q0, q1, v, a, j; stacked in one go when all five are
        # (dof,) (the common, fast case), else row by row with the shapes checked
        try:
            inp = np.array((q0, q1, v, a, j), dtype=float)
        except (ValueError, TypeError):
            inp = _stack_inputs(q0, q1, v, a, j)
        if inp.ndim != 2 or inp.shape[1] == 0:
            inp = _stack_inputs(q0, q1, v, a, j)
        n = inp.shape[1]
        inp.setflags(write=False)
        plan = np.empty((6, n))
        code, joint, T = nb.ptp_plan_kernel(inp, bool(phase_sync), plan)
        if code != nb.OK:
            if code == nb.ERR_NOTHING:
                raise ArmtrajError(
                    "S-curve PTP start and end joints are equal; nothing to move",
                    field="target", reason="nothing to move",
                )
            _raise(code, joint, {nb.ERR_Q0: inp[0], nb.ERR_Q1: inp[1], nb.ERR_V: inp[2],
                                 nb.ERR_A: inp[3], nb.ERR_J: inp[4]}, "S-curve PTP")
        plan.setflags(write=False)
        self._inp, self._plan = inp, plan
        self.q0, self.q1, self.dof = inp[0], inp[1], n
        self.v, self.a, self.j = inp[2], inp[3], inp[4]
        self.phase_sync = bool(phase_sync)
        self.duration = float(T)
        self.limiting_joint = int(joint) + 1
        self.joint_durations = plan[5]

    @property
    def profiles(self) -> FloatArray:
        """``(dof, 4)`` per joint ``tj, ta, tv`` (s) and the signed jerk (0 for a still joint)."""
        return self._plan[1:5].T

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """The distinct phase switch times of all joints inside ``(0, duration)``, s."""
        cuts: set[float] = set()
        for k in range(self.dof):
            if self._plan[4, k] != 0.0:
                cuts.update(_breakpoints(*(float(x) for x in self._plan[1:4, k])))
        return tuple(sorted(c for c in cuts if 0.0 < c < self.duration))

    @property
    def scaling(self) -> ScurveScaling:
        """With ``phase_sync``: the common scaling ``s(t)``, s from 0 to 1.

        Raises:
            ArmtrajError: The move is time-synchronised (each joint has its own law).
        """
        if not self.phase_sync:
            raise ArmtrajError(
                "a time-synchronised S-curve PTP has one scaling per joint, not a common one; "
                "build it with phase_sync=True",
                field="phase_sync",
                value=False,
            )
        delta = self._plan[0]
        nz = delta != 0.0
        d = np.abs(delta[nz])
        out = ScurveScaling.__new__(ScurveScaling)
        out.v = float(np.min(self.v[nz] / d))
        out.a = float(np.min(self.a[nz] / d))
        out.j = float(np.min(self.j[nz] / d))
        k = int(np.flatnonzero(nz)[0])
        out._set(1.0, *(float(x) for x in self._plan[1:4, k]))
        out.duration = self.duration
        return out

    def evaluate(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Joint positions, velocities, accelerations and jerks at times ``t``.

        Outside ``[0, duration]`` the joints are at rest at ``q0`` (before) or ``q1`` (after).

        Args:
            t: Scalar or ``(N,)`` times, s.

        Returns:
            ``(q, qd, qdd, qddd)``, each ``(N, dof)``: rad, rad/s, rad/s², rad/s³.

        Raises:
            ArmtrajError: ``t`` is not a finite scalar or 1-D array.
        """
        ta = np.atleast_1d(np.asarray(t, dtype=float))
        if ta.ndim != 1 or not np.all(np.isfinite(ta)):
            raise ArmtrajError(
                f"time t must be a finite 1-D array, got shape {ta.shape}", field="t"
            )
        n = ta.size
        q = np.empty((n, self.dof))
        qd = np.empty((n, self.dof))
        qdd = np.empty((n, self.dof))
        qddd = np.empty((n, self.dof))
        nb.ptp_eval_kernel(self.q0, self._plan, self.duration, kernel_input(ta), q, qd, qdd, qddd)
        return q, qd, qdd, qddd


def _batch(name: str, value: ArrayLike, shape: tuple[int, int]) -> FloatArray:
    arr = np.asarray(value, dtype=float)
    try:
        return np.ascontiguousarray(np.broadcast_to(arr, shape))
    except ValueError:
        raise ArmtrajError(
            f"scurve_ptp_durations {name} must be a scalar, (dof,) or (M, dof) = {shape}, got "
            f"shape {arr.shape}",
            field=name,
        ) from None


def scurve_ptp_durations(
    q0s: ArrayLike,
    q1s: ArrayLike,
    v: ArrayLike,
    a: ArrayLike,
    j: ArrayLike,
    *,
    phase_sync: bool = False,
) -> FloatArray:
    """The durations of ``M`` synchronised double-S PTP moves, in one compiled pass.

    The same durations as ``SynchronizedScurvePTP(q0s[i], q1s[i], v, a, j,
    phase_sync=phase_sync).duration``, except that a move with no motion gives 0 instead of an
    error.

    Args:
        q0s: ``(M, dof)`` start joints, rad.
        q1s: ``(M, dof)`` end joints, rad.
        v: Speed limits, rad/s: a scalar, ``(dof,)`` or ``(M, dof)``; > 0 (``inf`` allowed).
        a: Acceleration limits, rad/s², likewise; finite and > 0.
        j: Jerk limits, rad/s³, likewise; finite and > 0.
        phase_sync: Durations of the straight-line (one common scaling) moves.

    Returns:
        ``(M,)`` durations, s.

    Raises:
        ArmtrajError: Wrong shapes, or a bad value (named with its 1-based move and joint).
    """
    A0 = np.asarray(q0s, dtype=float)
    A1 = np.asarray(q1s, dtype=float)
    if A0.ndim != 2 or A0.shape != A1.shape:
        raise ArmtrajError(
            f"scurve_ptp_durations q0s and q1s must be two (M, dof) arrays of one shape, got "
            f"{A0.shape} and {A1.shape}",
            field="q0s" if A0.ndim != 2 else "q1s",
        )
    shape = (A0.shape[0], A0.shape[1])
    vv, aa, jj = _batch("v", v, shape), _batch("a", a, shape), _batch("j", j, shape)
    out = np.empty(shape[0])
    code, move, joint = nb.ptp_durations_kernel(
        kernel_input(A0), kernel_input(A1), kernel_input(vv), kernel_input(aa),
        kernel_input(jj), bool(phase_sync), out,
    )
    if code != nb.OK:
        _raise(code, joint, {nb.ERR_Q0: A0, nb.ERR_Q1: A1, nb.ERR_V: vv, nb.ERR_A: aa,
                             nb.ERR_J: jj}, "scurve_ptp_durations", move)
    return out
