"""Compiled constraint rows of the TOPP solver: joint velocity/acceleration, speed bounds.

Each kernel's NumPy twin is the ``*_reference`` next to it (``speed_curvature_reference``
here) or the constraint's ``rows_reference`` (:mod:`armtraj.timing.constraints`); the tests
compare them. (One of the kernel modules re-exported by :mod:`armtraj.timing._topp_kernels`.)
"""

from __future__ import annotations

import math

import numba
import numpy as np

from armtraj._typing import FloatArray

__all__ = [
    "SPEED_JOINT",
    "SPEED_TOOL",
    "acceleration_rows",
    "speed_curvature_reference",
    "speed_rows",
    "velocity_rows",
]

_INF = math.inf

SPEED_JOINT = 0
SPEED_TOOL = 1


@numba.njit(cache=True, inline="always")
def _speed_row(kind: int, d: FloatArray, cols: np.ndarray, hi: FloatArray, lo: FloatArray,
               p: int, r: int) -> tuple[float, float]:
    """``(β, γ)`` of speed row ``r`` at point ``p``: ``β x <= γ`` (see :func:`speed_rows`)."""
    if kind == SPEED_JOINT:
        v = d[p, cols[r]]
        g = hi[r] if v >= 0 else -lo[r]
        return v * v, g * g
    acc = 0.0
    for e in range(d.shape[1]):
        acc += d[p, e] * d[p, e]
    return acc, hi[r] * hi[r]


@numba.njit(cache=True)
def speed_rows(kind: int, d: FloatArray, cols: np.ndarray, hi: FloatArray, lo: FloatArray,
               idx: np.ndarray, scale: float, ng: int
               ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Rows of a speed limit at the grid points, its bound and its curvature pre-tightening.

    A speed limit bounds ``x`` alone: ``β x <= γ``, with ``β = q'²`` and ``γ`` the squared bound
    on the side of ``q'`` per joint (``kind = SPEED_JOINT``: ``d = q' (K, dof)``, ``cols`` the
    limited joints, ``hi``/``lo`` their bounds) or ``β = ‖p'‖²`` and ``γ = V²`` (``kind =
    SPEED_TOOL``: ``d = p' (K, 3)``, ``hi = (V,)``). The bound ``x̄ = γ / β`` (``inf`` where
    ``β <= 0``) is evaluated at every sample point and, per interval, ``scale`` times the largest
    positive second difference of ``x̄`` over its samples, capped at a quarter of its smallest
    ``x̄`` (0 where a bound is infinite), is the row's pre-tightening (see
    ``topp_problem.SolveRequest.assemble``). Nothing of size ``K`` is formed; the twin of the
    constraints' ``rows`` followed by :func:`speed_curvature_reference`, value for value.

    Args:
        kind: :data:`SPEED_JOINT` or :data:`SPEED_TOOL`.
        d: ``(K, w)`` ``q'`` or ``p'`` at all sample points (grid points first).
        cols: ``(r,)`` the limited joints (``SPEED_JOINT``; ignored otherwise).
        hi: ``(r,)`` upper bounds (``(1,)`` for the tool).
        lo: ``(r,)`` lower bounds (``SPEED_JOINT``).
        idx: ``(N, c)`` point index of each sample of each interval.
        scale: ``(c - 1)² / 8``.
        ng: Number of grid points (the first ``ng`` points).

    Returns:
        ``(lin_g (ng, r, 4), x_bound (ng,), corr (N, r))``: the rows ``(0, β, γ, 0)`` at the grid
        points, the smallest bound per grid point and the pre-tightening per interval.
    """
    n, c = idx.shape
    R = cols.size if kind == SPEED_JOINT else 1
    lin_g = np.zeros((ng, R, 4))
    xb_g = np.full(ng, _INF)
    xg = np.empty((ng, R))  # x̄ at the grid points (the interval ends), formed once
    for p in range(ng):
        for r in range(R):
            b, g = _speed_row(kind, d, cols, hi, lo, p, r)
            lin_g[p, r, 1] = b
            lin_g[p, r, 2] = g
            v = g / b if b > 0.0 else _INF
            xg[p, r] = v
            if v < xb_g[p]:
                xb_g[p] = v
    corr = np.zeros((n, R))
    xb = np.empty(c)
    for i in range(n):
        for r in range(R):
            xb[0] = xg[idx[i, 0], r]
            xb[c - 1] = xg[idx[i, c - 1], r]
            finite = math.isfinite(xb[0]) and math.isfinite(xb[c - 1])
            for k in range(1, c - 1):
                if not finite:
                    break
                b, g = _speed_row(kind, d, cols, hi, lo, idx[i, k], r)
                v = g / b if b > 0.0 else _INF
                if not math.isfinite(v):
                    finite = False
                xb[k] = v
            if not finite:
                continue
            w = 0.0
            xmin = min(xb[0], xb[c - 1])
            for k in range(1, c - 1):
                d2 = xb[k - 1] - 2.0 * xb[k] + xb[k + 1]
                if d2 > w:
                    w = d2
                if xb[k] < xmin:
                    xmin = xb[k]
            corr[i, r] = min(scale * w, 0.25 * xmin)
    return lin_g, xb_g, corr


def speed_curvature_reference(lin_p: FloatArray, idx: np.ndarray, scale: float, ng: int
                              ) -> tuple[FloatArray, FloatArray]:
    """Bound and pre-tightening of pure-x rows ``(0, β, γ_lim, γ_off)`` at all points (NumPy).

    The generic form of :func:`speed_rows` for any speed-type constraint's ``rows`` (its
    reference in the tests): ``x̄ = (γ_lim + γ_off) / β``.

    Returns:
        ``(x_bound (ng,), corr (N, r))``.
    """
    b = lin_p[..., 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        xb = np.where(b > 0.0, (lin_p[..., 2] + lin_p[..., 3]) / b, np.inf)  # (K, r)
    xb_g = xb[:ng].min(axis=1) if xb.shape[1] else np.full(ng, np.inf)
    s = xb[idx]  # (N, c, r)
    finite = np.all(np.isfinite(s), axis=1)
    with np.errstate(invalid="ignore"):
        d2 = s[:, :-2] - 2.0 * s[:, 1:-1] + s[:, 2:]
        w = np.maximum(np.max(d2, axis=1), 0.0) if d2.shape[1] else np.zeros(finite.shape)
        corr = np.minimum(scale * w, 0.25 * s.min(axis=1))
    return xb_g, np.where(finite, corr, 0.0)


@numba.njit(cache=True)
def velocity_rows(dq: FloatArray, joints: np.ndarray, hi: FloatArray, lo: FloatArray
                  ) -> FloatArray:
    """Joint-velocity rows ``0 u + q'² x <= v²`` at every point (compiled).

    The twin of ``constraints.JointVelocityConstraint.rows_reference``.

    Args:
        dq: ``(K, dof)`` path first derivatives.
        joints: ``(a,)`` limited joints (0-based).
        hi: ``(a,)`` upper bounds, rad/s.
        lo: ``(a,)`` lower bounds, rad/s.

    Returns:
        ``(K, a, 4)`` rows ``(0, q'², v², 0)``, ``v`` the bound on the side of q'.
    """
    n = dq.shape[0]
    a = joints.size
    out = np.empty((n, a, 4))
    for k in range(n):
        for j in range(a):
            d = dq[k, joints[j]]
            v = hi[j] if d >= 0 else -lo[j]
            out[k, j, 0] = 0.0
            out[k, j, 1] = d * d
            out[k, j, 2] = v * v
            out[k, j, 3] = 0.0
    return out


@numba.njit(cache=True)
def acceleration_rows(dq: FloatArray, ddq: FloatArray, j_hi: np.ndarray, b_hi: FloatArray,
                      j_lo: np.ndarray, b_lo: FloatArray) -> FloatArray:
    """Joint-acceleration rows ``±(q' u + q'' x) <= bound`` at every point (compiled).

    The twin of ``constraints.JointAccelerationConstraint.rows_reference``: first the rows of
    the finite upper bounds, then those of the finite lower bounds (negated).

    Args:
        dq: ``(K, dof)`` path first derivatives.
        ddq: ``(K, dof)`` path second derivatives.
        j_hi: ``(a,)`` joints (0-based) with a finite upper bound.
        b_hi: ``(a,)`` those bounds, rad/s².
        j_lo: ``(b,)`` joints with a finite lower bound.
        b_lo: ``(b,)`` minus those bounds (> 0), rad/s².

    Returns:
        ``(K, a + b, 4)`` rows ``(α, β, γ_lim, 0)``.
    """
    n = dq.shape[0]
    na = j_hi.size
    out = np.empty((n, na + j_lo.size, 4))
    for k in range(n):
        for j in range(na):
            out[k, j, 0] = dq[k, j_hi[j]]
            out[k, j, 1] = ddq[k, j_hi[j]]
            out[k, j, 2] = b_hi[j]
            out[k, j, 3] = 0.0
        for j in range(j_lo.size):
            out[k, na + j, 0] = -dq[k, j_lo[j]]
            out[k, na + j, 1] = -ddq[k, j_lo[j]]
            out[k, na + j, 2] = b_lo[j]
            out[k, na + j, 3] = 0.0
    return out
