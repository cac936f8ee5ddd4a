"""Batched sine and cosine for the compiled kinematics kernels (Numba, vectorisable).

The tool kinematics of a batch of path samples needs ``sin θ`` and ``1 - cos θ`` of every joint
angle of every sample; with the C library's ``sin``/``cos`` called one by one, those calls are
two thirds of the kernel's time. :func:`sincos_into` computes both from one argument reduction
in a branch-free loop that LLVM vectorises:

1. reduction: ``k = round(θ · 2/π)``, ``r = θ - k π/2`` with ``π/2`` split into three doubles
   (:data:`PIO2_1` and :data:`PIO2_2` have 33 significant bits, so ``k · PIO2_1`` and
   ``k · PIO2_2`` are exact for ``|k| < 2^20``; Cody & Waite, "Software Manual for the
   Elementary Functions", 1980), ``|r| <= π/4`` to rounding;
2. ``sin r`` and ``cos r`` by their Taylor series to the ``r^17`` and ``r^18`` terms (the first
   omitted terms are below ``1e-19`` on ``|r| <= π/4``, far under half an ulp), in Horner form;
3. the quadrant ``k mod 4`` picks and signs the two results.

Fused multiply-add contraction is allowed (it only makes the polynomial steps more exact).

The results agree with the C library's to within 2 ulp of 1 (tested on random and adversarial
arguments, :mod:`tests.test_trig_nb`). Arguments beyond :data:`REDUCTION_LIMIT` (never a joint
angle) fall back to the C library for the whole batch.

The three parts of ``π/2`` were computed from π to 80 digits (Machin's formula,
``π = 16 atan(1/5) - 4 atan(1/239)``, in Python's ``decimal``): ``PIO2_1`` is ``π/2`` truncated
to 33 bits, ``PIO2_2`` the remainder truncated to 33 bits, ``PIO2_3`` the rest rounded to a
double (what is left after it is ~1e-37). The tests recompute them the same way.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from armtraj._typing import FloatArray

__all__ = ["PIO2_1", "PIO2_2", "PIO2_3", "REDUCTION_LIMIT", "sincos_into"]

PIO2_1 = 1.5707963267341256
PIO2_2 = 6.077100506303966e-11
PIO2_3 = 2.0222662487959506e-21
_TWO_OVER_PI = 0.6366197723675814
#: Largest |θ| reduced by the three-part split (``|k| < 2^19``, well inside exactness).
REDUCTION_LIMIT = 2.0**19 * 1.5707963267948966

# Taylor coefficients in r², (-1)^k / (2k + 1)! for sin r / r and (-1)^k / (2k)! for cos r,
# k = 1 ... (Horner order); Numba freezes the tuples into constants
_S = tuple((-1.0) ** k / math.factorial(2 * k + 1) for k in range(1, 9))
_C = tuple((-1.0) ** k / math.factorial(2 * k) for k in range(1, 10))

@numba.njit(cache=True, fastmath={"contract"})
def sincos_into(theta: FloatArray, s_out: FloatArray, c_out: FloatArray) -> None:
    """``s_out[j] = sin θ_j`` and ``c_out[j] = cos θ_j`` for a flat array ``θ`` (compiled).

    Args:
        theta: ``(M,)`` finite angles, rad.
        s_out: ``(M,)`` output sines.
        c_out: ``(M,)`` output cosines.
    """  # pragma: no cover - compiled
    m = theta.shape[0]
    big = 0.0
    for j in range(m):
        big = max(big, abs(theta[j]))
    if not big <= REDUCTION_LIMIT:
        for j in range(m):
            s_out[j] = math.sin(theta[j])
            c_out[j] = math.cos(theta[j])
        return
    for j in range(m):
        x = theta[j]
        kf = math.floor(x * _TWO_OVER_PI + 0.5)
        r = ((x - kf * PIO2_1) - kf * PIO2_2) - kf * PIO2_3
        z = r * r
        sr = r + r * z * (_S[0] + z * (_S[1] + z * (_S[2] + z * (_S[3] + z * (_S[4] + z * (
            _S[5] + z * (_S[6] + z * _S[7])))))))
        cr = 1.0 + z * (_C[0] + z * (_C[1] + z * (_C[2] + z * (_C[3] + z * (_C[4] + z * (
            _C[5] + z * (_C[6] + z * (_C[7] + z * _C[8]))))))))
        q = np.int64(kf) & 3
        odd = (q & 1) == 1
        sv = cr if odd else sr
        cv = sr if odd else cr
        s_out[j] = -sv if q >= 2 else sv
        c_out[j] = -cv if (q == 1 or q == 2) else cv
