"""Kinematics: FK kernels, Jacobian, tool velocity/acceleration and J-dot against finite
differences, on the built-in robots and on a random general chain with prismatic joints."""

from __future__ import annotations

import math

import numpy as np
import pytest

import armtraj
from armtraj.errors import ArmtrajError
from armtraj.robot import kinematics
from armtraj.robot.model import (
    DHConvention,
    Joint,
    JointKind,
    Robot,
    dh_joint,
    rot_axis,
    transl,
)


def _random_transform(rng: np.random.Generator, scale: float = 0.3) -> np.ndarray:
    """A random rigid transform from a random unit quaternion and translation."""
    qv = rng.normal(size=4)
    w, x, y, z = qv / np.linalg.norm(qv)
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = rng.uniform(-scale, scale, 3)
    return T


def _general_robot(seed: int = 3) -> Robot:
    """A 7-joint chain with non-DH joints (random T_pre, axis, T_post) and two prismatic joints,
    plus non-trivial base and tool transforms."""
    rng = np.random.default_rng(seed)
    kinds = [JointKind.REVOLUTE, JointKind.PRISMATIC, JointKind.REVOLUTE, JointKind.REVOLUTE,
             JointKind.PRISMATIC, JointKind.REVOLUTE, JointKind.REVOLUTE]
    joints = tuple(
        Joint(
            name=f"g{i + 1}",
            kind=k,
            T_pre=_random_transform(rng),
            axis=rng.normal(size=3),
            offset=float(rng.uniform(-0.5, 0.5)),
            T_post=_random_transform(rng),
        )
        for i, k in enumerate(kinds)
    )
    return Robot(
        name="general7",
        joints=joints,
        base=_random_transform(rng, 1.0),
        tool=_random_transform(rng, 0.2),
    )


def _robots() -> list[Robot]:
    puma = armtraj.load_robot("puma560")
    ur5 = armtraj.load_robot("ur5")
    rng = np.random.default_rng(11)
    puma_bt = puma.with_base(_random_transform(rng, 0.5)).with_tool(_random_transform(rng, 0.15))
    scara_like = Robot(
        name="rrp_dh",
        joints=(
            dh_joint(0.3, 0.0, 0.2, name="r1"),
            dh_joint(0.25, math.pi, 0.0, name="r2"),
            dh_joint(0.0, 0.0, 0.1, kind=JointKind.PRISMATIC, name="p3"),
            dh_joint(0.0, 0.0, 0.05, convention=DHConvention.MODIFIED, name="r4"),
        ),
        tool=transl(0.01, 0.02, 0.1) @ rot_axis("y", 0.3),
    )
    return [puma, ur5, puma_bt, scara_like, _general_robot()]


ROBOTS = _robots()
IDS = [r.name if i != 2 else "puma560_base_tool" for i, r in enumerate(ROBOTS)]


def _skew_vee(M: np.ndarray) -> np.ndarray:
    """vee of the skew part of (..., 3, 3)."""
    return 0.5 * np.stack(
        [M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0], M[..., 1, 0] - M[..., 0, 1]],
        axis=-1,
    )


def _fd_motion(robot: Robot, q0, qd, qdd, h: float = 1e-3):
    """Twist and acceleration of the tool point from five-point finite differences of FK along
    q(t) = q0 + qd t + qdd t²/2, at t = 0."""
    ts = np.array([-2, -1, 0, 1, 2]) * h
    qs = q0[None] + ts[:, None, None] * qd[None] + 0.5 * ts[:, None, None] ** 2 * qdd[None]
    T = kinematics.fk_reference(robot, qs)  # (5, N, 4, 4)
    d1 = (T[0] - 8 * T[1] + 8 * T[3] - T[4]) / (12 * h)
    d2 = (-T[0] + 16 * T[1] - 30 * T[2] + 16 * T[3] - T[4]) / (12 * h * h)
    R = T[2, :, :3, :3]
    Rt = np.swapaxes(R, -1, -2)
    w = _skew_vee(d1[:, :3, :3] @ Rt)
    W = np.zeros((len(w), 3, 3))
    W[:, 0, 1], W[:, 0, 2], W[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    W = W - np.swapaxes(W, -1, -2)
    alpha = _skew_vee(d2[:, :3, :3] @ Rt - W @ W)
    twist = np.concatenate([d1[:, :3, 3], w], axis=1)
    accel = np.concatenate([d2[:, :3, 3], alpha], axis=1)
    return twist, accel


def _random_state(robot: Robot, rng: np.random.Generator, n: int):
    q = rng.uniform(-math.pi, math.pi, (n, robot.dof))
    q[:, ~robot.is_revolute] = rng.uniform(-0.3, 0.3, (n, int((~robot.is_revolute).sum())))
    qd = rng.uniform(-2.0, 2.0, (n, robot.dof))
    qdd = rng.uniform(-5.0, 5.0, (n, robot.dof))
    return q, qd, qdd


@pytest.mark.parametrize("robot", ROBOTS, ids=IDS)
def test_tool_velocity_acceleration_matches_finite_differences(robot: Robot) -> None:
    rng = np.random.default_rng(20261213)
    q, qd, qdd = _random_state(robot, rng, 40)
    twist, accel = kinematics.tool_velocity_acceleration(robot, q, qd, qdd)
    fd_twist, fd_accel = _fd_motion(robot, q, qd, qdd)
    assert twist.shape == (40, 6) and accel.shape == (40, 6)
    np.testing.assert_allclose(twist, fd_twist, atol=2e-8, rtol=0)
    np.testing.assert_allclose(accel, fd_accel, atol=2e-6, rtol=0)


@pytest.mark.parametrize("robot", ROBOTS, ids=IDS)
def test_twist_is_jacobian_times_rate_and_accel_splits(robot: Robot) -> None:
    rng = np.random.default_rng(7)
    q, qd, qdd = _random_state(robot, rng, 25)
    twist, accel = kinematics.tool_velocity_acceleration(robot, q, qd, qdd)
    J = robot.jacobian(q)
    np.testing.assert_allclose(twist, np.einsum("nij,nj->ni", J, qd), atol=1e-12)
    Jd = kinematics.jacobian_dot(robot, q, qd)
    np.testing.assert_allclose(
        accel, np.einsum("nij,nj->ni", J, qdd) + np.einsum("nij,nj->ni", Jd, qd), atol=1e-11
    )


@pytest.mark.parametrize("robot", ROBOTS, ids=IDS)
def test_jacobian_dot_matches_finite_differences(robot: Robot) -> None:
    rng = np.random.default_rng(99)
    q, qd, _ = _random_state(robot, rng, 20)
    h = 1e-4
    fd = (robot.jacobian(q + h * qd) - robot.jacobian(q - h * qd)) / (2 * h)
    np.testing.assert_allclose(kinematics.jacobian_dot(robot, q, qd), fd, atol=1e-7)


@pytest.mark.parametrize("robot", ROBOTS, ids=IDS)
def test_jacobian_matches_finite_differences(robot: Robot) -> None:
    rng = np.random.default_rng(5)
    q, _, _ = _random_state(robot, rng, 15)
    J = robot.jacobian(q)
    h = 1e-6
    for i in range(robot.dof):
        e = np.zeros(robot.dof)
        e[i] = 1.0
        twist, _ = _fd_motion(robot, q, np.broadcast_to(e, q.shape), np.zeros_like(q), h=1e-3)
        np.testing.assert_allclose(J[:, :, i], twist, atol=1e-9, err_msg=f"column {i}")
        # plain central difference of the tool position as a second, independent stencil
        dp = (robot.fk(q + h * e)[:, :3, 3] - robot.fk(q - h * e)[:, :3, 3]) / (2 * h)
        np.testing.assert_allclose(J[:, :3, i], dp, atol=1e-8)


def test_tool_velocity_acceleration_shapes_and_broadcast() -> None:
    robot = ROBOTS[0]
    rng = np.random.default_rng(1)
    q = rng.uniform(-1, 1, (3, 4, 6))
    qd = rng.uniform(-1, 1, 6)
    qdd = np.zeros(6)
    twist, accel = kinematics.tool_velocity_acceleration(robot, q, qd, qdd)
    assert twist.shape == (3, 4, 6) and accel.shape == (3, 4, 6)
    t1, a1 = kinematics.tool_velocity_acceleration(robot, q[1, 2], qd, qdd)
    assert t1.shape == (6,)
    np.testing.assert_allclose(t1, twist[1, 2], atol=1e-15)
    np.testing.assert_allclose(a1, accel[1, 2], atol=1e-15)
    assert kinematics.jacobian_dot(robot, q, qd).shape == (3, 4, 6, 6)


def test_tool_velocity_acceleration_rest_is_zero() -> None:
    robot = ROBOTS[1]
    q = np.linspace(-1, 1, 6)
    twist, accel = kinematics.tool_velocity_acceleration(robot, q, np.zeros(6), np.zeros(6))
    np.testing.assert_array_equal(twist, 0.0)
    np.testing.assert_array_equal(accel, 0.0)


def test_bad_shapes_raise_library_error() -> None:
    robot = ROBOTS[0]
    with pytest.raises(ArmtrajError, match="qd"):
        kinematics.tool_velocity_acceleration(robot, np.zeros(6), np.zeros(5), np.zeros(6))
    with pytest.raises(ArmtrajError, match="finite"):
        kinematics.tool_velocity_acceleration(
            robot, np.zeros(6), np.zeros(6), np.full(6, np.nan)
        )


@pytest.mark.parametrize("robot", ROBOTS, ids=IDS)
def test_compiled_fk_equals_numpy_reference(robot: Robot) -> None:
    rng = np.random.default_rng(2026)
    q, _, _ = _random_state(robot, rng, 500)
    T = kinematics.fk(robot, q)
    np.testing.assert_allclose(T, kinematics.fk_reference(robot, q), atol=1e-13, rtol=0)
    np.testing.assert_array_equal(T[:, 3], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (500, 4)))
    np.testing.assert_allclose(robot.fk(q), robot.fk_all(q)[:, -1], atol=1e-13)
    # leading shapes and a single configuration
    assert kinematics.fk(robot, q[:12].reshape(3, 4, -1)).shape == (3, 4, 4, 4)
    np.testing.assert_allclose(kinematics.fk(robot, q[7]), T[7], atol=1e-15)
    assert kinematics.fk(robot, np.zeros((0, robot.dof))).shape == (0, 4, 4)


def test_compiled_fk_rejects_bad_input() -> None:
    robot = ROBOTS[0]
    with pytest.raises(ArmtrajError, match=r"\(\.\.\., 6\)"):
        kinematics.fk(robot, np.zeros(5))
    with pytest.raises(ArmtrajError, match="finite"):
        kinematics.fk(robot, np.full(6, np.inf))


def test_chain_arrays_are_read_only_and_rebuild_the_tool_pose() -> None:
    """``robot.chain``: documented read-only arrays whose products give ``fk``."""
    robot = armtraj.load_robot("puma560").with_base(transl(0.1, -0.2, 0.3))
    ch = robot.chain
    assert ch.dof == robot.dof
    for arr in (ch.C0, ch.C1, ch.C2, ch.revolute, ch.offsets, ch.T_pre, ch.axes, ch.z_frames):
        assert not arr.flags.writeable
    q = np.random.default_rng(3).uniform(-1.0, 1.0, (5, robot.dof))
    A = ch.joint_transforms(q)
    T = np.broadcast_to(ch.base, (5, 4, 4))
    for i in range(robot.dof):
        T = T @ A[:, i]
    np.testing.assert_allclose(T @ ch.tool, robot.fk(q), atol=1e-12)
