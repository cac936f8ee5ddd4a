"""Compiled evaluations used by the time-optimal solver against their references."""

from __future__ import annotations

import numpy as np
import pytest

import armtraj
from armtraj.errors import ArmtrajError
from armtraj.path import JointSpline
from armtraj.path.joint import SplineEnd
from armtraj.robot import kinematics
from test_kinematics_compiled import ROBOTS, _random_state


@pytest.mark.parametrize("end", list(SplineEnd))
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_joint_spline_compiled_matches_scipy(end: SplineEnd, seed: int) -> None:
    """Compiled value/q'/q'' equal SciPy's PPoly evaluation (bit for bit, asserted to 1e-12)."""
    rng = np.random.default_rng(seed)
    n = [2, 3, 7][seed]
    s_k = np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 1.0, n - 1))])
    q_k = rng.uniform(-2.0, 2.0, (n, 6))
    kw = {}
    if end is SplineEnd.GIVEN:
        kw = {"dq_start": rng.uniform(-1, 1, 6), "dq_end": rng.uniform(-1, 1, 6)}
    path = JointSpline(s_k, q_k, end=end, **kw)
    s = np.concatenate([s_k, rng.uniform(0.0, s_k[-1], 500), [0.0, s_k[-1]]])
    got = path.evaluate(s)
    ref = path.evaluate_reference(s)
    for g, r in zip(got, ref, strict=True):
        np.testing.assert_allclose(g, r, rtol=0.0, atol=1e-12)
        assert np.array_equal(g, r)


def test_joint_spline_compiled_derivatives_finite_difference() -> None:
    """q' and q'' of the compiled evaluation agree with central differences of q."""
    rng = np.random.default_rng(7)
    s_k = np.linspace(0.0, 1.0, 6)
    path = JointSpline(s_k, rng.uniform(-1, 1, (6, 6)))
    s = rng.uniform(0.01, 0.99, 200)
    h = 1e-6
    ep, em = path.evaluate(s + h), path.evaluate(s - h)
    ev = path.evaluate(s)
    np.testing.assert_allclose((ep.q - em.q) / (2 * h), ev.dq, atol=1e-8)
    np.testing.assert_allclose((ep.dq - em.dq) / (2 * h), ev.ddq, atol=1e-7)


@pytest.mark.parametrize("idx", range(5), ids=["puma560", "ur5", "puma560_base_tool",
                                              "random_dh_prismatic", "random_general_prismatic"])
def test_tool_path_derivatives_match_references(idx: int) -> None:
    """The pose-free tool kernel equals the full kernel bit for bit and NumPy to 1e-12."""
    robot = ROBOTS[idx]
    rng = np.random.default_rng(100 + idx)
    q, dq, ddq = _random_state(robot, rng, 400)
    p1, p2, w1, w2 = kinematics.tool_path_derivatives(robot, q, dq, ddq)
    tw, ac = kinematics.tool_velocity_acceleration(robot, q, dq, ddq)
    for got, want in ((p1, tw[:, :3]), (p2, ac[:, :3]), (w1, tw[:, 3:]), (w2, ac[:, 3:])):
        assert got.flags.c_contiguous and got.shape == (400, 3)
        assert np.array_equal(got, want)
    rt, ra = kinematics.tool_velocity_acceleration_reference(robot, q, dq, ddq)
    np.testing.assert_allclose(np.hstack([p1, w1]), rt, atol=1e-12, rtol=0)
    np.testing.assert_allclose(np.hstack([p2, w2]), ra, atol=1e-12, rtol=0)


def test_tool_path_derivatives_finite_difference_along_path() -> None:
    """p' and p'' of a spline path equal central differences of the tool point p(q(s))."""

    robot = armtraj.load_robot("puma560")
    rng = np.random.default_rng(3)
    path = JointSpline(np.linspace(0.0, 1.0, 5), rng.uniform(-1.5, 1.5, (5, 6)))
    s = rng.uniform(0.05, 0.95, 50)
    h = 1e-5
    ev = path.evaluate(s)
    p1, p2, _, _ = kinematics.tool_path_derivatives(robot, ev.q, ev.dq, ev.ddq)
    pp = robot.fk(path.evaluate(s + h).q)[:, :3, 3]
    pm = robot.fk(path.evaluate(s - h).q)[:, :3, 3]
    p0 = robot.fk(ev.q)[:, :3, 3]
    np.testing.assert_allclose((pp - pm) / (2 * h), p1, atol=1e-7)
    np.testing.assert_allclose((pp - 2 * p0 + pm) / h**2, p2, atol=1e-3)


def test_tool_path_derivatives_bad_input() -> None:
    """Non-finite joints raise the library's error."""

    robot = armtraj.load_robot("puma560")
    q = np.zeros((3, 6))
    q[1, 2] = np.nan
    with pytest.raises(ArmtrajError):
        kinematics.tool_path_derivatives(robot, q, np.zeros((3, 6)), np.zeros((3, 6)))


def test_tool_path_derivatives_broadcast_shapes() -> None:
    """Leading shapes broadcast like tool_velocity_acceleration's, with the same values."""
    robot = ROBOTS[0]
    rng = np.random.default_rng(11)
    q = rng.uniform(-1, 1, (2, 3, 6))
    dq = rng.uniform(-1, 1, 6)
    ddq = rng.uniform(-1, 1, (3, 6))
    out = kinematics.tool_path_derivatives(robot, q, dq, ddq)
    tw, ac = kinematics.tool_velocity_acceleration(robot, q, dq, ddq)
    for got, want in zip(out, (tw[..., :3], ac[..., :3], tw[..., 3:], ac[..., 3:]), strict=True):
        assert got.shape == (2, 3, 3)
        assert np.array_equal(got, want)
    single = kinematics.tool_path_derivatives(robot, q[0, 0], dq, ddq[0])
    assert single[0].shape == (3,) and np.array_equal(single[0], out[0][0, 0])
