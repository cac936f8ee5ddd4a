"""Computed torque: nominal-model inverse dynamics with PD on the error.

With ``e = q_ref - q`` and ``ė = qd_ref - qd``::

    a = qdd_ref + Kp e + Kd ė                                   (rad/s²)
    τ = M̂(q) a + Ĉ(q, qd) qd + ĝ(q) + f̂(v)                      (N·m)
      = ID̂(q, qd, a)  with the friction term f̂ evaluated at v = qd_ref (default) or qd

clipped to ``±τ_max``. If the model were exact, the error would obey ``ë + Kd ė + Kp e = 0``
whatever the configuration, so the gains are in acceleration units; with ``Kp = ω²`` and
``Kd = 2ζω`` every joint has the closed-loop natural frequency ω. A model error ``Δτ`` (unknown
payload, friction, an external force) enters as the disturbance ``M̂⁻¹ Δτ``, giving a steady
error of about ``M̂⁻¹Δτ / Kp``.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np

from armtraj._kernel_cache import depends_on
from armtraj._typing import ArrayLike, FloatArray
from armtraj.control import _kernels, base
from armtraj.control._kernels import (
    FrictionCompensation,
    NominalModel,
    pd_acceleration,
)
from armtraj.control.base import Controller, ReferencePoint, resolve_gains, saturate_inplace
from armtraj.control.tuning import DEFAULT_BANDWIDTH_HZ, GainUnits, tune_pd
from armtraj.robot import _dynamics_nb
from armtraj.robot.model import Robot

__all__ = ["ComputedTorqueController", "computed_torque_reference"]


# Cached on disk, renewed when a file whose kernels it calls changes (depends_on below).
@numba.njit(cache=True)
def _ct_kernel(
    C: FloatArray,
    jp: FloatArray,
    S: FloatArray,
    P: FloatArray,
    drv: FloatArray,
    g0: FloatArray,
    q: FloatArray,
    qd: FloatArray,
    qr: FloatArray,
    qdr: FloatArray,
    qddr: FloatArray,
    kp: FloatArray,
    kd: FloatArray,
    mode: int,
    limit: FloatArray,
    saturated: np.ndarray,
) -> FloatArray:
    a = np.empty(q.shape[0])
    pd_acceleration(q, qd, qr, qdr, qddr, kp, kd, a)
    tau = _dynamics_nb.inverse_dynamics(C, jp, S, P, drv, g0, q, qd, a, np.bool_(True), mode == 0)
    if mode == 1:
        tau += _dynamics_nb.friction(drv, qdr)
    saturate_inplace(tau, limit, saturated)
    return tau


depends_on(_ct_kernel, _dynamics_nb, _kernels, base)


_MODES = {FrictionCompensation.MEASURED: 0, FrictionCompensation.REFERENCE: 1,
          FrictionCompensation.NONE: 2}  # fmt: skip


def computed_torque_reference(
    model: NominalModel,
    q: FloatArray,
    qd: FloatArray,
    ref: ReferencePoint,
    kp: FloatArray,
    kd: FloatArray,
    friction: FrictionCompensation,
    limit: FloatArray,
) -> FloatArray:
    """The computed-torque law with the NumPy dynamics (the compiled kernel is tested on it).

    Args:
        model: The nominal model.
        q: ``(dof,)`` measured positions, rad.
        qd: ``(dof,)`` measured velocities, rad/s.
        ref: The reference for the tick.
        kp: ``(dof,)`` 1/s².
        kd: ``(dof,)`` 1/s.
        friction: Where the friction is evaluated.
        limit: ``(dof,)`` torque limits, N·m.

    Returns:
        ``(dof,)`` torque, N·m.
    """
    from armtraj.robot import dynamics

    a = ref.qdd + kp * (ref.q - q) + kd * (ref.qd - qd)
    tau = dynamics.inverse_dynamics(model.robot, q, qd, a, friction=False)
    if friction is FrictionCompensation.MEASURED:
        tau = tau + dynamics.friction_torque(model.robot, qd)
    elif friction is FrictionCompensation.REFERENCE:
        tau = tau + dynamics.friction_torque(model.robot, ref.qd)
    return np.clip(tau, -limit, limit)


class ComputedTorqueController(Controller):
    """Inverse dynamics of the nominal model plus PD on the tracking error.

    Args:
        robot: The nominal model (what the controller believes; the plant may differ).
        kp: Proportional gain, 1/s², scalar or ``(dof,)``. Default ``ω²``.
        kd: Derivative gain, 1/s. Default ``2ζω``.
        bandwidth_hz: ``ω = 2π·bandwidth_hz`` for the default gains (default 10 Hz).
        damping: ζ for the default gains (default 1, critically damped).
        friction: Where the nominal friction is evaluated (default at the reference velocity).
        torque_limit: Saturation, N·m (default ``robot.torque_limit``).

    Raises:
        ArmtrajError: A gain is negative or not finite, or has the wrong shape.
    """

    name = "computed_torque"

    def __init__(
        self,
        robot: Robot,
        kp: ArrayLike | None = None,
        kd: ArrayLike | None = None,
        *,
        bandwidth_hz: float = DEFAULT_BANDWIDTH_HZ,
        damping: float = 1.0,
        friction: FrictionCompensation = FrictionCompensation.REFERENCE,
        torque_limit: ArrayLike | None = None,
    ) -> None:
        self.kp, self.kd = resolve_gains(
            robot.dof,
            {"kp": kp, "kd": kd},
            lambda: tune_pd(robot, bandwidth_hz, damping, units=GainUnits.ACCELERATION),
        )
        super().__init__(robot, torque_limit)
        self.friction = friction
        self.model = NominalModel(robot)
        self._kernel: Any = _ct_kernel  # a Numba dispatcher (typed loosely for mypy)
        self._mode = _MODES[friction]

    def gains(self) -> dict[str, Any]:
        """The gains: ``kp_per_s2``, ``kd_per_s`` and the friction compensation."""
        return {"kp_per_s2": self.kp, "kd_per_s": self.kd, "friction": self.friction.value}

    def _torque(
        self, dt: float, q: FloatArray, qd: FloatArray, ref: ReferencePoint, state: Any
    ) -> FloatArray:
        return self._kernel(*self.model.arrays, q, qd, ref.q, ref.qd, ref.qdd, self.kp, self.kd,
                            self._mode, self.torque_limit, state.saturated)  # fmt: skip
