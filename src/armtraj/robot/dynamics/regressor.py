"""The payload regressor: joint torque of a payload, linear in its 10 inertial parameters.

Built on the reference recursion of :mod:`armtraj.robot.dynamics.reference` (same frames and
conventions); the compiled twin is ``armtraj.robot._dynamics_nb.payload_regressor``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from armtraj._typing import ArrayLike, FloatArray
from armtraj.robot.dynamics.reference import (
    SpatialInertia,
    cross3,
    flat_states,
    gravity_accel,
    link_frames,
    motion_cross,
    ref_force,
    ref_motion,
)
from armtraj.robot.model import LinkInertia

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.robot.model import Robot

__all__ = ["N_INERTIAL_PARAMETERS", "inertia_parameters", "payload_regressor"]

#: Number of inertial parameters of one rigid body, ``[m, m cx, m cy, m cz, Ixx, Iyy, Izz, Ixy,
#: Iyz, Ixz]``.
N_INERTIAL_PARAMETERS = 10


# ---------------------------------------------------------------------------- payload regressor
def inertia_parameters(body: LinkInertia | None) -> FloatArray:
    """The 10 inertial parameters ``π`` of a body about its frame's origin.

    Args:
        body: A :class:`~armtraj.robot.model.Payload` (or any :class:`LinkInertia`), or ``None``
            (all zeros).

    Returns:
        ``(10,)``: ``[m, m cx, m cy, m cz, Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` (kg, kg·m, kg·m²) where
        ``I = Ic + m (|c|² 1 − c cᵀ)`` is the inertia tensor about the frame origin (parallel-axis
        theorem) and ``Ixy`` etc. are its off-diagonal tensor elements.
    """
    if body is None:
        return np.zeros(N_INERTIAL_PARAMETERS)
    m = float(body.mass)
    c = np.asarray(body.com)
    J = np.asarray(body.inertia) + m * (float(c @ c) * np.eye(3) - np.outer(c, c))
    return np.array(
        [m, *(m * c), J[0, 0], J[1, 1], J[2, 2], J[0, 1], J[1, 2], J[0, 2]], dtype=float
    )


def _basis_inertias(M: int) -> list[SpatialInertia]:
    """The spatial inertia of each unit inertial parameter, in flange coordinates."""
    out = []
    idx = {4: (0, 0), 5: (1, 1), 6: (2, 2), 7: (0, 1), 8: (1, 2), 9: (0, 2)}
    for k in range(N_INERTIAL_PARAMETERS):
        m = np.full(M, 1.0 if k == 0 else 0.0)
        h = np.zeros((M, 3))
        J = np.zeros((M, 3, 3))
        if 1 <= k <= 3:
            h[:, k - 1] = 1.0
        elif k >= 4:
            a, b = idx[k]
            J[:, a, b] = 1.0
            J[:, b, a] = 1.0
        out.append(SpatialInertia(m, h, J))
    return out


def _to_frame(frame: FloatArray, x: FloatArray) -> FloatArray:
    """Motion vectors at the base origin ``(M, ..., 6)`` in a frame's coordinates."""
    R, o = frame[:, :3, :3], frame[:, :3, 3]
    extra = x.ndim - 2
    R_ = R.reshape(R.shape[0], *([1] * extra), 3, 3)
    o_ = o.reshape(o.shape[0], *([1] * extra), 3)
    w, u = x[..., :3], x[..., 3:]
    w_f = np.einsum("...ba,...b->...a", R_, w)
    u_f = np.einsum("...ba,...b->...a", R_, u + cross3(w, o_))
    return np.concatenate((w_f, u_f), axis=-1)


def payload_regressor(
    robot: Robot,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    qd_ref: ArrayLike | None = None,
    gravity: bool = True,
) -> FloatArray:
    """Regressor of the payload's joint torque, linear in its inertial parameters.

    ``tau_payload = Y @ π`` with ``π`` from :func:`inertia_parameters` (about the flange origin,
    flange axes). Without ``qd_ref``, ``Y π`` equals ``rnea`` with the payload minus ``rnea``
    without it: ``M_p(q) qdd + C_p(q, qd) qd + g_p(q)``. With ``qd_ref`` (Slotine and Li's
    reference velocity) it is ``M_p(q) qdd + C_p(q, qd) qd_ref + g_p(q)`` with the Christoffel
    ``C_p`` (so an adaptive law built on it keeps ``Ṁ − 2C`` skew); pass the reference
    acceleration as ``qdd``.

    Args:
        robot: The robot model (its own payload is ignored here).
        q: Joint positions, ``(..., dof)``.
        qd: Joint velocities, ``(..., dof)``.
        qdd: Joint (reference) accelerations, ``(..., dof)``.
        qd_ref: Reference velocity for the Coriolis term, ``(..., dof)``; default ``qd``.
        gravity: Include the gravity term.

    Returns:
        ``(..., dof, 10)``: N·m per unit parameter.
    """
    arrays: list[tuple[ArrayLike, str]] = [(q, "q"), (qd, "qd"), (qdd, "qdd")]
    if qd_ref is not None:
        arrays.append((qd_ref, "qd_ref"))
    lead, flat = flat_states(robot, *arrays)
    qf, qdf, qddf = flat[:3]
    qrf = flat[3] if qd_ref is not None else qdf
    ch = link_frames(robot, qf, payload=False)
    Mn, n = qdf.shape
    v, vr, ar = ref_motion(ch, qdf, qrf, qddf, gravity_accel(robot, Mn, gravity))[-1]
    F = ch.frames[:, n]
    vf, vrf, arf, Sf = _to_frame(F, v), _to_frame(F, vr), _to_frame(F, ar), _to_frame(F, ch.S)
    vxvr = motion_cross(vf, vrf)
    Y = np.empty((Mn, n, N_INERTIAL_PARAMETERS))
    for k, I in enumerate(_basis_inertias(Mn)):
        f = ref_force(I, vf, vrf, arf, vxvr)
        Y[:, :, k] = np.einsum("nja,na->nj", Sf, f)
    return Y.reshape(*lead, n, N_INERTIAL_PARAMETERS)
