"""Classic time laws s(t): cubic, quintic and trapezoidal (LSPB), paper sections 3.1-3.2.1.

Every scaling here maps ``t`` in ``[0, duration]`` to ``s`` in ``[0, s_end]`` and is vectorised
over ``t``. On top of them:

* :class:`SynchronizedPTP`: a joint-space point-to-point move along the straight joint line in
  which every joint stays within its own velocity and acceleration limits and all joints start
  and stop together;
* :func:`cartesian_scaling`: the speed profile along a LIN or CIRC arc length with the Cartesian
  speed and acceleration, while the orientation change keeps to an angular speed and
  acceleration limit.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from armtraj._typing import ArrayLike, FloatArray
from armtraj.errors import ArmtrajError, UnlimitedMotionError
from armtraj.limits import unlimited_message
from armtraj.path.joint import JointLine
from armtraj.timing.base import ScalingSample, TimeScaling, positive
from armtraj.tolerances import ZERO_MOTION_TOL

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.limits import Limits
    from armtraj.path.cartesian import CartesianPath

__all__ = [
    "ArcAcceleration",
    "CubicScaling",
    "QuinticScaling",
    "SynchronizedPTP",
    "TimeLaw",
    "TrapezoidScaling",
    "cartesian_scaling",
    "fastest_scaling",
]


class ArcAcceleration(enum.Enum):
    """What the Cartesian acceleration limit bounds on a CIRC."""

    #: The norm of the whole tool acceleration, tangential and centripetal: the tangential
    #: acceleration is held to ``A / √2`` and the speed to ``sqrt(r A / √2)``, so that
    #: ``sqrt(s̈² + (ṡ² / r)²) <= A`` all along.
    TOTAL = "total"
    #: The tangential (path) acceleration ``s̈`` only, as in the paper; the centripetal part
    #: ``ṡ² / r`` comes on top.
    TANGENTIAL = "tangential"


class TimeLaw(enum.Enum):
    """Shape of a classic time law."""

    CUBIC = "cubic"  # eqs 9-11, zero end velocities
    QUINTIC = "quintic"  # zero end velocities and accelerations
    TRAPEZOID = "trapezoid"  # linear segment with parabolic blends, eqs 12-15


def _nonnegative(name: str, value: float, unit: str) -> float:
    v = float(value)
    if not math.isfinite(v) or v < 0:
        raise ArmtrajError(
            f"{name} must be finite and >= 0 {unit}, got {value}", field=name, value=value
        )
    return v


class _HoldEnds(TimeScaling):
    """Outside ``[0, duration]``: the end states held with ``s̈ = s⃛ = 0``.

    As :class:`TimeScaling` documents; inside, the law's own values (one-sided at the ends).
    """

    def evaluate(self, t: ArrayLike) -> ScalingSample:
        """Evaluate at times ``t`` (scalar or (N,)), s; returns (N,) arrays."""
        out = super().evaluate(t)
        ta = np.atleast_1d(np.asarray(t, dtype=float))
        outside = (ta < 0.0) | (ta > self.duration)
        if np.any(outside):
            out.sdd[outside] = 0.0
        return out


class _Polynomial(_HoldEnds):
    """``s(t) = Σ c_k t^k``; subclasses fill ``_c`` (ascending powers)."""

    _c: FloatArray
    breakpoints: tuple[float, ...] = ()
    #: The limits that bind, when built from limits (see :func:`cartesian_scaling`).
    limited_by: dict[str, str]

    def _evaluate(self, t: FloatArray) -> ScalingSample:
        c = self._c
        s = np.zeros_like(t)
        sd = np.zeros_like(t)
        sdd = np.zeros_like(t)
        sddd = np.zeros_like(t)
        for k in range(c.size - 1, -1, -1):  # Horner over the (few) coefficients
            sddd = sddd * t + 3.0 * sdd
            sdd = sdd * t + 2.0 * sd
            sd = sd * t + s
            s = s * t + c[k]
        return ScalingSample(s, sd, sdd, sddd)

    def _set_ends(
        self, name: str, s_end: float, duration: float, sd_start: float, sd_end: float
    ) -> tuple[float, float, float, float]:
        """Check and store the end conditions; returns ``(L, T, ṡ0, ṡ1)`` as floats.

        Raises:
            ArmtrajError: ``s_end`` or ``duration`` not finite and > 0, or an end velocity not
                finite and >= 0 (the field named ``"<name> <field>"``).
        """
        L = positive(f"{name} s_end", s_end, "(unit of s)")
        T = positive(f"{name} duration", duration, "s")
        v0 = _nonnegative(f"{name} sd_start", sd_start, "(unit of s)/s")
        v1 = _nonnegative(f"{name} sd_end", sd_end, "(unit of s)/s")
        self.s_end, self.duration = L, T
        self.sd_start, self.sd_end = v0, v1
        self.limited_by = {}
        return L, T, v0, v1

    def _check_monotone(self, name: str) -> None:
        # ṡ is a polynomial of degree <= 4: check its minimum on [0, T] at the roots of s̈.
        dc = np.polynomial.polynomial.polyder(self._c)
        ddc = np.polynomial.polynomial.polyder(dc)
        cand = [0.0, self.duration]
        if ddc.size and np.any(ddc != 0):
            for r in np.polynomial.polynomial.polyroots(ddc):
                if abs(r.imag) < 1e-12 and 0.0 < r.real < self.duration:
                    cand.append(float(r.real))
        sd = np.polynomial.polynomial.polyval(np.array(cand), dc)
        if np.min(sd) < -1e-12 * max(1.0, self.s_end / self.duration):
            k = int(np.argmin(sd))
            raise ArmtrajError(
                f"{name}: s(t) would run backwards (ṡ = {sd[k]:.6g} at t = {cand[k]:.6g} s); "
                f"end velocities too large for s_end = {self.s_end} in {self.duration} s",
                field="duration",
                value=self.duration,
            )


class CubicScaling(_Polynomial):
    """Cubic polynomial ``s(t) = a0 + a1 t + a2 t² + a3 t³`` (eq. 11).

    The four constraints are the end positions ``s(0) = 0``, ``s(T) = s_end`` (eq. 9) and the
    end velocities ``ṡ(0) = sd_start``, ``ṡ(T) = sd_end`` (eq. 10, read as velocities per the
    errata; zero by default), which give ``a0 = 0``, ``a1 = ṡ0``,
    ``a2 = (3 L - (2 ṡ0 + ṡ1) T) / T²``, ``a3 = ((ṡ0 + ṡ1) T - 2 L) / T³``.

    Args:
        s_end: Path length L (unit of s), > 0.
        duration: T, s, > 0.
        sd_start: ṡ(0), unit of s per second, >= 0.
        sd_end: ṡ(T), >= 0.

    Raises:
        ArmtrajError: Bad inputs, or end velocities so large that s(t) would run backwards.
    """

    def __init__(
        self, s_end: float, duration: float, *, sd_start: float = 0.0, sd_end: float = 0.0
    ) -> None:
        L, T, v0, v1 = self._set_ends("cubic", s_end, duration, sd_start, sd_end)
        self._c = np.array(
            [0.0, v0, (3.0 * L - (2.0 * v0 + v1) * T) / T**2, ((v0 + v1) * T - 2.0 * L) / T**3]
        )
        self._check_monotone("cubic")

    #: Peak ṡ of the rest-to-rest cubic is ``1.5 L / T`` (at T/2), peak |s̈| is ``6 L / T²``.
    PEAK_VELOCITY = 1.5
    PEAK_ACCELERATION = 6.0

    @classmethod
    def fastest(cls, s_end: float, v: float, a: float) -> CubicScaling:
        """The shortest rest-to-rest cubic with ``ṡ <= v`` and ``|s̈| <= a``.

        ``T = max(1.5 L / v, sqrt(6 L / a))``.
        """
        return cls(s_end, _fastest_duration(cls, s_end, v, a))


class QuinticScaling(_Polynomial):
    """Quintic polynomial with zero end accelerations (and given end velocities, zero default).

    Rest to rest it is ``s = L (10 τ³ - 15 τ⁴ + 6 τ⁵)``, ``τ = t / T``: peak ṡ ``15 L / (8 T)``
    at T/2 and peak ``|s̈| = 10 L / (√3 T²)`` at ``τ = 1/2 ∓ √3/6``.

    Args:
        s_end: Path length L, > 0.
        duration: T, s, > 0.
        sd_start: ṡ(0), >= 0.
        sd_end: ṡ(T), >= 0.

    Raises:
        ArmtrajError: Bad inputs, or end velocities so large that s(t) would run backwards.
    """

    PEAK_VELOCITY = 15.0 / 8.0
    PEAK_ACCELERATION = 10.0 / math.sqrt(3.0)

    def __init__(
        self, s_end: float, duration: float, *, sd_start: float = 0.0, sd_end: float = 0.0
    ) -> None:
        L, T, v0, v1 = self._set_ends("quintic", s_end, duration, sd_start, sd_end)
        # s = v0 t + c3 t³ + c4 t⁴ + c5 t⁵ with s(T) = L, ṡ(T) = v1, s̈(T) = 0.
        A = np.array(
            [[T**3, T**4, T**5], [3 * T**2, 4 * T**3, 5 * T**4], [6 * T, 12 * T**2, 20 * T**3]]
        )
        rhs = np.array([L - v0 * T, v1 - v0, 0.0])
        c3, c4, c5 = np.linalg.solve(A, rhs)
        self._c = np.array([0.0, v0, 0.0, c3, c4, c5])
        self._check_monotone("quintic")

    @classmethod
    def fastest(cls, s_end: float, v: float, a: float) -> QuinticScaling:
        """The shortest rest-to-rest quintic with ``ṡ <= v`` and ``|s̈| <= a``."""
        return cls(s_end, _fastest_duration(cls, s_end, v, a))


def _fastest_duration(
    cls: type[CubicScaling] | type[QuinticScaling], L: float, v: float, a: float
) -> float:
    L = positive(f"{cls.__name__} s_end", L, "(unit of s)")
    v = positive(f"{cls.__name__} speed limit", v, "(unit of s)/s", allow_inf=True)
    a = positive(f"{cls.__name__} acceleration limit", a, "(unit of s)/s^2", allow_inf=True)
    T = max(cls.PEAK_VELOCITY * L / v, math.sqrt(cls.PEAK_ACCELERATION * L / a))
    if T <= 0 or not math.isfinite(T):
        raise ArmtrajError(
            f"{cls.__name__}: speed and acceleration limits are both unset; "
            "the duration is undefined",
            field="limits",
        )
    return T


class TrapezoidScaling(_HoldEnds):
    """Linear segment with parabolic blends (LSPB, trapezoidal speed), eqs 12-15.

    With cruise speed ``v``, acceleration ``a`` and deceleration ``d`` (default ``a``): the
    blends last ``T_a = v / a`` and ``T_d = v / d`` (eq. 12) and cover ``L_a = a T_a² / 2`` and
    ``L_d = d T_d² / 2`` (eq. 13); the total time is ``T = T_a + T_d + (L - L_a - L_d) / v``
    (eq. 15; with ``a = d`` it is ``2 T_b + (L - 2 L_b) / v``). When ``L < L_a + L_d`` the move
    never reaches ``v`` (triangular case, outside the paper's eq. 15): the peak speed is
    ``v_p = sqrt(2 L a d / (a + d))`` and ``T = v_p / a + v_p / d``.

    Args:
        s_end: Path length L (eq. 14 for a line), > 0.
        v: Cruise speed limit, (unit of s)/s, > 0.
        a: Acceleration, (unit of s)/s², > 0.
        d: Deceleration magnitude, > 0; default ``a``.

    Attributes:
        v_peak: Speed actually reached.
        t_accel, t_cruise, t_decel: Phase durations, s.
        triangular: Whether the cruise phase is empty because ``v`` is not reached.
        breakpoints: Times where s̈ jumps, s.
    """

    def __init__(self, s_end: float, v: float, a: float, *, d: float | None = None) -> None:
        L = positive("trapezoid s_end", s_end, "(unit of s)")
        v = positive("trapezoid speed v", v, "(unit of s)/s", allow_inf=True)
        a = positive("trapezoid acceleration a", a, "(unit of s)/s^2")
        d = a if d is None else positive("trapezoid deceleration d", d, "(unit of s)/s^2")
        self.s_end, self.v, self.a, self.d = L, v, a, d
        self.limited_by: dict[str, str] = {}
        La, Ld = v * v / (2.0 * a), v * v / (2.0 * d)  # eq. 13
        if La + Ld <= L:
            self.triangular = False
            self.v_peak = v
            self.t_accel, self.t_decel = v / a, v / d  # eq. 12
            self.t_cruise = (L - La - Ld) / v
        else:
            self.triangular = True
            vp = math.sqrt(2.0 * L * a * d / (a + d))
            self.v_peak = vp
            self.t_accel, self.t_decel, self.t_cruise = vp / a, vp / d, 0.0
        self.duration = self.t_accel + self.t_cruise + self.t_decel  # eq. 15
        self.breakpoints = (self.t_accel, self.t_accel + self.t_cruise)

    @classmethod
    def with_duration(
        cls, s_end: float, duration: float, a: float, *, d: float | None = None
    ) -> TrapezoidScaling:
        """The trapezoid of a given duration with acceleration ``a`` (and ``d``), slowest cruise.

        Solves ``L = v T - v² (1/a + 1/d) / 2`` for the smaller root ``v``.

        Raises:
            ArmtrajError: ``duration`` is shorter than the triangular profile with ``a``, ``d``.
        """
        L = positive("trapezoid s_end", s_end, "(unit of s)")
        T = positive("trapezoid duration", duration, "s")
        a = positive("trapezoid acceleration a", a, "(unit of s)/s^2")
        d = a if d is None else positive("trapezoid deceleration d", d, "(unit of s)/s^2")
        k = 0.5 * (1.0 / a + 1.0 / d)
        disc = T * T - 4.0 * k * L
        t_min = math.sqrt(4.0 * k * L)
        if disc < -1e-12 * T * T:
            raise ArmtrajError(
                f"trapezoid: duration {T:.6g} s is shorter than the fastest profile with "
                f"acceleration {a:.6g} and deceleration {d:.6g} ({t_min:.6g} s)",
                field="duration",
                value=T,
            )
        v = (T - math.sqrt(max(disc, 0.0))) / (2.0 * k)
        return cls(L, v, a, d=d)

    def _evaluate(self, t: FloatArray) -> ScalingSample:
        a, d, vp = self.a, self.d, self.v_peak
        t1 = self.t_accel
        t2 = t1 + self.t_cruise
        T = self.duration
        L = self.s_end
        in_acc = t < t1
        in_dec = t >= t2
        tr = T - t  # time remaining
        s = np.where(
            in_acc,
            0.5 * a * t * t,
            np.where(in_dec, L - 0.5 * d * tr * tr, 0.5 * a * t1 * t1 + vp * (t - t1)),
        )
        sd = np.where(in_acc, a * t, np.where(in_dec, d * tr, vp))
        sdd = np.where(in_acc, a, np.where(in_dec, -d, 0.0))
        # Exact ends (the cruise formula rounds): s(T) = L, ṡ(T) = 0.
        s = np.minimum(s, L)
        # s̈ is constant in each phase: s⃛ = 0 there (an impulse, not a number, at a switch)
        return ScalingSample(s, sd, sdd, np.zeros_like(t))


def fastest_scaling(
    law: TimeLaw, s_end: float, v: float, a: float, *, d: float | None = None
) -> CubicScaling | QuinticScaling | TrapezoidScaling:
    """The fastest rest-to-rest scaling of a law with ``ṡ <= v``, ``s̈ <= a``, ``-s̈ <= d``.

    Args:
        law: The time law.
        s_end: Path length, > 0.
        v: Speed bound, (unit of s)/s.
        a: Acceleration bound, (unit of s)/s².
        d: Deceleration bound (trapezoid only; the polynomials are symmetric and use
            ``min(a, d)``); default ``a``.
    """
    if law is TimeLaw.TRAPEZOID:
        return TrapezoidScaling(s_end, v, a, d=d)
    amin = a if d is None else min(a, d)
    if law is TimeLaw.CUBIC:
        return CubicScaling.fastest(s_end, v, amin)
    if law is TimeLaw.QUINTIC:
        return QuinticScaling.fastest(s_end, v, amin)
    raise ArmtrajError(f"unknown time law {law!r}; use one of {[m.value for m in TimeLaw]}")


# ---------------------------------------------------------------------------- PTP
def _joint_vector(name: str, value: ArrayLike, n: int, unit: str) -> FloatArray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ArmtrajError(
            f"PTP {name} must have {n} values (one per joint), got {arr.shape}", field=name
        )
    for j in range(n):
        if math.isnan(arr[j]) or arr[j] <= 0:
            raise ArmtrajError(
                f"PTP {name}[joint {j + 1}] must be > 0 {unit}, got {arr[j]}",
                field=name,
                joint=j + 1,
                value=float(arr[j]),
            )
    return arr


class SynchronizedPTP:
    """A synchronised joint-space PTP move: straight joint line, one common time law.

    All joints follow ``q(s) = q0 + s (q1 - q0)``, ``s`` in ``[0, 1]``, under one scaling
    ``s(t)``, so they start and stop together and stay on the straight joint line. Joint ``j``
    moves ``Δ_j`` and needs ``|Δ_j| ṡ <= v_j`` and ``|Δ_j| s̈`` within its acceleration
    (``a_j`` while speeding up, ``d_j`` while slowing down, signs taken by the direction of
    motion): the common bounds on s are ``min_j v_j / |Δ_j|`` and ``min_j a_j / |Δ_j|``. For the
    trapezoid these give the shortest duration of any synchronised straight-line move; the joint
    with the smallest velocity (acceleration) ratio is the velocity- (acceleration-) limiting
    joint. For a polynomial law the shape is fixed and the slowest joint's own fastest duration
    sets the common duration.

    Args:
        q0: ``(dof,)`` start joints, rad (m).
        q1: ``(dof,)`` end joints.
        v: ``(dof,)`` (or scalar) joint speed limits, rad/s, > 0 (inf allowed).
        a: ``(dof,)`` joint acceleration limits, rad/s², > 0.
        d: ``(dof,)`` joint deceleration limits (magnitudes); default ``a``.
        law: Time law.

    Attributes:
        path: The :class:`~armtraj.path.joint.JointLine`.
        scaling: The common time scaling (s from 0 to 1).
        duration: s.
        joint_durations: ``(dof,)`` each joint's own fastest duration with the same law (0 for
            joints that do not move), s.
        velocity_joint: 1-based joint whose velocity limit binds (None for no motion limit).
        acceleration_joint: 1-based joint whose acceleration limit binds.
        limiting_joint: 1-based joint with the longest own duration.

    Raises:
        ArmtrajError: Bad limits, or ``q0 == q1`` (nothing to move).
    """

    def __init__(
        self,
        q0: ArrayLike,
        q1: ArrayLike,
        v: ArrayLike,
        a: ArrayLike,
        *,
        d: ArrayLike | None = None,
        law: TimeLaw = TimeLaw.TRAPEZOID,
    ) -> None:
        self.path = JointLine(q0, q1)
        n = self.path.dof
        vv = _joint_vector("velocity limit", v, n, "rad/s")
        aa = _joint_vector("acceleration limit", a, n, "rad/s^2")
        dd = aa if d is None else _joint_vector("deceleration limit", d, n, "rad/s^2")
        delta = np.abs(self.path.q1 - self.path.q0)
        moving = delta > 0
        if not np.any(delta > ZERO_MOTION_TOL):
            raise ArmtrajError(
                "PTP start and end joints are equal; nothing to move", field="target",
                reason="nothing to move",
            )
        with np.errstate(divide="ignore"):
            rv = np.where(moving, vv / np.where(moving, delta, 1.0), np.inf)
            ra = np.where(moving, aa / np.where(moving, delta, 1.0), np.inf)
            rd = np.where(moving, dd / np.where(moving, delta, 1.0), np.inf)
        V, A, D = float(rv.min()), float(ra.min()), float(rd.min())
        if not math.isfinite(A) or not math.isfinite(D):
            joints = tuple(int(j) + 1 for j in np.flatnonzero(moving))
            raise UnlimitedMotionError(
                unlimited_message("PTP", joints, "over the whole move",
                                  "a finite acceleration limit (a PTP's time law needs one)"),
                joints=joints, s=(0.0, 1.0), constraint="joint_acceleration",
            )
        self.velocity_joint = int(np.argmin(rv)) + 1 if math.isfinite(V) else None
        self.acceleration_joint = int(np.argmin(np.minimum(ra, rd))) + 1
        self.law = law
        durations = np.zeros(n)
        for j in range(n):  # each joint's own fastest move with this law
            if moving[j]:
                durations[j] = _own_duration(law, 1.0, rv[j], ra[j], rd[j])
        self.joint_durations = durations
        self.limiting_joint = int(np.argmax(durations)) + 1
        if law is TimeLaw.TRAPEZOID:
            self.scaling: TimeScaling = TrapezoidScaling(1.0, V, A, d=D)
        else:
            T = float(durations.max())
            self.scaling = CubicScaling(1.0, T) if law is TimeLaw.CUBIC else QuinticScaling(1.0, T)
        self.duration = self.scaling.duration

    @classmethod
    def from_limits(
        cls, q0: ArrayLike, q1: ArrayLike, limits: Limits, *, law: TimeLaw = TimeLaw.TRAPEZOID
    ) -> SynchronizedPTP:
        """Use the (possibly asymmetric) joint limits of a :class:`~armtraj.limits.Limits`.

        A joint moving in the + direction uses ``joint_velocity`` and speeds up within
        ``joint_acceleration`` and slows down within ``-joint_acceleration_min``; one moving in
        the - direction uses the mirrored bounds.
        """
        qa, qb = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
        up = (qb - qa) >= 0
        v_hi, v_lo = np.asarray(limits.joint_velocity), np.asarray(limits.joint_velocity_min)
        a_hi, a_lo = (
            np.asarray(limits.joint_acceleration),
            np.asarray(limits.joint_acceleration_min),
        )
        v = np.where(up, v_hi, -v_lo)
        a = np.where(up, a_hi, -a_lo)
        d = np.where(up, -a_lo, a_hi)
        return cls(qa, qb, v, a, d=d, law=law)


def _own_duration(law: TimeLaw, L: float, v: float, a: float, d: float) -> float:
    if law is TimeLaw.TRAPEZOID:
        return TrapezoidScaling(L, v, a, d=d).duration
    cls = CubicScaling if law is TimeLaw.CUBIC else QuinticScaling
    return _fastest_duration(cls, L, v, min(a, d))


# ---------------------------------------------------------------------------- Cartesian
def cartesian_scaling(
    path: CartesianPath,
    *,
    speed: float = math.inf,
    acceleration: float = math.inf,
    angular_speed: float = math.inf,
    angular_acceleration: float = math.inf,
    law: TimeLaw = TimeLaw.TRAPEZOID,
    arc_acceleration: ArcAcceleration = ArcAcceleration.TOTAL,
) -> CubicScaling | QuinticScaling | TrapezoidScaling:
    """The speed profile along a LIN or CIRC with Cartesian and angular limits.

    On an arc-length path the tool speed is ``ṡ`` and the path (tangential) acceleration
    ``s̈``; the orientation turns at ``κ ṡ`` with ``κ = Θ / s_end`` (slerp, constant), its
    angular acceleration is ``κ s̈``. So the profile runs with ``ṡ <= min(v, ω_max / κ)`` and
    ``|s̈| <= min(a, α_max / κ)``: whichever is slower sets the duration. On a CIRC of radius
    ``r`` the tool also accelerates towards the centre by ``ṡ² / r``; with
    :attr:`ArcAcceleration.TOTAL` (default) the profile keeps the whole norm within ``a`` (it
    uses ``a / √2`` along the path and at most ``sqrt(r a / √2)`` speed), with
    :attr:`ArcAcceleration.TANGENTIAL` ``a`` bounds ``s̈`` only, as in the paper. For a pure
    reorientation (s = angle, rad) only the angular limits apply.

    Args:
        path: A :class:`~armtraj.path.cartesian.CartesianPath`.
        speed: Tool speed limit V, m/s.
        acceleration: Tool path acceleration limit A, m/s².
        angular_speed: Tool angular speed limit, rad/s.
        angular_acceleration: Tool angular acceleration limit, rad/s².
        law: Time law.
        arc_acceleration: What ``acceleration`` bounds on a CIRC.

    Returns:
        The scaling, with ``limited_by``: a dict ``{"speed": name, "acceleration": name}``
        naming the limit that binds (``"tool_speed"``, ``"tool_angular_speed"``, ...).

    Raises:
        ArmtrajError: A limit is not > 0.
        UnlimitedMotionError: No acceleration limit applies (a speed limit alone leaves the
            start and stop without a time); an acceleration limit alone is enough.
    """
    v = positive("tool_speed", speed, "m/s", allow_inf=True)
    a = positive("tool_acceleration", acceleration, "m/s^2", allow_inf=True)
    w = positive("tool_angular_speed", angular_speed, "rad/s", allow_inf=True)
    al = positive("tool_angular_acceleration", angular_acceleration, "rad/s^2", allow_inf=True)
    if path.is_reorientation:
        cand_v: Sequence[tuple[float, str]] = [(w, "tool_angular_speed")]
        cand_a: Sequence[tuple[float, str]] = [(al, "tool_angular_acceleration")]
    else:
        k = path.rotation_rate
        radius = getattr(path, "radius", None)
        if radius is not None and arc_acceleration is ArcAcceleration.TOTAL and math.isfinite(a):
            cand_v_arc = [(math.sqrt(radius * a / math.sqrt(2.0)), "tool_acceleration")]
            a = a / math.sqrt(2.0)
        else:
            cand_v_arc = []
        cand_v = [
            (v, "tool_speed"),
            (w / k if k > 0 else math.inf, "tool_angular_speed"),
            *cand_v_arc,
        ]
        cand_a = [
            (a, "tool_acceleration"),
            (al / k if k > 0 else math.inf, "tool_angular_acceleration"),
        ]
    V, vname = min(cand_v, key=lambda c: c[0])
    A, aname = min(cand_a, key=lambda c: c[0])
    what = f"{path.kind} of {path.s_end:.6g} {'rad' if path.is_reorientation else 'm'}"
    if not math.isfinite(A):
        # a speed limit alone leaves the speed-up from rest without a time (a step in speed);
        # an acceleration limit alone is enough (triangular profile)
        name = cand_a[0][1]
        also = " or the move's acceleration:" if name == "tool_acceleration" else ""
        raise UnlimitedMotionError(
            f"{what}: no acceleration limit is set ({', '.join(c[1] for c in cand_a)}), so the "
            f"start and stop would take no time; give {name} (in the program's limits:{also}; "
            f"in Python the {name.removeprefix('tool_')} argument)",
            joints=(), s=(0.0, path.s_end), constraint=name,
        )
    if not math.isfinite(V):
        vname = "none"
    scaling: CubicScaling | QuinticScaling | TrapezoidScaling = fastest_scaling(
        law, path.s_end, V, A
    )
    scaling.limited_by = {"speed": vname, "acceleration": aname}
    return scaling
