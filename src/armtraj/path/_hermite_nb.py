"""Compiled (Numba) evaluation of a piecewise quintic Hermite joint path.

The sample-by-sample twin of :func:`armtraj.path.ik_path._hermite_eval` (its NumPy reference,
which ``tests/test_topp_speed_paths.py`` compares against): the same segment lookup
(``searchsorted(side="right") - 1`` clipped to the segments; the previous point's segment is
tried first, so ordered points cost no search), the same normalised coordinate
``u = (s - s_i) / h`` and the same polynomials, summed from the powers of ``u`` (shared by the
joints; shorter dependency chains than the reference's Horner recursion) with the derivative
coefficients and their ``1/h``, ``1/h²``, ``1/h³`` formed once per segment
(:func:`derivative_tables`): the results agree with the reference to rounding.
"""

from __future__ import annotations

import numba
import numpy as np

from armtraj._typing import FloatArray, kernel_input

__all__ = ["derivative_tables", "hermite_derivatives", "hermite_eval", "hermite_eval_kernel"]


@numba.njit(cache=True)
def derivative_tables(s_knots: FloatArray, coef: FloatArray) -> FloatArray:
    """Per segment, the value and derivative polynomials in ``u`` with ``1/h``, ``1/h²`` folded.

    Row ``k`` of ``tab[i, :6]`` is ``c_k`` (the value), of ``tab[i, 6:11]`` ``(k + 1) c_{k+1} / h``
    (``dq/ds``), of ``tab[i, 11:15]`` ``(k + 2)(k + 1) c_{k+2} / h²`` (``d²q/ds²``) and of
    ``tab[i, 15:18]`` ``(k + 3)(k + 2)(k + 1) c_{k+3} / h³`` (``d³q/ds³``), so that each point
    costs one polynomial per output and nothing else.

    Args:
        s_knots: ``(n,)`` increasing knots.
        coef: ``(n - 1, 6, dof)`` coefficients in ascending powers of ``u``.

    Returns:
        ``(n - 1, 18, dof)``.
    """  # pragma: no cover - compiled
    n_seg, _, dof = coef.shape
    tab = np.empty((n_seg, 18, dof))
    for i in range(n_seg):
        ih = 1.0 / (s_knots[i + 1] - s_knots[i])
        ihh = ih * ih
        ihhh = ihh * ih
        for j in range(dof):
            for k in range(6):
                tab[i, k, j] = coef[i, k, j]
            for k in range(5):
                tab[i, 6 + k, j] = (k + 1) * coef[i, k + 1, j] * ih
            for k in range(4):
                tab[i, 11 + k, j] = (k + 2) * (k + 1) * coef[i, k + 2, j] * ihh
            for k in range(3):
                tab[i, 15 + k, j] = (k + 3) * (k + 2) * (k + 1) * coef[i, k + 3, j] * ihhh
    return tab


@numba.njit(cache=True)
def hermite_eval_kernel(
    s_knots: FloatArray, tab: FloatArray, s: FloatArray,
    q: FloatArray, d1: FloatArray, d2: FloatArray, d3: FloatArray,
) -> None:  # pragma: no cover - compiled
    """Values and first three derivatives of the quintic Hermite interpolant at ``s``.

    At a knot the segment that starts there is used (the last segment at the end): the third
    derivative, which jumps at the knots, is right-continuous.

    Args:
        s_knots: ``(n,)`` increasing knots.
        tab: ``(n - 1, 18, dof)`` the :func:`derivative_tables` of the coefficients of
            :func:`armtraj.path.ik_path.quintic_hermite`.
        s: ``(N,)`` path parameters.
        q: ``(N, dof)`` output values.
        d1: ``(N, dof)`` output first derivatives dq/ds.
        d2: ``(N, dof)`` output second derivatives d²q/ds².
        d3: ``(N, dof)`` output third derivatives d³q/ds³.
    """
    n_seg = tab.shape[0]
    dof = tab.shape[2]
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
        u = (sm - s_knots[i]) / (s_knots[i + 1] - s_knots[i])
        u2 = u * u
        u3 = u2 * u
        u4 = u2 * u2
        u5 = u4 * u
        for j in range(dof):
            # powers of u shared by the joints: short dependency chains (not Horner's)
            q[m, j] = ((tab[i, 0, j] + tab[i, 1, j] * u) + (tab[i, 2, j] * u2 + tab[i, 3, j] * u3)
                       + (tab[i, 4, j] * u4 + tab[i, 5, j] * u5))
            d1[m, j] = ((tab[i, 6, j] + tab[i, 7, j] * u) + (tab[i, 8, j] * u2
                        + tab[i, 9, j] * u3) + tab[i, 10, j] * u4)
            d2[m, j] = ((tab[i, 11, j] + tab[i, 12, j] * u) + (tab[i, 13, j] * u2
                        + tab[i, 14, j] * u3))
            d3[m, j] = (tab[i, 15, j] + tab[i, 16, j] * u) + tab[i, 17, j] * u2


def hermite_derivatives(
    s_knots: FloatArray, coef: FloatArray, s: FloatArray, tab: FloatArray | None = None
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """The value and first three derivatives at ``s`` (see :func:`hermite_eval_kernel`).

    Args:
        s_knots: ``(n,)`` increasing knots.
        coef: ``(n - 1, 6, dof)`` coefficients of :func:`armtraj.path.ik_path.quintic_hermite`.
        s: ``(N,)`` path parameters.
        tab: ``derivative_tables(s_knots, coef)`` when the caller keeps it (a path does).

    Returns:
        ``q``, ``dq/ds``, ``d²q/ds²``, ``d³q/ds³``, each ``(N, dof)``.
    """
    sa = np.ascontiguousarray(s, dtype=float)
    knots = np.ascontiguousarray(s_knots, dtype=float)
    if tab is None:
        tab = derivative_tables(kernel_input(knots), np.ascontiguousarray(coef, dtype=float))
    n, dof = sa.size, coef.shape[2]
    q, d1, d2, d3 = np.empty((4, n, dof))  # one block
    hermite_eval_kernel(kernel_input(knots), kernel_input(tab), sa, q, d1, d2, d3)
    return q, d1, d2, d3


def hermite_eval(
    s_knots: FloatArray, coef: FloatArray, s: FloatArray, tab: FloatArray | None = None
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``q``, ``dq/ds``, ``d²q/ds²`` (each ``(N, dof)``): :func:`hermite_derivatives` but the third.

    ``tab`` is ``derivative_tables(s_knots, coef)`` when the caller keeps it (a path does).
    """
    q, d1, d2, _ = hermite_derivatives(s_knots, coef, s, tab)
    return q, d1, d2
