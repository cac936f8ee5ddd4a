"""Compiled (Numba) kernels of the jerk-limited double-S (7-phase) rest-to-rest time law.

A symmetric rest-to-rest double-S is held as three phase durations and a signed jerk
(a column of a "plan" array, see :func:`ptp_plan_kernel`):
``tj`` (each of the four jerk phases, ``±J``), ``ta`` (each of the two constant-acceleration
phases) and ``tv`` (the cruise); the phases run ``+J, 0, -J, cruise, -J, 0, +J`` for
``tj, ta, tj, tv, tj, ta, tj`` and the peak acceleration is ``J tj``, the peak speed
``J tj (tj + ta)``. The acceleration half lasts ``D = 2 tj + ta`` and covers
``vp D / 2``; the distance is ``L = vp (D + tv)`` and the duration ``T = 2 D + tv``.

The formulas are those of Biagiotti & Melchiorri, "Trajectory Planning for Automatic Machines
and Robots", Springer 2008, section 3.4 (double-S with zero end states; eqs 3.30-3.33 for the
fastest profile, 3.34-3.37 for the case where the limits are not reached), rewritten in
``(tj, ta, tv)``. For a given duration ``T`` longer than the fastest the profile keeps the jerk
``J`` and takes, of the two families that reach ``L`` in ``T`` exactly, the one Ruckig's time
synchronisation picks first (its ``time_acc0_acc1_vel`` and then ``time_vel`` rest-to-rest
profiles):

* the acceleration limit ``a`` still reached (``tj = a / J``) and the cruise speed lowered:
  ``a (D - tj) (T - D) = L`` for the smaller root ``D``, when that gives ``ta >= 0``;
* otherwise the acceleration lowered too (``ta = 0``): ``J tj² (T - 2 tj) = L`` for the root
  ``tj`` in ``[0, T / 4]`` (a cubic, solved in closed trigonometric form).

Every kernel takes only read-only inputs (see :func:`armtraj._typing.kernel_input`) so that it is
compiled once.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from armtraj._typing import FloatArray

__all__ = [
    "ERR_A",
    "ERR_J",
    "ERR_NOTHING",
    "ERR_Q0",
    "ERR_Q1",
    "ERR_V",
    "OK",
    "fastest_times",
    "ptp_durations_kernel",
    "ptp_eval_kernel",
    "ptp_plan_kernel",
    "timed_times",
]

#: Status codes of :func:`ptp_plan_kernel` (the joint is returned alongside).
OK = 0
ERR_Q0 = 1
ERR_Q1 = 2
ERR_V = 3
ERR_A = 4
ERR_J = 5
ERR_NOTHING = 6

_TWO_PI_3 = 2.0 * math.pi / 3.0


@numba.njit(cache=True)
def fastest_times(L: float, v: float, a: float, j: float) -> tuple[float, float, float]:
    """Phase durations ``(tj, ta, tv)`` of the fastest rest-to-rest double-S over ``L >= 0``.

    Args:
        L: Distance, >= 0.
        v: Speed limit, > 0 (``inf`` allowed).
        a: Acceleration limit, finite > 0.
        j: Jerk limit, finite > 0.

    Returns:
        ``(tj, ta, tv)``, s; the duration is ``4 tj + 2 ta + tv``.
    """  # pragma: no cover - compiled
    if L <= 0.0:
        return 0.0, 0.0, 0.0
    if v < math.inf:
        # the speed v reached: with a (v j >= a²) or without it (B&M eq. 3.31)
        if v * j >= a * a:
            tj = a / j
            ta = v / a - tj
        else:
            tj = math.sqrt(v / j)
            ta = 0.0
        D = 2.0 * tj + ta
        if L >= v * D:
            return tj, ta, L / v - D
    # the speed limit not reached (no cruise): with a, or neither (B&M eqs 3.32-3.33)
    tj = a / j
    if L >= 2.0 * a * tj * tj:
        # a (D - tj) D = L, D >= 2 tj
        D = 0.5 * (tj + math.sqrt(tj * tj + 4.0 * L / a))
        return tj, max(D - 2.0 * tj, 0.0), 0.0
    return np.cbrt(L / (2.0 * j)), 0.0, 0.0


@numba.njit(cache=True)
def timed_times(L: float, T: float, a: float, j: float) -> tuple[float, float, float]:
    """Phase durations ``(tj, ta, tv)`` of the double-S over ``L`` in exactly ``T``.

    ``T`` must be at least the fastest duration of ``L`` under the same ``a``, ``j`` (and the
    speed limit); the cruise speed is lowered and, when even the slowest cruise that still
    reaches ``a`` is too fast, the acceleration too (the module docstring).

    Args:
        L: Distance, >= 0.
        T: Duration, s, > 0.
        a: Acceleration limit, finite > 0.
        j: Jerk limit, finite > 0.

    Returns:
        ``(tj, ta, tv)``, s, with ``4 tj + 2 ta + tv = T``.
    """  # pragma: no cover - compiled
    if L <= 0.0:
        return 0.0, 0.0, T
    tj = a / j
    # a (D - tj)(T - D) = L: D² - (T + tj) D + (tj T + L / a) = 0, the smaller root (written
    # without cancellation)
    c = tj * T + L / a
    disc = (T - tj) * (T - tj) - 4.0 * L / a
    if disc >= 0.0:
        D = 2.0 * c / ((T + tj) + math.sqrt(disc))
        ta = D - 2.0 * tj
        tv = T - 2.0 * D
        if ta >= 0.0 and tv >= 0.0:
            return tj, ta, tv
    # j t² (T - 2 t) = L, t in [0, T / 4]: t³ - (T/2) t² + L / (2 j) = 0. With t = y + T / 6
    # the depressed cubic has the three real roots T/6 + (T/3) cos((φ - 2πk) / 3),
    # cos φ = 1 - 54 L / (j T³); the smallest non-negative one (k = 1) is, free of
    # cancellation, t = (T/6)(2 sin²(ψ/2) + √3 sin ψ) with ψ = φ / 3, φ = 2 asin(√x),
    # x = 27 L / (j T³).
    x = 27.0 * L / (j * T * T * T)
    if x > 1.0:
        x = 1.0
    psi = 2.0 * math.asin(math.sqrt(x)) / 3.0
    sh = math.sin(0.5 * psi)
    t = (T / 6.0) * (2.0 * sh * sh + math.sqrt(3.0) * math.sin(psi))
    # one Newton step on f(t) = j t² (T - 2 t) - L polishes the rounding
    if t > 0.0:
        der = 2.0 * j * t * (T - 3.0 * t)
        if der > 0.0:
            t -= (j * t * t * (T - 2.0 * t) - L) / der
    if t > 0.25 * T:
        t = 0.25 * T
    return t, 0.0, T - 4.0 * t


@numba.njit(cache=True)
def _first_half(
    tau: float, tj: float, ta: float, J: float
) -> tuple[float, float, float, float]:  # pragma: no cover - compiled
    """s, ṡ, s̈, s⃛ at ``tau`` in the first half (from rest, jerk ``J``, cruise beyond ``D``)."""
    if tau < tj:
        return J * tau * tau * tau / 6.0, 0.5 * J * tau * tau, J * tau, J
    ap = J * tj
    v1 = 0.5 * J * tj * tj
    s1 = v1 * tj / 3.0
    if tau < tj + ta:
        u = tau - tj
        return s1 + u * (v1 + 0.5 * ap * u), v1 + ap * u, ap, 0.0
    v2 = v1 + ap * ta
    s2 = s1 + ta * (v1 + 0.5 * ap * ta)
    D = 2.0 * tj + ta
    if tau < D:
        u = tau - tj - ta
        return (s2 + u * (v2 + u * (0.5 * ap - J * u / 6.0)), v2 + u * (ap - 0.5 * J * u),
                ap - J * u, -J)
    vp = ap * (tj + ta)
    s3 = 0.5 * vp * D
    return s3 + vp * (tau - D), vp, 0.0, 0.0


@numba.njit(cache=True)
def ptp_eval_kernel(
    q0: FloatArray, plan: FloatArray, T: float, t: FloatArray,
    q: FloatArray, qd: FloatArray, qdd: FloatArray, qddd: FloatArray,
) -> None:  # pragma: no cover - compiled
    """Joint states of a synchronised double-S move at times ``t``.

    The second half is the mirror image of the first (``q(t) = q1 - s(T - t)``), so that the
    end state is met exactly.

    Args:
        q0: ``(dof,)`` start joints.
        plan: ``(6, dof)`` rows ``Δ = q1 - q0``, ``tj``, ``ta``, ``tv``, the signed jerk ``J``
            (0 for a still joint) and the joint's own fastest duration (see
            :func:`ptp_plan_kernel`).
        T: Common duration, s.
        t: ``(N,)`` times, s (clipped to ``[0, T]``; s⃛ is 0 outside).
        q: ``(N, dof)`` output positions.
        qd: ``(N, dof)`` output velocities.
        qdd: ``(N, dof)`` output accelerations.
        qddd: ``(N, dof)`` output jerks.
    """
    dof = q0.size
    half = 0.5 * T
    for m in range(t.size):
        tm = t[m]
        outside = tm < 0.0 or tm > T
        if tm < 0.0:
            tm = 0.0
        elif tm > T:
            tm = T
        for k in range(dof):
            J = plan[4, k]
            if J == 0.0:
                q[m, k] = q0[k]
                qd[m, k] = 0.0
                qdd[m, k] = 0.0
                qddd[m, k] = 0.0
                continue
            if tm <= half:
                s, sd, sdd, sddd = _first_half(tm, plan[1, k], plan[2, k], J)
                q[m, k] = q0[k] + s
            else:
                s, sd, sdd, sddd = _first_half(T - tm, plan[1, k], plan[2, k], J)
                q[m, k] = (q0[k] + plan[0, k]) - s
                sdd = -sdd
            qd[m, k] = sd
            qdd[m, k] = sdd
            qddd[m, k] = 0.0 if outside else sddd


@numba.njit(cache=True)
def _check_limits(
    v: FloatArray, a: FloatArray, j: FloatArray
) -> tuple[int, int]:  # pragma: no cover - compiled
    for k in range(v.size):
        if not (v[k] > 0.0):  # NaN fails too; inf allowed
            return ERR_V, k
        if not (a[k] > 0.0 and a[k] < math.inf):
            return ERR_A, k
        if not (j[k] > 0.0 and j[k] < math.inf):
            return ERR_J, k
    return OK, -1


@numba.njit(cache=True)
def ptp_plan_kernel(
    inp: FloatArray, phase_sync: bool, plan: FloatArray
) -> tuple[int, int, float]:  # pragma: no cover - compiled
    """Check the inputs and plan a synchronised rest-to-rest double-S PTP move.

    Args:
        inp: ``(5, dof)`` rows ``q0``, ``q1``, the speed limits (> 0, inf allowed), the
            acceleration limits and the jerk limits (finite, > 0).
        phase_sync: One common scaling on the straight joint line (else each joint re-timed).
        plan: ``(6, dof)`` output rows ``Δ = q1 - q0``, ``tj``, ``ta``, ``tv`` (s), the signed
            jerk ``J`` (0 for a still joint) and each joint's own fastest duration (s).

    Returns:
        ``(status, joint, T)``: a status code (:data:`OK` or an ``ERR_*``), the 0-based joint
        it concerns (the limiting joint when OK; -1 for none), the common duration (s).
    """
    dof = inp.shape[1]
    q0 = inp[0]
    q1 = inp[1]
    v = inp[2]
    a = inp[3]
    j = inp[4]
    for k in range(dof):
        if not math.isfinite(q0[k]):
            return ERR_Q0, k, 0.0
        if not math.isfinite(q1[k]):
            return ERR_Q1, k, 0.0
    code, bad = _check_limits(v, a, j)
    if code != OK:
        return code, bad, 0.0
    T = 0.0
    lim = -1
    for k in range(dof):
        d = q1[k] - q0[k]
        plan[0, k] = d
        L = abs(d)
        tj, ta, tv = fastest_times(L, v[k], a[k], j[k])
        Tk = 4.0 * tj + 2.0 * ta + tv
        plan[1, k] = tj
        plan[2, k] = ta
        plan[3, k] = tv
        plan[4, k] = (j[k] if d > 0.0 else -j[k]) if L > 0.0 else 0.0
        plan[5, k] = Tk
        if Tk > T:
            T = Tk
            lim = k
    if lim < 0:
        return ERR_NOTHING, -1, 0.0
    if phase_sync:
        # s from 0 to 1 on the joint line: bounds min_k v_k / |Δ_k| etc.
        V = math.inf
        A = math.inf
        Jm = math.inf
        for k in range(dof):
            L = abs(plan[0, k])
            if L > 0.0:
                V = min(V, v[k] / L)
                A = min(A, a[k] / L)
                Jm = min(Jm, j[k] / L)
        tj, ta, tv = fastest_times(1.0, V, A, Jm)
        T = 4.0 * tj + 2.0 * ta + tv
        for k in range(dof):
            plan[1, k] = tj
            plan[2, k] = ta
            plan[3, k] = tv
            plan[4, k] = Jm * plan[0, k]
        return OK, lim, T
    for k in range(dof):
        if plan[4, k] != 0.0 and plan[5, k] < T:
            tj, ta, tv = timed_times(abs(plan[0, k]), T, a[k], j[k])
            plan[1, k] = tj
            plan[2, k] = ta
            plan[3, k] = tv
    return OK, lim, T


@numba.njit(cache=True)
def ptp_durations_kernel(
    q0s: FloatArray, q1s: FloatArray, v: FloatArray, a: FloatArray, j: FloatArray,
    phase_sync: bool, out: FloatArray,
) -> tuple[int, int, int]:  # pragma: no cover - compiled
    """Synchronised durations of ``M`` double-S PTP moves (0 for a move with no motion).

    Args:
        q0s: ``(M, dof)`` start joints.
        q1s: ``(M, dof)`` end joints.
        v: ``(M, dof)`` speed limits.
        a: ``(M, dof)`` acceleration limits.
        j: ``(M, dof)`` jerk limits.
        phase_sync: The straight-line (one scaling) duration instead of the per-joint one.
        out: ``(M,)`` output durations, s.

    Returns:
        ``(status, move, joint)``: :data:`OK` or the first error, its 0-based move and joint.
    """
    M, dof = q0s.shape
    for i in range(M):
        for k in range(dof):
            if not math.isfinite(q0s[i, k]):
                return ERR_Q0, i, k
            if not math.isfinite(q1s[i, k]):
                return ERR_Q1, i, k
        code, bad = _check_limits(v[i], a[i], j[i])
        if code != OK:
            return code, i, bad
        T = 0.0
        if phase_sync:
            V = math.inf
            A = math.inf
            Jm = math.inf
            for k in range(dof):
                L = abs(q1s[i, k] - q0s[i, k])
                if L > 0.0:
                    V = min(V, v[i, k] / L)
                    A = min(A, a[i, k] / L)
                    Jm = min(Jm, j[i, k] / L)
            if A < math.inf:
                tj, ta, tv = fastest_times(1.0, V, A, Jm)
                T = 4.0 * tj + 2.0 * ta + tv
        else:
            for k in range(dof):
                tj, ta, tv = fastest_times(abs(q1s[i, k] - q0s[i, k]), v[i, k], a[i, k], j[i, k])
                Tk = 4.0 * tj + 2.0 * ta + tv
                if Tk > T:
                    T = Tk
        out[i] = T
    return OK, -1, -1
