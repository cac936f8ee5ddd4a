"""Compiled per-tick arithmetic shared by the model-based controllers, and the nominal model.

The loops run over joints only (one state per call); the NumPy formulas they implement are
written out in each controller's docstring and re-derived independently in the tests.
"""

from __future__ import annotations

import enum

import numba
import numpy as np

from armtraj._kernel_cache import depends_on
from armtraj._typing import FloatArray
from armtraj.robot import _dynamics_nb
from armtraj.robot.model import Robot

__all__ = [
    "FrictionCompensation",
    "KernelArrays",
    "NominalModel",
    "pd_acceleration",
    "slotine_li_feedforward",
    "slotine_li_reference",
    "slotine_li_torque",
]


#: The model arrays ``(C, jp, S, P, drv, g0)`` of
#: :attr:`CompiledDynamics.kernel_arrays <armtraj.robot.dynamics.CompiledDynamics.kernel_arrays>`,
#: passed as one tuple to the compiled laws (layout in :mod:`armtraj.robot._dynamics_nb`).
KernelArrays = tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]


class FrictionCompensation(enum.Enum):
    """Which velocity the nominal friction model is evaluated at in the feed-forward."""

    #: At the reference velocity: smooth, no chattering of the Coulomb sign at rest (default).
    REFERENCE = "reference"
    #: At the measured velocity (exactly the model's inverse dynamics).
    MEASURED = "measured"
    #: Not compensated.
    NONE = "none"


@numba.njit(cache=True)
def pd_acceleration(
    q: FloatArray,
    qd: FloatArray,
    qr: FloatArray,
    qdr: FloatArray,
    qddr: FloatArray,
    kp: FloatArray,
    kd: FloatArray,
    out: FloatArray,
) -> None:
    """``out = qddr + kp (qr - q) + kd (qdr - qd)``, all ``(dof,)``."""
    for i in range(q.shape[0]):
        out[i] = qddr[i] + kp[i] * (qr[i] - q[i]) + kd[i] * (qdr[i] - qd[i])


@numba.njit(cache=True)
def slotine_li_reference(
    q: FloatArray,
    qd: FloatArray,
    qr: FloatArray,
    qdr: FloatArray,
    qddr: FloatArray,
    lam: FloatArray,
    v: FloatArray,
    a: FloatArray,
    s: FloatArray,
) -> None:
    """The reference motion and sliding variable of Slotine and Li, all ``(dof,)``.

    With ``q̃ = q − q_ref``: ``v = q̇_r = qd_ref − Λ q̃``, ``a = q̈_r = qdd_ref − Λ q̃̇`` and
    ``s = qd − q̇_r = q̃̇ + Λ q̃`` (rad/s, rad/s², rad/s), written into ``v``, ``a``, ``s``.
    """
    for i in range(q.shape[0]):
        v[i] = qdr[i] - lam[i] * (q[i] - qr[i])
        a[i] = qddr[i] - lam[i] * (qd[i] - qdr[i])
        s[i] = qd[i] - v[i]


# Cached on disk; it calls the dynamics kernels of armtraj.robot._dynamics_nb, so its cache is
# renewed when that file changes (depends_on below).
@numba.njit(cache=True)
def slotine_li_feedforward(
    arrays: KernelArrays,
    q: FloatArray,
    qd: FloatArray,
    v: FloatArray,
    a: FloatArray,
) -> FloatArray:
    """``M̂(q) a + Ĉ(q, qd) v + ĝ(q)``, ``(dof,)`` N·m, from the kernel arrays (no friction).

    ``arrays`` are the nominal model's :data:`KernelArrays`; see :func:`slotine_li_torque` for
    the formula.
    """
    C, jp, S, P, drv, g0 = arrays
    n = q.shape[0]
    zero = np.zeros(n)
    vp = np.empty(n)
    vm = np.empty(n)
    for i in range(n):
        vp[i] = qd[i] + v[i]
        vm[i] = qd[i] - v[i]
    tau = _dynamics_nb.inverse_dynamics(C, jp, S, P, drv, g0, q, zero, a, np.bool_(True),
                                        np.bool_(False))  # typed, not literals: one compile
    hp = _dynamics_nb.rnea(C, jp, S, P, g0, q, vp, zero, np.bool_(False))
    hm = _dynamics_nb.rnea(C, jp, S, P, g0, q, vm, zero, np.bool_(False))
    for i in range(n):
        tau[i] = tau[i] + 0.25 * (hp[i] - hm[i])
    return tau


depends_on(slotine_li_feedforward, _dynamics_nb)


class NominalModel:
    """The controller's nominal model, compiled for one state at a time.

    Args:
        robot: The nominal robot (whatever payload it carries is part of the model).

    Attributes:
        robot: The model.
        dynamics: :class:`armtraj.robot.dynamics.CompiledDynamics` of ``robot``.
        arrays: Its public ``kernel_arrays`` ``(C, jp, S, P, drv, g0)``, which a controller
            that fuses its law with the dynamics into one compiled call passes on.
    """

    def __init__(self, robot: Robot) -> None:
        from armtraj.robot.dynamics import CompiledDynamics

        self.robot = robot
        self.dynamics = CompiledDynamics(robot)
        self.arrays = self.dynamics.kernel_arrays


def slotine_li_torque(
    model: NominalModel,
    q: FloatArray,
    qd: FloatArray,
    v: FloatArray,
    a: FloatArray,
    v_friction: FloatArray | None,
) -> FloatArray:
    """``M̂(q) a + Ĉ(q, qd) v + ĝ(q) [+ f̂(v_friction)]``, the feed-forward of Slotine and Li.

    ``M̂ a + ĝ`` is the nominal inverse dynamics at zero velocity without friction, and
    the Christoffel-form ``Ĉ(q, qd) v`` follows from the quadratic velocity term
    ``h(x) = Ĉ(q, x) x`` by polarisation, because the Christoffel symbols are symmetric in their
    two velocity indices: ``Ĉ(q, qd) v = [h(qd + v) − h(qd − v)] / 4``.

    Args:
        model: The nominal model.
        q: ``(dof,)`` joint positions, rad.
        qd: ``(dof,)`` measured joint velocities, rad/s.
        v: ``(dof,)`` reference velocity ``q̇_r``, rad/s.
        a: ``(dof,)`` reference acceleration ``q̈_r``, rad/s².
        v_friction: ``(dof,)`` velocity the nominal friction is evaluated at, or ``None``.

    Returns:
        ``(dof,)`` torque, N·m (a new array).
    """
    tau = slotine_li_feedforward(model.arrays, q, qd, v, a)
    if v_friction is not None:
        tau += model.dynamics.friction(v_friction)
    return tau
