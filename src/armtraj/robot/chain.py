"""The kinematic chain of a robot as arrays: what the kinematics, IK and dynamics kernels read.

:class:`KinematicChain` is derived once from a :class:`~armtraj.robot.model.Robot` (its
``chain`` property) and never changes. Every array is read-only, float64 (bool for
``revolute``) and C-contiguous, so it can be handed to a compiled kernel as it is.

Joint ``i`` (0-based) moves as ``T_{i-1,i}(q_i) = C0[i] + sin θ · C1[i] + (1 - cos θ) · C2[i]``
with ``θ = q_i + offsets[i]`` (revolute), or ``T_{i-1,i}(q_i) = C0[i] + d · C1[i]`` with
``d = q_i + offsets[i]`` (prismatic),

and the tool pose is ``T_world_tool(q) = base · T_01(q_1) ⋯ T_{n-1,n}(q_n) · tool`` in the
base-reference (world) frame, the frame of :meth:`Robot.fk <armtraj.robot.model.Robot.fk>`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from armtraj._typing import FloatArray

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.robot.model import Joint

__all__ = ["KinematicChain"]


def _readonly(a: np.ndarray) -> np.ndarray:
    out = np.ascontiguousarray(a)
    out.setflags(write=False)
    return out


def _align_z(a: FloatArray) -> FloatArray:
    """A right-handed frame ``(4, 4)`` whose z axis is the unit vector ``a`` (3,).

    The identity for z itself, so that DH chains keep their sparse frames.
    """
    if a[0] == 0.0 and a[1] == 0.0 and a[2] == 1.0:
        return np.eye(4)
    t = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(t, a)
    x /= np.linalg.norm(x)
    M = np.eye(4)
    M[:3, 0], M[:3, 1], M[:3, 2] = x, np.cross(a, x), a
    return M


@dataclass(frozen=True, eq=False)
class KinematicChain:
    """The chain of a robot as read-only arrays (``dof`` joints).

    Attributes:
        C0: ``(dof, 4, 4)`` constant part of each joint transform (``T_pre · T_post``).
        C1: ``(dof, 4, 4)`` coefficient of ``sin θ`` (revolute) or of ``d`` (prismatic).
        C2: ``(dof, 4, 4)`` coefficient of ``1 - cos θ`` (revolute; zeros for prismatic).
        revolute: ``(dof,)`` bool, True for a revolute joint.
        offsets: ``(dof,)`` joint offsets added to q before the motion, rad or m.
        T_pre: ``(dof, 4, 4)`` fixed transform before each joint's motion.
        axes: ``(dof, 3)`` unit motion axes, in the frame after ``T_pre``.
        base: ``(4, 4)`` ``T_world_base``.
        tool: ``(4, 4)`` ``T_flange_tool``.
        z_frames: ``(dof + 1, 3, 4)`` the chain as fixed frames between motions about (or
            along) local z, top 3x4 blocks. With ``M_i`` a rotation taking z to ``axes[i]``,
            ``Motion(axis_i, θ) = M_i Motion(z, θ) M_iᵀ``, so ``T_world_tool(q) = F_0 Z(θ_1) F_1
            ⋯ Z(θ_n) F_n`` with ``F_0 = base T_pre_1 M_1``, ``F_i = M_iᵀ T_post_i T_pre_{i+1}
            M_{i+1}`` and ``F_n = M_nᵀ T_post_n tool``. In the running product ``F_0 Z ⋯
            F_{i-1}`` the z column is joint ``i``'s axis and the origin a point on it, in the
            world frame; each motion mixes only two columns (or shifts the origin),
            which is what the compiled tool kernels (:mod:`armtraj.robot._kinematics_nb`)
            exploit.
    """

    C0: FloatArray
    C1: FloatArray
    C2: FloatArray
    revolute: np.ndarray
    offsets: FloatArray
    T_pre: FloatArray
    axes: FloatArray
    base: FloatArray
    tool: FloatArray
    z_frames: FloatArray

    @property
    def dof(self) -> int:
        """Number of joints."""
        return int(self.offsets.shape[0])

    @classmethod
    def from_joints(
        cls, joints: Sequence[Joint], base: FloatArray, tool: FloatArray
    ) -> KinematicChain:
        """Build the arrays of ``joints`` between ``base`` (4, 4) and ``tool`` (4, 4)."""
        from armtraj.robot.model import JointKind

        C = np.array([j.coefficients() for j in joints])  # (dof, 3, 4, 4)
        C0, C1, C2 = (C[:, k] for k in range(3))
        revolute = np.array([j.kind is JointKind.REVOLUTE for j in joints])
        offsets = np.array([j.offset for j in joints], dtype=float)
        T_pre = np.array([np.asarray(j.T_pre) for j in joints])
        axes = np.array([np.asarray(j.axis) for j in joints])
        Ms = [_align_z(np.asarray(j.axis, dtype=float)) for j in joints]
        dof = len(joints)
        F = np.empty((dof + 1, 4, 4))
        left = np.asarray(base, dtype=float)
        for i, j in enumerate(joints):
            F[i] = left @ np.asarray(j.T_pre) @ Ms[i]
            left = Ms[i].T @ np.asarray(j.T_post)
        F[dof] = left @ np.asarray(tool)
        return cls(
            C0=_readonly(C0),
            C1=_readonly(C1),
            C2=_readonly(C2),
            revolute=_readonly(revolute),
            offsets=_readonly(offsets),
            T_pre=_readonly(T_pre),
            axes=_readonly(axes),
            base=_readonly(np.array(base, dtype=float)),
            tool=_readonly(np.array(tool, dtype=float)),
            z_frames=_readonly(F[:, :3, :]),
        )

    def joint_transforms(self, q: FloatArray) -> FloatArray:
        """Each joint's transform ``T_{i-1,i}``.

        Args:
            q: ``(N, dof)`` joint positions, rad or m.

        Returns:
            ``(N, dof, 4, 4)`` transforms (m).
        """
        th = q + self.offsets
        s = np.where(self.revolute, np.sin(th), th)
        c = np.where(self.revolute, 1.0 - np.cos(th), 0.0)
        return self.C0 + s[..., None, None] * self.C1 + c[..., None, None] * self.C2
