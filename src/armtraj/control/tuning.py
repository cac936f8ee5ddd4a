"""Gains from a desired closed-loop bandwidth.

Each joint is treated as a rigid inertia ``J_i`` (the diagonal of the nominal mass matrix
``M(q)`` at a reference configuration, armature included) and the closed-loop poles are placed
at the natural frequency ``ω = 2π · bandwidth_hz``:

- PD (torque units, N·m/rad and N·m·s/rad): ``J s² + Kd s + Kp`` has poles
  ``s² + 2ζω s + ω²``, so ``Kp = J ω²`` and ``Kd = 2ζ J ω``.
- PD in acceleration units (for computed torque, where the inverse dynamics supplies ``M``):
  ``Kp = ω²`` (1/s²) and ``Kd = 2ζω`` (1/s).
- PID: ``J s³ + Kd s² + Kp s + Ki`` with poles at ``(s + ω)(s² + 2ζω s + ω²)``, so
  ``Kd = (2ζ + 1) J ω``, ``Kp = (2ζ + 1) J ω²``, ``Ki = J ω³``.

``bandwidth_hz`` is this natural frequency of the closed-loop poles, not a −3 dB point (which
depends on where the reference enters: for ζ = 1 it is 0.644 ω for ``ω²/(s + ω)²`` and 2.48 ω
for the PD loop's ``(2ωs + ω²)/(s + ω)²``).

At the same ω the two loops are not equally aggressive: the open-loop gain
``L(s) = (Kd s + Kp) / (J s²)`` of the PD loop crosses 1 at ``2.058 ω`` (ζ = 1), that of the
PID loop ``(Kd s² + Kp s + Ki) / (J s³)`` at ``3.06 ω``. The crossover frequency is what a real
arm's structural resonances and servo delays limit, so to compare an independent-joint PID with
the model-based controllers (whose feedback is a PD at ω) on equal terms, tune the PID at
:func:`equivalent_pid_bandwidth` of the PD's bandwidth: both loops then cross over at the same
frequency.
"""

from __future__ import annotations

import enum
import logging
import math
from typing import NamedTuple

import numpy as np

from armtraj._typing import ArrayLike, FloatArray
from armtraj.errors import ArmtrajError
from armtraj.robot.model import Robot

_log = logging.getLogger(__name__)

__all__ = [
    "DEFAULT_BANDWIDTH_HZ",
    "GainUnits",
    "PDGains",
    "PIDGains",
    "crossover_ratio",
    "equivalent_pid_bandwidth",
    "joint_inertia",
    "natural_frequency",
    "tune_configuration",
    "tune_pd",
    "tune_pid",
]

#: Default closed-loop natural frequency of every controller's feedback part, Hz. At a 1 kHz
#: servo rate it leaves a factor of 100 to the sampling frequency (the delay of one period costs
#: 2π·10·1.5e-3 rad ≈ 5° of phase at the crossover).
DEFAULT_BANDWIDTH_HZ: float = 10.0


class GainUnits(enum.Enum):
    """Units of PD gains."""

    #: N·m/rad and N·m·s/rad (independent-joint PD/PID, PD + gravity).
    TORQUE = "torque"
    #: 1/s² and 1/s (computed torque: the gains multiply M(q)).
    ACCELERATION = "acceleration"


class PDGains(NamedTuple):
    """Proportional and derivative gains, each ``(dof,)``; units per :class:`GainUnits`."""

    kp: FloatArray
    kd: FloatArray


class PIDGains(NamedTuple):
    """PID gains, each ``(dof,)``: N·m/rad, N·m/(rad·s) and N·m·s/rad."""

    kp: FloatArray
    ki: FloatArray
    kd: FloatArray


def tune_configuration(robot: Robot, q: ArrayLike | None = None) -> FloatArray:
    """The configuration the gains are tuned at: ``q`` or, by default, zero clipped to limits.

    Args:
        robot: The nominal robot model.
        q: ``(dof,)`` joint positions, rad, or ``None``.

    Returns:
        ``(dof,)`` joint positions, rad.
    """
    if q is None:
        lo = np.where(np.isfinite(robot.q_lower), robot.q_lower, -np.inf)
        hi = np.where(np.isfinite(robot.q_upper), robot.q_upper, np.inf)
        return np.clip(np.zeros(robot.dof), lo, hi)
    qa = robot.check_q(q, "q_tune")
    if qa.shape != (robot.dof,):
        raise ArmtrajError(f"q_tune must have shape ({robot.dof},), got {qa.shape}", field="q")
    return np.array(qa, dtype=float)


def joint_inertia(robot: Robot, q: ArrayLike | None = None) -> FloatArray:
    """The diagonal of the nominal mass matrix at the tuning configuration, ``(dof,)`` kg·m².

    Args:
        robot: The nominal robot model.
        q: ``(dof,)`` configuration, rad (default :func:`tune_configuration`).

    Raises:
        ArmtrajError: A diagonal entry is not positive (a joint without inertia cannot be
            tuned from a bandwidth).
    """
    qt = tune_configuration(robot, q)
    J = np.diagonal(robot.mass_matrix(qt)).copy()
    for i, v in enumerate(J):
        if not v > 0:
            raise ArmtrajError(
                f"joint {i + 1}: mass-matrix diagonal {v} kg·m² at q = {qt.tolist()} must be > 0 "
                "to tune gains from a bandwidth",
                joint=i + 1,
                value=float(v),
            )
    return J


def natural_frequency(bandwidth_hz: float, damping: float = 1.0) -> float:
    """``ω = 2π·bandwidth_hz``, rad/s, after checking both arguments are finite and > 0.

    Raises:
        ArmtrajError: ``bandwidth_hz`` or ``damping`` is not finite and > 0.
    """
    if not (math.isfinite(bandwidth_hz) and bandwidth_hz > 0):
        raise ArmtrajError(
            f"bandwidth_hz must be finite and > 0, got {bandwidth_hz}",
            field="bandwidth_hz",
            value=bandwidth_hz,
        )
    if not (math.isfinite(damping) and damping > 0):
        raise ArmtrajError(
            f"damping must be finite and > 0, got {damping}", field="damping", value=damping
        )
    return 2.0 * math.pi * bandwidth_hz


def _ro(a: FloatArray) -> FloatArray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def tune_pd(
    robot: Robot,
    bandwidth_hz: float = DEFAULT_BANDWIDTH_HZ,
    damping: float = 1.0,
    *,
    q: ArrayLike | None = None,
    units: GainUnits = GainUnits.TORQUE,
) -> PDGains:
    """PD gains that place each joint's closed-loop poles at ``2π·bandwidth_hz``.

    Args:
        robot: The nominal robot model.
        bandwidth_hz: Closed-loop natural frequency, Hz.
        damping: Damping ratio ζ.
        q: ``(dof,)`` tuning configuration, rad (default zero clipped to the limits).
        units: Torque units (``Kp = J ω²``, ``Kd = 2ζJω``) or acceleration units (``ω²``, ``2ζω``).

    Returns:
        The gains, each ``(dof,)``.

    Raises:
        ArmtrajError: Non-positive bandwidth or damping, or a joint without inertia.
    """
    w = natural_frequency(bandwidth_hz, damping)
    if units is GainUnits.ACCELERATION:
        J = np.ones(robot.dof)
    else:
        J = joint_inertia(robot, q)
    _log.debug("tune_pd: %s at %.4g Hz (omega %.4g rad/s, zeta %g), J %s, units %s", robot.name,
               bandwidth_hz, w, damping, np.round(J, 6).tolist(), units.value)  # fmt: skip
    return PDGains(_ro(J * w * w), _ro(2.0 * damping * J * w))


def tune_pid(
    robot: Robot,
    bandwidth_hz: float = DEFAULT_BANDWIDTH_HZ,
    damping: float = 1.0,
    *,
    q: ArrayLike | None = None,
) -> PIDGains:
    """Independent-joint PID gains with poles at ``(s + ω)(s² + 2ζωs + ω²)``, ``ω = 2π·f``.

    Args:
        robot: The nominal robot model.
        bandwidth_hz: Closed-loop natural frequency, Hz.
        damping: Damping ratio ζ of the complex pole pair.
        q: ``(dof,)`` tuning configuration, rad (default zero clipped to the limits).

    Returns:
        ``PIDGains(kp, ki, kd)`` in N·m/rad, N·m/(rad·s), N·m·s/rad, each ``(dof,)``.

    Raises:
        ArmtrajError: Non-positive bandwidth or damping, or a joint without inertia.
    """
    w = natural_frequency(bandwidth_hz, damping)
    J = joint_inertia(robot, q)
    c = 2.0 * damping + 1.0
    _log.debug("tune_pid: %s at %.4g Hz (omega %.4g rad/s, zeta %g), joint inertias %s",
               robot.name, bandwidth_hz, w, damping, np.round(J, 6).tolist())  # fmt: skip
    return PIDGains(_ro(c * J * w * w), _ro(J * w**3), _ro(c * J * w))


def crossover_ratio(kind: str, damping: float = 1.0) -> float:
    """Open-loop crossover frequency over the natural frequency ω of the tuned loop.

    Args:
        kind: ``"pd"`` (``L = (2ζω s + ω²)/s²``) or ``"pid"``
            (``L = ((2ζ+1)ω s² + (2ζ+1)ω² s + ω³)/s³``).
        damping: ζ.

    Returns:
        ``ω_c / ω`` (2.058 for the PD and 3.06 for the PID at ζ = 1).

    Raises:
        ArmtrajError: Unknown kind or invalid damping.
    """
    natural_frequency(1.0, damping)
    z = damping
    if kind == "pd":
        # |L(ju)|^2 = 1 with ω = 1: 4ζ²u² + 1 = u⁴
        poly = [1.0, 0.0, -4.0 * z * z, 0.0, -1.0]
    elif kind == "pid":
        # (1 − c u²)² + c² u² = u⁶ with c = 2ζ + 1
        c = 2.0 * z + 1.0
        poly = [1.0, 0.0, -c * c, 0.0, 2.0 * c - c * c, 0.0, -1.0]
    else:
        raise ArmtrajError(f"crossover_ratio: kind must be 'pd' or 'pid', got {kind!r}",
                           field="kind", value=kind)  # fmt: skip
    roots = np.roots(poly)
    real = roots[(np.abs(roots.imag) < 1e-9) & (roots.real > 0)].real
    return float(real.max())


def equivalent_pid_bandwidth(bandwidth_hz: float, damping: float = 1.0) -> float:
    """The PID natural frequency (Hz) whose loop crosses over where a PD at ``bandwidth_hz`` does.

    Args:
        bandwidth_hz: The PD loop's natural frequency, Hz.
        damping: ζ of both loops.

    Returns:
        ``bandwidth_hz · crossover_ratio("pd") / crossover_ratio("pid")`` (0.673·f at ζ = 1).
    """
    natural_frequency(bandwidth_hz, damping)
    return bandwidth_hz * crossover_ratio("pd", damping) / crossover_ratio("pid", damping)
