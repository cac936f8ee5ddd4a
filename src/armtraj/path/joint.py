"""Joint-space paths: a straight segment (PTP) and a cubic spline through via points (Fig. 5)."""

from __future__ import annotations

import enum

import numba
import numpy as np

from armtraj._typing import ArrayLike, FloatArray
from armtraj.errors import ArmtrajError
from armtraj.path.base import JointPath, PathSample

__all__ = ["JointLine", "JointSpline", "SplineEnd"]


@numba.njit(cache=True)
def _ppoly_eval3(
    brk: FloatArray, c0: FloatArray, c1: FloatArray, c2: FloatArray, s: FloatArray,
    q: FloatArray, dq: FloatArray, ddq: FloatArray, dddq: FloatArray,
) -> None:  # pragma: no cover - compiled
    """Value and first three derivatives of a piecewise cubic, in one pass.

    The compiled twin of calling SciPy's ``PPoly`` objects of the spline and of its first three
    derivatives (the reference the tests compare against, to the last bit): each point finds
    the interval ``i`` with ``brk[i] <= s < brk[i + 1]`` (the last interval closed on the
    right, outside points extrapolated from the end intervals), and each polynomial is summed
    as SciPy sums it, ``0 + Σ_k c[order - 1 - k, i, j] (s - brk[i])^k`` in increasing ``k``
    with the powers formed by repeated multiplication (``h``, ``h·h``, ``(h·h)·h``). The third
    derivative is the constant ``c2[0, i]`` of the interval, so at an inner knot it is the
    value of the interval that starts there (right-continuous).

    Args:
        brk: ``(n,)`` strictly increasing breakpoints.
        c0: ``(4, n - 1, dof)`` coefficients of ``q`` (highest power first).
        c1: ``(3, n - 1, dof)`` coefficients of ``q'``.
        c2: ``(2, n - 1, dof)`` coefficients of ``q''``.
        s: ``(N,)`` path parameters.
        q: ``(N, dof)`` output ``q(s)``.
        dq: ``(N, dof)`` output ``q'(s)``.
        ddq: ``(N, dof)`` output ``q''(s)``.
        dddq: ``(N, dof)`` output ``q'''(s)``.
    """
    nb = brk.size
    dof = c0.shape[2]
    a = brk[0]
    b = brk[nb - 1]
    for n in range(s.size):
        x = s[n]
        if x <= a:
            i = 0
        elif x >= b:
            i = nb - 2
        else:
            lo = 0
            hi = nb - 2
            while lo < hi:
                mid = (lo + hi + 1) // 2
                if x < brk[mid]:
                    hi = mid - 1
                else:
                    lo = mid
            i = lo
        h = x - brk[i]
        h2 = h * h
        h3 = h2 * h
        for j in range(dof):
            v = ((0.0 + c0[3, i, j]) + c0[2, i, j] * h) + c0[1, i, j] * h2
            q[n, j] = v + c0[0, i, j] * h3
            dq[n, j] = ((0.0 + c1[2, i, j]) + c1[1, i, j] * h) + c1[0, i, j] * h2
            ddq[n, j] = (0.0 + c2[1, i, j]) + c2[0, i, j] * h
            dddq[n, j] = 0.0 + c2[0, i, j]


class SplineEnd(enum.Enum):
    """End condition of a cubic spline."""

    CLAMPED = "clamped"  # zero first derivative at the ends
    NATURAL = "natural"  # zero second derivative at the ends
    GIVEN = "given"  # first derivatives given at the ends
    NOT_A_KNOT = "not-a-knot"


class JointLine(JointPath):
    """A straight joint-space segment ``q(s) = q0 + s (q1 - q0)``, s in [0, 1].

    Args:
        q0: ``(dof,)`` start joints.
        q1: ``(dof,)`` end joints.
    """

    def __init__(self, q0: ArrayLike, q1: ArrayLike) -> None:
        a, b = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
        if (
            a.ndim != 1
            or a.shape != b.shape
            or not (np.all(np.isfinite(a)) and np.all(np.isfinite(b)))
        ):
            raise ArmtrajError(
                f"JointLine needs two finite joint vectors of one size, got {a.shape}, {b.shape}"
            )
        self.q0, self.q1 = a, b
        self.dof = a.size
        self.s_end = 1.0

    def _evaluate(self, s: FloatArray) -> PathSample:
        d = self.q1 - self.q0
        q = self.q0 + s[:, None] * d
        z = np.zeros_like(q)
        return PathSample(q, np.broadcast_to(d, q.shape).copy(), z, z.copy())


class JointSpline(JointPath):
    """A C2 cubic spline through joint via points ``q_knots`` at parameters ``s_knots``.

    With :attr:`SplineEnd.CLAMPED` and ``s_knots = linspace(0, 1, n)`` this is exactly the path
    toppra's ``SplineInterpolator(ss, qs, bc_type="clamped")`` builds.

    The third derivative ``q'''`` is constant on each interval and jumps at the inner knots; at
    a knot the value of the interval that starts there is given (right-continuous; at ``s_end``
    the last interval's).

    Args:
        s_knots: ``(n,)`` strictly increasing parameters, starting at 0.
        q_knots: ``(n, dof)`` joint positions.
        end: End condition.
        dq_start: ``(dof,)`` dq/ds at s = 0 when ``end`` is GIVEN.
        dq_end: ``(dof,)`` dq/ds at s = s_end when ``end`` is GIVEN.
    """

    def __init__(
        self,
        s_knots: ArrayLike,
        q_knots: ArrayLike,
        *,
        end: SplineEnd = SplineEnd.CLAMPED,
        dq_start: ArrayLike | None = None,
        dq_end: ArrayLike | None = None,
    ) -> None:
        s = np.asarray(s_knots, dtype=float)
        q = np.asarray(q_knots, dtype=float)
        if s.ndim != 1 or q.ndim != 2 or q.shape[0] != s.size or s.size < 2:
            raise ArmtrajError(
                "JointSpline needs s_knots (n,) and q_knots (n, dof) with n >= 2, got "
                f"{s.shape}, {q.shape}"
            )
        if not (np.all(np.isfinite(s)) and np.all(np.isfinite(q))):
            raise ArmtrajError("JointSpline knots must be finite")
        if abs(s[0]) > 0 or np.any(np.diff(s) <= 0):
            raise ArmtrajError("JointSpline s_knots must start at 0 and increase strictly")
        if end is SplineEnd.GIVEN:
            if dq_start is None or dq_end is None:
                raise ArmtrajError("JointSpline with end=GIVEN needs dq_start and dq_end")
            bc: object = ((1, np.asarray(dq_start, float)), (1, np.asarray(dq_end, float)))
        else:
            bc = end.value
        self.s_knots, self.q_knots, self.end = s, q, end
        from scipy.interpolate import CubicSpline  # imported on first use: 0.5 s

        self._cs = CubicSpline(s, q, bc_type=bc, axis=0)
        self._d1 = self._cs.derivative(1)
        self._d2 = self._cs.derivative(2)
        self._d3 = self._cs.derivative(3)
        self._brk = np.ascontiguousarray(self._cs.x, dtype=float)
        self._c0 = np.ascontiguousarray(self._cs.c, dtype=float)  # (4, n - 1, dof)
        self._c1 = np.ascontiguousarray(self._d1.c, dtype=float)  # (3, n - 1, dof)
        self._c2 = np.ascontiguousarray(self._d2.c, dtype=float)  # (2, n - 1, dof)
        self.dof = q.shape[1]
        self.s_end = float(s[-1])

    def _evaluate(self, s: FloatArray) -> PathSample:
        sa = np.ascontiguousarray(s, dtype=float)
        q = np.empty((sa.size, self.dof))
        dq = np.empty((sa.size, self.dof))
        ddq = np.empty((sa.size, self.dof))
        dddq = np.empty((sa.size, self.dof))
        _ppoly_eval3(self._brk, self._c0, self._c1, self._c2, sa, q, dq, ddq, dddq)
        return PathSample(q, dq, ddq, dddq)

    def evaluate_reference(self, s: ArrayLike) -> PathSample:
        """SciPy's evaluation of the same spline (the reference of the compiled one).

        Args:
            s: ``(N,)`` path parameters (not clipped).

        Returns:
            ``q``, ``q'``, ``q''`` and ``q'''``, each ``(N, dof)``.
        """
        sa = np.asarray(s, dtype=float)
        return PathSample(self._cs(sa), self._d1(sa), self._d2(sa), self._d3(sa))
