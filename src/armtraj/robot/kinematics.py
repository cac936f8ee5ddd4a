"""Forward kinematics kernels (batched) and tool-point velocity and acceleration.

All results are in the world frame: the frame in which ``robot.base`` places the
robot, i.e. the frame of ``robot.fk``. The tool point is the origin of the tool frame
(``robot.tool`` applied to the flange).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numba
import numpy as np

from armtraj._typing import ArrayLike, FloatArray, kernel_input
from armtraj.robot._kinematics_nb import tool_path_kernel, tool_state_kernel

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.robot.model import Robot

__all__ = [
    "affine_mul",
    "fk",
    "fk_reference",
    "jacobian_dot",
    "joint_matrix",
    "tool_path_derivatives",
    "tool_state",
    "tool_velocity_acceleration",
    "tool_velocity_acceleration_reference",
]


def fk_reference(robot: Robot, q: ArrayLike) -> FloatArray:
    """Tool pose ``T_world_tool`` by plain NumPy products (the reference implementation).

    Args:
        robot: The robot model.
        q: ``(..., dof)`` joint positions, rad or m.

    Returns:
        ``(..., 4, 4)`` transforms (m).
    """
    qa = robot.check_q(q)
    lead = qa.shape[:-1]
    flat = qa.reshape(-1, robot.dof)
    A = robot.chain.joint_transforms(flat)
    T = np.broadcast_to(robot.base, (flat.shape[0], 4, 4))
    for i in range(robot.dof):
        T = T @ A[:, i]
    return (T @ robot.tool).reshape(*lead, 4, 4)


@numba.njit(cache=True, inline="always")
def joint_matrix(
    C0: FloatArray,
    C1: FloatArray,
    C2: FloatArray,
    rev: np.ndarray,
    off: FloatArray,
    i: int,
    qi: float,
    A: FloatArray,
) -> None:  # pragma: no cover - compiled
    """Top 3x4 block of joint ``i``'s transform ``C0 + s C1 + (1 - cos) C2`` into ``A``."""
    th = qi + off[i]
    if rev[i]:
        sn = math.sin(th)
        cs = 1.0 - math.cos(th)
    else:
        sn = th
        cs = 0.0
    for r in range(3):
        for k in range(4):
            A[r, k] = C0[i, r, k] + sn * C1[i, r, k] + cs * C2[i, r, k]


@numba.njit(cache=True, inline="always")
def affine_mul(T: FloatArray, A: FloatArray, out: FloatArray) -> None:  # pragma: no cover
    """``out[:3] = (T @ A)[:3]`` for affine 3x4 blocks (bottom rows implicit)."""
    for r in range(3):
        t0, t1, t2 = T[r, 0], T[r, 1], T[r, 2]
        for k in range(3):
            out[r, k] = t0 * A[0, k] + t1 * A[1, k] + t2 * A[2, k]
        out[r, 3] = t0 * A[0, 3] + t1 * A[1, 3] + t2 * A[2, 3] + T[r, 3]


@numba.njit(cache=True)
def _fk_kernel(
    q: FloatArray,
    C0: FloatArray,
    C1: FloatArray,
    C2: FloatArray,
    rev: np.ndarray,
    off: FloatArray,
    base: FloatArray,
    tool: FloatArray,
    out: FloatArray,
) -> None:  # pragma: no cover - compiled
    """Batched FK: ``out[n] = base @ prod_i T_i(q[n, i]) @ tool``, ``q (N, dof)``."""
    n_s, dof = q.shape
    A = np.empty((3, 4))
    T = np.empty((3, 4))
    W = np.empty((3, 4))
    for n in range(n_s):
        for r in range(3):
            for k in range(4):
                T[r, k] = base[r, k]
        for i in range(dof):
            joint_matrix(C0, C1, C2, rev, off, i, q[n, i], A)
            affine_mul(T, A, W)
            for r in range(3):
                for k in range(4):
                    T[r, k] = W[r, k]
        affine_mul(T, tool, W)
        for r in range(3):
            for k in range(4):
                out[n, r, k] = W[r, k]
        out[n, 3, 0] = 0.0
        out[n, 3, 1] = 0.0
        out[n, 3, 2] = 0.0
        out[n, 3, 3] = 1.0


def fk(robot: Robot, q: ArrayLike) -> FloatArray:
    """Tool pose ``T_world_tool`` for joint positions ``q`` (compiled kernel).

    Each joint transform is formed as ``C0 + sin θ C1 + (1 - cos θ) C2`` (``C0 + d C1`` for a
    prismatic joint) from ``robot.chain`` (:class:`~armtraj.robot.chain.KinematicChain`) and
    chained as affine 3x4 products, one sample at a time in a Numba loop.
    :func:`fk_reference` is the reference it is tested against.

    Args:
        robot: The robot model.
        q: ``(..., dof)`` joint positions, rad or m.

    Returns:
        ``(..., 4, 4)`` transforms (m).

    Raises:
        ArmtrajError: ``q`` has the wrong shape or is not finite.
    """
    qa = robot.check_q(q)
    lead = qa.shape[:-1]
    flat = np.ascontiguousarray(qa.reshape(-1, robot.dof))
    ch = robot.chain
    out = np.empty((flat.shape[0], 4, 4))
    _fk_kernel(
        kernel_input(flat), ch.C0, ch.C1, ch.C2, ch.revolute, ch.offsets, ch.base, ch.tool, out
    )
    return out.reshape(*lead, 4, 4)


def _axis_points(robot: Robot, q: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Joint axes, points on them and the tool point, in the world frame.

    Args:
        robot: The robot model.
        q: ``(N, dof)`` joint positions.

    Returns:
        ``z (N, dof, 3)`` unit joint axes, ``p (N, dof + 1, 3)`` the point of each joint axis
        (the origin of the frame after ``T_pre_i``) followed by the tool point.
    """
    frames = robot.fk_all(q)  # (N, dof + 2, 4, 4)
    pres = np.array([j.T_pre for j in robot.joints])  # (dof, 4, 4)
    axes = np.array([j.axis for j in robot.joints])  # (dof, 3)
    Jf = np.einsum("nkab,kbc->nkac", frames[:, :-2], pres)  # frame in which joint k moves
    z = np.einsum("nkab,kb->nka", Jf[..., :3, :3], axes)
    p = np.concatenate([Jf[..., :3, 3], frames[:, -1:, :3, 3]], axis=1)
    return z, p, frames[:, -1]


def _propagate(
    robot: Robot, q: FloatArray, qd: FloatArray, qdd: FloatArray, *, want_jdot: bool
) -> tuple[FloatArray, FloatArray, FloatArray | None]:
    """Forward recursion of angular and point velocity/acceleration along the chain.

    Point ``p_i`` (on joint ``i``'s axis) is fixed in link ``i - 1`` and, for a revolute joint,
    in link ``i`` too. With ``r = p_{i+1} - p_i`` and ``z`` the axis of joint ``i``:

    - revolute: ``ω_i = ω_{i-1} + z q̇``, ``α_i = α_{i-1} + z q̈ + ω_{i-1} × z q̇``,
      ``v_{i+1} = v_i + ω_i × r``, ``a_{i+1} = a_i + α_i × r + ω_i × (ω_i × r)``;
    - prismatic: ``ω_i = ω_{i-1}``, ``α_i = α_{i-1}``, ``v_{i+1} = v_i + ω_i × r + z q̇``,
      ``a_{i+1} = a_i + α_i × r + ω_i × (ω_i × r) + 2 ω_i × z q̇ + z q̈``.

    The base is fixed, so ``p_1`` has zero velocity and acceleration.

    Args:
        robot: The robot model.
        q: ``(N, dof)`` joint positions, rad or m.
        qd: ``(N, dof)`` joint rates, rad/s or m/s.
        qdd: ``(N, dof)`` joint accelerations, rad/s² or m/s².
        want_jdot: Also return ``J̇(q, q̇)``.

    Returns:
        ``twist (N, 6)``, ``accel (N, 6)`` and, if asked, ``jdot (N, 6, dof)``.
    """
    n_s, dof = q.shape
    rev = robot.is_revolute
    z, p, _ = _axis_points(robot, q)
    w = np.zeros((n_s, 3))
    al = np.zeros((n_s, 3))
    v = np.zeros((n_s, 3))
    a = np.zeros((n_s, 3))
    zdots = np.empty((n_s, dof, 3))
    vps = np.empty((n_s, dof, 3))
    for i in range(dof):
        zi = z[:, i]
        qdi = qd[:, i : i + 1]
        qddi = qdd[:, i : i + 1]
        zdot = np.cross(w, zi)  # axis i is fixed in link i - 1
        zdots[:, i] = zdot
        vps[:, i] = v
        r = p[:, i + 1] - p[:, i]
        if rev[i]:
            al = al + zi * qddi + zdot * qdi
            w = w + zi * qdi
            a = a + np.cross(al, r) + np.cross(w, np.cross(w, r))
            v = v + np.cross(w, r)
        else:
            a = a + np.cross(al, r) + np.cross(w, np.cross(w, r)) + 2.0 * zdot * qdi + zi * qddi
            v = v + np.cross(w, r) + zi * qdi
    twist = np.concatenate([v, w], axis=1)
    accel = np.concatenate([a, al], axis=1)
    if not want_jdot:
        return twist, accel, None
    p_t = p[:, -1]
    jd = np.zeros((n_s, 6, dof))
    for i in range(dof):
        if rev[i]:
            jd[:, :3, i] = np.cross(zdots[:, i], p_t - p[:, i]) + np.cross(z[:, i], v - vps[:, i])
            jd[:, 3:, i] = zdots[:, i]
        else:
            jd[:, :3, i] = zdots[:, i]
    return twist, accel, jd


def tool_velocity_acceleration_reference(
    robot: Robot, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Tool-point twist and classical acceleration by NumPy (the reference implementation).

    ``twist = J(q) q̇`` and ``accel = J(q) q̈ + J̇(q, q̇) q̇``, computed by a forward recursion
    over the joints (vectorised over samples, frames from :meth:`Robot.fk_all`);
    :func:`tool_velocity_acceleration` is the compiled twin it is tested against.

    Args:
        robot: The robot model (base and tool transforms, revolute and prismatic joints).
        q: ``(..., dof)`` joint positions, rad or m.
        qd: ``(..., dof)`` joint rates, rad/s or m/s (broadcast against ``q``).
        qdd: ``(..., dof)`` joint accelerations, rad/s² or m/s² (broadcast against ``q``).

    Returns:
        ``twist (..., 6)``: ``[v; ω]``, tool-point linear velocity (m/s) and angular velocity
        (rad/s); ``accel (..., 6)``: ``[a; α]``, the classical (not spatial) linear
        acceleration of the tool point (m/s²) and the angular acceleration (rad/s²).

    Raises:
        ArmtrajError: A shape is wrong or a value is not finite.
    """
    qa = robot.check_q(q)
    qda = robot.check_q(qd, "qd")
    qdda = robot.check_q(qdd, "qdd")
    qa, qda, qdda = np.broadcast_arrays(qa, qda, qdda)
    lead = qa.shape[:-1]
    dof = robot.dof
    twist, accel, _ = _propagate(
        robot,
        qa.reshape(-1, dof),
        qda.reshape(-1, dof),
        qdda.reshape(-1, dof),
        want_jdot=False,
    )
    return twist.reshape(*lead, 6), accel.reshape(*lead, 6)


def _tool_state_flat(
    robot: Robot, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike
) -> tuple[tuple[int, ...], FloatArray, FloatArray, FloatArray]:
    """Check and broadcast the inputs and run :func:`tool_state_kernel` on the flat batch.

    Returns:
        The broadcast leading shape, ``T (N, 4, 4)``, ``twist (N, 6)`` and ``accel (N, 6)``.
    """
    qa = robot.check_q(q)
    qda = robot.check_q(qd, "qd")
    qdda = robot.check_q(qdd, "qdd")
    qa, qda, qdda = np.broadcast_arrays(qa, qda, qdda)
    lead = qa.shape[:-1]
    dof = robot.dof
    fq, fqd, fqdd = (np.ascontiguousarray(x.reshape(-1, dof)) for x in (qa, qda, qdda))
    n_s = fq.shape[0]
    ch = robot.chain
    T = np.empty((n_s, 4, 4))
    twist = np.empty((n_s, 6))
    accel = np.empty((n_s, 6))
    tool_state_kernel(fq, fqd, fqdd, ch.z_frames, ch.revolute, ch.offsets, T, twist, accel)
    return lead, T, twist, accel


def tool_path_derivatives(
    robot: Robot, q: ArrayLike, dq: ArrayLike, ddq: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Tool path derivatives ``(p', p'', ω', ω'')`` along a joint path, each contiguous.

    The values of ``tool_velocity_acceleration(robot, q, dq, ddq)`` split as
    ``(twist[:, :3], accel[:, :3], twist[:, 3:], accel[:, 3:])``, identical to the last bit,
    from :func:`armtraj.robot._kinematics_nb.tool_path_kernel` (no pose is formed).

    Args:
        robot: The robot model.
        q: ``(..., dof)`` joint positions on the path, rad or m.
        dq: ``(..., dof)`` ``q'`` (per unit of s; broadcast against ``q``).
        ddq: ``(..., dof)`` ``q''`` (broadcast against ``q``).

    Returns:
        ``p' (..., 3)`` (m per unit of s), ``p'' (..., 3)``, ``ω' (..., 3)`` (rad per unit of
        s) and ``ω'' (..., 3)``.

    Raises:
        ArmtrajError: A shape is wrong or a value is not finite.
    """
    qa = robot.check_q(q)
    qda = robot.check_q(dq, "qd")
    qdda = robot.check_q(ddq, "qdd")
    qa, qda, qdda = np.broadcast_arrays(qa, qda, qdda)
    lead = qa.shape[:-1]
    dof = robot.dof
    fq, fqd, fqdd = (np.ascontiguousarray(x.reshape(-1, dof)) for x in (qa, qda, qdda))
    v, a, w, al = tool_path_derivatives_flat(robot, fq, fqd, fqdd)
    return tuple(x.reshape(*lead, 3) for x in (v, a, w, al))  # type: ignore[return-value]


def tool_path_derivatives_flat(
    robot: Robot, q: FloatArray, dq: FloatArray, ddq: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """:func:`tool_path_derivatives` of checked, C-contiguous ``(N, dof)`` float arrays.

    For callers that produced the samples themselves (the time-optimal solver's path samples):
    no validation, broadcasting or copies.
    """
    n_s = q.shape[0]
    ch = robot.chain
    v, w, a, al = np.empty((4, n_s, 3))  # one block
    tool_path_kernel(q, dq, ddq, ch.z_frames, ch.revolute, ch.offsets, v, w, a, al)
    return v, a, w, al


def tool_velocity_acceleration(
    robot: Robot, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Tool-point twist and classical acceleration in the world frame.

    ``twist = J(q) q̇`` and ``accel = J(q) q̈ + J̇(q, q̇) q̇``, computed by a forward recursion
    over the joints, in blocks of samples in a compiled Numba kernel
    (:func:`armtraj.robot._kinematics_nb.tool_state_kernel`);
    :func:`tool_velocity_acceleration_reference` is the NumPy reference it is tested against.
    Because a path has ``d/ds p(q(s)) = J q'`` and ``d²/ds² p = J q'' + J̇(q, q') q'``, calling
    it with ``(q, q', q'')`` gives the tool path derivatives with respect to ``s``.

    Args:
        robot: The robot model (base and tool transforms, revolute and prismatic joints).
        q: ``(..., dof)`` joint positions, rad or m.
        qd: ``(..., dof)`` joint rates, rad/s or m/s (broadcast against ``q``).
        qdd: ``(..., dof)`` joint accelerations, rad/s² or m/s² (broadcast against ``q``).

    Returns:
        ``twist (..., 6)``: ``[v; ω]``, tool-point linear velocity (m/s) and angular velocity
        (rad/s); ``accel (..., 6)``: ``[a; α]``, the classical (not spatial) linear
        acceleration of the tool point (m/s²) and the angular acceleration (rad/s²).

    Raises:
        ArmtrajError: A shape is wrong or a value is not finite.
    """
    lead, _, twist, accel = _tool_state_flat(robot, q, qd, qdd)
    return twist.reshape(*lead, 6), accel.reshape(*lead, 6)


def tool_state(
    robot: Robot, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Tool pose, twist and classical acceleration in one compiled pass.

    The same as ``(fk(robot, q), *tool_velocity_acceleration(robot, q, qd, qdd))`` but the
    chain of joint transforms is formed once per sample: the twist and acceleration are those
    of :func:`tool_velocity_acceleration` bit for bit, the pose agrees with :func:`fk` to
    rounding (within 1e-14 m, tested: the two chain the same frames in different factorings).

    Args:
        robot: The robot model (base and tool transforms, revolute and prismatic joints).
        q: ``(..., dof)`` joint positions, rad or m.
        qd: ``(..., dof)`` joint rates, rad/s or m/s (broadcast against ``q``).
        qdd: ``(..., dof)`` joint accelerations, rad/s² or m/s² (broadcast against ``q``).

    Returns:
        ``T (..., 4, 4)``: ``T_world_tool`` (m); ``twist (..., 6)``: ``[v; ω]`` (m/s, rad/s);
        ``accel (..., 6)``: ``[a; α]`` (m/s², rad/s²), all over the broadcast leading shape.

    Raises:
        ArmtrajError: A shape is wrong or a value is not finite.
    """
    lead, T, twist, accel = _tool_state_flat(robot, q, qd, qdd)
    return T.reshape(*lead, 4, 4), twist.reshape(*lead, 6), accel.reshape(*lead, 6)


def jacobian_dot(robot: Robot, q: ArrayLike, qd: ArrayLike) -> FloatArray:
    """Time derivative of the geometric Jacobian ``J̇(q, q̇)`` in the world frame.

    Column ``i`` of a revolute joint is ``[ż_i × (p_t - p_i) + z_i × (ṗ_t - ṗ_i); ż_i]`` and of a
    prismatic joint ``[ż_i; 0]``, with ``ż_i = ω_{i-1} × z_i``.

    Args:
        robot: The robot model.
        q: ``(..., dof)`` joint positions, rad or m.
        qd: ``(..., dof)`` joint rates, rad/s or m/s (broadcast against ``q``).

    Returns:
        ``(..., 6, dof)``, rows ``[v; ω]`` like :meth:`Robot.jacobian`, per second.
    """
    qa = robot.check_q(q)
    qda = robot.check_q(qd, "qd")
    qa, qda = np.broadcast_arrays(qa, qda)
    lead = qa.shape[:-1]
    dof = robot.dof
    flat_q = qa.reshape(-1, dof)
    _, _, jd = _propagate(
        robot, flat_q, qda.reshape(-1, dof), np.zeros_like(flat_q), want_jdot=True
    )
    if jd is None:  # pragma: no cover - _propagate always returns it when asked
        raise RuntimeError("internal: J-dot not computed")
    return jd.reshape(*lead, 6, dof)
