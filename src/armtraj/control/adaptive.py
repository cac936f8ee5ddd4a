"""Adaptive control in the manner of Slotine and Li, estimating the payload online.

J.-J. E. Slotine and W. Li, "On the adaptive control of robot manipulators", Int. J. Robotics
Research 6(3), 1987. With ``q̃ = q − q_ref`` (note the sign: the error of the measured motion)::

    q̇_r = qd_ref − Λ q̃           q̈_r = qdd_ref − Λ q̃̇          s = qd − q̇_r = q̃̇ + Λ q̃
    τ   = M̂₀(q) q̈_r + Ĉ₀(q, qd) q̇_r + ĝ₀(q) + f̂₀(qd_ref) + Y(q, qd, q̇_r, q̈_r) π̂ − K_D s
    π̂̇  = −Γ Yᵀ s

``M̂₀, Ĉ₀, ĝ₀, f̂₀`` are the nominal arm without its payload; the payload's 10 inertial
parameters ``π = [m, m cx, m cy, m cz, Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` (about the flange origin,
flange axes) are estimated, starting from the nominal robot's payload (zero if it has none).
``Y π = M_p q̈_r + C_p(q, qd) q̇_r + g_p`` is the payload regressor in Slotine-Li form
(:func:`armtraj.robot.dynamics.payload_regressor` with ``qd_ref``); with the Christoffel ``C``
the function ``V = ½ sᵀ M s + ½ π̃ᵀ Γ⁻¹ π̃`` has ``V̇ = −sᵀ K_D s`` for an exact arm model, so
``s → 0`` and with it ``q̃ → 0``.

The update is explicit Euler over the servo period. Anti-windup: the estimate is frozen on any
tick where the torque saturates (the adaptation is integral action). The mass estimate is
projected onto ``m ≥ 0`` (the projection of a diagonal-Γ gradient law onto a half-space keeps
``V̇ ≤ 0``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numba
import numpy as np

from armtraj._kernel_cache import depends_on
from armtraj._typing import ArrayLike, FloatArray
from armtraj.control import _kernels, base
from armtraj.control._kernels import (
    NominalModel,
    slotine_li_feedforward,
    slotine_li_reference,
)
from armtraj.control.base import (
    Controller,
    ControllerState,
    ReferencePoint,
    check_gain,
    saturate_inplace,
)
from armtraj.control.tuning import DEFAULT_BANDWIDTH_HZ, joint_inertia, natural_frequency
from armtraj.errors import ArmtrajError
from armtraj.robot import _dynamics_nb
from armtraj.robot.dynamics import inertia_parameters
from armtraj.robot.model import Payload, Robot

__all__ = [
    "DEFAULT_ADAPTATION_GAIN",
    "AdaptiveController",
    "AdaptiveState",
    "payload_from_parameters",
]

#: Default adaptation gains Γ (diagonal) for ``[m, m c (3), I (6)]``; the units follow from
#: ``π̂̇ = −Γ Yᵀ s`` (the mass column of Y is of order 5 N·m/kg on the PUMA 560's shoulder and
#: elbow). With them, a 2.5 kg load attached to the PUMA 560 at rest (feedback at 10-25 Hz) is
#: estimated at 1.8-2.0 kg after 20 ms, overshoots to about 4 kg at 50 ms and settles to
#: 2.5-2.6 kg within 0.2-0.4 s.
DEFAULT_ADAPTATION_GAIN: tuple[float, float, float] = (2000.0, 50.0, 2.0)


# Cached on disk, renewed when a file whose kernels it calls changes (depends_on below).
@numba.njit(cache=True)
def _adaptive_kernel(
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
    lam: FloatArray,
    kd: FloatArray,
    gamma: FloatArray,
    friction: bool,
    limit: FloatArray,
    dt: float,
    pi_hat: FloatArray,
    saturated: np.ndarray,
) -> FloatArray:
    n = q.shape[0]
    v = np.empty(n)
    a = np.empty(n)
    s = np.empty(n)
    slotine_li_reference(q, qd, qr, qdr, qddr, lam, v, a, s)
    tau = slotine_li_feedforward((C, jp, S, P, drv, g0), q, qd, v, a)
    Y = _dynamics_nb.payload_regressor(C, jp, S, g0, q, qd, a, v, np.bool_(True))
    f = _dynamics_nb.friction(drv, qdr)
    for i in range(n):
        t = tau[i] - kd[i] * s[i]
        if friction:
            t += f[i]
        for k in range(10):
            t += Y[i, k] * pi_hat[k]
        tau[i] = t
    any_sat = saturate_inplace(tau, limit, saturated)
    if dt > 0.0 and not any_sat:
        for k in range(10):
            g = 0.0
            for i in range(n):
                g += Y[i, k] * s[i]
            pi_hat[k] -= dt * gamma[k] * g
        if pi_hat[0] < 0.0:
            pi_hat[0] = 0.0
    return tau


depends_on(_adaptive_kernel, _dynamics_nb, _kernels, base)


def payload_from_parameters(pi: ArrayLike) -> Payload:
    """A :class:`Payload` from its 10 inertial parameters (inverse of ``inertia_parameters``).

    Args:
        pi: ``(10,)`` ``[m, m cx, m cy, m cz, Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` about the flange
            origin.

    Raises:
        ArmtrajError: ``m <= 0`` or the inertia about the centre of mass is not positive
            semi-definite (the estimate is not a physical body).
    """
    p = np.asarray(pi, dtype=float)
    if p.shape != (10,) or not np.all(np.isfinite(p)):
        raise ArmtrajError(f"payload parameters must be a finite (10,) vector, got {p.shape}")
    m = float(p[0])
    if m <= 0:
        raise ArmtrajError(f"payload mass estimate {m} kg must be > 0", field="mass", value=m)
    c = p[1:4] / m
    J = np.array([[p[4], p[7], p[9]], [p[7], p[5], p[8]], [p[9], p[8], p[6]]])
    Ic = J - m * (float(c @ c) * np.eye(3) - np.outer(c, c))
    return Payload(mass=m, com=c, inertia=0.5 * (Ic + Ic.T))


@dataclass
class AdaptiveState(ControllerState):
    """State of :class:`AdaptiveController`.

    Attributes:
        pi_hat: ``(10,)`` current payload parameter estimate.
    """

    pi_hat: FloatArray


class AdaptiveController(Controller):
    """Slotine-Li adaptive control with an online estimate of the payload's 10 parameters.

    Args:
        robot: The nominal model. Its payload (if any) is the initial estimate; the arm without
            it is the fixed part of the model.
        lam: Λ, 1/s, scalar or ``(dof,)``. Default ``ω``.
        kd: K_D, N·m·s/rad. Default ``ω J`` (J the diagonal of M̂ at ``q_tune``); with
            ``Λ = ω`` an exact model gives the error dynamics ``ë + 2ω ė + ω² e = 0``.
        gamma: Γ: a scalar, ``(3,)`` (for mass, first moments, inertias) or ``(10,)``
            (default :data:`DEFAULT_ADAPTATION_GAIN`).
        pi0: ``(10,)`` initial estimate (default from ``robot.payload``).
        bandwidth_hz: ``ω = 2π·bandwidth_hz`` for the default gains (default 10 Hz).
        q_tune: ``(dof,)`` configuration for the default ``kd``, rad.
        compensate_friction: Add the nominal friction at the reference velocity.
        torque_limit: Saturation, N·m (default ``robot.torque_limit``).

    Raises:
        ArmtrajError: A gain is negative or not finite, or has the wrong shape.
    """

    name = "adaptive"

    def __init__(
        self,
        robot: Robot,
        lam: ArrayLike | None = None,
        kd: ArrayLike | None = None,
        gamma: ArrayLike = DEFAULT_ADAPTATION_GAIN,
        *,
        pi0: ArrayLike | None = None,
        bandwidth_hz: float = DEFAULT_BANDWIDTH_HZ,
        q_tune: ArrayLike | None = None,
        compensate_friction: bool = True,
        torque_limit: ArrayLike | None = None,
    ) -> None:
        self.arm = robot.with_payload(None)
        w = natural_frequency(bandwidth_hz)
        self.lam = check_gain(w if lam is None else lam, robot.dof, "lam")
        kd_value = w * joint_inertia(robot, q_tune) if kd is None else kd
        self.kd = check_gain(kd_value, robot.dof, "kd")
        g = np.asarray(gamma, dtype=float)
        if g.ndim == 0:
            g = np.full(10, float(g))
        elif g.shape == (3,):
            g = np.concatenate([g[:1], np.full(3, g[1]), np.full(6, g[2])])
        self.gamma = check_gain(g, 10, "gamma")
        p0 = inertia_parameters(robot.payload) if pi0 is None else np.asarray(pi0, dtype=float)
        if p0.shape != (10,) or not np.all(np.isfinite(p0)):
            raise ArmtrajError(f"pi0 must be a finite (10,) vector, got shape {p0.shape}",
                               field="pi0")  # fmt: skip
        self.pi0 = p0.copy()
        self.pi0.setflags(write=False)
        self.compensate_friction = bool(compensate_friction)
        super().__init__(robot, torque_limit)
        self.model = NominalModel(self.arm)
        self._kernel: Any = _adaptive_kernel  # a Numba dispatcher (typed loosely for mypy)

    def gains(self) -> dict[str, Any]:
        """The gains: ``lambda_per_s``, ``kd_nm_s_per_rad``, ``gamma`` (10,), ``pi0``."""
        return {
            "lambda_per_s": self.lam,
            "kd_nm_s_per_rad": self.kd,
            "gamma": self.gamma,
            "pi0": np.asarray(self.pi0),
            "compensate_friction": self.compensate_friction,
        }

    def state_summary(self, state: AdaptiveState) -> dict[str, Any]:
        """The final estimate: ``pi_hat`` (10,) and ``payload_mass_kg``."""
        return {"pi_hat": state.pi_hat.tolist(), "payload_mass_kg": float(state.pi_hat[0])}

    def _new_state(self, q0: FloatArray, qd0: FloatArray) -> AdaptiveState:
        return AdaptiveState.fresh(self.robot.dof, self.pi0.copy())

    def _torque(
        self, dt: float, q: FloatArray, qd: FloatArray, ref: ReferencePoint, state: AdaptiveState
    ) -> FloatArray:
        return self._kernel(*self.model.arrays, q, qd, ref.q, ref.qd, ref.qdd, self.lam, self.kd,
                            self.gamma, self.compensate_friction, self.torque_limit, dt,
                            state.pi_hat, state.saturated)  # fmt: skip
