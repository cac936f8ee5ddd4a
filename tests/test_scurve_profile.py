"""The ``scurve`` profile of the move pipeline: a jerk-limited double S along each move's path.

Every move of the program below (PTP, LIN, CIRC) is planned with the S-curve under joint
velocity, acceleration and jerk limits and a tool speed limit; the dense check (which counts a
step of the acceleration as its size over the check step) passes at 0.1 ms, the acceleration
starts and ends at 0, and the binding joint of the PTP reaches its jerk limit.
"""

from __future__ import annotations

import numpy as np
import pytest

import armtraj
from armtraj.errors import ArmtrajError
from armtraj.program import plan_program
from armtraj.program.reader import parse_program

PROGRAM = """
name: scurve
robot: puma560
limits:
  joint_velocity: 1.0
  joint_acceleration: 2.0
  joint_jerk: 8.0
  tool_speed: 0.5
profile: scurve
start: {joints_deg: [0, 45, -180, 0, 45, 0]}
moves:
  - ptp: {joints_deg: [20, 30, -170, 0, 50, 0]}
  - lin: {xyz: [0.45, 0.10, -0.10]}
  - circ: {via: {xyz: [0.52, 0.05, -0.02]}, to: {xyz: [0.55, -0.1, 0.0]}}
"""


@pytest.fixture(scope="module")
def plan():
    return plan_program(parse_program(PROGRAM, source="scurve.yaml"))


def test_every_move_passes_the_dense_check_with_its_jerk(plan):
    for pm in plan.moves:
        report = armtraj.check(pm.trajectory, pm.move.limits, dt=1e-4)
        assert report.ok, f"{pm.move.label}\n{report.summary()}"
        a = pm.trajectory(np.array([0.0, pm.duration]))
        np.testing.assert_allclose(a.qd, 0.0, atol=1e-12)
        np.testing.assert_allclose(a.qdd, 0.0, atol=1e-9)  # the S-curve starts and ends at 0


def test_the_ptp_is_the_jerk_limited_straight_line(plan):
    pm = plan.moves[0]
    report = armtraj.check(pm.trajectory, pm.move.limits, dt=1e-4)
    jerk = max(report.get("joint_jerk", j + 1).ratio for j in range(6))
    assert jerk == pytest.approx(1.0, abs=1e-6)  # the binding joint on its jerk limit
    # the joint path is the straight joint line; s(t) is a double S on [0, 1]
    q0, q1 = plan.program.q_start, pm.trajectory(np.array([pm.duration])).q[0]
    t = np.linspace(0.0, pm.duration, 301)
    q = pm.trajectory(t).q
    moving = np.abs(q1 - q0) > 1e-9
    frac = (q - q0)[:, moving] / (q1 - q0)[moving]
    np.testing.assert_allclose(frac, np.repeat(frac[:, :1], frac.shape[1], axis=1), atol=1e-12)
    np.testing.assert_allclose(q[:, ~moving], np.broadcast_to(q0[~moving], (t.size,
                                                                          int((~moving).sum()))))


def test_slower_than_the_quintic_is_never_needed_for_the_same_jerk(plan):
    quintic = plan_program(parse_program(PROGRAM.replace("profile: scurve", "profile: quintic"),
                                         source="q.yaml"))
    assert plan.moves[0].duration < quintic.moves[0].duration


def test_an_scurve_without_a_jerk_limit_is_refused_by_name():
    text = PROGRAM.replace("  joint_jerk: 8.0\n", "")
    with pytest.raises(ArmtrajError, match="no moving joint has a jerk limit") as exc:
        plan_program(parse_program(text, source="nojerk.yaml"))
    assert "joint_jerk" in exc.value.message


def test_the_ptp_profile_equals_the_phase_synchronised_scurve(puma):
    q0 = np.radians([0.0, 45.0, -180.0, 0.0, 45.0, 0.0])
    q1 = q0 + np.radians([20.0, -15.0, 10.0, 0.0, 5.0, 40.0])
    v, a, j = np.full(6, 1.0), np.array([2.0, 1.5, 2.0, 3.0, 3.0, 4.0]), np.full(6, 8.0)
    lim = armtraj.Limits(dof=6, joint_velocity=v, joint_acceleration=a, joint_jerk=j)
    move = armtraj.ptp(puma, q0, q1, lim, profile=armtraj.Profile.SCURVE)
    sync = armtraj.SynchronizedScurvePTP(q0, q1, v, a, j, phase_sync=True)
    assert move.duration == pytest.approx(sync.duration, rel=1e-12)
    t = np.linspace(0.0, move.duration, 97)
    q, qd, qdd, _ = sync.evaluate(t)
    got = move(t)
    np.testing.assert_allclose(got.q, q, atol=1e-12)
    np.testing.assert_allclose(got.qd, qd, atol=1e-12)
    np.testing.assert_allclose(got.qdd, qdd, atol=1e-10)
