"""The batched sine/cosine of the compiled kinematics kernels against the C library."""

from __future__ import annotations

import math
from decimal import Decimal, getcontext

import numpy as np
import pytest

from armtraj.robot import _trig_nb as T


def _ulps(got: np.ndarray, ref: np.ndarray) -> float:
    """Largest difference in units of the last place of 1 (absolute, as |sin| <= 1)."""
    return float(np.max(np.abs(got - ref)) / np.spacing(1.0))


def _run(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    s, c = np.empty_like(x), np.empty_like(x)
    T.sincos_into(np.ascontiguousarray(x), s, c)
    return s, c


def _pi_decimal() -> Decimal:
    """π to 80 digits by Machin's formula (the source of the split of π/2)."""
    getcontext().prec = 90

    def atan_inv(n: int) -> Decimal:
        x = Decimal(1) / n
        x2, term, total, k = x * x, x, x, 1
        while abs(term) > Decimal(10) ** -85:
            term *= -x2
            k += 2
            total += term / k
        return total

    return 16 * atan_inv(5) - 4 * atan_inv(239)


def test_split_of_half_pi_is_recomputed_from_pi() -> None:
    half = _pi_decimal() / 2
    # the first two parts have 33 significant bits (k * part exact for |k| < 2^20)
    for part in (T.PIO2_1, T.PIO2_2):
        m, _ = math.frexp(part)
        assert (m * 2**33) == int(m * 2**33)
    rest = half - Decimal(T.PIO2_1) - Decimal(T.PIO2_2) - Decimal(T.PIO2_3)
    assert abs(rest) < Decimal(10) ** -36
    assert Decimal(T.PIO2_1) <= half  # truncated, not rounded up
    assert str(_pi_decimal()).startswith("3.14159265358979323846264338327950288")


def test_random_arguments_within_two_ulps_of_libm() -> None:
    rng = np.random.default_rng(20261213)
    for scale in (1e-8, 1.0, 7.0, 100.0, 1e4, 4e5):
        x = rng.uniform(-scale, scale, 20_000)
        s, c = _run(x)
        assert _ulps(s, np.sin(x)) <= 2.0, scale
        assert _ulps(c, np.cos(x)) <= 2.0, scale


def test_adversarial_arguments() -> None:
    """Multiples of π/4 and π/2 (quadrant edges, cos or sin near 0), zeros, tiny values."""
    k = np.arange(-4000, 4001)
    x = np.concatenate([
        k * (math.pi / 4), k * (math.pi / 2), np.nextafter(k * (math.pi / 2), np.inf),
        [0.0, -0.0, 5e-324, -5e-324, 1e-300, math.pi, -math.pi, 2 * math.pi],
    ])
    s, c = _run(x)
    assert _ulps(s, np.sin(x)) <= 2.0
    assert _ulps(c, np.cos(x)) <= 2.0
    # near zero the sine is the argument itself (relative accuracy, not only absolute)
    tiny = np.array([1e-300, -3e-200, 1e-20, 1e-9])
    st, ct = _run(tiny)
    np.testing.assert_array_equal(st, tiny)
    np.testing.assert_array_equal(ct, 1.0)


def test_identities_and_quadrants() -> None:
    rng = np.random.default_rng(3)
    x = rng.uniform(-50.0, 50.0, 5000)
    s, c = _run(x)
    np.testing.assert_allclose(s * s + c * c, 1.0, rtol=0, atol=4e-16)
    s2, c2 = _run(x + math.pi / 2)  # sin(x + π/2) = cos x, cos(x + π/2) = -sin x
    np.testing.assert_allclose(s2, c, rtol=0, atol=1e-14)
    np.testing.assert_allclose(c2, -s, rtol=0, atol=1e-14)


@pytest.mark.parametrize("n", [1, 3, 4, 5, 17, 64, 1001])
def test_result_does_not_depend_on_batch_position(n: int) -> None:
    """The vectorised body and the scalar remainder give the same bits."""
    rng = np.random.default_rng(n)
    x = rng.uniform(-10.0, 10.0, n)
    s, c = _run(x)
    for j in range(n):
        sj, cj = _run(x[j:j + 1])
        assert sj[0] == s[j] and cj[0] == c[j]


def test_beyond_the_reduction_limit_uses_the_c_library() -> None:
    x = np.array([1.0, T.REDUCTION_LIMIT * 4.0, -1e22])
    s, c = _run(x)
    np.testing.assert_array_equal(s, np.sin(x))
    np.testing.assert_array_equal(c, np.cos(x))
