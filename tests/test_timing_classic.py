"""Classic time laws: cubic (eqs 9-11), quintic, trapezoid (eqs 12-15), PTP, Cartesian."""

from __future__ import annotations

import math

import numpy as np
import pytest

from armtraj.errors import ArmtrajError, UnlimitedMotionError
from armtraj.limits import Limits
from armtraj.path import CartesianArc, CartesianLine
from armtraj.timing.classic import (
    ArcAcceleration,
    CubicScaling,
    QuinticScaling,
    SynchronizedPTP,
    TimeLaw,
    TrapezoidScaling,
    cartesian_scaling,
    fastest_scaling,
)
from conftest import P0, P1, pose


def fd_check(sc, *, avoid=(), h=1e-6) -> None:
    """ṡ and s̈ against central differences, away from the phase switches in ``avoid``."""
    t = np.linspace(2 * h, sc.duration - 2 * h, 997)
    for b in avoid:
        t = t[np.abs(t - b) > 4 * h]
    a, p, m = sc.evaluate(t), sc.evaluate(t + h), sc.evaluate(t - h)
    scale = max(1.0, sc.s_end / sc.duration)
    np.testing.assert_allclose(a.sd, (p.s - m.s) / (2 * h), atol=1e-8 * scale)
    np.testing.assert_allclose(a.sdd, (p.sd - m.sd) / (2 * h), atol=1e-7 * scale / sc.duration)


def dense(sc, n=20001):
    return sc.evaluate(np.linspace(0, sc.duration, n))


# ---------------------------------------------------------------------------- cubic
@pytest.mark.parametrize(("v0", "v1"), [(0.0, 0.0), (0.3, 0.0), (0.0, 0.5), (0.4, 0.2)])
def test_cubic_end_conditions_and_coefficients(v0: float, v1: float) -> None:
    L, T = 1.3, 2.5
    sc = CubicScaling(L, T, sd_start=v0, sd_end=v1)
    e = sc.evaluate([0.0, T])
    # eq. 9 (end positions) and eq. 10 corrected (end velocities)
    np.testing.assert_allclose(e.s, [0.0, L], atol=1e-14)
    np.testing.assert_allclose(e.sd, [v0, v1], atol=1e-14)
    # eq. 11: the four constraints solved as a linear system agree with the closed form.
    A = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [1, T, T**2, T**3], [0, 1, 2 * T, 3 * T**2]], float)
    a = np.linalg.solve(A, [0.0, v0, L, v1])
    t = np.linspace(0, T, 50)
    np.testing.assert_allclose(sc.evaluate(t).s, np.polyval(a[::-1], t), atol=1e-13)
    fd_check(sc)
    assert np.all(np.diff(dense(sc).s) >= 0)


def test_cubic_fastest_touches_its_limits() -> None:
    for v, a in ((0.25, 10.0), (10.0, 0.25), (0.5, 0.4)):
        sc = CubicScaling.fastest(0.7, v, a)
        e = dense(sc)
        assert e.sd.max() <= v * (1 + 1e-9) and np.abs(e.sdd).max() <= a * (1 + 1e-9)
        assert max(e.sd.max() / v, np.abs(e.sdd).max() / a) == pytest.approx(1.0, abs=1e-6)


def test_cubic_running_backwards_raises() -> None:
    with pytest.raises(ArmtrajError, match="backwards"):
        CubicScaling(0.1, 2.0, sd_start=1.0, sd_end=1.0)
    with pytest.raises(ArmtrajError, match="duration"):
        CubicScaling(1.0, 0.0)


# ---------------------------------------------------------------------------- quintic
def test_quintic_rest_to_rest_and_given_velocities() -> None:
    sc = QuinticScaling(2.0, 3.0)
    tau = np.linspace(0, 1, 40)
    np.testing.assert_allclose(
        sc.evaluate(3.0 * tau).s, 2.0 * (10 * tau**3 - 15 * tau**4 + 6 * tau**5), atol=1e-13
    )
    e = sc.evaluate([0.0, 3.0])
    np.testing.assert_allclose([*e.s, *e.sd, *e.sdd], [0, 2.0, 0, 0, 0, 0], atol=1e-13)
    fd_check(sc)
    sc2 = QuinticScaling(2.0, 3.0, sd_start=0.3, sd_end=0.6)
    e = sc2.evaluate([0.0, 3.0])
    np.testing.assert_allclose([*e.s, *e.sd, *e.sdd], [0, 2.0, 0.3, 0.6, 0, 0], atol=1e-13)
    fd_check(sc2)


def test_quintic_fastest_peaks() -> None:
    sc = QuinticScaling.fastest(1.0, 1.0, 100.0)  # velocity bound binds: T = 15/8 L / v
    assert sc.duration == pytest.approx(15 / 8)
    assert dense(sc).sd.max() == pytest.approx(1.0, rel=1e-8)
    sc = QuinticScaling.fastest(1.0, 100.0, 1.0)  # acceleration binds: T² = 10/√3 L / a
    assert sc.duration == pytest.approx(math.sqrt(10 / math.sqrt(3)))
    assert np.abs(dense(sc, 200001).sdd).max() == pytest.approx(1.0, rel=1e-6)


# ---------------------------------------------------------------------------- trapezoid
def test_paper_line_trapezoid_eq15() -> None:
    V = A = 0.25
    L = float(np.linalg.norm(P1 - P0))  # eq. 14
    Tb = V / A  # eq. 12
    Lb = 0.5 * A * Tb**2  # eq. 13
    assert L >= 2 * Lb
    T_expected = 2 * Tb + (L - 2 * Lb) / V  # eq. 15
    sc = TrapezoidScaling(L, V, A)
    assert not sc.triangular
    assert sc.duration == pytest.approx(T_expected, rel=1e-14)
    e = dense(sc)
    assert e.sd.max() == pytest.approx(V, rel=1e-12)
    assert np.abs(e.sdd).max() == pytest.approx(A, rel=1e-12)
    b = sc.evaluate([0.0, sc.duration])
    np.testing.assert_allclose(b.s, [0.0, L], atol=1e-15)
    np.testing.assert_allclose(b.sd, [0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(b.sdd, [A, -A])  # one-sided: accelerating from, braking into rest
    fd_check(sc, avoid=sc.breakpoints)


def test_triangular_case() -> None:
    a = 0.25
    L = 0.1  # < 2 Lb = 0.25: never reaches v = 0.25
    sc = TrapezoidScaling(L, 0.25, a)
    assert sc.triangular and sc.t_cruise == 0.0
    assert sc.v_peak == pytest.approx(math.sqrt(a * L))
    assert sc.duration == pytest.approx(2 * math.sqrt(L / a))
    assert dense(sc).sd.max() == pytest.approx(math.sqrt(a * L), rel=1e-6)
    fd_check(sc, avoid=sc.breakpoints)


@pytest.mark.parametrize("seed", range(12))
def test_trapezoid_random_asymmetric(seed: int) -> None:
    rng = np.random.default_rng(seed)
    L, v, a, d = (
        rng.uniform(0.01, 3.0),
        rng.uniform(0.05, 2.0),
        rng.uniform(0.05, 3),
        rng.uniform(0.05, 3),
    )
    sc = TrapezoidScaling(L, v, a, d=d)
    e = dense(sc)
    assert np.all(np.diff(e.s) >= -1e-15), (L, v, a, d)
    assert e.s[-1] == pytest.approx(L, abs=1e-14)
    assert e.sd.max() <= v * (1 + 1e-12)
    assert e.sdd.max() <= a * (1 + 1e-12) and -e.sdd.min() <= d * (1 + 1e-12)
    # s(T) = ∫ ṡ dt: the area under the speed profile is the length.
    t = np.linspace(0, sc.duration, 200001)
    assert np.trapezoid(sc.evaluate(t).sd, t) == pytest.approx(L, rel=1e-8)
    fd_check(sc, avoid=sc.breakpoints)
    # with_duration reproduces it (same accelerations, slowest cruise for that time).
    sc2 = TrapezoidScaling.with_duration(L, sc.duration, a, d=d)
    assert sc2.duration == pytest.approx(sc.duration, rel=1e-9)
    assert sc2.v_peak == pytest.approx(sc.v_peak, rel=1e-6)
    slower = TrapezoidScaling.with_duration(L, 1.5 * sc.duration, a, d=d)
    assert slower.duration == pytest.approx(1.5 * sc.duration, rel=1e-9)
    assert slower.v_peak < sc.v_peak
    with pytest.raises(ArmtrajError, match="shorter than the fastest"):
        TrapezoidScaling.with_duration(
            L, 0.5 * TrapezoidScaling(L, math.inf, a, d=d).duration, a, d=d
        )


def test_trapezoid_is_time_optimal_like_toppra() -> None:
    """A 1-dof path q = s with |q̇| <= v, |q̈| <= a: toppra's time-optimal duration."""
    toppra = pytest.importorskip("toppra")
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    L, v, a = 0.8, 0.5, 0.7
    path = toppra.SplineInterpolator(np.linspace(0, 1, 5), np.linspace(0, L, 5)[:, None])
    pc_v = constraint.JointVelocityConstraint(np.array([[-v, v]]))
    pc_a = constraint.JointAccelerationConstraint(np.array([[-a, a]]))
    inst = algo.TOPPRA(
        [pc_v, pc_a], path, gridpoints=np.linspace(0, 1, 801), solver_wrapper="seidel"
    )
    jnt = inst.compute_trajectory(0, 0)
    assert TrapezoidScaling(L, v, a).duration == pytest.approx(jnt.duration, rel=5e-3)


def test_bad_trapezoid_inputs() -> None:
    for args in ((0.0, 1, 1), (1, -1, 1), (1, 1, math.nan)):
        with pytest.raises(ArmtrajError, match="must be"):
            TrapezoidScaling(*args)


# ---------------------------------------------------------------------------- PTP
@pytest.mark.parametrize("law", list(TimeLaw))
@pytest.mark.parametrize("seed", range(4))
def test_synchronised_ptp(seed: int, law: TimeLaw) -> None:
    rng = np.random.default_rng(50 + seed)
    q0, q1 = rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6)
    v, a = rng.uniform(0.3, 2.0, 6), rng.uniform(0.3, 4.0, 6)
    ptp = SynchronizedPTP(q0, q1, v, a, law=law)
    t = np.linspace(0, ptp.duration, 20001)
    e = ptp.scaling.evaluate(t)
    ps = ptp.path.evaluate(e.s)
    qd = ps.dq * e.sd[:, None]
    qdd = ps.dq * e.sdd[:, None] + ps.ddq * e.sd[:, None] ** 2
    # all start and stop together, at rest
    np.testing.assert_allclose(ps.q[0], q0, atol=1e-14)
    np.testing.assert_allclose(ps.q[-1], q1, atol=1e-13)
    np.testing.assert_allclose(qd[[0, -1]], 0.0, atol=1e-12)
    # each joint within its own limits
    rv = np.abs(qd).max(0) / v
    ra = np.abs(qdd).max(0) / a
    assert rv.max() <= 1 + 1e-9 and ra.max() <= 1 + 1e-6
    # the reported limiting joints are the ones at their limits
    if law is TimeLaw.TRAPEZOID:
        assert rv[ptp.velocity_joint - 1] == pytest.approx(1.0, abs=1e-9) or ptp.scaling.triangular
        assert ra[ptp.acceleration_joint - 1] == pytest.approx(1.0, abs=1e-9)
        # no faster synchronised straight-line move: the slowest joint alone takes at least as long
        assert ptp.duration >= ptp.joint_durations.max() * (1 - 1e-12)
    else:
        j = ptp.limiting_joint - 1
        assert ptp.duration == pytest.approx(ptp.joint_durations.max())
        assert max(rv[j], ra[j]) == pytest.approx(1.0, abs=1e-4)


def test_ptp_from_asymmetric_limits() -> None:
    lim = Limits(
        dof=2,
        joint_velocity=[1.0, 1.0],
        joint_velocity_min=[-0.5, -1.0],
        joint_acceleration=[2.0, 2.0],
        joint_acceleration_min=[-1.0, -2.0],
    )
    # joint 1 moves in the - direction: speed 0.5, speeds up within 1 (its min), brakes within 2
    ptp = SynchronizedPTP.from_limits([0.0, 0.0], [-1.0, 0.1], lim)
    assert ptp.velocity_joint == 1
    t = np.linspace(0, ptp.duration, 20001)
    e = ptp.scaling.evaluate(t)
    qd = e.sd * -1.0
    qdd = e.sdd * -1.0
    assert qd.min() == pytest.approx(-0.5, rel=1e-9)
    assert qdd.min() == pytest.approx(-1.0, rel=1e-9)  # speeding up in the - direction
    assert qdd.max() == pytest.approx(2.0, rel=1e-9)  # braking


def test_ptp_no_motion_raises() -> None:
    with pytest.raises(ArmtrajError, match="nothing to move"):
        SynchronizedPTP(np.ones(3), np.ones(3), 1.0, 1.0)
    with pytest.raises(ArmtrajError, match=r"acceleration limit\[joint 2\]"):
        SynchronizedPTP(np.zeros(3), np.ones(3), 1.0, [1.0, -1.0, 1.0])


# ---------------------------------------------------------------------------- Cartesian
def test_cartesian_line_speed_or_angular_limit_binds() -> None:
    R0 = np.eye(3)
    ang = 1.0
    R1 = np.array(
        [[math.cos(ang), -math.sin(ang), 0], [math.sin(ang), math.cos(ang), 0], [0, 0, 1]]
    )
    lin = CartesianLine(pose(R0, P0), pose(R1, P1))
    k = lin.rotation_rate
    sc = cartesian_scaling(lin, speed=0.25, acceleration=0.25)
    assert sc.limited_by == {"speed": "tool_speed", "acceleration": "tool_acceleration"}
    # A tight angular speed limit binds: the angular speed κ ṡ peaks at it.
    w = 0.2
    sc2 = cartesian_scaling(lin, speed=0.25, acceleration=0.25, angular_speed=w)
    assert sc2.limited_by["speed"] == "tool_angular_speed"
    assert dense(sc2).sd.max() * k == pytest.approx(w, rel=1e-12)
    assert sc2.duration > sc.duration
    al = 0.1
    sc3 = cartesian_scaling(lin, speed=0.25, acceleration=0.25, angular_acceleration=al)
    assert sc3.limited_by["acceleration"] == "tool_angular_acceleration"
    assert np.abs(dense(sc3).sdd).max() * k == pytest.approx(al, rel=1e-12)


def test_cartesian_pure_reorientation_needs_angular_limits() -> None:
    lin = CartesianLine(
        pose(np.eye(3), P0), pose(np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0.0]]), P0)
    )
    with pytest.raises(UnlimitedMotionError, match="no acceleration limit.*tool_angular_acc"):
        cartesian_scaling(lin, speed=0.25, acceleration=0.25)
    with pytest.raises(UnlimitedMotionError, match="no acceleration limit"):
        cartesian_scaling(lin, angular_speed=0.5)  # a speed limit alone: a step in speed
    sc = cartesian_scaling(lin, angular_speed=0.5, angular_acceleration=1.0)
    assert sc.s_end == pytest.approx(math.pi / 2)
    assert sc.duration == pytest.approx(TrapezoidScaling(math.pi / 2, 0.5, 1.0).duration)
    # an acceleration limit alone is enough: the triangular profile, peak speed sqrt(L a)
    tri = cartesian_scaling(lin, angular_acceleration=1.0)
    assert tri.duration == pytest.approx(2.0 * math.sqrt(math.pi / 2 / 1.0), rel=1e-12)
    assert tri.limited_by == {"speed": "none", "acceleration": "tool_angular_acceleration"}


def test_cartesian_arc_total_acceleration() -> None:
    r = 0.1
    T0 = pose(np.eye(3), [r, 0, 0])
    arc = CartesianArc.about_centre(T0, [0, 0, 0], [0, 0, 1], math.pi)
    A = 0.5
    for law in TimeLaw:
        sc = cartesian_scaling(arc, speed=0.25, acceleration=A, law=law)
        e = dense(sc)
        total = np.hypot(e.sdd, e.sd**2 / r)
        assert total.max() <= A * (1 + 1e-9)
    tang = cartesian_scaling(
        arc, speed=0.25, acceleration=A, arc_acceleration=ArcAcceleration.TANGENTIAL
    )
    e = dense(tang)
    assert np.abs(e.sdd).max() == pytest.approx(A)
    assert np.hypot(e.sdd, e.sd**2 / r).max() > A  # the centripetal part comes on top


def test_fastest_scaling_dispatch() -> None:
    for law, cls in (
        (TimeLaw.CUBIC, CubicScaling),
        (TimeLaw.QUINTIC, QuinticScaling),
        (TimeLaw.TRAPEZOID, TrapezoidScaling),
    ):
        sc = fastest_scaling(law, 1.0, 0.5, 0.5)
        assert isinstance(sc, cls)
        e = dense(sc)
        assert e.sd.max() <= 0.5 * (1 + 1e-9) and np.abs(e.sdd).max() <= 0.5 * (1 + 1e-6)


def test_outside_the_duration_the_end_states_are_held() -> None:
    for sc in (
        TrapezoidScaling(1.0, 0.5, 1.0),
        CubicScaling(1.0, 2.0),
        QuinticScaling(1.0, 2.0, sd_start=0.2),
    ):
        e = sc.evaluate([-1.0, sc.duration + 1.0])
        np.testing.assert_allclose(e.s, [0.0, sc.s_end], atol=1e-14)
        np.testing.assert_allclose(e.sdd, 0.0)
