"""The compiled tool pose/twist/acceleration kernel against its NumPy reference and against
finite differences of FK along q(t) = q0 + qd t + qdd t²/2.

Robots: PUMA 560, UR5, PUMA 560 with random base and tool transforms, a random DH chain
(standard and modified rows) with prismatic joints, and a random non-DH chain (random
``T_pre``, axis, ``T_post``) with prismatic joints.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import armtraj
from armtraj.errors import ArmtrajError
from armtraj.robot import kinematics
from armtraj.robot.model import DHConvention, Joint, JointKind, Robot, dh_joint

REF_ATOL = 1e-12  # compiled vs NumPy reference (same recursion, different summation order)


def _random_transform(rng: np.random.Generator, scale: float) -> np.ndarray:
    """A random rigid transform: rotation from a random unit quaternion, uniform translation."""
    w, x, y, z = (v := rng.normal(size=4)) / np.linalg.norm(v)
    T = np.eye(4)
    T[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    T[:3, 3] = rng.uniform(-scale, scale, 3)
    return T


def _random_dh_chain(seed: int) -> Robot:
    """Six random DH rows, mixed standard/modified, joints 2 and 5 prismatic, base and tool."""
    rng = np.random.default_rng(seed)
    kinds = [JointKind.REVOLUTE, JointKind.PRISMATIC, JointKind.REVOLUTE,
             JointKind.REVOLUTE, JointKind.PRISMATIC, JointKind.REVOLUTE]  # fmt: skip
    joints = tuple(
        dh_joint(
            float(rng.uniform(-0.4, 0.4)),
            float(rng.uniform(-math.pi, math.pi)),
            float(rng.uniform(-0.3, 0.3)),
            float(rng.uniform(-math.pi, math.pi)),
            convention=DHConvention.MODIFIED if i % 2 else DHConvention.STANDARD,
            kind=k,
            name=f"d{i + 1}",
        )
        for i, k in enumerate(kinds)
    )
    return Robot(
        name="random_dh_rprrpr",
        joints=joints,
        base=_random_transform(rng, 0.8),
        tool=_random_transform(rng, 0.2),
    )


def _random_general_chain(seed: int) -> Robot:
    """Five joints with random ``T_pre``, axis and ``T_post``; joints 1 and 4 prismatic."""
    rng = np.random.default_rng(seed)
    kinds = [JointKind.PRISMATIC, JointKind.REVOLUTE, JointKind.REVOLUTE,
             JointKind.PRISMATIC, JointKind.REVOLUTE]  # fmt: skip
    joints = tuple(
        Joint(
            name=f"g{i + 1}",
            kind=k,
            T_pre=_random_transform(rng, 0.3),
            axis=rng.normal(size=3),
            offset=float(rng.uniform(-0.5, 0.5)),
            T_post=_random_transform(rng, 0.3),
        )
        for i, k in enumerate(kinds)
    )
    return Robot(
        name="random_general_prrpr",
        joints=joints,
        base=_random_transform(rng, 1.0),
        tool=_random_transform(rng, 0.2),
    )


def _robots() -> list[Robot]:
    puma = armtraj.load_robot("puma560")
    ur5 = armtraj.load_robot("ur5")
    rng = np.random.default_rng(5)
    puma_bt = puma.with_base(_random_transform(rng, 0.5)).with_tool(_random_transform(rng, 0.2))
    return [puma, ur5, puma_bt, _random_dh_chain(17), _random_general_chain(23)]


ROBOTS = _robots()
IDS = ["puma560", "ur5", "puma560_base_tool", "random_dh_prismatic", "random_general_prismatic"]


def _random_state(
    robot: Robot, rng: np.random.Generator, n: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    q = rng.uniform(-math.pi, math.pi, (n, robot.dof))
    pri = ~robot.is_revolute
    q[:, pri] = rng.uniform(-0.4, 0.4, (n, int(pri.sum())))
    qd = rng.uniform(-2.0, 2.0, (n, robot.dof))
    qdd = rng.uniform(-6.0, 6.0, (n, robot.dof))
    return q, qd, qdd


def test_robot_set_has_base_tool_and_prismatic_joints() -> None:
    """Guard: the suite really covers base/tool transforms and prismatic joints."""
    assert not np.allclose(ROBOTS[2].base, np.eye(4)) and not np.allclose(ROBOTS[2].tool, np.eye(4))
    for r in ROBOTS[3:]:
        assert int((~r.is_revolute).sum()) == 2
        assert not np.allclose(r.base, np.eye(4)) and not np.allclose(r.tool, np.eye(4))


@pytest.mark.parametrize("robot", ROBOTS, ids=IDS)
def test_compiled_matches_numpy_reference(robot: Robot) -> None:
    rng = np.random.default_rng(20261213)
    q, qd, qdd = _random_state(robot, rng, 300)
    twist, accel = kinematics.tool_velocity_acceleration(robot, q, qd, qdd)
    ref_twist, ref_accel = kinematics.tool_velocity_acceleration_reference(robot, q, qd, qdd)
    assert twist.shape == (300, 6) and accel.shape == (300, 6)
    np.testing.assert_allclose(twist, ref_twist, atol=REF_ATOL, rtol=0)
    np.testing.assert_allclose(accel, ref_accel, atol=REF_ATOL, rtol=0)
    T, twist2, accel2 = kinematics.tool_state(robot, q, qd, qdd)
    np.testing.assert_allclose(T, kinematics.fk_reference(robot, q), atol=REF_ATOL, rtol=0)
    np.testing.assert_allclose(T, kinematics.fk(robot, q), atol=1e-14, rtol=0)  # rounding
    np.testing.assert_array_equal(twist2, twist)
    np.testing.assert_array_equal(accel2, accel)
    np.testing.assert_array_equal(T[:, 3], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (300, 4)))


def _fd_motion(
    robot: Robot, q0: np.ndarray, qd: np.ndarray, qdd: np.ndarray, h: float
) -> tuple[np.ndarray, np.ndarray]:
    """Tool twist and classical acceleration by five-point central differences of ``fk_reference``
    along ``q(t) = q0 + qd t + qdd t²/2`` at ``t = 0``.

    ``ω`` is the vee of ``Ṙ Rᵀ``; ``α`` the vee of ``R̈ Rᵀ - Ω²`` (since ``R̈ Rᵀ = Ω̇ + Ω²``);
    ``v`` and ``a`` are the first and second derivatives of the tool origin.
    """
    ts = np.array([-2.0, -1.0, 0.0, 1.0, 2.0]) * h
    qs = q0[None] + ts[:, None, None] * qd[None] + 0.5 * ts[:, None, None] ** 2 * qdd[None]
    T = kinematics.fk_reference(robot, qs)  # (5, N, 4, 4)
    d1 = (T[0] - 8.0 * T[1] + 8.0 * T[3] - T[4]) / (12.0 * h)
    d2 = (-T[0] + 16.0 * T[1] - 30.0 * T[2] + 16.0 * T[3] - T[4]) / (12.0 * h * h)
    Rt = np.swapaxes(T[2, :, :3, :3], -1, -2)

    def vee(M: np.ndarray) -> np.ndarray:
        return 0.5 * np.stack(
            [M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0], M[:, 1, 0] - M[:, 0, 1]], axis=-1
        )

    w = vee(d1[:, :3, :3] @ Rt)
    Om = np.zeros((w.shape[0], 3, 3))
    Om[:, 0, 1], Om[:, 0, 2], Om[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    Om = Om - np.swapaxes(Om, -1, -2)
    alpha = vee(d2[:, :3, :3] @ Rt - Om @ Om)
    return (
        np.concatenate([d1[:, :3, 3], w], axis=1),
        np.concatenate([d2[:, :3, 3], alpha], axis=1),
    )


@pytest.mark.parametrize("robot", ROBOTS, ids=IDS)
def test_compiled_matches_finite_differences_of_fk(robot: Robot) -> None:
    rng = np.random.default_rng(4242)
    q, qd, qdd = _random_state(robot, rng, 60)
    T, twist, accel = kinematics.tool_state(robot, q, qd, qdd)
    # Two step sizes: the five-point error is O(h⁴), so the finer one must be much closer
    # (guards against a tolerance loose enough to hide an error).
    fd_twist, fd_accel = _fd_motion(robot, q, qd, qdd, 1e-3)
    scale_v = 1.0 + np.abs(twist).max()
    scale_a = 1.0 + np.abs(accel).max()
    err_v = np.abs(twist - fd_twist).max() / scale_v
    err_a = np.abs(accel - fd_accel).max() / scale_a
    assert err_v < 5e-10, err_v
    assert err_a < 2e-9, err_a
    coarse_twist, coarse_accel = _fd_motion(robot, q, qd, qdd, 2e-2)
    assert np.abs(twist - coarse_twist).max() / scale_v > 10.0 * err_v
    assert np.abs(accel - coarse_accel).max() / scale_a > 10.0 * err_a
    np.testing.assert_allclose(T, kinematics.fk_reference(robot, q), atol=REF_ATOL, rtol=0)


@pytest.mark.parametrize("robot", ROBOTS, ids=IDS)
def test_rest_and_pure_acceleration(robot: Robot) -> None:
    """At rest the tool has no twist nor acceleration; with q̇ = 0, accel = J q̈ exactly."""
    rng = np.random.default_rng(8)
    q, _, qdd = _random_state(robot, rng, 20)
    zero = np.zeros_like(q)
    twist, accel = kinematics.tool_velocity_acceleration(robot, q, zero, zero)
    np.testing.assert_array_equal(twist, 0.0)
    np.testing.assert_array_equal(accel, 0.0)
    twist, accel = kinematics.tool_velocity_acceleration(robot, q, zero, qdd)
    np.testing.assert_array_equal(twist, 0.0)
    J = robot.jacobian(q)
    np.testing.assert_allclose(accel, np.einsum("nij,nj->ni", J, qdd), atol=REF_ATOL, rtol=0)


def test_puma_wrist_singularity_and_joint_limits() -> None:
    """Hard states: PUMA wrist singular (q5 = 0), arm stretched (q3 = -π/2), at ±limits."""
    robot = ROBOTS[0]
    rng = np.random.default_rng(31)
    q = np.array(
        [
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.3, -0.7, -math.pi / 2, 1.1, 0.0, -0.4],
            np.where(np.isfinite(robot.q_lower), robot.q_lower, -math.pi),
            np.where(np.isfinite(robot.q_upper), robot.q_upper, math.pi),
        ]
    )
    qd = rng.uniform(-3.0, 3.0, q.shape)
    qdd = rng.uniform(-10.0, 10.0, q.shape)
    got = kinematics.tool_velocity_acceleration(robot, q, qd, qdd)
    ref = kinematics.tool_velocity_acceleration_reference(robot, q, qd, qdd)
    for g, r in zip(got, ref, strict=True):
        np.testing.assert_allclose(g, r, atol=REF_ATOL, rtol=0)


def test_single_joint_chains() -> None:
    """dof = 1, revolute and prismatic: closed-form motion of a point."""
    L = 0.7
    rev = Robot(name="r1", joints=(dh_joint(L, 0.0, 0.0, name="r"),))
    th, w, dw = 0.4, 1.3, -2.1
    _, tw, ac = kinematics.tool_state(rev, [th], [w], [dw])
    # tool at L (cos θ, sin θ, 0) rotating about z
    np.testing.assert_allclose(tw, [-L * math.sin(th) * w, L * math.cos(th) * w, 0, 0, 0, w],
                               atol=1e-15)  # fmt: skip
    a_x = -L * (math.cos(th) * w * w + math.sin(th) * dw)
    a_y = L * (-math.sin(th) * w * w + math.cos(th) * dw)
    np.testing.assert_allclose(ac, [a_x, a_y, 0, 0, 0, dw], atol=1e-15)
    pri = Robot(name="p1", joints=(dh_joint(0.0, 0.0, 0.2, kind=JointKind.PRISMATIC, name="p"),))
    T, tw, ac = kinematics.tool_state(pri, [0.1], [0.5], [-0.25])
    np.testing.assert_allclose(T[:3, 3], [0.0, 0.0, 0.3], atol=1e-15)
    np.testing.assert_allclose(tw, [0, 0, 0.5, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(ac, [0, 0, -0.25, 0, 0, 0], atol=1e-15)


def test_broadcasting_shapes_and_layout() -> None:
    robot = ROBOTS[4]
    rng = np.random.default_rng(2)
    q, qd, qdd = _random_state(robot, rng, 12)
    q3 = q.reshape(3, 4, robot.dof)
    T, tw, ac = kinematics.tool_state(robot, q3, qd[0], qdd[0])
    assert T.shape == (3, 4, 4, 4) and tw.shape == (3, 4, 6) and ac.shape == (3, 4, 6)
    ref_tw, ref_ac = kinematics.tool_velocity_acceleration_reference(robot, q3, qd[0], qdd[0])
    np.testing.assert_allclose(tw, ref_tw, atol=REF_ATOL, rtol=0)
    np.testing.assert_allclose(ac, ref_ac, atol=REF_ATOL, rtol=0)
    # one sample -> no leading axis
    T1, tw1, ac1 = kinematics.tool_state(robot, q[5], qd[5], qdd[5])
    assert T1.shape == (4, 4) and tw1.shape == (6,) and ac1.shape == (6,)
    tw_b, ac_b = kinematics.tool_velocity_acceleration(robot, q, qd, qdd)
    np.testing.assert_array_equal(tw1, tw_b[5])
    np.testing.assert_array_equal(ac1, ac_b[5])
    # non-contiguous and Fortran-ordered inputs give the same numbers
    qf, qdf, qddf = (np.asfortranarray(x) for x in (q, qd, qdd))
    tw_f, ac_f = kinematics.tool_velocity_acceleration(robot, qf, qdf, qddf)
    np.testing.assert_array_equal(tw_f, tw_b)
    np.testing.assert_array_equal(ac_f, ac_b)
    wide = np.repeat(q, 2, axis=0)[::2]
    tw_s, _ = kinematics.tool_velocity_acceleration(robot, wide, qd, qdd)
    np.testing.assert_array_equal(tw_s, tw_b)
    # empty batch
    T0, tw0, ac0 = kinematics.tool_state(robot, np.zeros((0, robot.dof)), qd[0], qdd[0])
    assert T0.shape == (0, 4, 4) and tw0.shape == (0, 6) and ac0.shape == (0, 6)


@pytest.mark.parametrize(
    ("args", "field"),
    [
        ((np.zeros(5), np.zeros(6), np.zeros(6)), "q"),
        ((np.zeros(6), np.zeros((2, 7)), np.zeros(6)), "qd"),
        ((np.zeros(6), np.zeros(6), np.full(6, np.nan)), "qdd"),
        ((np.full(6, np.inf), np.zeros(6), np.zeros(6)), "q"),
    ],
)
def test_bad_input_raises_library_error(args: tuple[np.ndarray, ...], field: str) -> None:
    robot = ROBOTS[1]
    for fn in (kinematics.tool_state, kinematics.tool_velocity_acceleration):
        with pytest.raises(ArmtrajError, match=field) as info:
            fn(robot, *args)
        assert info.value.field == field
