"""Numba-compiled dynamics of one robot (:class:`CompiledDynamics`), for control loops.

The kernels are in :mod:`armtraj.robot._dynamics_nb`; the tests compare them with the reference
implementation (:mod:`armtraj.robot.dynamics.reference`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from armtraj._typing import ArrayLike, FloatArray
from armtraj.errors import ArmtrajError
from armtraj.robot.dynamics.reference import drive_arrays
from armtraj.robot.dynamics.regressor import inertia_parameters
from armtraj.robot.model import JointKind

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.robot.model import Robot

__all__ = ["CompiledDynamics"]


# ---------------------------------------------------------------------------- compiled
def _as_state(x: ArrayLike, n: int, name: str) -> FloatArray:
    arr = np.ascontiguousarray(x, dtype=np.float64)
    if arr.shape != (n,):
        raise ArmtrajError(f"{name} must have shape ({n},), got {arr.shape}", field=name)
    return arr


def _as_batch(x: ArrayLike, n: int, name: str) -> FloatArray:
    arr = np.ascontiguousarray(x, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != n:
        raise ArmtrajError(f"{name} must have shape (N, {n}), got {arr.shape}", field=name)
    return arr


class CompiledDynamics:
    """Numba-compiled dynamics of one robot, for one state at a time (control loops).

    The kernels (:mod:`armtraj.robot._dynamics_nb`) use the link-frame RNEA and CRBA; they
    include the payload the robot carries when this object is built, the armature and (where
    stated) the friction, exactly as the NumPy functions of this module. Single-state methods
    take 1-D ``(dof,)`` arrays; they check only the shape (the hot path stays cheap), so pass
    finite values.

    Args:
        robot: The robot model (with its payload, if any).

    Attributes:
        robot: The model the kernels were built from.
        dof: Number of joints.
    """

    def __init__(self, robot: Robot) -> None:
        from armtraj.robot import _dynamics_nb as nb

        self._nb = nb
        self.robot = robot
        n = self.dof = robot.dof
        ch = robot.chain
        self._C = np.ascontiguousarray(np.stack((ch.C0, ch.C1, ch.C2)))
        self._jp = np.ascontiguousarray(np.stack((ch.revolute.astype(float), ch.offsets), axis=1))
        S = np.zeros((n, 6))
        for i, j in enumerate(robot.joints):
            Rp, pp = np.asarray(j.T_post)[:3, :3], np.asarray(j.T_post)[:3, 3]
            z = Rp.T @ np.asarray(j.axis)
            if j.kind is JointKind.REVOLUTE:
                S[i, :3] = z
                S[i, 3:] = np.cross(-Rp.T @ pp, z)
            else:
                S[i, 3:] = z
        self._S = S
        P = np.array([inertia_parameters(link) for link in robot.links])
        P[-1] += inertia_parameters(robot.payload)
        self._P = np.ascontiguousarray(P)
        arm, damp, cp, cn = drive_arrays(robot)
        self._drv = np.ascontiguousarray(np.stack((arm, damp, cp, cn), axis=1))
        self._g0 = np.ascontiguousarray(np.asarray(robot.base)[:3, :3].T @ robot.gravity)
        self._zero = np.zeros(n)
        self._arrays = (self._C, self._jp, self._S, self._P, self._drv, self._g0)

    def inverse_dynamics(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        *,
        gravity: bool = True,
        friction: bool = True,
    ) -> FloatArray:
        """Joint torques, ``(dof,)`` N·m; see :func:`inverse_dynamics`."""
        n = self.dof
        qa, qda, qdda = _as_state(q, n, "q"), _as_state(qd, n, "qd"), _as_state(qdd, n, "qdd")
        return self._nb.inverse_dynamics(*self._arrays, qa, qda, qdda, gravity, friction)

    def inverse_dynamics_batch(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        *,
        gravity: bool = True,
        friction: bool = True,
    ) -> FloatArray:
        """Joint torques for ``(N, dof)`` states, ``(N, dof)`` N·m."""
        n = self.dof
        qa, qda, qdda = _as_batch(q, n, "q"), _as_batch(qd, n, "qd"), _as_batch(qdd, n, "qdd")
        if not qa.shape == qda.shape == qdda.shape:
            raise ArmtrajError(
                f"q, qd, qdd shapes differ: {qa.shape}, {qda.shape}, {qdda.shape}", field="shape"
            )
        return self._nb.inverse_dynamics_batch(*self._arrays, qa, qda, qdda, gravity, friction)

    def mass_matrix(self, q: ArrayLike) -> FloatArray:
        """Mass matrix with armature, ``(dof, dof)`` kg·m²; see :func:`mass_matrix`."""
        return self._nb.mass_matrix(
            self._C, self._jp, self._S, self._P, self._drv, _as_state(q, self.dof, "q")
        )

    def gravity(self, q: ArrayLike) -> FloatArray:
        """Gravity torque ``g(q)``, ``(dof,)`` N·m."""
        z = self._zero
        return self._nb.rnea(
            self._C, self._jp, self._S, self._P, self._g0, _as_state(q, self.dof, "q"), z, z, True
        )

    def coriolis_vector(self, q: ArrayLike, qd: ArrayLike) -> FloatArray:
        """Coriolis and centripetal torque ``C(q, qd) qd``, ``(dof,)`` N·m."""
        n = self.dof
        return self._nb.rnea(
            self._C, self._jp, self._S, self._P, self._g0,
            _as_state(q, n, "q"), _as_state(qd, n, "qd"), self._zero, False,
        )  # fmt: skip

    def slotine_li(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qd_ref: ArrayLike,
        qdd_ref: ArrayLike,
        *,
        gravity: bool = True,
    ) -> FloatArray:
        """``M(q) qdd_ref + C(q, qd) qd_ref + g(q)``, ``(dof,)`` N·m, in one pass.

        The feed-forward of Slotine and Li's adaptive law with the Christoffel ``C`` (see
        :func:`slotine_li_torque`); armature included, friction not.
        """
        n = self.dof
        qdd = _as_state(qdd_ref, n, "qdd_ref")
        tau = self._nb.rnea_ref(
            self._C, self._jp, self._S, self._P, self._g0, _as_state(q, n, "q"),
            _as_state(qd, n, "qd"), _as_state(qd_ref, n, "qd_ref"), qdd, gravity,
        )  # fmt: skip
        return tau + self._drv[:, 0] * qdd

    @property
    def kernel_arrays(
        self,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """The model arrays ``(C, jp, S, P, drv, g0)`` the Numba kernels take.

        See :mod:`armtraj.robot._dynamics_nb` for their layout; for callers that fuse a control
        law with the dynamics in their own compiled code. Read-only by convention.
        """
        return self._arrays

    def friction(self, qd: ArrayLike) -> FloatArray:
        """Viscous plus Coulomb friction torque, ``(dof,)`` N·m; see :func:`friction_torque`."""
        return self._nb.friction(self._drv, _as_state(qd, self.dof, "qd"))

    def payload_regressor(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        qd_ref: ArrayLike | None = None,
        *,
        gravity: bool = True,
    ) -> FloatArray:
        """Payload regressor ``(dof, 10)``; see :func:`payload_regressor` (same ``π``)."""
        n = self.dof
        qda = _as_state(qd, n, "qd")
        qra = qda if qd_ref is None else _as_state(qd_ref, n, "qd_ref")
        return self._nb.payload_regressor(
            self._C, self._jp, self._S, self._g0, _as_state(q, n, "q"), qda,
            _as_state(qdd, n, "qdd"), qra, gravity,
        )  # fmt: skip
