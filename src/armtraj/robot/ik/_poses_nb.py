"""Compiled kernels shared by every IK solver: pose validation and 2π wrapping into limits.

Their NumPy twins are :func:`armtraj.robot.ik.poses.wrap_into_limits_reference` (tested against
:func:`wrap_limits_kernel`) and the checks of :func:`armtraj.robot.ik.poses.check_poses`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from armtraj._typing import FloatArray

__all__ = ["pose_check_kernel", "wrap_limits_kernel"]


@numba.njit(cache=True)
def wrap_limits_kernel(
    q: FloatArray, ref: FloatArray, lo: FloatArray, hi: FloatArray, rev: np.ndarray, tol: float,
    out: FloatArray, inside: np.ndarray,
) -> None:  # pragma: no cover - compiled; tested against poses.wrap_into_limits_reference
    """Shift revolute joints by 2π k into ``[lo - tol, hi + tol]``, nearest ``ref``.

    Args:
        q: ``(M, dof)`` joint positions.
        ref: ``(M, dof)`` reference positions.
        lo: ``(dof,)`` lower limits.
        hi: ``(dof,)`` upper limits.
        rev: ``(dof,)`` revolute mask.
        tol: Limit margin.
        out: ``(M, dof)`` out: shifted positions.
        inside: ``(M, dof)`` out: whether each lies inside its limits.
    """
    two_pi = 2.0 * math.pi
    m, dof = q.shape
    for i in range(m):
        for j in range(dof):
            x = q[i, j]
            if rev[j]:
                k = math.floor((ref[i, j] - x) / two_pi + 0.5)
                if math.isfinite(lo[j]):
                    k_lo = math.ceil((lo[j] - tol - x) / two_pi)
                else:
                    k_lo = -math.inf
                if math.isfinite(hi[j]):
                    k_hi = math.floor((hi[j] + tol - x) / two_pi)
                else:
                    k_hi = math.inf
                if k_lo <= k_hi:
                    k = min(max(k, k_lo), k_hi)
                x = x + two_pi * k
            out[i, j] = x
            inside[i, j] = (x >= lo[j] - tol) and (x <= hi[j] + tol)


@numba.njit(cache=True)
def pose_check_kernel(T: FloatArray) -> tuple[bool, float, float]:  # pragma: no cover
    """``(all finite, max |R Rᵀ - I|, min det R)`` over poses ``T (N, 4, 4)``."""
    finite = True
    worst = 0.0
    det_min = math.inf
    for n in range(T.shape[0]):
        for r in range(4):
            for c in range(4):
                if not math.isfinite(T[n, r, c]):
                    finite = False
        if not finite:
            return False, math.inf, -math.inf
        for r in range(3):
            for c in range(3):
                s = T[n, r, 0] * T[n, c, 0] + T[n, r, 1] * T[n, c, 1] + T[n, r, 2] * T[n, c, 2]
                worst = max(worst, abs(s - (1.0 if r == c else 0.0)))
        d = (
            T[n, 0, 0] * (T[n, 1, 1] * T[n, 2, 2] - T[n, 1, 2] * T[n, 2, 1])
            - T[n, 0, 1] * (T[n, 1, 0] * T[n, 2, 2] - T[n, 1, 2] * T[n, 2, 0])
            + T[n, 0, 2] * (T[n, 1, 0] * T[n, 2, 1] - T[n, 1, 1] * T[n, 2, 0])
        )
        det_min = min(det_min, d)
    return finite, worst, det_min
