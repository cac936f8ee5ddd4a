"""Rigid-body dynamics of a serial chain: RNEA, CRBA, Coriolis matrix, payload regressor.

Every function is batched over leading axes like :meth:`Robot.fk`: ``q`` of shape
``(..., dof)`` gives torques of shape ``(..., dof)``. Python loops run over links only; the
samples are vectorised with NumPy. This module is the plain reference implementation;
:class:`armtraj.robot.dynamics.compiled.CompiledDynamics` (Numba, one state at a time) is checked
against it in the tests; the payload regressor is in :mod:`armtraj.robot.dynamics.regressor`.

Formulation
-----------
All quantities are spatial vectors in the world frame (the frame of ``Robot.fk``) with
Plücker coordinates taken at its origin: a motion vector is ``[ω; v_O]`` (angular velocity, and
the velocity of the body point that is momentarily at the origin), a force vector ``[n_O; f]``
(moment about the origin, force). With ``S_i`` the motion subspace of joint ``i`` (``[z; p × z]``
for a revolute joint through point ``p`` with unit axis ``z``, ``[0; z]`` for a prismatic one) the
recursive Newton-Euler algorithm (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §5.3) is::

    v_i = v_{i-1} + S_i qd_i
    a_i = a_{i-1} + S_i qdd_i + v_i ×ₘ S_i qd_i          a_0 = [0; -g]  (gravity as base accel.)
    f_i = I_i a_i + v_i ×_f I_i v_i
    F_i = f_i + F_{i+1},   tau_i = S_iᵀ F_i

``I_i`` is link ``i``'s spatial inertia about the origin; because all inertias are in the same
coordinates they add, so the payload simply joins the last link's inertia and the composite
inertias of the CRBA (Featherstone §6.2) are running sums. The link's parameters are given in
frame ``fk_all[..., i]`` and the payload's in the flange frame ``fk_all[..., dof]`` (before the
tool transform).

Drive model (Corke's): each joint carries the rotor inertia reflected through the gear,
``armature = G² Jm``, added as ``armature · qdd`` on that joint only. This neglects the
gyroscopic coupling of the spinning rotors with the link motion (the rotor's own angular velocity
about axes other than its spin axis), exactly as Corke's toolbox and MuJoCo's joint ``armature``
do. Friction is ``damping · qd`` (viscous, ``G² B``) plus Coulomb ``coulomb_pos`` for ``qd > 0``
and ``coulomb_neg`` for ``qd < 0`` (zero at ``qd == 0``).

The equation of motion is::

    tau = M(q) qdd + C(q, qd) qd + g(q) + tau_friction(qd)

with ``M`` including the armature and ``C`` the Coriolis matrix built from the Christoffel
symbols of ``M`` (computed with the body-level formula of Echeandia and Wensing, "Numerical
methods to compute the Coriolis matrix and Christoffel symbols for rigid-body systems", J.
Comput. Nonlinear Dynam. 16(9), 2021, eq. 18), so that ``Ṁ − 2C`` is skew-symmetric.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from armtraj._typing import ArrayLike, FloatArray
from armtraj.errors import ArmtrajError
from armtraj.robot.model import LinkInertia

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.robot.model import Robot

__all__ = [
    "LinkFrames",
    "PathTorqueCoefficients",
    "SpatialInertia",
    "coriolis",
    "coriolis_vector",
    "cross3",
    "drive_arrays",
    "flat_states",
    "friction_torque",
    "gravity_accel",
    "gravity_torque",
    "inverse_dynamics",
    "kinetic_energy",
    "link_frames",
    "mass_matrix",
    "motion_cross",
    "path_torque_coefficients",
    "ref_force",
    "ref_motion",
    "rnea",
    "slotine_li_torque",
]



# ---------------------------------------------------------------------------- spatial helpers
def cross3(a: FloatArray, b: FloatArray) -> FloatArray:
    """Batched 3-vector cross product along the last axis (faster than np.cross for small n)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0), axis=-1)


def _skew(w: FloatArray) -> FloatArray:
    """Skew-symmetric matrices of 3-vectors, ``(..., 3) -> (..., 3, 3)``."""
    out = np.zeros((*w.shape[:-1], 3, 3))
    out[..., 0, 1], out[..., 0, 2] = -w[..., 2], w[..., 1]
    out[..., 1, 0], out[..., 1, 2] = w[..., 2], -w[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -w[..., 1], w[..., 0]
    return out


def motion_cross(v: FloatArray, m: FloatArray) -> FloatArray:
    """Spatial motion cross product ``v ×ₘ m``, both ``(..., 6)`` ``[ang; lin]``."""
    w, u = v[..., :3], v[..., 3:]
    return np.concatenate(
        (cross3(w, m[..., :3]), cross3(w, m[..., 3:]) + cross3(u, m[..., :3])), -1
    )


def _crf(v: FloatArray, f: FloatArray) -> FloatArray:
    """Spatial force cross product ``v ×_f f``, ``(..., 6)`` each."""
    w, u = v[..., :3], v[..., 3:]
    return np.concatenate(
        (cross3(w, f[..., :3]) + cross3(u, f[..., 3:]), cross3(w, f[..., 3:])), -1
    )


class SpatialInertia(NamedTuple):
    """Spatial inertias about the frame origin.

    Fields: mass ``(...,)``, first moment ``h = m c`` ``(..., 3)``, and the rotational inertia
    about the origin ``(..., 3, 3)``.
    """

    m: FloatArray
    h: FloatArray
    J: FloatArray

    def apply(self, x: FloatArray) -> FloatArray:
        """``I x`` for motion vectors ``x`` ``(..., 6)`` -> force vectors ``(..., 6)``."""
        w, u = x[..., :3], x[..., 3:]
        lin = self.m[..., None] * u + cross3(w, self.h)
        ang = np.einsum("...ab,...b->...a", self.J, w) + cross3(self.h, u)
        return np.concatenate((ang, lin), axis=-1)

    def matrix(self) -> FloatArray:
        """The 6x6 matrices ``[[J, h×], [h×ᵀ, m 1]]``, ``(..., 6, 6)``."""
        out = np.zeros((*self.m.shape, 6, 6))
        H = _skew(self.h)
        out[..., :3, :3] = self.J
        out[..., :3, 3:] = H
        out[..., 3:, :3] = -H
        out[..., 3:, 3:] = self.m[..., None, None] * np.eye(3)
        return out


def _body_inertia(body: LinkInertia, frame: FloatArray) -> SpatialInertia:
    """A body's spatial inertia about the base origin, given its frame ``(M, 4, 4)``."""
    R, o = frame[:, :3, :3], frame[:, :3, 3]
    m = float(body.mass)
    c = np.einsum("nab,b->na", R, np.asarray(body.com)) + o
    Ic = np.einsum("nab,bc,ndc->nad", R, np.asarray(body.inertia), R)
    cc = np.einsum("na,na->n", c, c)
    J = Ic + m * (cc[:, None, None] * np.eye(3) - c[:, :, None] * c[:, None, :])
    return SpatialInertia(np.full(frame.shape[0], m), m * c, J)


class LinkFrames(NamedTuple):
    """Kinematic quantities of a batch of configurations, flattened to ``M`` samples."""

    frames: FloatArray  # (M, dof + 2, 4, 4)
    S: FloatArray  # (M, dof, 6) motion subspaces in base coordinates
    inertia: tuple[SpatialInertia, ...]  # per link, payload merged into the last one


def link_frames(robot: Robot, q: FloatArray, *, payload: bool = True) -> LinkFrames:
    """Frames, joint motion subspaces and link inertias for ``q`` ``(M, dof)``."""
    frames = robot.fk_all(q)
    n = robot.dof
    pres, axes = robot.chain.T_pre, robot.chain.axes  # (dof, 4, 4), (dof, 3)
    Jf = np.einsum("nkab,kbc->nkac", frames[:, :n], pres)
    z = np.einsum("nkab,kb->nka", Jf[..., :3, :3], axes)
    p = Jf[..., :3, 3]
    rev = robot.is_revolute[None, :, None]
    S = np.concatenate((np.where(rev, z, 0.0), np.where(rev, cross3(p, z), z)), axis=-1)
    inertia = [_body_inertia(link, frames[:, i + 1]) for i, link in enumerate(robot.links)]
    if payload and robot.payload is not None:
        pl = _body_inertia(robot.payload, frames[:, n])
        last = inertia[-1]
        inertia[-1] = SpatialInertia(last.m + pl.m, last.h + pl.h, last.J + pl.J)
    return LinkFrames(frames, S, tuple(inertia))


def gravity_accel(robot: Robot, M: int, gravity: bool) -> FloatArray:
    """Base spatial acceleration ``[0; -g]`` (or zero), ``(M, 6)``."""
    a0 = np.zeros((M, 6))
    if gravity:
        a0[:, 3:] = -np.asarray(robot.gravity)
    return a0


def _project(S: FloatArray, f: FloatArray) -> FloatArray:
    """Inward pass: ``τ_i = S_iᵀ Σ_{k >= i} f_k`` (base coordinates, so a plain sum).

    Args:
        S: ``(M, dof, 6)`` joint motion subspaces.
        f: ``(M, dof, 6)`` net force each body needs.

    Returns:
        ``(M, dof)`` joint torques.
    """
    M, n = f.shape[:2]
    tau = np.empty((M, n))
    F = np.zeros((M, 6))
    for i in reversed(range(n)):
        F = F + f[:, i]
        tau[:, i] = np.einsum("na,na->n", S[:, i], F)
    return tau


def ref_motion(
    ch: LinkFrames, qd: FloatArray, qr: FloatArray, qdd: FloatArray, a0: FloatArray
) -> list[tuple[FloatArray, FloatArray, FloatArray]]:
    """Outward pass with a reference velocity: each link's ``(v, v_r, a_r)``, ``(M, 6)`` each.

    ``v`` from ``qd``, ``v_r`` from ``qr``, and ``a_r = a_0 + Σ S qdd + Σ (v_j ×ₘ S_j) qr_j``
    (base coordinates; Echeandia and Wensing 2021, eq. 18).
    """
    Mn, n = qd.shape
    v = np.zeros((Mn, 6))
    vr = np.zeros((Mn, 6))
    a = a0
    out = []
    for i in range(n):
        Si = ch.S[:, i]
        v = v + Si * qd[:, i, None]
        vr = vr + Si * qr[:, i, None]
        a = a + Si * qdd[:, i, None] + motion_cross(v, Si) * qr[:, i, None]
        out.append((v, vr, a))
    return out


def ref_force(
    I: SpatialInertia, v: FloatArray, vr: FloatArray, a: FloatArray, vxvr: FloatArray
) -> FloatArray:
    """``I a_r + ½ (v ×_f I v_r + v_r ×_f I v − I (v ×ₘ v_r))``, ``(..., 6)``.

    The Christoffel-consistent body force (Echeandia and Wensing 2021, eq. 18); ``vxvr`` is
    ``v ×ₘ v_r``.
    """
    return I.apply(a) + 0.5 * (_crf(v, I.apply(vr)) + _crf(vr, I.apply(v)) - I.apply(vxvr))


# ---------------------------------------------------------------------------- input handling
def flat_states(
    robot: Robot, *arrays: tuple[ArrayLike, str]
) -> tuple[tuple[int, ...], list[FloatArray]]:
    """Validate, broadcast and flatten joint-space arrays to ``(M, dof)``."""
    checked = [robot.check_q(a, name) for a, name in arrays]
    try:
        lead = np.broadcast_shapes(*(c.shape[:-1] for c in checked))
    except ValueError as exc:
        shapes = ", ".join(
            f"{name} {c.shape}" for c, (_, name) in zip(checked, arrays, strict=True)
        )
        raise ArmtrajError(
            f"dynamics: joint arrays do not broadcast together: {shapes}", field="shape"
        ) from exc
    flat = [np.broadcast_to(c, (*lead, robot.dof)).reshape(-1, robot.dof) for c in checked]
    return lead, flat


def drive_arrays(robot: Robot) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Joint-side armature, damping, Coulomb (positive) and Coulomb (negative), each (dof,)."""
    arm = np.array([d.armature for d in robot.drives])
    damp = np.array([d.damping for d in robot.drives])
    cp = np.array([d.coulomb[0] for d in robot.drives])
    cn = np.array([d.coulomb[1] for d in robot.drives])
    return arm, damp, cp, cn


# ---------------------------------------------------------------------------- RNEA
def _rnea_flat(
    robot: Robot, ch: LinkFrames, qd: FloatArray, qdd: FloatArray, gravity: bool
) -> FloatArray:
    M, n = qd.shape
    v = np.zeros((M, 6))
    a = gravity_accel(robot, M, gravity)
    f = np.empty((M, n, 6))
    for i in range(n):
        Si = ch.S[:, i]
        vj = Si * qd[:, i, None]
        v = v + vj
        a = a + Si * qdd[:, i, None] + motion_cross(v, vj)
        I = ch.inertia[i]
        f[:, i] = I.apply(a) + _crf(v, I.apply(v))
    return _project(ch.S, f)


def rnea(
    robot: Robot,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    gravity: bool = True,
    payload: bool = True,
) -> FloatArray:
    """Rigid-body inverse dynamics of the links (and payload) only: no armature, no friction.

    Args:
        robot: The robot model.
        q: Joint positions, ``(..., dof)``, rad or m.
        qd: Joint velocities, ``(..., dof)``, rad/s or m/s.
        qdd: Joint accelerations, ``(..., dof)``, rad/s² or m/s².
        gravity: Include gravity (``robot.gravity``, world frame).
        payload: Include ``robot.payload``.

    Returns:
        ``(..., dof)`` joint torques (N·m) or forces (N): ``M_rb(q) qdd + C qd + g(q)``.

    Raises:
        ArmtrajError: An array has the wrong shape or is not finite.
    """
    lead, (qf, qdf, qddf) = flat_states(robot, (q, "q"), (qd, "qd"), (qdd, "qdd"))
    ch = link_frames(robot, qf, payload=payload)
    return _rnea_flat(robot, ch, qdf, qddf, gravity).reshape(*lead, robot.dof)


def friction_torque(
    robot: Robot, qd: ArrayLike, *, viscous: bool = True, coulomb: bool = True
) -> FloatArray:
    """Joint friction ``damping · qd + Coulomb(sign qd)``, joint side.

    Args:
        robot: The robot model.
        qd: Joint velocities, ``(..., dof)``, rad/s or m/s.
        viscous: Include the viscous term ``G² B qd``.
        coulomb: Include Coulomb friction: ``|G| Tc⁺`` for ``qd > 0``, ``|G| Tc⁻`` (<= 0) for
            ``qd < 0``, zero at ``qd == 0``.

    Returns:
        ``(..., dof)`` friction torques, N·m (N for prismatic joints); the torque the drive must
        supply to overcome friction.
    """
    qda = robot.check_q(qd, "qd")
    _, damp, cp, cn = drive_arrays(robot)
    out = np.zeros_like(qda)
    if viscous:
        out = out + damp * qda
    if coulomb:
        out = out + np.where(qda > 0, cp, 0.0) + np.where(qda < 0, cn, 0.0)
    return out


def inverse_dynamics(
    robot: Robot,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    gravity: bool = True,
    friction: bool = True,
) -> FloatArray:
    """Joint torques for a motion: RNEA plus armature plus friction.

    ``tau = M_rb(q) qdd + C(q, qd) qd + g(q) + armature · qdd + damping · qd + Coulomb(qd)``;
    see the module docstring for the frames and the drive approximation.

    Args:
        robot: The robot model (its payload, if any, is included).
        q: Joint positions, ``(..., dof)``, rad or m.
        qd: Joint velocities, ``(..., dof)``, rad/s or m/s.
        qdd: Joint accelerations, ``(..., dof)``, rad/s² or m/s².
        gravity: Include gravity.
        friction: Include viscous and Coulomb friction.

    Returns:
        ``(..., dof)`` joint torques, N·m (N for prismatic joints).

    Raises:
        ArmtrajError: An array has the wrong shape or is not finite.
    """
    lead, (qf, qdf, qddf) = flat_states(robot, (q, "q"), (qd, "qd"), (qdd, "qdd"))
    ch = link_frames(robot, qf)
    arm, _, _, _ = drive_arrays(robot)
    tau = _rnea_flat(robot, ch, qdf, qddf, gravity) + arm * qddf
    if friction:
        tau = tau + friction_torque(robot, qdf)
    return tau.reshape(*lead, robot.dof)


def gravity_torque(robot: Robot, q: ArrayLike) -> FloatArray:
    """Gravity torque ``g(q)``: the torque that holds the arm (and payload) still.

    Args:
        robot: The robot model.
        q: Joint positions, ``(..., dof)``, rad or m.

    Returns:
        ``(..., dof)`` N·m (N for prismatic joints).
    """
    qa = robot.check_q(q, "q")
    z = np.zeros_like(qa)
    return rnea(robot, qa, z, z, gravity=True)


def coriolis_vector(robot: Robot, q: ArrayLike, qd: ArrayLike) -> FloatArray:
    """Coriolis and centripetal torque ``C(q, qd) qd``, ``(..., dof)`` N·m."""
    lead, (qf, qdf) = flat_states(robot, (q, "q"), (qd, "qd"))
    ch = link_frames(robot, qf)
    return _rnea_flat(robot, ch, qdf, np.zeros_like(qdf), False).reshape(*lead, robot.dof)


# ---------------------------------------------------------------------------- CRBA, Coriolis
def _composite(ch: LinkFrames) -> list[SpatialInertia]:
    """Composite inertias ``Ic_i = sum_{k >= i} I_k`` (base coordinates, so a plain sum)."""
    out: list[SpatialInertia] = []
    acc = None
    for I in reversed(ch.inertia):
        acc = I if acc is None else SpatialInertia(acc.m + I.m, acc.h + I.h, acc.J + I.J)
        out.append(acc)
    return out[::-1]


def mass_matrix(robot: Robot, q: ArrayLike, *, armature: bool = True) -> FloatArray:
    """Joint-space mass matrix by the composite-rigid-body algorithm (Featherstone §6.2).

    ``M_ij = S_iᵀ Ic_{max(i, j)} S_j`` with ``Ic_k`` the inertia of links ``k..n`` (and the
    payload); the armature ``G² Jm`` is added on the diagonal.

    Args:
        robot: The robot model.
        q: Joint positions, ``(..., dof)``, rad or m.
        armature: Add the reflected rotor inertia on the diagonal.

    Returns:
        ``(..., dof, dof)`` symmetric positive (semi-)definite, kg·m² (kg for prismatic joints).
    """
    qa = robot.check_q(q, "q")
    lead = qa.shape[:-1]
    qf = qa.reshape(-1, robot.dof)
    ch = link_frames(robot, qf)
    n = robot.dof
    Mq = np.empty((qf.shape[0], n, n))
    for i, Ic in enumerate(_composite(ch)):
        F = Ic.apply(ch.S[:, i])  # (M, 6)
        col = np.einsum("nja,na->nj", ch.S[:, : i + 1], F)
        Mq[:, i, : i + 1] = col
        Mq[:, : i + 1, i] = col
    if armature:
        arm, _, _, _ = drive_arrays(robot)
        Mq = Mq + np.diag(arm)
    return Mq.reshape(*lead, n, n)


def _crm_matrix(v: FloatArray) -> FloatArray:
    """``v ×ₘ`` as matrices, ``(..., 6) -> (..., 6, 6)``."""
    out = np.zeros((*v.shape[:-1], 6, 6))
    W, U = _skew(v[..., :3]), _skew(v[..., 3:])
    out[..., :3, :3] = W
    out[..., 3:, 3:] = W
    out[..., 3:, :3] = U
    return out


def _bar_matrix(f: FloatArray) -> FloatArray:
    """``f ×̄`` with ``(f ×̄) v = v ×_f f``, ``(..., 6) -> (..., 6, 6)`` (skew-symmetric)."""
    out = np.zeros((*f.shape[:-1], 6, 6))
    N, Fl = _skew(f[..., :3]), _skew(f[..., 3:])
    out[..., :3, :3] = -N
    out[..., :3, 3:] = -Fl
    out[..., 3:, :3] = -Fl
    return out


def coriolis(robot: Robot, q: ArrayLike, qd: ArrayLike) -> FloatArray:
    """Coriolis matrix ``C(q, qd)`` from the Christoffel symbols of ``M``.

    ``C_ij = sum_k Γ_ijk qd_k`` with ``Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)``,
    computed without differentiation by ``C = sum_k J_kᵀ (I_k J̇_k + B_k J_k)``, ``B_k =
    ½ (v_k ×_f I_k + (I_k v_k) ×̄ − I_k v_k ×ₘ)`` (Echeandia and Wensing 2021, eq. 18), grouped
    by composite sums. ``C qd`` is the Coriolis/centripetal torque and ``Ṁ − 2C`` is
    skew-symmetric. Armature (constant) and friction do not enter.

    Args:
        robot: The robot model.
        q: Joint positions, ``(..., dof)``, rad or m.
        qd: Joint velocities, ``(..., dof)``, rad/s or m/s.

    Returns:
        ``(..., dof, dof)``, N·m·s/rad.
    """
    lead, (qf, qdf) = flat_states(robot, (q, "q"), (qd, "qd"))
    ch = link_frames(robot, qf)
    Mn, n = qdf.shape
    # body velocities v_k and the columns of J̇: Ṡ_j = v_j ×ₘ S_j
    v = np.zeros((Mn, 6))
    Sd = np.empty((Mn, n, 6))
    Imat = np.empty((Mn, n, 6, 6))
    Bmat = np.empty((Mn, n, 6, 6))
    for k in range(n):
        v = v + ch.S[:, k] * qdf[:, k, None]
        Sd[:, k] = motion_cross(v, ch.S[:, k])
        I6 = ch.inertia[k].matrix()
        crm = _crm_matrix(v)
        crf = -np.swapaxes(crm, -1, -2)
        Iv = ch.inertia[k].apply(v)
        Imat[:, k] = I6
        Bmat[:, k] = 0.5 * (crf @ I6 + _bar_matrix(Iv) - I6 @ crm)
    # composite sums over k >= m
    Ic = np.cumsum(Imat[:, ::-1], axis=1)[:, ::-1]
    Bc = np.cumsum(Bmat[:, ::-1], axis=1)[:, ::-1]
    C = np.empty((Mn, n, n))
    for i in range(n):
        for j in range(n):
            m = max(i, j)
            col = Ic[:, m] @ Sd[:, j, :, None] + Bc[:, m] @ ch.S[:, j, :, None]
            C[:, i, j] = np.einsum("na,na->n", ch.S[:, i], col[..., 0])
    return C.reshape(*lead, n, n)


def slotine_li_torque(
    robot: Robot,
    q: ArrayLike,
    qd: ArrayLike,
    qd_ref: ArrayLike,
    qdd_ref: ArrayLike,
    *,
    gravity: bool = True,
) -> FloatArray:
    """``M(q) qdd_ref + C(q, qd) qd_ref + g(q)`` with the Christoffel ``C``, in one RNEA pass.

    Slotine and Li's feed-forward. Each link's force is ``I a_r + ½ (v ×_f I v_r + v_r ×_f I v
    − I (v ×ₘ v_r))`` with ``v`` from ``qd``, ``v_r`` from ``qd_ref`` and ``a_r`` from
    ``qdd_ref`` and the ``J̇ qd_ref`` terms (Echeandia and Wensing 2021, eq. 18); with
    ``qd_ref = qd`` it is the ordinary RNEA. Armature included, friction not.

    Args:
        robot: The robot model (payload included).
        q: Joint positions, ``(..., dof)``.
        qd: Joint velocities, ``(..., dof)``.
        qd_ref: Reference velocities, ``(..., dof)``.
        qdd_ref: Reference accelerations, ``(..., dof)``.
        gravity: Include ``g(q)``.

    Returns:
        ``(..., dof)`` N·m.
    """
    lead, (qf, qdf, qrf, qddf) = flat_states(
        robot, (q, "q"), (qd, "qd"), (qd_ref, "qd_ref"), (qdd_ref, "qdd_ref")
    )
    ch = link_frames(robot, qf)
    Mn, n = qdf.shape
    f = np.empty((Mn, n, 6))
    motion = ref_motion(ch, qdf, qrf, qddf, gravity_accel(robot, Mn, gravity))
    for i, (v, vr, a) in enumerate(motion):
        f[:, i] = ref_force(ch.inertia[i], v, vr, a, motion_cross(v, vr))
    tau = _project(ch.S, f)
    arm, _, _, _ = drive_arrays(robot)
    return (tau + arm * qddf).reshape(*lead, n)


def kinetic_energy(robot: Robot, q: ArrayLike, qd: ArrayLike) -> FloatArray:
    """Kinetic energy ``½ qdᵀ M(q) qd`` including the armature, ``(...,)`` J."""
    Mq = mass_matrix(robot, q)
    qda = robot.check_q(qd, "qd")
    return 0.5 * np.einsum("...i,...ij,...j->...", qda, Mq, qda)


# ---------------------------------------------------------------------------- along a path
class PathTorqueCoefficients(NamedTuple):
    """Joint torque along a path ``q(s)`` for ``ṡ > 0``: ``tau = a s̈ + b ṡ² + c + d ṡ``.

    Attributes:
        a: ``M(q) q'``, ``(N, dof)`` N·m per (unit of s)/s².
        b: ``M(q) q'' + C(q, q') q'``, ``(N, dof)``.
        c: ``g(q)`` plus Coulomb friction by the sign of ``q'``, ``(N, dof)`` N·m.
        d: Viscous friction ``damping · q'``, ``(N, dof)`` N·m per (unit of s)/s.
    """

    a: FloatArray
    b: FloatArray
    c: FloatArray
    d: FloatArray


def path_torque_coefficients(
    robot: Robot,
    q: ArrayLike,
    dq: ArrayLike,
    ddq: ArrayLike,
    *,
    gravity: bool = True,
    friction: bool = True,
) -> PathTorqueCoefficients:
    """Coefficients of the joint torque along a path, for time-optimal parameterisation.

    With ``qd = q' ṡ`` and ``qdd = q' s̈ + q'' ṡ²`` the equation of motion becomes
    ``tau = M q' s̈ + (M q'' + C(q, q') q') ṡ² + g + F_c(sign q') + B q' ṡ`` for ``ṡ > 0``
    (``C`` is linear in its velocity argument, so ``C(q, q'ṡ) q'ṡ = C(q, q') q' ṡ²``).

    Args:
        robot: The robot model (payload and armature included).
        q: Path positions ``q(s)``, ``(..., dof)``.
        dq: First derivative ``q'(s)``, ``(..., dof)``.
        ddq: Second derivative ``q''(s)``, ``(..., dof)``.
        gravity: Include gravity in ``c``.
        friction: Include Coulomb friction in ``c`` and viscous friction in ``d``.

    Returns:
        :class:`PathTorqueCoefficients` ``(a, b, c, d)``, each the shape of ``q``.
    """
    lead, (qf, dqf, ddqf) = flat_states(robot, (q, "q"), (dq, "dq"), (ddq, "ddq"))
    ch = link_frames(robot, qf)
    arm, damp, cp, cn = drive_arrays(robot)
    zero = np.zeros_like(qf)
    a = _rnea_flat(robot, ch, zero, dqf, False) + arm * dqf
    b = _rnea_flat(robot, ch, dqf, ddqf, False) + arm * ddqf
    c = _rnea_flat(robot, ch, zero, zero, True) if gravity else zero.copy()
    d = zero.copy()
    if friction:
        c = c + np.where(dqf > 0, cp, 0.0) + np.where(dqf < 0, cn, 0.0)
        d = damp * dqf
    shape = (*lead, robot.dof)
    return PathTorqueCoefficients(
        a.reshape(shape), b.reshape(shape), c.reshape(shape), d.reshape(shape)
    )
