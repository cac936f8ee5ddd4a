"""Inverse kinematics: closed form for PUMA-type arms, numerical for every other chain.

Closed form
-----------
An arm is *PUMA-type* when it has six revolute joints built from a standard DH table (rows
``[a, alpha, d, theta]``) with ``a1 = 0``, ``alpha1 = ±90°``, ``alpha2 = 0``, ``alpha3 = ±90°``,
``a4 = a5 = a6 = 0``, ``d5 = 0``, ``alpha4 = ±90°``, ``alpha5 = ±90°``, ``a2 != 0`` and
``a3² + d4² > 0``. ``d1``, the shoulder offset ``d2 + d3``, the flange offset ``d6``, ``alpha6``
and the joint offsets are arbitrary. The wrist centre (where the axes of joints 4, 5 and 6 meet)
then depends on joints 1-3 only (a two-link planar arm turned by joint 1), and the wrist
orientation on joints 4-6 only (a ZYZ Euler triple). ``robot.base`` and ``robot.tool`` are
honoured: the flange pose ``base⁻¹ T tool⁻¹`` is solved for.

Branch labels (geometric; ``S`` = a point on joint 2's axis, the origin of DH frame 1, ``E`` =
the elbow point on joint 3's axis, the origin of DH frame 2, ``W`` = the wrist centre, "up" =
the direction of joint 1's axis ``z0``):

* shoulder ``"right"`` when a positive rotation of joint 2 moves the wrist centre along ``+z0``
  (Lee's definition of the right arm), ``"left"`` otherwise;
* elbow ``"up"`` when, projected along joint 2's axis, ``E`` lies on the ``+z0`` side of the
  line through ``S`` and ``W``; ``"down"`` otherwise;
* wrist ``"noflip"`` when ``(a4 × a6) · a5 > 0`` for the unit axes ``a4, a5, a6`` of joints
  4, 5, 6 (for the PUMA 560 this is ``sin q5 > 0``), ``"flip"`` otherwise.

A label reads ``"right/up/noflip"``. Against the Robotics Toolbox for Python (``ikine_a``
config letters): shoulder ``l``/``r`` and elbow ``u``/``d`` mean the same; its wrist letters
are the other way round (``n`` is ``"flip"`` here, ``f`` is ``"noflip"``), so the paper's
nominal PUMA pose (q5 = +45°) is ``"right/up/noflip"`` here and ``"ruf"`` there. The flip
partner of a solution is ``(q4 + π, -q5 - 2 θ5_offset, q6 + π)`` modulo 2π.

Singular poses. Where a solution is not isolated the closed form makes a documented choice and
flags the solution in :attr:`IKSolutions.singular`:

* wrist singularity (axes of joints 4 and 6 aligned, ``sin q5 = 0`` for the PUMA 560): only
  ``q4 ± q6`` is determined; ``q4`` is taken from the seed (``q_seed[3]``, default 0) for the
  ``noflip`` solution and ``q4 + π`` for the ``flip`` one, and ``q6`` solves the pose exactly;
* shoulder singularity with no shoulder offset (wrist centre on joint 1's axis): ``q1`` is taken
  from the seed for ``right`` and ``q1 + π`` for ``left``;
* where two branches coincide (wrist centre on the shoulder-offset cylinder, elbow straight or
  folded at the edge of reach) both are returned, flagged.

Joint positions are wrapped by multiples of 2π into the joint limits where possible; a
solution whose joints cannot all be wrapped inside is returned with ``within_limits = False``.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numba
import numpy as np

from armtraj._typing import ArrayLike, FloatArray, frozen
from armtraj.errors import ArmtrajError, JointLimitError, SingularityError, UnreachableError
from armtraj.tolerances import ANGLE_EPS, IK_POS_TOL, IK_ROT_TOL, SINGULAR_TOL

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.robot.model import Robot

__all__ = [
    "IKMethod",
    "IKSolutions",
    "PumaGeometry",
    "ik",
    "ik_all",
    "ik_numeric",
    "puma_geometry",
]

TWO_PI = 2.0 * math.pi
#: Tolerance used to recognise DH values that must be exactly 0 or ±90° (m or rad).
_DH_EXACT_TOL = 1e-12
#: Margin by which a wrapped joint value may pass a limit and still count as inside (rad or m).
_LIMIT_TOL = 1e-9


class IKMethod(enum.Enum):
    """How an inverse-kinematics answer was obtained."""

    CLOSED_FORM = "closed_form"
    NUMERIC = "numeric"


@dataclass(frozen=True)
class IKSolutions:
    """All inverse-kinematics solutions of one pose.

    Attributes:
        q: ``(k, dof)`` joint positions, rad or m, wrapped into the limits where possible.
        labels: ``k`` configuration labels, e.g. ``"right/up/noflip"`` (closed form) or
            ``"numeric-1"`` (numerical multi-start, ordered by distance from the first seed).
        within_limits: ``(k,)`` bool, whether every joint of the solution is inside its limits.
        singular: ``(k,)`` bool, whether the solution sits at a singularity (not isolated, or
            two branches coincide); see the module docstring for the choice made there.
        method: Closed form or numeric.
    """

    q: FloatArray
    labels: tuple[str, ...]
    within_limits: np.ndarray
    singular: np.ndarray
    method: IKMethod

    def __post_init__(self) -> None:
        object.__setattr__(self, "q", frozen(self.q))
        for name in ("within_limits", "singular"):
            arr = np.array(getattr(self, name), dtype=bool, copy=True)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "labels", tuple(self.labels))

    def __len__(self) -> int:
        return int(self.q.shape[0])

    def by_label(self, label: str) -> FloatArray:
        """The solution with configuration ``label``, ``(dof,)``.

        Raises:
            ArmtrajError: No solution carries that label.
        """
        if label not in self.labels:
            raise ArmtrajError(
                f"ik: no solution labelled '{label}' (have: {', '.join(self.labels)})",
                field="label",
                value=label,
            )
        return self.q[self.labels.index(label)]


# ---------------------------------------------------------------------------- geometry
@dataclass(frozen=True)
class PumaGeometry:
    """The parameters of a PUMA-type arm that its closed-form IK needs (standard DH, m, rad).

    Attributes:
        d1: Offset of joint 2 along joint 1's axis, m.
        sig1: Sign of alpha1 (±1).
        shoulder: Shoulder offset ``d2 + d3``, m.
        a2: Upper-arm length, m (signed).
        a3: Elbow offset, m.
        d4: Forearm length, m.
        sig3: Sign of alpha3.
        sig4: Sign of alpha4.
        sig5: Sign of alpha5.
        d6: Flange offset along joint 6's axis, m.
        alpha6: Twist of the last DH row, rad.
        offsets: Joint angle offsets ``theta_i``, (6,), rad (``θ_i = q_i + offset_i``).
    """

    d1: float
    sig1: float
    shoulder: float
    a2: float
    a3: float
    d4: float
    sig3: float
    sig4: float
    sig5: float
    d6: float
    alpha6: float
    offsets: FloatArray

    @property
    def l3(self) -> float:
        """Distance from joint 3's axis to the wrist centre, m."""
        return math.hypot(self.a3, self.d4)

    @property
    def phi(self) -> float:
        """Angle of the elbow-to-wrist vector in DH frame 2 at ``θ3 = 0``, rad."""
        return math.atan2(-self.sig3 * self.d4, self.a3)

    @property
    def kappa(self) -> float:
        """``θ6 = kappa · γ`` for the ZYZ angle ``γ`` (±1)."""
        return -self.sig4 * self.sig5

    @property
    def radii(self) -> tuple[float, float]:
        """Inner and outer radius of the wrist-centre workspace shell about ``(0, 0, d1)``, m."""
        D2 = self.shoulder**2
        return (
            math.sqrt((abs(self.a2) - self.l3) ** 2 + D2),
            math.sqrt((abs(self.a2) + self.l3) ** 2 + D2),
        )


def _is_quarter(alpha: float) -> float:
    """``±1`` when ``alpha`` is ``±90°``, else 0."""
    for sgn in (1.0, -1.0):
        if abs(alpha - sgn * math.pi / 2) < _DH_EXACT_TOL:
            return sgn
    return 0.0


def puma_geometry(robot: Robot) -> PumaGeometry | None:
    """The closed-form parameters of ``robot``, or ``None`` if it is not a PUMA-type arm.

    The DH table in ``robot.dh`` is checked against the joints themselves (their transform
    coefficients), so a chain edited after construction is not mistaken for its table.
    """
    from armtraj.robot.model import JointKind, dh_joint

    if robot.dh is None or robot.dh_modified or robot.dof != 6:
        return None
    dh = np.asarray(robot.dh, dtype=float)
    if dh.shape != (6, 4) or any(j.kind is not JointKind.REVOLUTE for j in robot.joints):
        return None
    a, al, d, th = dh.T
    s1, s3, s4, s5 = (_is_quarter(float(al[i])) for i in (0, 2, 3, 4))
    exact_zero = [a[0], al[1], a[3], a[4], a[5], d[4]]
    if 0.0 in (s1, s3, s4, s5) or max(abs(v) for v in exact_zero) > _DH_EXACT_TOL:
        return None
    if abs(a[1]) < _DH_EXACT_TOL or math.hypot(a[2], d[3]) < _DH_EXACT_TOL:
        return None
    ch = robot.chain
    C0, C1, C2, off = ch.C0, ch.C1, ch.C2, ch.offsets
    for i, row in enumerate(dh):
        ref = dh_joint(*row)
        R0, R1, R2 = ref.coefficients()
        if not (
            np.allclose(C0[i], R0, atol=1e-12)
            and np.allclose(C1[i], R1, atol=1e-12)
            and np.allclose(C2[i], R2, atol=1e-12)
            and abs(off[i] - ref.offset) < 1e-12
        ):
            return None
    return PumaGeometry(
        d1=float(d[0]),
        sig1=s1,
        shoulder=float(d[1] + d[2]),
        a2=float(a[1]),
        a3=float(a[2]),
        d4=float(d[3]),
        sig3=s3,
        sig4=s4,
        sig5=s5,
        d6=float(d[5]),
        alpha6=float(al[5]),
        offsets=frozen(th),
    )


@dataclass(frozen=True)
class _PumaSolver:
    """Per-robot data of the compiled closed form.

    Its geometry, the packed kernel parameters and the inverses of the base and tool transforms.
    """

    geom: PumaGeometry
    par: FloatArray
    binv: FloatArray
    tinv: FloatArray


def closed_form_solver(robot: Robot) -> _PumaSolver | None:
    """Build the closed-form solver data of ``robot`` (``None`` if it is not PUMA-type)."""
    from armtraj.robot.ik_puma import pack

    geom = puma_geometry(robot)
    if geom is None:
        return None
    return _PumaSolver(
        geom=geom,
        par=frozen(pack(geom, IK_POS_TOL, ANGLE_EPS, SINGULAR_TOL)),
        binv=frozen(np.linalg.inv(robot.base)),
        tinv=frozen(np.linalg.inv(robot.tool)),
    )


def _solver_info(robot: Robot) -> _PumaSolver | None:
    """Cached :func:`closed_form_solver` (stored by the robot's own cached property)."""
    return robot._ik_solver  # type: ignore[no-any-return]


# ---------------------------------------------------------------------------- helpers
def _check_poses(T: ArrayLike, what: str = "T") -> FloatArray:
    from armtraj.robot.ik_puma import pose_check_kernel

    arr = np.asarray(T, dtype=float)
    if arr.ndim < 2 or arr.shape[-2:] != (4, 4):
        raise ArmtrajError(
            f"ik: {what} must be a (4, 4) pose or an (N, 4, 4) batch, got shape {arr.shape}",
            field=what,
            value=arr.shape,
        )
    arr = np.ascontiguousarray(arr)
    finite, err, det_min = pose_check_kernel(arr.reshape(-1, 4, 4))
    if not finite:
        raise ArmtrajError(f"ik: {what} must be finite", field=what)
    if err > 1e-6 or det_min < 0:
        raise ArmtrajError(
            f"ik: {what} has a rotation block that is not a proper rotation "
            f"(orthogonality error {err:.3g}, determinant {det_min:.3g})",
            field=what,
        )
    return arr


def _flange_in_frame0(robot: Robot, T: FloatArray) -> FloatArray:
    """``base⁻¹ T tool⁻¹``, (N, 4, 4)."""
    return np.linalg.inv(robot.base) @ T @ np.linalg.inv(robot.tool)


def _rx(angle: float) -> FloatArray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _wrap_pi(x: FloatArray) -> FloatArray:
    """Wrap angles into ``(-π, π]``."""
    return x - TWO_PI * np.ceil((x - math.pi) / TWO_PI)


def wrap_into_limits(
    robot: Robot, q: FloatArray, ref: ArrayLike | None = None
) -> tuple[FloatArray, np.ndarray]:
    """Shift revolute joints by multiples of 2π into the limits, nearest to ``ref``.

    Args:
        robot: The robot.
        q: ``(..., dof)`` joint positions.
        ref: ``(..., dof)`` reference positions (broadcast); default 0. Among the in-limit
            shifts the one nearest ``ref`` is taken; where no shift is inside, the shift nearest
            ``ref``.

    Returns:
        ``(q_wrapped (..., dof), inside (..., dof) bool)``.
    """
    from armtraj.robot.ik_puma import wrap_limits_kernel

    qa = np.ascontiguousarray(q, dtype=float)
    flat = qa.reshape(-1, robot.dof)
    if ref is None:
        r = np.zeros_like(flat)
    else:
        r = np.ascontiguousarray(np.broadcast_to(np.asarray(ref, float), qa.shape)).reshape(
            flat.shape
        )
    out = np.empty_like(flat)
    inside = np.empty(flat.shape, dtype=np.bool_)
    wrap_limits_kernel(
        flat, r, robot.q_lower, robot.q_upper, robot.is_revolute, _LIMIT_TOL, out, inside
    )
    return out.reshape(qa.shape), inside.reshape(qa.shape)


def wrap_into_limits_reference(
    robot: Robot, q: FloatArray, ref: ArrayLike | None = None
) -> tuple[FloatArray, np.ndarray]:
    """NumPy reference of :func:`wrap_into_limits` (same arguments and results).

    Args:
        robot: The robot.
        q: ``(..., dof)`` joint positions.
        ref: ``(..., dof)`` reference positions (broadcast); default 0. Among the in-limit
            shifts the one nearest ``ref`` is taken; where no shift is inside, the shift nearest
            ``ref``.

    Returns:
        ``(q_wrapped (..., dof), inside (..., dof) bool)``.
    """
    q = np.asarray(q, dtype=float)
    r = np.zeros_like(q) if ref is None else np.broadcast_to(np.asarray(ref, float), q.shape)
    lo, hi, rev = robot.q_lower, robot.q_upper, robot.is_revolute
    with np.errstate(invalid="ignore"):
        k_lo = np.ceil((lo - _LIMIT_TOL - q) / TWO_PI)
        k_hi = np.floor((hi + _LIMIT_TOL - q) / TWO_PI)
    k0 = np.round((r - q) / TWO_PI)
    has = k_lo <= k_hi
    k = np.where(
        has,
        np.clip(k0, np.where(np.isfinite(k_lo), k_lo, k0), np.where(np.isfinite(k_hi), k_hi, k0)),
        k0,
    )
    k = np.where(rev, k, 0.0)
    out = q + TWO_PI * k
    inside = (out >= lo - _LIMIT_TOL) & (out <= hi + _LIMIT_TOL)
    return out, inside


# ---------------------------------------------------------------------------- reach
def wrist_centre_miss(geom: PumaGeometry, p_w: FloatArray) -> FloatArray:
    """Distance from wrist-centre positions to the wrist-centre workspace (joint limits ignored).

    The workspace is rotationally symmetric about joint 1's axis: in the half-plane
    ``(r, z)`` (distance from the axis, height above ``d1``) it is the part of the annulus
    ``R_in <= sqrt(r² + z²) <= R_out`` with ``r >= |d2 + d3|``. Outside it the distance is the
    smallest distance to its four boundary pieces (two arcs, two segments). With the
    orientation fixed, the reachable tool positions are this set translated, so this is also the
    distance by which the *tool position* misses.

    Args:
        geom: The arm's geometry.
        p_w: ``(N, 3)`` wrist-centre positions in DH frame 0, m.

    Returns:
        ``(N,)`` distances, m (0 inside).
    """
    r = np.hypot(p_w[:, 0], p_w[:, 1])
    z = p_w[:, 2] - geom.d1
    rho = np.hypot(r, z)
    D = abs(geom.shoulder)
    r_in, r_out = geom.radii
    z_in = math.sqrt(max(r_in**2 - D**2, 0.0))
    z_out = math.sqrt(max(r_out**2 - D**2, 0.0))
    inside = (r >= D) & (rho >= r_in) & (rho <= r_out)
    big = np.full_like(r, np.inf)
    safe = np.where(rho > 0, rho, 1.0)
    d_out = np.where((rho > 0) & (r * r_out / safe >= D), np.abs(rho - r_out), big)
    d_in = np.where((rho > 0) & (r * r_in / safe >= D), np.abs(rho - r_in), big)
    d_segp = np.hypot(r - D, z - np.clip(z, z_in, z_out))
    d_segm = np.hypot(r - D, z - np.clip(z, -z_out, -z_in))
    dist = np.minimum(np.minimum(d_out, d_in), np.minimum(d_segp, d_segm))
    return np.where(inside, 0.0, dist)


# ---------------------------------------------------------------------------- closed form
#: Branch order of the closed form: (shoulder, elbow, wrist) signs, +1 = right/up/noflip.
_BRANCHES = tuple((s, e, w) for s in (1, -1) for e in (1, -1) for w in (1, -1))
_LABELS = tuple(
    f"{'right' if s > 0 else 'left'}/{'up' if e > 0 else 'down'}/{'noflip' if w > 0 else 'flip'}"
    for s, e, w in _BRANCHES
)


@dataclass(frozen=True)
class _ClosedForm:
    """Closed-form output for N poses.

    ``q (N, 8, 6)`` (θ - offset, wrapped into (-π, π]), ``singular (N, 8)``,
    ``wrist_free (N, 8)`` (exact wrist degeneracy), ``dq6_dq4 (N, 8)`` (slope of the singular
    family) and ``miss (N,)`` (m).
    """

    q: FloatArray
    singular: np.ndarray
    wrist_free: np.ndarray
    dq6_dq4: FloatArray
    miss: FloatArray


def _closed_form(robot: Robot, solver: _PumaSolver, T: FloatArray, seed: FloatArray
                 ) -> _ClosedForm:
    """All eight closed-form branches of tool poses ``T (N, 4, 4)`` (compiled kernel).

    Args:
        robot: The robot.
        solver: Its closed-form data (:func:`closed_form_solver`).
        T: ``(N, 4, 4)`` tool poses in the base-reference frame.
        seed: ``(N, 6)`` seeds for the free joint at a degenerate singularity.
    """
    from armtraj.robot.ik_puma import closed_form_kernel

    n = T.shape[0]
    q = np.empty((n, 8, 6))
    sing = np.empty((n, 8), dtype=np.bool_)
    wfree = np.empty((n, 8), dtype=np.bool_)
    slope = np.empty((n, 8))
    miss = np.empty(n)
    closed_form_kernel(
        np.ascontiguousarray(T), solver.binv, solver.tinv, np.ascontiguousarray(seed),
        solver.par, q, sing, wfree, slope, miss,
    )
    return _ClosedForm(q=q, singular=sing, wrist_free=wfree, dq6_dq4=slope, miss=miss)


def _closed_form_numpy(geom: PumaGeometry, Tf: FloatArray, seed: FloatArray) -> _ClosedForm:
    """All eight closed-form branches for flange poses ``Tf (N, 4, 4)`` in DH frame 0.

    The vectorised NumPy reference of the compiled kernel in :mod:`armtraj.robot.ik_puma`.

    Args:
        geom: The arm geometry.
        Tf: ``(N, 4, 4)`` flange poses in DH frame 0.
        seed: ``(N, 6)`` seeds for the free joint at a degenerate singularity.
    """
    n = Tf.shape[0]
    off = np.asarray(geom.offsets)
    s1, s3, s4, s5 = geom.sig1, geom.sig3, geom.sig4, geom.sig5
    a2, l3, D = geom.a2, geom.l3, geom.shoulder
    G = Tf[:, :3, :3] @ _rx(-geom.alpha6)  # R_05 Rz(θ6)
    p_w = Tf[:, :3, 3] - geom.d6 * G[:, :, 2]
    x, y, zz = p_w[:, 0], p_w[:, 1], p_w[:, 2] - geom.d1
    miss = wrist_centre_miss(geom, p_w)
    r2 = x * x + y * y
    ux_mag = np.sqrt(np.maximum(r2 - D * D, 0.0))
    on_axis = np.sqrt(r2) < IK_POS_TOL  # only reachable when D == 0
    base_angle = np.where(on_axis, seed[:, 0] + off[0], np.arctan2(y, x))
    uy = s1 * zz
    u2 = ux_mag**2 + uy**2
    c_el = np.clip((u2 - a2 * a2 - l3 * l3) / (2.0 * a2 * l3), -1.0, 1.0)
    acos_el = np.arccos(c_el)
    reach_scale = abs(a2) + l3
    q = np.empty((n, 8, 6))
    sing = np.zeros((n, 8), dtype=bool)
    wfree = np.zeros((n, 8), dtype=bool)
    slope = np.zeros((n, 8))
    for b, (s, e, w) in enumerate(_BRANCHES):
        ux = s1 * s * ux_mag
        if s > 0:
            th1 = np.where(on_axis, base_angle, base_angle - np.arctan2(-s1 * D, ux))
        else:
            th1 = np.where(on_axis, base_angle + math.pi, base_angle - np.arctan2(-s1 * D, ux))
        psi = -s * math.copysign(1.0, a2) * e * acos_el
        th3 = psi - geom.phi
        th2 = np.arctan2(uy, ux) - np.arctan2(l3 * np.sin(psi), a2 + l3 * np.cos(psi))
        # R_03 = Rz(θ1) Rx(α1) Rz(θ2 + θ3) Rx(α3), with α = ±90°
        c1, sn1 = np.cos(th1), np.sin(th1)
        c23, s23 = np.cos(th2 + th3), np.sin(th2 + th3)
        R03 = _r03(c1, sn1, c23, s23, s1, s3)
        M = np.swapaxes(R03, -1, -2) @ G
        if geom.kappa < 0:  # α4 = α5: N = M Rx(π)
            Nm = M * np.array([1.0, -1.0, -1.0])
        else:
            Nm = M
        h = np.hypot(Nm[:, 0, 2], Nm[:, 1, 2])
        sg = s5 * w  # sign of sin β on this branch
        beta = np.arctan2(sg * h, Nm[:, 2, 2])
        th4 = np.arctan2(sg * Nm[:, 1, 2], sg * Nm[:, 0, 2])
        gam = np.arctan2(sg * Nm[:, 2, 1], -sg * Nm[:, 2, 0])
        degen = h < ANGLE_EPS
        if np.any(degen):
            t4 = seed[:, 3] + off[3] + (0.0 if w > 0 else math.pi)
            ct, st = np.cos(t4), np.sin(t4)
            # K = Rz(-θ4) N = Ry(β) Rz(γ)
            K02 = ct * Nm[:, 0, 2] + st * Nm[:, 1, 2]
            K10 = -st * Nm[:, 0, 0] + ct * Nm[:, 1, 0]
            K11 = -st * Nm[:, 0, 1] + ct * Nm[:, 1, 1]
            beta = np.where(degen, np.arctan2(K02, Nm[:, 2, 2]), beta)
            gam = np.where(degen, np.arctan2(K10, K11), gam)
            th4 = np.where(degen, t4, th4)
        th5 = -s4 * beta
        th6 = geom.kappa * gam
        theta = np.stack([th1, th2, th3, th4, th5, th6], axis=-1)
        q[:, b] = _wrap_pi(theta - off)
        sing[:, b] = (
            (h < SINGULAR_TOL)
            | (np.abs(ux) < SINGULAR_TOL * reach_scale)
            | (np.abs(np.sin(psi)) < SINGULAR_TOL)
        )
        wfree[:, b] = degen
        # along the singular family: β ≈ 0 keeps θ4 + γ, β ≈ π keeps θ4 - γ
        slope[:, b] = -geom.kappa * np.sign(np.where(Nm[:, 2, 2] >= 0, 1.0, -1.0))
    return _ClosedForm(q=q, singular=sing, wrist_free=wfree, dq6_dq4=slope, miss=miss)


def _r03(
    c1: FloatArray, s1_: FloatArray, c23: FloatArray, s23: FloatArray, sig1: float, sig3: float
) -> FloatArray:
    """``Rz(θ1) Rx(σ1 90°) Rz(θ23) Rx(σ3 90°)``, (N, 3, 3)."""
    n = c1.shape[0]
    # B = Rz(θ23) Rx(σ3 90°) = [[c, 0, σ3 s], [s, 0, -σ3 c], [0, σ3, 0]]
    B = np.zeros((n, 3, 3))
    B[:, 0, 0], B[:, 0, 2] = c23, sig3 * s23
    B[:, 1, 0], B[:, 1, 2] = s23, -sig3 * c23
    B[:, 2, 1] = sig3
    # A = Rz(θ1) Rx(σ1 90°) = [[c1, 0, σ1 s1], [s1, 0, -σ1 c1], [0, σ1, 0]]
    A = np.zeros((n, 3, 3))
    A[:, 0, 0], A[:, 0, 2] = c1, sig1 * s1_
    A[:, 1, 0], A[:, 1, 2] = s1_, -sig1 * c1
    A[:, 2, 1] = sig1
    return A @ B


def _metres(x: float) -> str:
    """A distance with the digits it needs: ``0.1235 m`` but ``1.2e-05 m`` (never ``0.0000``)."""
    return f"{x:.4f} m" if abs(x) >= 1e-3 else f"{x:.2g} m"


def _unreachable(robot: Robot, T: FloatArray, miss: float, index: int | None) -> UnreachableError:
    pos = T[:3, 3]
    where = "" if index is None else f" (pose {index})"
    return UnreachableError(
        f"ik: pose{where} is out of reach of {robot.name}: tool position "
        f"({pos[0]:.4f}, {pos[1]:.4f}, {pos[2]:.4f}) m misses the workspace by {_metres(miss)} "
        f"(allowed miss {IK_POS_TOL:g} m)",
        distance=float(miss),
        position=pos.copy(),
        index=index,
    )


# ---------------------------------------------------------------------------- public API
def ik_all(robot: Robot, T: ArrayLike, *, q_seed: ArrayLike | None = None) -> IKSolutions:
    """Every inverse-kinematics solution of one tool pose.

    For a PUMA-type arm (see the module docstring) the eight closed-form branches, in the order
    right/left × up/down × noflip/flip. For any other robot a numerical multi-start from a
    deterministic set of seeds, deduplicated modulo 2π (labels ``"numeric-<i>"``).

    Args:
        robot: The robot.
        T: ``(4, 4)`` tool pose ``T_base_tool`` in the base-reference frame (m).
        q_seed: ``(dof,)`` seed for the free joint at a degenerate singularity (closed form) and
            the first start (numeric); default zeros.

    Returns:
        The solutions; joints wrapped into the limits where possible.

    Raises:
        UnreachableError: The pose is out of reach; ``distance`` (m) is how far the tool position
            misses the positions reachable with the requested orientation.
        ArmtrajError: ``T`` or ``q_seed`` is malformed.
    """
    Ta = _check_poses(T)
    if Ta.shape != (4, 4):
        raise ArmtrajError(f"ik_all: T must be one (4, 4) pose, got {Ta.shape}", field="T")
    seed = np.zeros(robot.dof) if q_seed is None else robot.check_q(q_seed, "q_seed")
    if seed.shape != (robot.dof,):
        raise ArmtrajError(
            f"ik_all: q_seed must have shape ({robot.dof},), got {seed.shape}", field="q_seed"
        )
    solver = _solver_info(robot)
    if solver is None:
        from armtraj.robot.ik_numeric import numeric_all

        return numeric_all(robot, Ta, seed)
    cf = _closed_form(robot, solver, Ta[None], seed[None])
    if cf.miss[0] > IK_POS_TOL:
        raise _unreachable(robot, Ta, float(cf.miss[0]), None)
    q, inside = wrap_into_limits(robot, cf.q[0])
    return IKSolutions(
        q=q,
        labels=_LABELS,
        within_limits=np.all(inside, axis=-1),
        singular=cf.singular[0],
        method=IKMethod.CLOSED_FORM,
    )


def _limit_error(
    robot: Robot, q: FloatArray, inside: np.ndarray, index: int | None, n_checked: int
) -> JointLimitError:
    """The error for solutions ``q (k, dof)`` none of which is inside the limits.

    It names the joint of the solution with the fewest violated joints (then smallest excess).
    """
    lo, hi = robot.q_lower, robot.q_upper
    excess = np.maximum(lo - q, 0.0) + np.maximum(q - hi, 0.0)
    order = np.lexsort((excess.sum(axis=1), (~inside).sum(axis=1)))
    best = int(order[0])
    j = int(np.argmax(excess[best]))
    joint = robot.joints[j]
    where = "" if index is None else f" (pose {index})"
    unit = "rad" if robot.is_revolute[j] else "m"
    return JointLimitError(
        f"ik: no solution{where} within the joint limits of {robot.name} "
        f"({n_checked} checked); nearest needs joint {j + 1} ({joint.name}) = "
        f"{q[best, j]:.6g} {unit}, outside [{lo[j]:.6g}, {hi[j]:.6g}] {unit}",
        joint=j + 1,
        value=float(q[best, j]),
        lower=float(lo[j]),
        upper=float(hi[j]),
        index=index,
    )


def _singular_error(robot: Robot, q: FloatArray, index: int | None) -> SingularityError:
    measure = float(robot.singularity_measure(q))
    where = "" if index is None else f" (pose {index})"
    return SingularityError(
        f"ik: the solution{where} is singular (measure {measure:.3g}, singular below "
        f"{SINGULAR_TOL:g}); a unique solution was required",
        measure=measure,
        index=index,
        q=q.copy(),
    )


def _nearest(
    robot: Robot, sols: IKSolutions, q_near: FloatArray, index: int | None = None
) -> tuple[int, FloatArray]:
    """Index and wrapped value of the in-limit solution nearest ``q_near``."""
    q, inside = wrap_into_limits(robot, np.asarray(sols.q), q_near)
    ok = np.all(inside, axis=-1)
    if not np.any(ok):
        raise _limit_error(robot, q, inside, index, len(sols))
    dist = np.where(ok, np.sum((q - q_near) ** 2, axis=-1), np.inf)
    k = int(np.argmin(dist))
    return k, q[k]


def ik(
    robot: Robot,
    T: ArrayLike,
    q_near: ArrayLike,
    *,
    require_unique: bool = False,
    tol: float = IK_POS_TOL,
    rot_tol: float = IK_ROT_TOL,
    max_iter: int = 100,
) -> FloatArray:
    """The inverse-kinematics solution nearest ``q_near`` within the joint limits.

    One pose: of all solutions (closed form, or numerical for other robots), wrapped by 2π
    towards ``q_near``, the in-limit one nearest to ``q_near`` (Euclidean in joint space).

    A batch ``(N, 4, 4)``: pose 0 is solved as above; every later pose keeps the shoulder and
    elbow branch of pose 0 and takes, of that branch's two wrist solutions, the one nearest the
    previous pose's solution after 2π unwrapping. The result is continuous: no 2π jumps, no
    shoulder or elbow branch change, and a wrist that passes through its singularity goes on
    smoothly to the other wrist label instead of jumping by π. At an exact wrist singularity
    the free joint 4 keeps the previous value. For a robot without closed form each pose is
    solved numerically from the previous solution, and the answers are Newton-refined to
    rounding level (:func:`armtraj.robot.ik_numeric.polish`).

    Args:
        robot: The robot.
        T: ``(4, 4)`` or ``(N, 4, 4)`` tool poses in the base-reference frame, m.
        q_near: ``(dof,)`` reference configuration (the seed), rad or m.
        require_unique: Raise :class:`SingularityError` when a returned solution is singular
            (not isolated, or where branches coincide).
        tol: Position tolerance of the numerical solver, m.
        rot_tol: Orientation tolerance of the numerical solver, rad.
        max_iter: Iteration limit of the numerical solver per start.

    Returns:
        ``(dof,)`` or ``(N, dof)`` joint positions.

    Raises:
        UnreachableError: A pose is out of reach (``distance`` in m, ``index`` of the pose).
        JointLimitError: No solution within the limits, or the continuous solution leaves them
            (``joint`` 1-based, ``value``, ``lower``, ``upper``, ``index``).
        SingularityError: ``require_unique`` and a solution is singular.
    """
    Ta = _check_poses(T)
    qn = robot.check_q(q_near, "q_near")
    if qn.shape != (robot.dof,):
        raise ArmtrajError(
            f"ik: q_near must have shape ({robot.dof},), got {qn.shape}", field="q_near"
        )
    solver = _solver_info(robot)
    if solver is None:
        from armtraj.robot.ik_numeric import numeric_ik

        return numeric_ik(
            robot,
            Ta,
            qn,
            require_unique=require_unique,
            tol=tol,
            rot_tol=rot_tol,
            max_iter=max_iter,
        )
    if Ta.ndim == 2:
        sols = ik_all(robot, Ta, q_seed=qn)
        k, q = _nearest(robot, sols, qn)
        if require_unique and sols.singular[k]:
            raise _singular_error(robot, q, None)
        return q
    return _ik_path(robot, solver, Ta.reshape(-1, 4, 4), qn, require_unique).reshape(
        *Ta.shape[:-2], robot.dof
    )


def _ik_path(
    robot: Robot, solver: _PumaSolver, T: FloatArray, qn: FloatArray, require_unique: bool
) -> FloatArray:
    """Continuous closed-form IK along ``T (N, 4, 4)``; see :func:`ik`."""
    n = T.shape[0]
    if n == 0:
        return np.zeros((0, robot.dof))
    cf = _closed_form(robot, solver, T, np.broadcast_to(qn, (n, robot.dof)))
    bad = np.flatnonzero(cf.miss > IK_POS_TOL)
    if bad.size:
        i = int(bad[0])
        raise _unreachable(robot, T[i], float(cf.miss[i]), i)
    first = IKSolutions(
        q=wrap_into_limits(robot, cf.q[0])[0],
        labels=_LABELS,
        within_limits=np.ones(8, bool),
        singular=cf.singular[0],
        method=IKMethod.CLOSED_FORM,
    )
    k0, q0 = _nearest(robot, first, qn, 0)
    arm = k0 // 2  # the two wrist variants of one shoulder/elbow branch are 2 arm, 2 arm + 1
    cols = [2 * arm, 2 * arm + 1]
    cand = np.ascontiguousarray(cf.q[:, cols])
    out = select_continuous(
        cand,
        np.ascontiguousarray(cf.wrist_free[:, cols]),
        np.ascontiguousarray(cf.dq6_dq4[:, cols]),
        q0,
        robot.is_revolute,
    )
    lo, hi = robot.q_lower, robot.q_upper
    outside = (out < lo - _LIMIT_TOL) | (out > hi + _LIMIT_TOL)
    if np.any(outside):
        i, j = (int(v) for v in np.argwhere(outside)[0])
        unit = "rad" if robot.is_revolute[j] else "m"
        raise JointLimitError(
            f"ik: the continuous solution leaves the joint limits of {robot.name} at pose {i} "
            f"of {n}: joint {j + 1} ({robot.joints[j].name}) = {out[i, j]:.6g} {unit}, "
            f"outside [{lo[j]:.6g}, {hi[j]:.6g}] {unit}",
            joint=j + 1,
            value=float(out[i, j]),
            lower=float(lo[j]),
            upper=float(hi[j]),
            index=i,
        )
    if require_unique:
        # a chosen wrist variant is singular iff its branch column is flagged
        sing = cf.singular[:, cols]
        chosen = _chosen_columns(cand, out, robot.is_revolute)
        flagged = np.flatnonzero(sing[np.arange(n), chosen])
        if flagged.size:
            i = int(flagged[0])
            raise _singular_error(robot, out[i], i)
    return out


def _chosen_columns(cand: FloatArray, out: FloatArray, rev: np.ndarray) -> np.ndarray:
    """Which of the candidate columns each output row came from (nearest modulo 2π)."""
    d = cand - out[:, None, :]
    d = np.where(rev, _wrap_pi(d), d)
    return np.argmin(np.sum(d * d, axis=-1), axis=1)


# ---------------------------------------------------------------------------- continuity
def select_continuous_reference(
    cand: FloatArray, wrist_free: np.ndarray, slope: FloatArray, q0: FloatArray, rev: np.ndarray
) -> FloatArray:
    """Pure-Python reference of :func:`select_continuous` (same arguments and result)."""
    n, k, dof = cand.shape
    out = np.empty((n, dof))
    prev = np.array(q0, dtype=float)
    for i in range(n):
        best = cand[i, 0].copy()
        best_d = math.inf
        for c in range(k):
            x = cand[i, c].copy()
            if wrist_free[i, c]:
                delta = prev[3] - x[3]
                x[3] += delta
                x[5] += slope[i, c] * delta
            for j in range(dof):
                if rev[j]:
                    x[j] += TWO_PI * round((prev[j] - x[j]) / TWO_PI)
            d = float(np.sum((x - prev) ** 2))
            if d < best_d:
                best_d, best = d, x
        out[i] = best
        prev = best
    return out


@numba.njit(cache=True)
def _select_kernel(
    cand: FloatArray,
    wrist_free: np.ndarray,
    slope: FloatArray,
    q0: FloatArray,
    rev: np.ndarray,
    out: FloatArray,
) -> None:  # pragma: no cover - compiled; tested against the reference
    n, k, dof = cand.shape
    prev = q0.copy()
    x = np.empty(dof)
    for i in range(n):
        best_d = np.inf
        for c in range(k):
            for j in range(dof):
                x[j] = cand[i, c, j]
            if wrist_free[i, c]:
                delta = prev[3] - x[3]
                x[3] += delta
                x[5] += slope[i, c] * delta
            d = 0.0
            for j in range(dof):
                if rev[j]:
                    x[j] += TWO_PI * np.round((prev[j] - x[j]) / TWO_PI)
                d += (x[j] - prev[j]) ** 2
            if d < best_d:
                best_d = d
                for j in range(dof):
                    out[i, j] = x[j]
        for j in range(dof):
            prev[j] = out[i, j]


def select_continuous(
    cand: FloatArray, wrist_free: np.ndarray, slope: FloatArray, q0: FloatArray, rev: np.ndarray
) -> FloatArray:
    """Pick, pose after pose, the candidate nearest the previous pick, unwrapped by 2π.

    Args:
        cand: ``(N, k, dof)`` candidate solutions per pose.
        wrist_free: ``(N, k)`` bool: the candidate is a degenerate wrist solution whose joint 4
            is free; it is moved to the previous joint-4 value (joint 6 follows by ``slope``).
        slope: ``(N, k)`` ``dq6/dq4`` along the degenerate family.
        q0: ``(dof,)`` the solution before pose 0.
        rev: ``(dof,)`` revolute mask (only those are unwrapped).

    Returns:
        ``(N, dof)`` the continuous selection.
    """
    out = np.empty((cand.shape[0], cand.shape[2]))
    _select_kernel(cand, wrist_free, slope, np.asarray(q0, float), rev, out)
    return out


def ik_numeric(
    robot: Robot,
    T: ArrayLike,
    q_seed: ArrayLike,
    *,
    tol: float = IK_POS_TOL,
    rot_tol: float = IK_ROT_TOL,
    max_iter: int = 100,
) -> FloatArray:
    """Numerical IK (damped least squares / Levenberg-Marquardt) from a seed, within limits.

    See :func:`armtraj.robot.ik_numeric.solve`. Works for any robot (also PUMA-type ones).

    Args:
        robot: The robot.
        T: ``(4, 4)`` or ``(N, 4, 4)`` tool poses in the base-reference frame, m.
        q_seed: ``(dof,)`` or ``(N, dof)`` seeds, rad or m.
        tol: Position tolerance, m.
        rot_tol: Orientation tolerance, rad.
        max_iter: Iteration limit.

    Returns:
        ``(dof,)`` or ``(N, dof)`` joint positions inside the limits.

    Raises:
        UnreachableError: The solver did not converge (``distance``: the smallest position
            residual it reached, m; ``index`` of the pose).
    """
    from armtraj.robot.ik_numeric import solve

    return solve(robot, T, q_seed, tol=tol, rot_tol=rot_tol, max_iter=max_iter)
