"""Compiled chain rule of a trajectory: joint rates, accelerations and jerks from q(s) and s(t).

One pass over the samples instead of ten NumPy array operations with their temporaries. The
products are formed in the order the NumPy expressions ``dq * sd`` and
``dq * sdd + ddq * sd * sd`` form them (no fused multiply-add), so that ``qd`` and ``qdd`` are
the same to the last bit; ``tests/test_third_derivatives.py`` compares all three with the NumPy
formulas.
"""

from __future__ import annotations

import numba

from armtraj._typing import FloatArray

__all__ = ["chain_rule_kernel"]


@numba.njit(cache=True)
def chain_rule_kernel(
    dq: FloatArray, ddq: FloatArray, dddq: FloatArray,
    sd: FloatArray, sdd: FloatArray, sddd: FloatArray,
    qd: FloatArray, qdd: FloatArray, qddd: FloatArray,
) -> None:  # pragma: no cover - compiled
    """``q̇ = q' ṡ``, ``q̈ = q' s̈ + q'' ṡ²``, ``q⃛ = q''' ṡ³ + 3 q'' ṡ s̈ + q' s⃛``.

    Args:
        dq: ``(N, dof)`` dq/ds.
        ddq: ``(N, dof)`` d²q/ds².
        dddq: ``(N, dof)`` d³q/ds³.
        sd: ``(N,)`` ṡ, (unit of s)/s.
        sdd: ``(N,)`` s̈, (unit of s)/s².
        sddd: ``(N,)`` s⃛, (unit of s)/s³.
        qd: ``(N, dof)`` output joint rates, rad/s.
        qdd: ``(N, dof)`` output joint accelerations, rad/s².
        qddd: ``(N, dof)`` output joint jerks, rad/s³.
    """
    n, dof = dq.shape
    for i in range(n):
        v = sd[i]
        a = sdd[i]
        j3 = sddd[i]
        v3 = (v * v) * v
        va3 = (3.0 * v) * a
        for k in range(dof):
            d1 = dq[i, k]
            d2 = ddq[i, k]
            qd[i, k] = d1 * v
            qdd[i, k] = d1 * a + (d2 * v) * v
            qddd[i, k] = (dddq[i, k] * v3 + d2 * va3) + d1 * j3
