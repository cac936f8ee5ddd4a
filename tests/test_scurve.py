"""Jerk-limited double-S time laws and the synchronised S-curve PTP, checked against Ruckig.

Ruckig (``pip install ruckig``, in the test extras) is the reference: durations and the states
at sampled times of seeded random rest-to-rest 6-joint moves, time-synchronised and
phase-synchronised. On top: the limits re-checked on a dense 0.1 ms grid, the boundary states,
finite differences of every derivative (the jerk too) away from the phase switches, a list of
hard cases and the input errors.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import ruckig

from armtraj.errors import ArmtrajError
from armtraj.timing.scurve import ScurveScaling, SynchronizedScurvePTP, scurve_ptp_durations

#: Largest duration difference to Ruckig's accepted, s.
DURATION_TOL = 1e-6
#: Largest difference to Ruckig's position, velocity and acceleration at a sampled time.
STATE_TOL = 1e-9
#: Relative excess over a velocity, acceleration or jerk limit a dense check still accepts.
LIMIT_RTOL = 1e-9
#: Step of the dense re-check, s.
DENSE_DT = 1e-4
#: Relative tolerance of the (central) finite differences, of the derivative's scale.
FD_RTOL = 1e-5

DOF = 6


def random_case(rng: np.random.Generator, *, common_limits: bool = False):
    """A rest-to-rest 6-joint move: distances up to 3 rad, tiny (1e-9..1e-3) and zero ones;
    limits over a few decades (v 0.1..10 or inf, a 0.1..100, j 1..1000)."""
    d = rng.uniform(-3.0, 3.0, DOF)
    tiny = rng.random(DOF) < 0.2
    d = np.where(tiny, d * 10.0 ** rng.uniform(-9.0, -3.0, DOF), d)
    d = np.where(rng.random(DOF) < 0.1, 0.0, d)
    if not np.any(d):
        d[rng.integers(DOF)] = 1.0
    q0 = rng.uniform(-2.0, 2.0, DOF)
    q1 = q0 + d
    m = 1 if common_limits else DOF
    v = np.broadcast_to(10.0 ** rng.uniform(-1.0, 1.0, m), DOF).copy()
    v = np.where(rng.random(m) < 0.1, np.inf, v)
    a = np.broadcast_to(10.0 ** rng.uniform(-1.0, 2.0, m), DOF).copy()
    j = np.broadcast_to(10.0 ** rng.uniform(0.0, 3.0, m), DOF).copy()
    return q0, q1, v, a, j


def ruckig_input(q0, q1, v, a, j, sync):
    """Ruckig's input of a rest-to-rest move (also used by ``benchmarks/bench_scurve.py``)."""
    inp = ruckig.InputParameter(len(q0))
    inp.current_position = list(q0)
    inp.target_position = list(q1)
    inp.max_velocity = list(v)
    inp.max_acceleration = list(a)
    inp.max_jerk = list(j)
    inp.synchronization = sync
    return inp


def ruckig_traj(q0, q1, v, a, j, sync):
    n = len(q0)
    otg = ruckig.Ruckig(n)
    inp = ruckig_input(q0, q1, v, a, j, sync)
    traj = ruckig.Trajectory(n)
    result = otg.calculate(inp, traj)
    assert result == ruckig.Result.Working, (result, q0, q1, v, a, j)
    return traj


def ruckig_states(traj, t):
    out = np.array([traj.at_time(float(ti)) for ti in t])  # (N, 3, dof)
    return out[:, 0], out[:, 1], out[:, 2]


def case_text(q0, q1, v, a, j) -> str:
    return f"q0={list(q0)!r} q1={list(q1)!r} v={list(v)!r} a={list(a)!r} j={list(j)!r}"


def ruckig_asymmetric(traj, k) -> bool:
    """Whether Ruckig's profile of joint ``k`` is clearly not a symmetric double-S (its four
    jerk phases, or its two constant-acceleration phases, of different lengths)."""
    t = np.array(traj.profiles[0][k].t)
    tol = 1e-6 * max(np.max(t[[0, 1, 2, 4, 5, 6]]), 1e-300)
    return max(abs(t[0] - t[2]), abs(t[0] - t[4]), abs(t[0] - t[6]), abs(t[1] - t[5])) > tol


def ruckig_cubic_degenerate(T: float, L: float, j: float) -> bool:
    """Whether Ruckig's rest-to-rest ``time_vel`` cubic ``t³ - (T/2) t² + L/(2j) = 0`` has a
    discriminant ``p³/27 + (q/2)² = -T³ L / (216 j) + L² / (16 j²)`` that its solver
    (``roots::solve_cubic``: ``|yy| <= DBL_EPSILON`` counts as a double root) takes for zero."""
    yy = -(T**3) * L / (216.0 * j) + L * L / (16.0 * j * j)
    return abs(yy) <= 4.0 * np.finfo(float).eps


def compare_with_ruckig(move, traj, q0, q1, v, a, j, n_samples=13) -> int:
    """Assert agreement with Ruckig; returns the number of joints that disagree (allowed).

    A joint may disagree only where Ruckig's own numerics fail: a tiny distance re-timed to a
    short duration, where its cubic solver takes the discriminant of the rest-to-rest
    ``time_vel`` cubic for zero (:func:`ruckig_cubic_degenerate`), misses the root, and Ruckig
    falls back to another, asymmetric profile of the same duration (a lowered jerk, or a long
    phase of tiny constant acceleration). Ours is then checked on its own (limits on a dense
    grid, end states).
    """
    info = case_text(q0, q1, v, a, j)
    assert abs(move.duration - traj.duration) <= DURATION_TOL, (move.duration, traj.duration, info)
    t = np.linspace(0.0, traj.duration, n_samples)
    q, qd, qdd, _ = move.evaluate(t)
    rq, rqd, rqdd = ruckig_states(traj, t)
    err = np.max(np.abs(np.stack([q - rq, qd - rqd, qdd - rqdd])), axis=(0, 1))
    off = np.flatnonzero(err > STATE_TOL)
    for k in off:
        assert ruckig_asymmetric(traj, k), (k, err, info)
        assert ruckig_cubic_degenerate(traj.duration, abs(q1[k] - q0[k]), j[k]), (k, err, info)
    if off.size:
        dense_check(move, dt=traj.duration / 2000)
        boundary_check(move)
    return int(off.size)


def is_straight(q, q0, q1, tol=1e-9) -> bool:
    d = q1 - q0
    k = int(np.argmax(np.abs(d)))
    lam = (q[:, k] - q0[k]) / d[k]
    return bool(np.max(np.abs(q - q0 - lam[:, None] * d)) <= tol)


# ------------------------------------------------------------------------------- Ruckig suite
def test_time_synchronised_agrees_with_ruckig():
    rng = np.random.default_rng(20261217)
    skipped = 0
    for _ in range(1000):
        q0, q1, v, a, j = random_case(rng)
        move = SynchronizedScurvePTP(q0, q1, v, a, j)
        traj = ruckig_traj(q0, q1, v, a, j, ruckig.Synchronization.Time)
        skipped += compare_with_ruckig(move, traj, q0, q1, v, a, j)
        np.testing.assert_allclose(
            move.joint_durations, traj.independent_min_durations, rtol=0, atol=DURATION_TOL
        )
        assert move.joint_durations[move.limiting_joint - 1] == move.duration
    assert skipped <= 10  # joint-moves, of 6000 (see compare_with_ruckig): Ruckig's fallbacks


def test_phase_synchronised_agrees_with_ruckig():
    # common limits: the limiting joint's profile scaled to the others keeps within their
    # limits, so Ruckig stays on the straight line and the two must agree
    rng = np.random.default_rng(7)
    for _ in range(1000):
        q0, q1, v, a, j = random_case(rng, common_limits=True)
        move = SynchronizedScurvePTP(q0, q1, v, a, j, phase_sync=True)
        traj = ruckig_traj(q0, q1, v, a, j, ruckig.Synchronization.Phase)
        assert compare_with_ruckig(move, traj, q0, q1, v, a, j) == 0


def test_phase_synchronised_per_joint_limits_vs_ruckig():
    # per-joint limits: where Ruckig keeps the straight line the two agree; where it gives it
    # up (time synchronisation instead), ours stays straight and is not shorter
    rng = np.random.default_rng(11)
    n_straight = 0
    for _ in range(300):
        q0, q1, v, a, j = random_case(rng)
        move = SynchronizedScurvePTP(q0, q1, v, a, j, phase_sync=True)
        traj = ruckig_traj(q0, q1, v, a, j, ruckig.Synchronization.Phase)
        t = np.linspace(0.0, traj.duration, 13)
        rq = ruckig_states(traj, t)[0]
        if is_straight(rq, q0, q1):
            n_straight += 1
            compare_with_ruckig(move, traj, q0, q1, v, a, j)
        else:
            assert move.duration >= traj.duration - DURATION_TOL, case_text(q0, q1, v, a, j)
        q = move.evaluate(np.linspace(0.0, move.duration, 13))[0]
        assert is_straight(q, q0, q1), case_text(q0, q1, v, a, j)
    assert n_straight > 10


def test_batched_durations_match_the_class_and_ruckig():
    rng = np.random.default_rng(3)
    cases = [random_case(rng) for _ in range(200)]
    q0s = np.array([c[0] for c in cases])
    q1s = np.array([c[1] for c in cases])
    v, a, j = (np.array([c[k] for c in cases]) for k in (2, 3, 4))
    for phase in (False, True):
        T = scurve_ptp_durations(q0s, q1s, v, a, j, phase_sync=phase)
        ref = [SynchronizedScurvePTP(*c, phase_sync=phase).duration for c in cases]
        np.testing.assert_array_equal(T, ref)
    T = scurve_ptp_durations(q0s, q1s, v, a, j)
    for i in range(0, 200, 10):
        traj = ruckig_traj(q0s[i], q1s[i], v[i], a[i], j[i], ruckig.Synchronization.Time)
        assert abs(T[i] - traj.duration) <= DURATION_TOL
    # (dof,) limits broadcast; a move with no motion has duration 0
    q1s[5] = q0s[5]
    T = scurve_ptp_durations(q0s, q1s, v[0], a[0], j[0])
    assert T[5] == 0.0
    assert T[0] == SynchronizedScurvePTP(q0s[0], q1s[0], v[0], a[0], j[0]).duration


# ------------------------------------------------------------------------------ hard cases
#: (name, q0, q1, v, a, j): each is compared with Ruckig and checked densely.
HARD_CASES = [
    # tiny distance: neither v nor a is reached (tj = cbrt(L / 2j))
    ("tiny", [0.0] * 6, [1e-6, -2e-9, 3e-7, 1e-12, 5e-5, 1e-8], 1.0, 1.0, 1.0),
    # a reached but not v
    ("acc_not_vel", [0.0] * 6, [1.0, 0.5, -0.8, 0.2, 0.9, -1.0], 10.0, 1.0, 10.0),
    # v reached and a reached; a not reachable before v (v j < a²)
    ("vel_and_acc", [0.0] * 6, [3.0, -2.0, 1.0, 2.5, -0.5, 0.1], 0.5, 1.0, 10.0),
    ("vel_not_acc", [0.0] * 6, [3.0, -2.0, 1.0, 2.5, -0.5, 0.1], 0.5, 10.0, 10.0),
    # no speed limit
    ("v_inf", [0.1] * 6, [2.0, 1.1, -0.4, 0.3, 0.2, 0.15], math.inf, 2.0, 5.0),
    # one joint does not move
    ("still_joint", [0.3, 0.1, 0.0, -1.0, 0.5, 0.2], [1.3, 0.1, 0.7, -1.2, 0.5, 0.9], 1.0, 2.0,
     10.0),
    # very different limits per joint
    ("mixed_limits", [0.0] * 6, [1.0, -1.0, 1.0, -1.0, 1.0, -1.0],
     [0.1, 10.0, 1.0, math.inf, 0.3, 5.0], [0.1, 100.0, 1.0, 50.0, 3.0, 0.5],
     [1.0, 1000.0, 10.0, 300.0, 5.0, 2.0]),
    # the synchronised joints must lower their acceleration (short moves, long common time)
    ("lowered_acc", [0.0] * 6, [3.0, 0.01, -0.002, 1e-4, 0.05, -0.3], 0.2, 1.0, 2.0),
    # Ruckig's fallback (see compare_with_ruckig): joint 5 moves 2.2e-8 rad in 44 ms
    ("ruckig_tiny_fallback",
     [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.02, -2.1910227077093225e-08, 0.0],
     [0.28056574, 5.19075489, 0.75995634, math.inf, 0.38289472464061014, 1.6916884],
     [0.165659, 32.99993816, 2.87725247, 35.98203705, 11.160299893381556, 0.24867113],
     [8.97592432, 820.17473837, 1.90751245, 786.60129477, 72.05357718473911, 28.10208161]),
    # two joints with the same own duration (a tie for the limiting joint)
    ("tie", [0.0] * 6, [1.0, -1.0, 0.5, 0.5, 1.0, 0.2], 1.0, 2.0, 5.0),
]


def _hard(case):
    _, q0, q1, v, a, j = case
    b = np.broadcast_to
    return (np.array(q0, float), np.array(q1, float), b(np.asarray(v, float), 6).copy(),
            b(np.asarray(a, float), 6).copy(), b(np.asarray(j, float), 6).copy())


@pytest.mark.parametrize("case", HARD_CASES, ids=[c[0] for c in HARD_CASES])
def test_hard_cases_agree_with_ruckig(case):
    q0, q1, v, a, j = _hard(case)
    for phase, sync in ((False, ruckig.Synchronization.Time),
                        (True, ruckig.Synchronization.Phase)):
        move = SynchronizedScurvePTP(q0, q1, v, a, j, phase_sync=phase)
        traj = ruckig_traj(q0, q1, v, a, j, sync)
        if phase and not is_straight(ruckig_states(traj, np.linspace(0, traj.duration, 9))[0],
                                     q0, q1):
            # Ruckig gave up the straight line; ours keeps it and is not shorter
            assert move.duration >= traj.duration - DURATION_TOL
        else:
            compare_with_ruckig(move, traj, q0, q1, v, a, j, n_samples=41)
        dense_check(move)
        boundary_check(move)


def test_hard_case_profiles_are_the_intended_ones():
    cases = {c[0]: _hard(c) for c in HARD_CASES}
    m = SynchronizedScurvePTP(*cases["tiny"])
    k = m.limiting_joint - 1
    tj, ta, tv, _ = m.profiles[k]
    assert ta == 0.0 and tv == 0.0 and tj == pytest.approx(np.cbrt(5e-5 / 2.0))
    s = ScurveScaling(1.0, 10.0, 1.0, 10.0)  # acc_not_vel
    assert s.t_accel > 0 and s.t_cruise == 0 and s.a_peak == pytest.approx(1.0)
    assert s.v_peak < 10.0
    s = ScurveScaling(3.0, 0.5, 10.0, 10.0)  # vel_not_acc
    assert s.t_accel == 0 and s.t_cruise > 0 and s.v_peak == pytest.approx(0.5)
    assert s.a_peak < 10.0
    m = SynchronizedScurvePTP(*cases["lowered_acc"])
    lowered = [k for k in range(6) if k != m.limiting_joint - 1
               and m.profiles[k, 1] == 0.0 and m.profiles[k, 0] < 1.0 / 2.0]
    assert len(lowered) >= 3  # their peak acceleration j tj < a
    qdd = m.evaluate(np.linspace(0, m.duration, 2001))[2]
    assert np.all(np.max(np.abs(qdd[:, lowered]), axis=0) < 1.0 - 1e-3)
    m = SynchronizedScurvePTP(*cases["still_joint"])
    assert m.joint_durations[1] == 0.0 and m.joint_durations[4] == 0.0
    q, qd, qdd, qddd = m.evaluate(np.linspace(-1.0, m.duration + 1.0, 101))
    for k in (1, 4):
        assert np.all(q[:, k] == m.q0[k]) and not np.any(qd[:, k]) and not np.any(qdd[:, k])
        assert not np.any(qddd[:, k])


# --------------------------------------------------------------- dense, boundary, derivatives
def dense_check(move, dt=DENSE_DT):
    t = np.arange(0.0, move.duration + dt, dt)
    t = np.concatenate([t[t < move.duration], [move.duration], move.breakpoints])
    _, qd, qdd, qddd = move.evaluate(t)
    for name, x, lim in (("velocity", qd, move.v), ("acceleration", qdd, move.a),
                         ("jerk", qddd, move.j)):
        excess = np.max(np.abs(x) - lim * (1.0 + LIMIT_RTOL), axis=0)
        assert np.all(excess <= 0.0), (name, excess, move.q0, move.q1, move.v, move.a, move.j)


def boundary_check(move):
    q, qd, qdd, _ = move.evaluate([0.0, move.duration])
    np.testing.assert_array_equal(q[0], move.q0)
    assert np.all(np.abs(q[1] - move.q1) <= 1e-15 * (1.0 + np.abs(move.q0) + np.abs(move.q1)))
    scale_v = np.where(np.isfinite(move.v), move.v, 1.0)
    assert np.all(np.abs(qd) <= 1e-12 * scale_v)
    assert np.all(np.abs(qdd) <= 1e-12 * move.a)


def dense_cases(n):
    # moderate durations (a dense 0.1 ms grid over each)
    rng = np.random.default_rng(99)
    out = []
    while len(out) < n:
        q0, q1, v, a, j = random_case(rng)
        if scurve_ptp_durations(q0[None], q1[None], v, a, j)[0] < 8.0:
            out.append((q0, q1, v, a, j))
    return out


@pytest.mark.parametrize("phase", [False, True])
def test_dense_limits_and_boundaries(phase):
    for case in dense_cases(25):
        move = SynchronizedScurvePTP(*case, phase_sync=phase)
        dense_check(move)
        boundary_check(move)


@pytest.mark.parametrize("phase", [False, True])
def test_finite_differences(phase):
    h = 1e-6
    for q0, q1, v, a, j in dense_cases(15):
        move = SynchronizedScurvePTP(q0, q1, v, a, j, phase_sync=phase)
        t = np.linspace(0.0, move.duration, 400)[1:-1]
        brk = np.array(move.breakpoints)
        if brk.size:
            t = t[np.min(np.abs(t[:, None] - brk[None, :]), axis=1) > 3 * h]
        up = move.evaluate(t + h)
        dn = move.evaluate(t - h)
        mid = move.evaluate(t)
        for k, name in enumerate(("qd", "qdd", "qddd")):
            fd = (up[k] - dn[k]) / (2 * h)
            scale = 1.0 + np.max(np.abs(mid[k + 1]), axis=0)
            err = np.max(np.abs(fd - mid[k + 1]), axis=0) / scale
            assert np.all(err <= FD_RTOL), (name, err, case_text(q0, q1, v, a, j))


def test_outside_the_move_at_rest():
    q0, q1 = np.zeros(6), np.array([1.0, 2.0, -1.0, 0.5, 0.1, 3.0])
    move = SynchronizedScurvePTP(q0, q1, 2.0, 5.0, 50.0)
    q, qd, qdd, qddd = move.evaluate([-1.0, move.duration + 5.0])
    np.testing.assert_array_equal(q[0], q0)
    np.testing.assert_allclose(q[1], q1, atol=1e-15)
    assert not np.any(qd) and not np.any(qdd) and not np.any(qddd)
    q, *_ = move.evaluate(0.5)
    assert q.shape == (1, 6)


# ------------------------------------------------------------------------------ ScurveScaling
def test_scaling_closed_form_and_interface():
    # v and a reached: T = L / v + v / a + a / j (B&M eq. 3.30 with zero end states)
    L, v, a, j = 10.0, 2.0, 4.0, 16.0
    s = ScurveScaling(L, v, a, j)
    assert s.duration == pytest.approx(L / v + v / a + a / j, rel=1e-15)
    assert (s.t_jerk, s.t_accel) == pytest.approx((a / j, v / a - a / j))
    assert len(s.breakpoints) == 6
    out = s.evaluate([-1.0, 0.0, s.duration / 2, s.duration, s.duration + 1.0])
    np.testing.assert_allclose(out.s, [0.0, 0.0, L / 2, L, L], atol=1e-14)
    np.testing.assert_allclose(out.sd, [0.0, 0.0, v, 0.0, 0.0], atol=1e-14)
    assert out.sdd[0] == out.sdd[-1] == 0.0 and out.sddd[0] == out.sddd[-1] == 0.0
    # neither reached: T = 4 cbrt(L / 2j)
    s = ScurveScaling(1e-3, 1.0, 1.0, 1.0)
    assert s.duration == pytest.approx(4.0 * np.cbrt(5e-4), rel=1e-15)
    assert len(s.breakpoints) == 3


def test_scaling_with_duration_agrees_with_ruckig():
    rng = np.random.default_rng(5)
    fallbacks = 0
    for _ in range(200):
        L = 10.0 ** rng.uniform(-6, 0.5)
        v, a, j = 10.0 ** rng.uniform(-1, 1), 10.0 ** rng.uniform(-1, 2), 10.0 ** rng.uniform(0, 3)
        fast = ScurveScaling(L, v, a, j)
        T = fast.duration * (1.0 + 10.0 ** rng.uniform(-6, 1))
        # Ruckig: a second joint whose own fastest move takes T fixes the common time (speed 1,
        # acceleration 1e4 and jerk 1e8 reached: T = L2 + 1e-4 + 1e-4)
        traj = ruckig_traj([0.0, 0.0], [L, T - 2e-4], [v, 1.0], [a, 1e4], [j, 1e8],
                           ruckig.Synchronization.Time)
        assert traj.duration == pytest.approx(T, rel=1e-12)
        assert traj.independent_min_durations[0] < traj.duration
        s = ScurveScaling.with_duration(L, traj.duration, a, j, v=v)
        assert s.duration == traj.duration
        t = np.linspace(0.0, traj.duration, 9)
        out = s.evaluate(t)
        rq, rqd, rqdd = ruckig_states(traj, t)
        info = (L, T, v, a, j)
        err = max(np.max(np.abs(out.s - rq[:, 0])), np.max(np.abs(out.sd - rqd[:, 0])),
                  np.max(np.abs(out.sdd - rqdd[:, 0])))
        if err > STATE_TOL:  # only where Ruckig falls back (see compare_with_ruckig)
            assert ruckig_asymmetric(traj, 0), (err, info)
            assert ruckig_cubic_degenerate(traj.duration, L, j), (err, info)
            fallbacks += 1
        assert np.all(np.abs(out.sd) <= v * (1 + LIMIT_RTOL))
        assert np.all(np.abs(out.sdd) <= a * (1 + LIMIT_RTOL))
        assert np.all(np.abs(out.sddd) <= j * (1 + LIMIT_RTOL))
    assert fallbacks <= 20  # of 200, all at tiny L and T < 15 ms
    with pytest.raises(ArmtrajError, match="duration") as e:
        ScurveScaling.with_duration(1.0, 0.5 * ScurveScaling(1.0, 1.0, 1.0, 1.0).duration, 1.0,
                                    1.0, v=1.0)
    assert e.value.field == "duration"


def test_phase_sync_scaling_is_the_common_law():
    q0, q1 = np.zeros(6), np.array([1.0, 2.0, -1.0, 0.5, 0.1, 3.0])
    move = SynchronizedScurvePTP(q0, q1, 2.0, 5.0, 50.0, phase_sync=True)
    sc = move.scaling
    assert sc.duration == move.duration and sc.s_end == 1.0
    t = np.linspace(0, move.duration, 50)
    q = move.evaluate(t)[0]
    np.testing.assert_allclose(q, q0 + sc.evaluate(t).s[:, None] * (q1 - q0), atol=1e-12)
    with pytest.raises(ArmtrajError, match="phase_sync"):
        _ = SynchronizedScurvePTP(q0, q1, 2.0, 5.0, 50.0).scaling


# ----------------------------------------------------------------------------------- errors
GOOD = dict(q0=np.zeros(6), q1=np.ones(6), v=np.ones(6), a=np.ones(6), j=np.ones(6))


@pytest.mark.parametrize(
    ("field", "index", "value", "match"),
    [
        ("v", 2, -1.0, r"velocity limit \[joint 3\].*> 0.*-1\.0"),
        ("v", 0, math.nan, r"velocity limit \[joint 1\]"),
        ("a", 4, 0.0, r"acceleration limit \[joint 5\].*finite and > 0.*0\.0"),
        ("a", 1, math.inf, r"acceleration limit \[joint 2\].*inf"),
        ("j", 5, -3.0, r"jerk limit \[joint 6\].*-3\.0"),
        ("j", 3, math.inf, r"jerk limit \[joint 4\]"),
        ("q0", 1, math.nan, r"start joint \[joint 2\].*finite"),
        ("q1", 0, math.inf, r"end joint \[joint 1\].*finite"),
    ],
)
def test_bad_values_raise_with_field_joint_value(field, index, value, match):
    args = {k: v.copy() for k, v in GOOD.items()}
    args[field][index] = value
    with pytest.raises(ArmtrajError, match=match) as e:
        SynchronizedScurvePTP(**args)
    assert e.value.joint == index + 1
    with pytest.raises(ArmtrajError, match=match.replace(r"\[joint", r"\[move 2, joint")):
        stacked = {k: np.stack([GOOD[k], args[k]]) for k in GOOD}
        scurve_ptp_durations(stacked["q0"], stacked["q1"], stacked["v"], stacked["a"],
                             stacked["j"])


def test_bad_shapes_and_nothing_to_move():
    with pytest.raises(ArmtrajError, match="nothing to move"):
        SynchronizedScurvePTP(np.ones(6), np.ones(6), 1.0, 1.0, 1.0)
    with pytest.raises(ArmtrajError, match="q0 and q1") as e:
        SynchronizedScurvePTP(np.zeros(6), np.zeros(5), 1.0, 1.0, 1.0)
    assert e.value.field == "q1"
    with pytest.raises(ArmtrajError, match="jerk limit must have 6 values"):
        SynchronizedScurvePTP(np.zeros(6), np.ones(6), 1.0, 1.0, np.ones(5))
    with pytest.raises(ArmtrajError, match="q0s and q1s"):
        scurve_ptp_durations(np.zeros(6), np.ones(6), 1.0, 1.0, 1.0)
    with pytest.raises(ArmtrajError, match="scurve_ptp_durations v"):
        scurve_ptp_durations(np.zeros((3, 6)), np.ones((3, 6)), np.ones(5), 1.0, 1.0)
    move = SynchronizedScurvePTP(np.zeros(6), np.ones(6), 1.0, 1.0, 1.0)
    with pytest.raises(ArmtrajError, match="time t"):
        move.evaluate([0.0, math.nan])
    for name, bad, match in (("s_end", 0.0, "s_end"), ("v", 0.0, "speed v"),
                             ("a", math.inf, "acceleration a"), ("j", -1.0, "jerk j")):
        kw = dict(s_end=1.0, v=1.0, a=1.0, j=1.0) | {name: bad}
        with pytest.raises(ArmtrajError, match=f"scurve {match} must be .*, got {bad}"):
            ScurveScaling(**kw)


def test_the_library_never_imports_ruckig():
    import ast
    from pathlib import Path

    import armtraj

    root = Path(armtraj.__file__).parent
    for path in root.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            assert not any(n.split(".")[0] == "ruckig" for n in names), path
