"""Cartesian paths (LIN, CIRC) and the joint path along them (IK at adaptive knots)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import armtraj
from armtraj.errors import ArmtrajError, JointLimitError, SingularityError, UnreachableError
from armtraj.path import (
    CartesianArc,
    CartesianJointPath,
    CartesianLine,
    joint_path_from_cartesian,
    rotation_angle,
)
from armtraj.path.ik_path import quintic_hermite
from armtraj.spatial import axis_angle_to_matrix
from armtraj.tolerances import G_P, G_R, KNOT_MIN_SPACING, PATH_RATE_RTOL
from conftest import P0, P1, R_PAPER, pose
from conftest import Q_PAPER as QN


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def vee(S: np.ndarray) -> np.ndarray:
    return (
        np.stack(
            [S[..., 2, 1] - S[..., 1, 2], S[..., 0, 2] - S[..., 2, 0], S[..., 1, 0] - S[..., 0, 1]],
            -1,
        )
        / 2
    )


@pytest.fixture(scope="module")
def puma() -> armtraj.Robot:
    return armtraj.load_robot("puma560")


def check_cartesian_derivatives(path, s: np.ndarray, h: float = 1e-6) -> None:
    """p', p'' and ω_s against central differences of the poses."""
    smp = path.evaluate(s)
    Tp, Tm = path.evaluate_pose(s + h), path.evaluate_pose(s - h)
    T0 = path.evaluate_pose(s)
    dp_fd = (Tp[:, :3, 3] - Tm[:, :3, 3]) / (2 * h)
    ddp_fd = (path.evaluate(s + h).dp - path.evaluate(s - h).dp) / (2 * h)
    np.testing.assert_allclose(T0, smp.T_world_tool)
    np.testing.assert_allclose(smp.dp, dp_fd, atol=1e-8)
    np.testing.assert_allclose(smp.ddp, ddp_fd, atol=1e-7 * max(1.0, np.abs(smp.ddp).max()))
    # ω from R(s+h) R(s-h)ᵀ ≈ I + 2h [ω]×
    w_fd = vee(Tp[:, :3, :3] @ np.swapaxes(Tm[:, :3, :3], 1, 2)) / (2 * h)
    np.testing.assert_allclose(smp.omega, w_fd, atol=1e-7)
    np.testing.assert_allclose(smp.domega, 0.0)


# ---------------------------------------------------------------------------- LIN
def test_paper_line_geometry() -> None:
    T0, T1 = pose(R_PAPER, P0), pose(R_PAPER, P1)
    lin = CartesianLine(T0, T1)
    # eq. 14: L = |P1 - P0|
    assert lin.s_end == pytest.approx(math.sqrt(0.2**2 + 0.5**2), rel=1e-12)
    assert lin.angle == 0.0
    s = np.linspace(0, lin.s_end, 101)
    T = lin.evaluate_pose(s)
    np.testing.assert_allclose(T[0], T0, atol=1e-15)
    np.testing.assert_allclose(T[-1], T1, atol=1e-15)
    np.testing.assert_allclose(T[:, :3, :3], np.broadcast_to(R_PAPER, (101, 3, 3)), atol=1e-15)
    assert lin.position_deviation(T[:, :3, 3]).max() < 1e-15
    np.testing.assert_allclose(np.linalg.norm(lin.evaluate(s).dp, axis=1), 1.0, rtol=1e-15)


@pytest.mark.parametrize("seed", range(5))
def test_line_random_slerp_and_derivatives(seed: int) -> None:
    rng = np.random.default_rng(seed)
    R0, R1 = random_rotation(rng), random_rotation(rng)
    p0, p1 = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3)
    lin = CartesianLine(pose(R0, p0), pose(R1, p1))
    s = np.sort(rng.uniform(1e-5, lin.s_end - 1e-5, 40))
    check_cartesian_derivatives(lin, s)
    T = lin.evaluate_pose(s)
    # On the line, and the slerp angle grows in proportion to s (constant rate).
    assert lin.position_deviation(T[:, :3, 3]).max() < 1e-14
    np.testing.assert_allclose(rotation_angle(R0, T), lin.angle * s / lin.s_end, atol=1e-12)
    np.testing.assert_allclose(rotation_angle(T, R1), lin.angle * (1 - s / lin.s_end), atol=1e-12)
    np.testing.assert_allclose(lin.evaluate_pose(lin.s_end)[0], pose(R1, p1), atol=1e-12)


def test_slerp_near_pi_is_shortest() -> None:
    R0 = np.eye(3)
    a = math.pi - 1e-7
    R1 = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    lin = CartesianLine(pose(R0, np.zeros(3)), pose(R1, np.array([0.1, 0, 0])))
    assert lin.angle == pytest.approx(a, abs=1e-12)
    np.testing.assert_allclose(lin.evaluate_pose(lin.s_end)[0, :3, :3], R1, atol=1e-12)


def test_pure_reorientation_parameterised_by_angle() -> None:
    rng = np.random.default_rng(7)
    R0, R1 = random_rotation(rng), random_rotation(rng)
    p = np.array([0.3, 0.1, 0.2])
    lin = CartesianLine(pose(R0, p), pose(R1, p))
    assert lin.is_reorientation
    assert lin.s_end == pytest.approx(rotation_angle(R0, R1), abs=1e-14)
    s = np.linspace(0, lin.s_end, 30)
    smp = lin.evaluate(s)
    np.testing.assert_allclose(smp.T_world_tool[:, :3, 3], np.broadcast_to(p, (30, 3)))
    np.testing.assert_allclose(np.linalg.norm(smp.omega, axis=1), 1.0, rtol=1e-14)
    np.testing.assert_allclose(smp.dp, 0.0)
    np.testing.assert_allclose(rotation_angle(R0, smp.T_world_tool), s, atol=1e-12)
    check_cartesian_derivatives(lin, s[1:-1])


def test_zero_motion_and_bad_input_raise() -> None:
    T = pose(np.eye(3), np.ones(3))
    with pytest.raises(ArmtrajError, match="equal"):
        CartesianLine(T, T)
    with pytest.raises(ArmtrajError, match="proper rotation"):
        CartesianLine(pose(2 * np.eye(3), np.zeros(3)), T)
    lin = CartesianLine(pose(np.eye(3), np.zeros(3)), T)
    with pytest.raises(ArmtrajError, match=r"must lie in \[0"):
        lin.evaluate_pose([lin.s_end * 1.01])


# ---------------------------------------------------------------------------- CIRC
def circle_frame(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    c = rng.uniform(-0.5, 0.5, 3)
    Rf = random_rotation(rng)
    return c, Rf[:, 0], Rf[:, 1], float(rng.uniform(0.05, 1.0))


@pytest.mark.parametrize("seed", range(8))
def test_arc_through_three_points_recovers_circle(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    c, e1, e2, r = circle_frame(rng)
    phi3 = rng.uniform(0.2, 2 * math.pi - 0.2)  # also > π
    phi2 = rng.uniform(0.05, phi3 - 0.05)

    def P(phi: float) -> np.ndarray:
        return c + r * (math.cos(phi) * e1 + math.sin(phi) * e2)

    R0, R1 = random_rotation(rng), random_rotation(rng)
    arc = CartesianArc.through(pose(R0, P(0.0)), P(phi2), pose(R1, P(phi3)))
    np.testing.assert_allclose(arc.centre, c, atol=1e-10)
    assert arc.radius == pytest.approx(r, rel=1e-10)  # eq. 19
    np.testing.assert_allclose(arc.normal, np.cross(e1, e2), atol=1e-10)
    assert arc.sweep == pytest.approx(phi3, abs=1e-10)
    assert arc.via_s == pytest.approx(r * phi2, abs=1e-10)
    # The centre satisfies the three plane equations: M (eq. 16), T (eq. 17), S (eq. 18 fixed).
    p1, p2, p3 = P(0.0), P(phi2), P(phi3)
    x = arc.centre
    assert abs(np.linalg.det(np.stack([x - p3, p1 - p3, p2 - p3]))) < 1e-10
    assert abs((x - (p1 + p2) / 2) @ (p2 - p1)) < 1e-10
    assert abs((x - (p3 + p2) / 2) @ (p3 - p2)) < 1e-10
    s = np.linspace(0, arc.s_end, 200)
    T = arc.evaluate_pose(s)
    assert arc.position_deviation(T[:, :3, 3]).max() < 1e-12
    np.testing.assert_allclose(np.linalg.norm(T[:, :3, 3] - c, axis=1), r, rtol=1e-10)
    np.testing.assert_allclose(T[0, :3, 3], p1, atol=1e-12)
    np.testing.assert_allclose(T[-1, :3, 3], p3, atol=1e-10)
    np.testing.assert_allclose(arc.evaluate_pose(arc.via_s)[0, :3, 3], p2, atol=1e-10)
    np.testing.assert_allclose(T[-1, :3, :3], R1, atol=1e-12)
    check_cartesian_derivatives(arc, np.sort(rng.uniform(1e-5, arc.s_end - 1e-5, 30)))
    # |p'| = 1 (arc length) and |p''| = 1 / r
    smp = arc.evaluate(s)
    np.testing.assert_allclose(np.linalg.norm(smp.dp, axis=1), 1.0, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(smp.ddp, axis=1), 1.0 / r, rtol=1e-12)


def test_full_circle_and_about_centre() -> None:
    c, e1, e2 = np.array([0.4, 0.0, 0.3]), np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    r = 0.1
    P = [c + r * (math.cos(a) * e1 + math.sin(a) * e2) for a in (0.0, 1.0, 2.5)]
    T0 = pose(np.eye(3), P[0])
    full = CartesianArc.through(T0, P[1], pose(np.eye(3), P[2]), full_circle=True)
    assert full.sweep == pytest.approx(2 * math.pi)
    assert full.s_end == pytest.approx(2 * math.pi * r)
    np.testing.assert_allclose(full.evaluate_pose(full.s_end)[0, :3, 3], P[0], atol=1e-12)
    # Turning -90° about +z == +90° about -z; the centre is projected into the start's plane.
    arc = CartesianArc.about_centre(T0, c + np.array([0, 0, 0.7]), [0, 0, 1], -math.pi / 2)
    np.testing.assert_allclose(arc.centre, c, atol=1e-15)
    np.testing.assert_allclose(arc.evaluate_pose(arc.s_end)[0, :3, 3], c - r * e2, atol=1e-12)
    np.testing.assert_allclose(arc.evaluate_pose(arc.s_end)[0, :3, :3], np.eye(3), atol=1e-15)
    assert arc.angle == 0.0


def test_arc_degenerate_points_raise_naming_them() -> None:
    T0 = pose(np.eye(3), np.zeros(3))
    T1 = pose(np.eye(3), np.array([1.0, 0, 0]))
    with pytest.raises(ArmtrajError, match="start P1.*via P2.*end P3.*collinear") as ei:
        CartesianArc.through(T0, [0.5, 1e-9, 0.0], T1)
    assert ei.value.points == ("start P1", "via P2", "end P3")
    with pytest.raises(ArmtrajError, match="via P2 .* and end P3 .* coincide"):
        CartesianArc.through(T0, [1.0, 0.0, 0.0], T1)
    with pytest.raises(ArmtrajError, match="start P1 .* and via P2 .* coincide"):
        CartesianArc.through(T0, [0.0, 0.0, 0.0], T1)
    with pytest.raises(ArmtrajError, match="angle"):
        CartesianArc.about_centre(T0, [1, 0, 0], [0, 0, 1], 0.0)
    with pytest.raises(ArmtrajError, match="radius"):
        CartesianArc.about_centre(T0, [0, 0, 1], [0, 0, 1], 1.0)


# ---------------------------------------------------------------------------- IK along paths
def test_quintic_hermite_matches_end_conditions() -> None:
    rng = np.random.default_rng(3)
    s = np.array([0.0, 0.3, 0.7, 1.2])
    q, dq, ddq = rng.normal(size=(4, 2)), rng.normal(size=(4, 2)), rng.normal(size=(4, 2))
    c = quintic_hermite(s, q, dq, ddq)
    k = np.arange(6)
    for i in range(3):
        h = s[i + 1] - s[i]
        # value, derivative and second derivative at u = 0 and u = 1
        np.testing.assert_allclose(c[i, 0], q[i])
        np.testing.assert_allclose(c[i, 1] / h, dq[i])
        np.testing.assert_allclose(2 * c[i, 2] / h**2, ddq[i])
        np.testing.assert_allclose(c[i].sum(0), q[i + 1], atol=1e-12)
        np.testing.assert_allclose((k[:, None] * c[i]).sum(0) / h, dq[i + 1], atol=1e-12)
        np.testing.assert_allclose(
            (k[:, None] * (k[:, None] - 1) * c[i]).sum(0) / h**2, ddq[i + 1], atol=1e-10
        )


def executed_error(robot, jp: CartesianJointPath, n: int = 2001) -> tuple[float, float]:
    s = np.linspace(0, jp.s_end, n)
    T = robot.fk(jp.evaluate(s).q)
    T_true = jp.cartesian.evaluate_pose(s)
    return (
        float(np.linalg.norm(T[:, :3, 3] - T_true[:, :3, 3], axis=1).max()),
        float(rotation_angle(T, T_true).max()),
    )


def test_paper_line_joint_path(puma) -> None:
    lin = CartesianLine(pose(R_PAPER, P0), pose(R_PAPER, P1))
    jp = joint_path_from_cartesian(puma, lin, QN)
    assert isinstance(jp, CartesianJointPath)
    assert jp.cartesian is lin and jp.s_end == lin.s_end
    e_p, e_r = executed_error(puma, jp)
    assert e_p < G_P and e_r < G_R
    s = np.linspace(0, jp.s_end, 2001)
    q = jp.evaluate(s).q
    assert lin.position_deviation(puma.fk(q)[:, :3, 3]).max() < G_P
    # The start configuration's branch is kept: it starts next to qn (P0 is 1e-4 m off FK(qn)).
    np.testing.assert_allclose(jp.q_knots[0], QN, atol=2e-3)
    assert np.abs(np.diff(q, axis=0)).max() < 1e-3  # no jumps along the path
    labels_start = puma.ik_all(puma.fk(q[0])).labels
    sols0 = puma.ik_all(puma.fk(q[0]))
    sols1 = puma.ik_all(puma.fk(q[-1]))
    k0 = int(np.argmin(np.linalg.norm(sols0.q - q[0], axis=1)))
    k1 = int(np.argmin(np.linalg.norm(sols1.q - q[-1], axis=1)))
    assert labels_start[k0] == sols1.labels[k1]


def test_joint_path_derivatives_match_finite_differences_and_cartesian(puma) -> None:
    T0 = puma.fk(QN)
    R1 = (
        T0[:3, :3]
        @ np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
        @ np.array([[1, 0, 0], [0, 0.8, -0.6], [0, 0.6, 0.8]])
    )  # orientation changes too
    T1 = pose(R1, T0[:3, 3] + np.array([-0.15, 0.2, 0.1]))
    lin = CartesianLine(T0, T1)
    jp = joint_path_from_cartesian(puma, lin, QN)
    np.testing.assert_array_equal(jp.q_knots[0], QN)  # exact start kept
    h = 1e-6
    s = np.linspace(2 * h, jp.s_end - 2 * h, 157)
    a, p, m = jp.evaluate(s), jp.evaluate(s + h), jp.evaluate(s - h)
    np.testing.assert_allclose(a.dq, (p.q - m.q) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(a.ddq, (p.dq - m.dq) / (2 * h), atol=1e-6)
    # The tool path derivatives of the joint path agree with the Cartesian path's.
    from armtraj.robot.kinematics import tool_velocity_acceleration

    d1, d2 = tool_velocity_acceleration(puma, a.q, a.dq, a.ddq)
    c = lin.evaluate(s)
    x1 = np.concatenate([c.dp, c.omega], axis=1)
    tol1 = 2 * PATH_RATE_RTOL * np.linalg.norm(x1, axis=1).max()
    np.testing.assert_allclose(d1, x1, atol=tol1)
    np.testing.assert_allclose(d2, 0.0, atol=2 * tol1 / lin.s_end)


def test_arc_joint_path_within_tolerance_via_and_target(puma) -> None:
    T0 = puma.fk(QN)
    P = T0[:3, 3]
    via = P + np.array([-0.1, 0.1, 0.05])
    T1 = pose(T0[:3, :3], P + np.array([-0.2, 0.0, 0.0]))
    arc = CartesianArc.through(T0, via, T1)
    jp = joint_path_from_cartesian(puma, arc, QN, move=2)
    assert jp.move == 2
    s = np.linspace(0, jp.s_end, 3001)
    Tq = puma.fk(jp.evaluate(s).q)
    assert arc.position_deviation(Tq[:, :3, 3]).max() < G_P
    assert np.linalg.norm(Tq[:, :3, 3] - via, axis=1).min() < G_P
    np.testing.assert_allclose(Tq[-1], T1, atol=1e-9)
    e_p, e_r = executed_error(puma, jp)
    assert e_p < G_P and e_r < G_R


def test_branch_kept_across_the_2pi_wrap(puma) -> None:
    # Joint 6 starts at 160° and the tool turns by +46° about its axis: atan2 would wrap at 180°.
    q_start = np.radians([0.0, 45.0, -180.0, 0.0, 45.0, 160.0])
    T0 = puma.fk(q_start)
    a = 0.8
    Rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    T1 = pose(T0[:3, :3] @ Rz, T0[:3, 3] + np.array([0.0, 0.1, 0.0]))
    jp = joint_path_from_cartesian(puma, CartesianLine(T0, T1), q_start)
    q = jp.evaluate(np.linspace(0, jp.s_end, 4001)).q
    assert q[-1, 5] > math.pi  # went past the wrap, not jumped to -π
    assert np.abs(np.diff(q, axis=0)).max() < 2e-3
    e_p, e_r = executed_error(puma, jp)
    assert e_p < G_P and e_r < G_R


def test_line_through_wrist_singularity_raises_with_where(puma) -> None:
    q_sing = np.radians([10.0, 40.0, -170.0, 30.0, 0.0, 20.0])  # q5 = 0: wrist singular
    Ts = puma.fk(q_sing)
    d = np.array([0.05, 0.03, -0.02])
    Ta, Tb = Ts.copy(), Ts.copy()
    Ta[:3, 3] -= d
    Tb[:3, 3] += 1.7 * d  # asymmetric: no knot lands on the singularity
    q_a = puma.ik(Ta, q_sing + np.radians([0, 0, 0, 0, 5, 0]))
    with pytest.raises(SingularityError) as ei:
        joint_path_from_cartesian(puma, CartesianLine(Ta, Tb), q_a, move=4)
    e = ei.value
    assert e.move == 4
    assert e.s == pytest.approx(np.linalg.norm(d), abs=1e-5)
    np.testing.assert_allclose(e.position, Ts[:3, 3], atol=1e-5)
    assert "move 4" in str(e) and "LIN at s = " in str(e)


def test_unreachable_line_raises_with_where(puma) -> None:
    # The paper's second target, ~5 m from the base (errata): out of reach.
    T0 = puma.fk(QN)
    Tu = pose(T0[:3, :3], np.array([4.7556, 0.6000, -2.5728]))
    lin = CartesianLine(T0, Tu)
    with pytest.raises(UnreachableError) as ei:
        joint_path_from_cartesian(puma, lin, QN, move=1)
    e = ei.value
    assert e.move == 1 and 0 < e.s < lin.s_end
    # s is where the path leaves the workspace: just before it the IK still solves.
    before = lin.evaluate_pose(np.array([0.0, e.s - 10 * KNOT_MIN_SPACING]))
    puma.ik(before, QN)
    np.testing.assert_allclose(e.position, lin.evaluate_pose(e.s)[0, :3, 3], atol=1e-9)


def test_joint_limit_on_the_branch_raises(puma) -> None:
    # Joint 5 is limited to ±100°: turn the tool so that q5 must go beyond it.
    q_start = np.radians([0.0, 45.0, -180.0, 0.0, 80.0, 0.0])
    T0 = puma.fk(q_start)
    a = math.radians(40.0)
    Ry = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    T1 = pose(T0[:3, :3] @ Ry, T0[:3, 3])
    for sign in (1, -1):
        T1 = pose(T0[:3, :3] @ (Ry if sign > 0 else Ry.T), T0[:3, 3])
        try:
            joint_path_from_cartesian(puma, CartesianLine(T0, T1), q_start, move=0)
        except JointLimitError as e:
            assert e.joint is not None and e.move == 0 and e.s > 0
            assert not (e.lower <= e.value <= e.upper) or e.value == pytest.approx(e.upper)
            return
    pytest.fail("no direction of the reorientation hit the joint-5 limit")


def test_start_configuration_must_match_path_start(puma) -> None:
    lin = CartesianLine(pose(R_PAPER, P0), pose(R_PAPER, P1))
    with pytest.raises(ArmtrajError, match="away from the tool pose of q_start"):
        joint_path_from_cartesian(puma, lin, QN + 0.1, move=0)
    with pytest.raises(ArmtrajError, match="g_p must be"):
        joint_path_from_cartesian(puma, lin, QN, g_p=0.0)


def test_tighter_tolerance_adds_knots(puma) -> None:
    T0 = puma.fk(QN)
    arc = CartesianArc.through(
        T0, T0[:3, 3] + [-0.1, 0.1, 0.0], pose(T0[:3, :3], T0[:3, 3] + [-0.2, 0.0, 0.0])
    )
    coarse = joint_path_from_cartesian(puma, arc, QN, g_p=1e-2, g_r=1e-2)
    fine = joint_path_from_cartesian(puma, arc, QN, g_p=1e-12, g_r=1e-12)
    assert fine.s_knots.size >= coarse.s_knots.size
    assert fine.position_error <= 1e-12
    e_p, _ = executed_error(puma, fine)
    assert e_p < 1e-11


# ---------------------------------------------------------------------------- hard cases
@pytest.mark.parametrize("sweep", [math.pi - 1e-6, math.pi + 1e-6, 2 * math.pi - 1e-4, 1e-4])
def test_arc_sweeps_near_pi_and_full(sweep: float) -> None:
    c, r = np.array([0.1, -0.2, 0.3]), 0.25
    e1, e2 = np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])

    def P(phi: float) -> np.ndarray:
        return c + r * (math.cos(phi) * e1 + math.sin(phi) * e2)

    arc = CartesianArc.through(pose(np.eye(3), P(0.0)), P(sweep / 3), pose(np.eye(3), P(sweep)))
    assert arc.sweep == pytest.approx(sweep, abs=1e-9)
    assert arc.s_end == pytest.approx(r * sweep, rel=1e-8)
    np.testing.assert_allclose(arc.evaluate_pose(arc.s_end)[0, :3, 3], P(sweep), atol=1e-9)


def test_nearly_collinear_points_give_a_large_circle() -> None:
    eps = 1e-4  # above COLLINEAR_EPS: a valid, very flat arc
    T0 = pose(np.eye(3), np.zeros(3))
    arc = CartesianArc.through(T0, [0.5, eps, 0.0], pose(np.eye(3), np.array([1.0, 0, 0])))
    # sagitta eps over half-chord 0.5: r = (0.25 + eps²) / (2 eps)
    assert arc.radius == pytest.approx((0.25 + eps**2) / (2 * eps), rel=1e-6)
    s = np.linspace(0, arc.s_end, 50)
    assert arc.position_deviation(arc.evaluate_pose(s)[:, :3, 3]).max() < 1e-9


def test_tiny_line_and_pure_reorientation_on_the_robot(puma) -> None:
    T0 = puma.fk(QN)
    tiny = CartesianLine(T0, pose(T0[:3, :3], T0[:3, 3] + [1e-6, 0.0, 0.0]))
    jp = joint_path_from_cartesian(puma, tiny, QN)
    assert jp.s_knots.size >= 2 and executed_error(puma, jp)[0] < 1e-12
    a = 0.6
    Rx = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    turn = CartesianLine(T0, pose(T0[:3, :3] @ Rx, T0[:3, 3]))
    jr = joint_path_from_cartesian(puma, turn, QN)
    assert jr.s_end == pytest.approx(a)
    e_p, e_r = executed_error(puma, jr)
    assert e_p < G_P and e_r < G_R


@pytest.mark.parametrize("seed", range(10))
def test_random_lines_succeed_or_raise_typed_errors(puma, seed: int) -> None:
    """Random reachable starts and random displacements: a path within tolerance, or one of
    the library's errors saying where; never anything else."""
    rng = np.random.default_rng(900 + seed)
    lo, hi = np.asarray(puma.q_lower), np.asarray(puma.q_upper)
    q0 = rng.uniform(lo + 0.3 * (hi - lo) * 0.5, hi - 0.3 * (hi - lo) * 0.5)
    T0 = puma.fk(q0)
    R1 = T0[:3, :3]
    if seed % 3 == 0:  # with a 0.4 rad reorientation about a random axis
        R1 = R1 @ axis_angle_to_matrix(rng.normal(size=3), 0.4)
    T1 = pose(R1, T0[:3, 3] + rng.uniform(-0.2, 0.2, 3))
    lin = CartesianLine(T0, T1)
    try:
        jp = joint_path_from_cartesian(puma, lin, q0, move=seed)
    except (UnreachableError, JointLimitError, SingularityError) as e:
        assert e.move == seed and 0.0 <= e.s <= lin.s_end, (q0, T1)
        assert len(e.position) == 3
        return
    except ArmtrajError as e:  # discontinuous IK branch: still says where
        assert "at s = " in str(e), (q0, T1)
        return
    e_p, e_r = executed_error(puma, jp)
    assert e_p < G_P and e_r < G_R, (q0, T1)
    np.testing.assert_array_equal(jp.q_knots[0], q0)


def test_line_near_the_wrist_singularity(puma) -> None:
    """Passing δ beside the singular point: q4 and q6 swing by ~π over a length ~δ. With room
    in their ranges a 1 cm pass is interpolated within tolerance; a 0.1 mm pass is refused as
    too close to the singularity; with the PUMA's own q4 range the swing hits its limit."""
    import dataclasses

    js = list(puma.joints)
    for k in (3, 5):
        js[k] = dataclasses.replace(js[k], lower=-4 * math.pi, upper=4 * math.pi)
    wide = puma.replace(joints=tuple(js))
    q_sing = np.radians([10.0, 40.0, -170.0, 30.0, 0.0, 20.0])
    Ts = puma.fk(q_sing)
    d = np.array([0.05, 0.03, -0.02])
    side = np.cross(d, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)

    def line(delta: float) -> CartesianLine:
        Ta, Tb = Ts.copy(), Ts.copy()
        Ta[:3, 3] += -d + delta * side
        Tb[:3, 3] += 1.7 * d + delta * side
        return CartesianLine(Ta, Tb)

    seed = q_sing + np.radians([0, 0, 0, 0, 5, 0])
    lin = line(1e-2)
    jp = joint_path_from_cartesian(wide, lin, wide.ik(lin.T_start, seed))
    e_p, e_r = executed_error(wide, jp)
    assert e_p < G_P and e_r < G_R
    q = jp.evaluate(np.linspace(0, jp.s_end, 20001)).q
    assert np.ptp(q[:, 3]) > math.radians(120)  # the wrist swings
    lin = line(1e-4)
    with pytest.raises(SingularityError, match="too close to a singularity") as ei:
        joint_path_from_cartesian(wide, lin, wide.ik(lin.T_start, seed), move=5)
    assert ei.value.measure < 1e-2 and ei.value.move == 5
    assert ei.value.s == pytest.approx(np.linalg.norm(d), abs=2e-3)
    lin = line(1e-3)
    with pytest.raises(JointLimitError) as ej:
        joint_path_from_cartesian(puma, lin, puma.ik(lin.T_start, seed), move=5)
    assert ej.value.joint == 4 and ej.value.s == pytest.approx(np.linalg.norm(d), abs=2e-3)
