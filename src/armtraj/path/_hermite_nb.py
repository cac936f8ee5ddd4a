"""Compiled (Numba) evaluation of a piecewise quintic Hermite joint path.

The sample-by-sample twin of :func:`armtraj.path.ik_path._hermite_eval` (its NumPy reference,
which ``tests/test_topp_speed_paths.py`` compares against): the same segment lookup
(``searchsorted(side="right") - 1`` clipped to the segments; the previous point's segment is
tried first, so ordered points cost no search), the same normalised coordinate
``u = (s - s_i) / h`` and the same polynomial, summed from the powers of ``u`` (shared by the
joints; shorter dependency chains than the reference's Horner recursion), the derivatives
scaled by ``1/h`` and ``1/h²`` computed once per point: the results agree with the reference
to rounding.
"""

from __future__ import annotations

import numba
import numpy as np

from armtraj._typing import FloatArray

__all__ = ["hermite_eval_kernel"]


@numba.njit(cache=True)
def hermite_eval_kernel(
    s_knots: FloatArray, coef: FloatArray, s: FloatArray,
    q: FloatArray, d1: FloatArray, d2: FloatArray,
) -> None:  # pragma: no cover - compiled
    """Values and first two derivatives of the quintic Hermite interpolant at ``s``.

    Args:
        s_knots: ``(n,)`` increasing knots.
        coef: ``(n - 1, 6, dof)`` coefficients in ascending powers of ``u`` (from
            :func:`armtraj.path.ik_path.quintic_hermite`).
        s: ``(N,)`` path parameters.
        q: ``(N, dof)`` output values.
        d1: ``(N, dof)`` output first derivatives dq/ds.
        d2: ``(N, dof)`` output second derivatives d²q/ds².
    """
    n_seg = coef.shape[0]
    dof = coef.shape[2]
    n_k = s_knots.size
    i = 0
    for m in range(s.size):
        sm = s[m]
        # searchsorted(s_knots, sm, side="right") - 1, clipped to [0, n_seg - 1]: the segment
        # of the previous point when it still holds (ordered input walks), else bisection
        if not ((i == 0 or s_knots[i] <= sm) and (i == n_seg - 1 or sm < s_knots[i + 1])):
            lo = 0
            hi = n_k
            while lo < hi:
                mid = (lo + hi) >> 1
                if s_knots[mid] <= sm:
                    lo = mid + 1
                else:
                    hi = mid
            i = lo - 1
            if i < 0:
                i = 0
            elif i > n_seg - 1:
                i = n_seg - 1
        h = s_knots[i + 1] - s_knots[i]
        u = (sm - s_knots[i]) / h
        ih = 1.0 / h
        ihh = ih * ih
        u2 = u * u
        u3 = u2 * u
        u4 = u2 * u2
        u5 = u4 * u
        for j in range(dof):
            c0, c1, c2 = coef[i, 0, j], coef[i, 1, j], coef[i, 2, j]
            c3, c4, c5 = coef[i, 3, j], coef[i, 4, j], coef[i, 5, j]
            # powers of u shared by the joints: short dependency chains (not Horner's)
            q[m, j] = (c0 + c1 * u) + (c2 * u2 + c3 * u3) + (c4 * u4 + c5 * u5)
            d1[m, j] = ((c1 + 2.0 * c2 * u) + (3.0 * c3 * u2 + 4.0 * c4 * u3)
                        + 5.0 * c5 * u4) * ih
            d2[m, j] = ((2.0 * c2 + 6.0 * c3 * u) + (12.0 * c4 * u2 + 20.0 * c5 * u3)) * ihh

def hermite_eval(
    s_knots: FloatArray, coef: FloatArray, s: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(q, q', q'')``, each ``(N, dof)``, at ``s`` ``(N,)`` (see :func:`hermite_eval_kernel`)."""
    sa = np.ascontiguousarray(s, dtype=float)
    n, dof = sa.size, coef.shape[2]
    q, d1, d2 = np.empty((3, n, dof))  # one block
    hermite_eval_kernel(np.ascontiguousarray(s_knots, dtype=float),
                        np.ascontiguousarray(coef, dtype=float), sa, q, d1, d2)
    return q, d1, d2
