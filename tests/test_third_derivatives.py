"""Third derivatives: d³q/ds³ of every path kind, s⃛ of every time law, and the trajectory jerk.

Each analytic third derivative is compared with finite differences of the second derivative:
central differences away from the knots and phase switches, one-sided ones (second order) on
both sides of a knot, where the third derivative jumps and the value given is the right-hand
one.
"""

from __future__ import annotations

import numpy as np
import pytest

import armtraj
from armtraj.path import CartesianArc, CartesianLine, JointLine, joint_path_from_cartesian
from armtraj.path._hermite_nb import hermite_derivatives, hermite_eval
from armtraj.path.base import JointPath, PathSample
from armtraj.path.ik_path import _hermite_derivatives, _hermite_eval, quintic_hermite
from armtraj.path.joint import JointSpline, SplineEnd
from armtraj.timing.base import ScalingSample, TimeScaling
from armtraj.timing.classic import (
    CubicScaling,
    QuinticScaling,
    TimeLaw,
    TrapezoidScaling,
    cartesian_scaling,
)
from armtraj.trajectory import Trajectory, TrajectorySequence
from conftest import P0, P1, R_PAPER, pose
from conftest import Q_PAPER as QN


def away_from(s: np.ndarray, knots: np.ndarray, gap: float) -> np.ndarray:
    """The points of ``s`` farther than ``gap`` from every knot."""
    if knots.size == 0:
        return s
    return s[np.min(np.abs(s[:, None] - knots[None, :]), axis=1) > gap]


def central_third(path: JointPath, s: np.ndarray, h: float) -> np.ndarray:
    return (path.evaluate(s + h).ddq - path.evaluate(s - h).ddq) / (2.0 * h)


def assert_close(got: np.ndarray, want: np.ndarray, rtol: float, what: str) -> None:
    scale = max(1.0, float(np.abs(want).max()))
    err = float(np.abs(got - want).max())
    assert err <= rtol * scale, f"{what}: error {err:.3g} vs scale {scale:.3g}"


@pytest.fixture(scope="module")
def puma() -> armtraj.Robot:
    return armtraj.load_robot("puma560")


@pytest.fixture(scope="module")
def lin_path(puma):
    lin = CartesianLine(pose(R_PAPER, P0), pose(R_PAPER, P1))
    return joint_path_from_cartesian(puma, lin, QN)


@pytest.fixture(scope="module")
def arc_path(puma):
    T0 = puma.fk(QN)
    via = T0[:3, 3] + np.array([-0.10, 0.15, 0.05])
    T1 = T0.copy()
    T1[:3, 3] = T0[:3, 3] + np.array([-0.05, 0.30, 0.0])
    arc = CartesianArc.through(T0, via, T1)
    return joint_path_from_cartesian(puma, arc, QN)


def random_spline(seed: int, end: SplineEnd) -> JointSpline:
    rng = np.random.default_rng(seed)
    n = 6
    s_k = np.concatenate([[0.0], np.cumsum(rng.uniform(0.2, 1.0, n - 1))])
    q_k = rng.uniform(-2.0, 2.0, (n, 3))
    kw = {}
    if end is SplineEnd.GIVEN:
        kw = {"dq_start": rng.uniform(-1, 1, 3), "dq_end": rng.uniform(-1, 1, 3)}
    return JointSpline(s_k, q_k, end=end, **kw)


# ---------------------------------------------------------------------------- joint paths
def test_joint_line_has_zero_third_derivative() -> None:
    path = JointLine(np.zeros(3), np.array([1.0, -2.0, 0.5]))
    smp = path.evaluate(np.linspace(0.0, 1.0, 7))
    assert smp.dddq.shape == (7, 3)
    assert np.array_equal(smp.dddq, np.zeros((7, 3)))


@pytest.mark.parametrize("end", list(SplineEnd))
def test_spline_third_derivative_is_piecewise_constant_and_right_continuous(end) -> None:
    path = random_spline(3, end)
    k = path.s_knots
    h = 1e-5
    s = away_from(np.random.default_rng(1).uniform(0.0, path.s_end, 300), k, 3 * h)
    assert_close(path.evaluate(s).dddq, central_third(path, s, h), 1e-6, "inside")
    # the SciPy reference agrees everywhere, knots included
    s_all = np.concatenate([s, k])
    assert_close(path.evaluate(s_all).dddq, path.evaluate_reference(s_all).dddq, 1e-12, "ref")
    # at an inner knot: the interval on the right (exact: q'' is linear on each interval)
    inner = k[1:-1]
    right = (path.evaluate(inner + h).ddq - path.evaluate(inner).ddq) / h
    left = (path.evaluate(inner).ddq - path.evaluate(inner - h).ddq) / h
    at = path.evaluate(inner).dddq
    assert_close(at, right, 1e-6, "right side at the knots")
    assert_close(path.evaluate(inner - 1e-9).dddq, left, 1e-6, "left side at the knots")
    assert np.abs(right - left).max() > 1e-3  # the jump is real, so the side matters
    # s_end belongs to the last interval
    assert_close(path.evaluate(k[-1]).dddq, path.evaluate(k[-1] - h).dddq, 1e-12, "end")


def test_compiled_hermite_third_derivative_equals_reference() -> None:
    rng = np.random.default_rng(5)
    n, dof = 9, 4
    s_k = np.concatenate([[0.0], np.cumsum(rng.uniform(0.05, 0.5, n - 1))])
    q, dq, ddq = (rng.uniform(-2, 2, (n, dof)) for _ in range(3))
    coef = quintic_hermite(s_k, q, dq, ddq)
    s = np.concatenate([rng.uniform(0.0, s_k[-1], 400), s_k])
    got = hermite_derivatives(s_k, coef, s)
    ref = _hermite_derivatives(s_k, coef, s)
    for g, r in zip(got, ref, strict=True):
        assert_close(g, r, 1e-12, "compiled vs reference")
    for g, r in zip(hermite_eval(s_k, coef, s), got[:3], strict=True):
        assert np.array_equal(g, r)
    for g, r in zip(_hermite_eval(s_k, coef, s), ref[:3], strict=True):
        assert np.array_equal(g, r)


@pytest.mark.parametrize("which", ["lin", "arc"])
def test_ik_path_third_derivative_against_finite_differences(which, lin_path, arc_path) -> None:
    path = lin_path if which == "lin" else arc_path
    k = path.s_knots
    h = 1e-6 * path.s_end
    s = away_from(np.linspace(0.0, path.s_end, 2001)[1:-1], k, 4 * h)
    dddq = path.evaluate(s).dddq
    assert dddq.shape == (s.size, 6) and np.all(np.isfinite(dddq))
    assert_close(dddq, central_third(path, s, h), 1e-5, f"{which} inside")
    # both sides of the inner knots, by second-order one-sided differences
    inner = k[1:-1]
    f0 = path.evaluate(inner).ddq
    right = (-3 * f0 + 4 * path.evaluate(inner + h).ddq - path.evaluate(inner + 2 * h).ddq) / (
        2 * h
    )
    left = (3 * f0 - 4 * path.evaluate(inner - h).ddq + path.evaluate(inner - 2 * h).ddq) / (
        2 * h
    )
    assert_close(path.evaluate(inner).dddq, right, 1e-5, f"{which} right of the knots")
    assert_close(path.evaluate(inner - 1e-10).dddq, left, 1e-5, f"{which} left of the knots")


# ---------------------------------------------------------------------------- Cartesian paths
def test_cartesian_line_and_arc_third_derivatives(puma) -> None:
    lin = CartesianLine(pose(R_PAPER, P0), pose(R_PAPER, P1))
    T0 = puma.fk(QN)
    via = T0[:3, 3] + np.array([-0.10, 0.15, 0.05])
    T1 = T0.copy()
    T1[:3, 3] = T0[:3, 3] + np.array([-0.05, 0.30, 0.0])
    arc = CartesianArc.through(T0, via, T1)
    for cp in (lin, arc):
        h = 1e-5
        s = np.linspace(2 * h, cp.s_end - 2 * h, 101)
        e, ep, em = cp.evaluate(s), cp.evaluate(s + h), cp.evaluate(s - h)
        assert e.dddp.shape == (101, 3) and e.ddomega.shape == (101, 3)
        assert_close(e.dddp, (ep.ddp - em.ddp) / (2 * h), 1e-7, f"{cp.kind} p'''")
        assert_close(e.ddomega, (ep.domega - em.domega) / (2 * h), 1e-12, f"{cp.kind} w''")
        assert np.array_equal(e.ddomega, np.zeros((101, 3)))
    assert np.array_equal(lin.evaluate(s).dddp, np.zeros((101, 3)))
    e = arc.evaluate(s)
    assert_close(e.dddp, -e.dp / arc.radius**2, 1e-12, "arc p''' = -p'/r^2")


def test_a_path_without_a_third_derivative_reports_nan_and_unpacks_three() -> None:
    class Mine(JointPath):
        dof = 2
        s_end = 1.0

        def _evaluate(self, s: np.ndarray) -> PathSample:
            q = np.stack([s, s * s], axis=1)
            return PathSample(q, np.ones_like(q), np.zeros_like(q))

    smp = Mine().evaluate([0.0, 0.5])
    assert smp.dddq.shape == (2, 2) and np.all(np.isnan(smp.dddq))
    q, dq, ddq = smp
    assert q is smp.q and dq is smp.dq and ddq is smp.ddq


# ---------------------------------------------------------------------------- time scalings
@pytest.mark.parametrize(
    "scaling",
    [
        CubicScaling(0.7, 2.0),
        CubicScaling(0.7, 2.0, sd_start=0.1, sd_end=0.3),
        QuinticScaling(0.7, 2.0),
        QuinticScaling(0.7, 2.0, sd_start=0.2, sd_end=0.05),
        TrapezoidScaling(0.7, 0.5, 1.0),
        TrapezoidScaling(0.7, 5.0, 1.0, d=3.0),  # triangular
    ],
    ids=["cubic", "cubic-ends", "quintic", "quintic-ends", "trapezoid", "triangle"],
)
def test_scaling_third_derivative_against_finite_differences(scaling: TimeScaling) -> None:
    h = 1e-5
    T = scaling.duration
    t = away_from(np.linspace(2 * h, T - 2 * h, 501), np.array(scaling.breakpoints), 3 * h)
    e = scaling.evaluate(t)
    fd = (scaling.evaluate(t + h).sdd - scaling.evaluate(t - h).sdd) / (2 * h)
    assert e.sddd.shape == t.shape
    assert_close(e.sddd, fd, 1e-6, type(scaling).__name__)
    out = scaling.evaluate([-1.0, T + 1.0])
    assert np.array_equal(out.sddd, [0.0, 0.0])  # end states held


def test_trapezoid_third_derivative_is_zero_within_phases() -> None:
    sc = TrapezoidScaling(1.0, 0.5, 2.0, d=1.0)
    e = sc.evaluate(np.linspace(0.0, sc.duration, 333))
    assert np.array_equal(e.sddd, np.zeros(333))


def test_the_base_default_and_an_override_of_the_third_derivative() -> None:
    class Steps(TimeScaling):
        """s̈ piecewise constant, no s⃛ of its own (like the time-optimal scaling)."""

        duration = 2.0
        s_end = 1.0

        def _evaluate(self, t: np.ndarray) -> ScalingSample:
            first = t < 1.0
            sdd = np.where(first, 1.0, -1.0)
            sd = np.where(first, t, 2.0 - t)
            s = np.where(first, 0.5 * t * t, 1.0 - 0.5 * (2.0 - t) ** 2)
            return ScalingSample(s, sd, sdd)

    class Smooth(Steps):
        def _evaluate_sddd(self, t: np.ndarray, sample: ScalingSample) -> np.ndarray:
            return np.full_like(t, 7.0)

    e = Steps().evaluate(np.array([0.0, 0.5, 1.5, 3.0]))
    assert np.array_equal(e.sddd, np.zeros(4))
    e = Smooth().evaluate(np.array([0.5, 3.0]))
    assert np.array_equal(e.sddd, [7.0, 0.0])


# ---------------------------------------------------------------------------- trajectory jerk
def jerk_fd(traj: Trajectory | TrajectorySequence, t: np.ndarray, h: float) -> np.ndarray:
    return (traj.joint_sample(t + h).qdd - traj.joint_sample(t - h).qdd) / (2 * h)


def test_trajectory_jerk_is_the_chain_rule(lin_path) -> None:
    sc = QuinticScaling(lin_path.s_end, 3.0)
    traj = Trajectory(None, lin_path, sc)
    t = np.linspace(0.0, 3.0, 97)
    js, e, ps = traj.joint_sample(t), sc.evaluate(t), lin_path.evaluate(sc.evaluate(t).s)
    sd, sdd, sddd = e.sd[:, None], e.sdd[:, None], e.sddd[:, None]
    want = ps.dddq * sd**3 + 3 * ps.ddq * sd * sdd + ps.dq * sddd
    assert_close(js.qddd, want, 1e-13, "chain rule")
    # the compiled chain rule forms q̇ and q̈ exactly as the NumPy expressions do
    assert np.array_equal(js.qd, ps.dq * sd)
    assert np.array_equal(js.qdd, ps.dq * sdd + ps.ddq * sd * sd)


def test_trajectory_jerk_against_finite_differences_in_time(puma, lin_path) -> None:
    lin = lin_path.cartesian
    sc = cartesian_scaling(lin, speed=0.25, acceleration=0.25, law=TimeLaw.QUINTIC)
    traj = Trajectory(puma, lin_path, sc)
    h = 1e-5
    t = np.linspace(2 * h, traj.duration - 2 * h, 1501)
    s = sc.evaluate(t).s
    t = t[np.min(np.abs(s[:, None] - lin_path.s_knots[None, :]), axis=1) > 1e-4]  # not at knots
    got = traj.sample(t).qddd
    assert_close(got, jerk_fd(traj, t, h), 1e-5, "LIN quintic")
    assert_close(traj.at_time(t).qddd, got, 0.0, "at_time")

    # joint paths need no robot: a PTP line under a cubic, a spline under a quintic
    ptp = Trajectory(None, JointLine(np.zeros(3), np.array([1.0, -0.5, 2.0])),
                     CubicScaling(1.0, 1.5))
    tt = np.linspace(2 * h, 1.5 - 2 * h, 301)
    assert_close(ptp.joint_sample(tt).qddd, jerk_fd(ptp, tt, h), 1e-6, "PTP cubic")
    spl = random_spline(2, SplineEnd.NATURAL)
    tr = Trajectory(None, spl, QuinticScaling(spl.s_end, 2.0))
    tt = np.linspace(2 * h, 2.0 - 2 * h, 801)
    s = tr.scaling.evaluate(tt).s
    tt = tt[np.min(np.abs(s[:, None] - spl.s_knots[None, :]), axis=1) > 1e-3]
    assert_close(tr.joint_sample(tt).qddd, jerk_fd(tr, tt, h), 1e-5, "spline quintic")


def test_sequence_jerk_against_finite_differences() -> None:
    q0, q1, q2 = np.zeros(2), np.array([1.0, 0.5]), np.array([0.2, 1.5])
    seq = TrajectorySequence([
        Trajectory(None, JointLine(q0, q1), QuinticScaling(1.0, 1.0)),
        Trajectory(None, JointLine(q1, q2), QuinticScaling(1.0, 2.0)),
    ])
    h = 1e-5
    t = away_from(np.linspace(2 * h, seq.duration - 2 * h, 601), np.array([1.0]), 3 * h)
    assert_close(seq.joint_sample(t).qddd, jerk_fd(seq, t, h), 1e-6, "sequence")
    # at the join the later move is used
    later = seq.moves[1].joint_sample(0.0).qddd
    assert np.array_equal(seq.at_time(1.0).qddd, later[0])
