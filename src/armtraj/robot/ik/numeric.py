"""Numerical inverse kinematics: Levenberg-Marquardt with joint-limit projection.

For a pose error ``e = [p* - p(q); log(R* R(q)ᵀ)]`` (m, rad; world frame) and the
geometric Jacobian ``J(q)`` (rows ``[v; ω]``), one step is the damped least-squares step

    ``Δq = Jᵀ (J Jᵀ + λ I)⁻¹ e``,

followed by projection onto the joint limits, ``q ← clip(q + Δq, lower, upper)``. A step is
accepted when it lowers ``|e|²``; then ``λ`` shrinks (towards Gauss-Newton, quadratic
convergence), otherwise it grows (towards gradient descent) and the step is retried. The solver
stops when ``|e_p| <= tol`` and ``|e_r| <= rot_tol``.

The compiled kernel (:func:`solve`) runs one pose after another; :func:`solve_reference` is the
same algorithm in plain NumPy on top of ``Robot.fk`` and ``Robot.jacobian``, used by the tests.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numba
import numpy as np

from armtraj._kernel_cache import depends_on
from armtraj._typing import ArrayLike, FloatArray, kernel_input
from armtraj.errors import ArmtrajError
from armtraj.robot import kinematics
from armtraj.robot.ik.errors import limit_error, not_converged_error, singular_error
from armtraj.robot.ik.poses import check_poses, wrap_into_limits
from armtraj.robot.ik.protocol import IKMethod, IKSolutions
from armtraj.robot.kinematics import affine_mul, joint_matrix
from armtraj.tolerances import IK_POS_TOL, IK_ROT_TOL, SINGULAR_TOL

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.robot.model import Robot

__all__ = [
    "multistart_seeds",
    "numeric_all",
    "numeric_ik",
    "polish",
    "run_batch",
    "solve",
    "solve_reference",
]

#: Initial, smallest and largest LM damping (m², the scale of J Jᵀ for arms of about 1 m).
_LAMBDA0 = 1e-2
_LAMBDA_MIN = 1e-12
_LAMBDA_MAX = 1e8
#: Largest joint step per iteration, rad or m (keeps early steps inside the linear region).
_MAX_STEP = 0.5
#: Number of deterministic starts of the multi-start search.
_N_STARTS = 48
#: Two solutions closer than this (max abs difference after 2π wrapping) are the same, rad or m.
_DEDUP_TOL = 1e-6
#: Newton steps of :func:`polish` (each squares the residual; two reach rounding from 1e-9).
_POLISH_STEPS = 3


# ---------------------------------------------------------------------------- compiled
@numba.njit(cache=True, inline="always")
def _log_rotation(R: FloatArray, out: FloatArray) -> None:  # pragma: no cover - compiled
    """``out = vee(log R)`` for a rotation matrix ``R`` (3, 3)."""
    vx = 0.5 * (R[2, 1] - R[1, 2])
    vy = 0.5 * (R[0, 2] - R[2, 0])
    vz = 0.5 * (R[1, 0] - R[0, 1])
    s = math.sqrt(vx * vx + vy * vy + vz * vz)
    c = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    th = math.atan2(s, c)
    if s > 1e-7:
        f = th / s
        out[0], out[1], out[2] = vx * f, vy * f, vz * f
    elif c > 0.0:
        out[0], out[1], out[2] = vx, vy, vz
    else:  # angle near π: axis from the diagonal of (R + I) / 2
        ax = math.sqrt(max(0.5 * (R[0, 0] + 1.0), 0.0))
        ay = math.sqrt(max(0.5 * (R[1, 1] + 1.0), 0.0))
        az = math.sqrt(max(0.5 * (R[2, 2] + 1.0), 0.0))
        if ax >= ay and ax >= az:
            ay = math.copysign(ay, R[0, 1] + R[1, 0])
            az = math.copysign(az, R[0, 2] + R[2, 0])
        elif ay >= az:
            ax = math.copysign(ax, R[0, 1] + R[1, 0])
            az = math.copysign(az, R[1, 2] + R[2, 1])
        else:
            ax = math.copysign(ax, R[0, 2] + R[2, 0])
            ay = math.copysign(ay, R[1, 2] + R[2, 1])
        out[0], out[1], out[2] = th * ax, th * ay, th * az


@numba.njit(cache=True)
def _error_jacobian(
    q: FloatArray,
    target: FloatArray,
    C0: FloatArray,
    C1: FloatArray,
    C2: FloatArray,
    rev: np.ndarray,
    off: FloatArray,
    pre: FloatArray,
    axes: FloatArray,
    base: FloatArray,
    tool: FloatArray,
    e: FloatArray,
    J: FloatArray,
    work: FloatArray,
) -> float:  # pragma: no cover - compiled
    """Pose error ``e (6,)`` and geometric Jacobian ``J (6, dof)`` at ``q``; returns ``|e|²``.

    ``work`` is scratch of shape ``(dof + 4, 3, 4)``: ``work[i, :, 3]`` holds the point and
    ``work[i, :, 0]`` the axis of joint ``i``.
    """
    dof = q.shape[0]
    T = work[dof]
    W = work[dof + 1]
    A = work[dof + 2]
    F = work[dof + 3]
    for r in range(3):
        for k in range(4):
            T[r, k] = base[r, k]
    for i in range(dof):
        affine_mul(T, pre[i], F)
        for r in range(3):
            work[i, r, 3] = F[r, 3]
            work[i, r, 0] = F[r, 0] * axes[i, 0] + F[r, 1] * axes[i, 1] + F[r, 2] * axes[i, 2]
        joint_matrix(C0, C1, C2, rev, off, i, q[i], A)
        affine_mul(T, A, W)
        for r in range(3):
            for k in range(4):
                T[r, k] = W[r, k]
    affine_mul(T, tool, W)
    for r in range(3):
        e[r] = target[r, 3] - W[r, 3]
    Rerr = np.empty((3, 3))
    for r in range(3):
        for k in range(3):
            Rerr[r, k] = target[r, 0] * W[k, 0] + target[r, 1] * W[k, 1] + target[r, 2] * W[k, 2]
    rv = np.empty(3)
    _log_rotation(Rerr, rv)
    e[3], e[4], e[5] = rv[0], rv[1], rv[2]
    px, py, pz = W[0, 3], W[1, 3], W[2, 3]
    for i in range(dof):
        zx, zy, zz = work[i, 0, 0], work[i, 1, 0], work[i, 2, 0]
        if rev[i]:
            dx, dy, dz = px - work[i, 0, 3], py - work[i, 1, 3], pz - work[i, 2, 3]
            J[0, i] = zy * dz - zz * dy
            J[1, i] = zz * dx - zx * dz
            J[2, i] = zx * dy - zy * dx
            J[3, i], J[4, i], J[5, i] = zx, zy, zz
        else:
            J[0, i], J[1, i], J[2, i] = zx, zy, zz
            J[3, i], J[4, i], J[5, i] = 0.0, 0.0, 0.0
    s = 0.0
    for r in range(6):
        s += e[r] * e[r]
    return s


@numba.njit(cache=True)
def _dls_step(J: FloatArray, e: FloatArray, lam: float, dq: FloatArray) -> None:
    """``dq = Jᵀ (J Jᵀ + λ I)⁻¹ e`` by a 6x6 Cholesky solve."""  # pragma: no cover - compiled
    dof = J.shape[1]
    A = np.empty((6, 6))
    for r in range(6):
        for c in range(r + 1):
            s = 0.0
            for k in range(dof):
                s += J[r, k] * J[c, k]
            A[r, c] = s
        A[r, r] += lam
    L = np.zeros((6, 6))
    for r in range(6):
        for c in range(r + 1):
            s = A[r, c]
            for k in range(c):
                s -= L[r, k] * L[c, k]
            if r == c:
                L[r, r] = math.sqrt(max(s, 1e-300))
            else:
                L[r, c] = s / L[c, c]
    y = np.empty(6)
    for r in range(6):
        s = e[r]
        for k in range(r):
            s -= L[r, k] * y[k]
        y[r] = s / L[r, r]
    for r in range(5, -1, -1):
        s = y[r]
        for k in range(r + 1, 6):
            s -= L[k, r] * y[k]
        y[r] = s / L[r, r]
    big = 0.0
    for k in range(dof):
        s = 0.0
        for r in range(6):
            s += J[r, k] * y[r]
        dq[k] = s
        big = max(big, abs(s))
    if big > 0.5:  # _MAX_STEP
        f = 0.5 / big
        for k in range(dof):
            dq[k] *= f


@numba.njit(cache=True)
def _lm_kernel(
    targets: FloatArray,
    seeds: FloatArray,
    chain: bool,
    C0: FloatArray,
    C1: FloatArray,
    C2: FloatArray,
    rev: np.ndarray,
    off: FloatArray,
    pre: FloatArray,
    axes: FloatArray,
    base: FloatArray,
    tool: FloatArray,
    lo: FloatArray,
    hi: FloatArray,
    tol: float,
    rot_tol: float,
    max_iter: int,
    out: FloatArray,
    resid: FloatArray,
    status: np.ndarray,
) -> int:  # pragma: no cover - compiled; tested against solve_reference
    """Solve every pose; with ``chain`` pose ``n`` starts from pose ``n - 1``'s answer.

    Returns the index of the first failed pose when chaining (``-1`` if none); without chaining
    every pose is attempted. ``resid[n] = (|e_p|, |e_r|)``, ``status[n]`` = 1 on success.
    """
    n_s, dof = seeds.shape
    work = np.empty((dof + 4, 3, 4))
    e = np.empty(6)
    e_try = np.empty(6)
    J = np.empty((6, dof))
    J_try = np.empty((6, dof))
    q = np.empty(dof)
    q_try = np.empty(dof)
    dq = np.empty(dof)
    for n in range(n_s):
        for j in range(dof):
            x = out[n - 1, j] if (chain and n > 0) else seeds[n, j]
            q[j] = min(max(x, lo[j]), hi[j])
        err = _error_jacobian(
            q, targets[n], C0, C1, C2, rev, off, pre, axes, base, tool, e, J, work
        )
        lam = 1e-2  # _LAMBDA0
        ok = False
        for _ in range(max_iter):
            ep = math.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2)
            er = math.sqrt(e[3] ** 2 + e[4] ** 2 + e[5] ** 2)
            if ep <= tol and er <= rot_tol:
                ok = True
                break
            improved = False
            while lam < 1e8:  # _LAMBDA_MAX
                _dls_step(J, e, lam, dq)
                for j in range(dof):
                    q_try[j] = min(max(q[j] + dq[j], lo[j]), hi[j])
                err_try = _error_jacobian(
                    q_try,
                    targets[n],
                    C0,
                    C1,
                    C2,
                    rev,
                    off,
                    pre,
                    axes,
                    base,
                    tool,
                    e_try,
                    J_try,
                    work,
                )
                if err_try < err:
                    improved = True
                    break
                lam *= 4.0
            if not improved:
                break
            err = err_try
            for j in range(dof):
                q[j] = q_try[j]
            e[:] = e_try
            J[:, :] = J_try
            lam = max(lam / 3.0, 1e-12)  # _LAMBDA_MIN
        else:
            ep = math.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2)
            er = math.sqrt(e[3] ** 2 + e[4] ** 2 + e[5] ** 2)
            ok = ep <= tol and er <= rot_tol
        for j in range(dof):
            out[n, j] = q[j]
        resid[n, 0] = math.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2)
        resid[n, 1] = math.sqrt(e[3] ** 2 + e[4] ** 2 + e[5] ** 2)
        status[n] = 1 if ok else 0
        if chain and not ok:
            return n
    return -1


# The kernels call the joint-transform kernels of armtraj.robot.kinematics (inlined): their disk
# cache is renewed when that file changes.
depends_on(_error_jacobian, kinematics)
depends_on(_lm_kernel, kinematics)


def _robot_arrays(robot: Robot) -> tuple[FloatArray, ...]:
    ch = robot.chain
    return ch.C0, ch.C1, ch.C2, ch.revolute, ch.offsets, ch.T_pre, ch.axes, ch.base, ch.tool


def run_batch(
    robot: Robot,
    T: FloatArray,
    seeds: FloatArray,
    *,
    chain: bool,
    tol: float,
    rot_tol: float,
    max_iter: int,
    bounded: bool = True,
) -> tuple[FloatArray, FloatArray, np.ndarray, int]:
    """Run the compiled LM kernel on poses ``T (N, 4, 4)`` from ``seeds (N, dof)``.

    Args:
        robot: The robot.
        T: ``(N, 4, 4)`` tool poses in the world frame, m (C-contiguous or not).
        seeds: ``(N, dof)`` seeds, rad or m; with ``chain`` only row 0 is used.
        chain: Seed each pose with the previous answer and stop at the first failure.
        tol: Position tolerance, m.
        rot_tol: Orientation tolerance, rad.
        max_iter: Accepted-step limit per pose.
        bounded: Project onto the joint limits (else solve unbounded).

    Returns:
        ``(q (N, dof), residuals (N, 2) [m, rad], converged (N,) bool, first failure or -1)``.
    """
    n = T.shape[0]
    out = np.empty((n, robot.dof))
    resid = np.empty((n, 2))
    status = np.zeros(n, dtype=np.int64)
    lo = np.array(robot.q_lower) if bounded else np.full(robot.dof, -np.inf)
    hi = np.array(robot.q_upper) if bounded else np.full(robot.dof, np.inf)
    first_fail = _lm_kernel(
        kernel_input(T),
        kernel_input(seeds),
        chain,
        *_robot_arrays(robot),  # type: ignore[call-arg, arg-type]
        lo,
        hi,
        float(tol),
        float(rot_tol),
        int(max_iter),
        out,
        resid,
        status,
    )
    return out, resid, status.astype(bool), int(first_fail)


def _check_options(tol: float, rot_tol: float, max_iter: int) -> None:
    for name, v in (("tol", tol), ("rot_tol", rot_tol)):
        if not (math.isfinite(v) and v > 0):
            raise ArmtrajError(f"ik: {name} must be finite and > 0, got {v}", field=name, value=v)
    if int(max_iter) < 1:
        raise ArmtrajError(
            f"ik: max_iter must be >= 1, got {max_iter}", field="max_iter", value=max_iter
        )


def solve(
    robot: Robot,
    T: ArrayLike,
    q_seed: ArrayLike,
    *,
    tol: float = IK_POS_TOL,
    rot_tol: float = IK_ROT_TOL,
    max_iter: int = 100,
) -> FloatArray:
    """Levenberg-Marquardt IK of each pose from its own seed, inside the joint limits.

    Args:
        robot: The robot.
        T: ``(4, 4)`` or ``(N, 4, 4)`` tool poses in the world frame, m.
        q_seed: ``(dof,)`` (shared) or ``(N, dof)`` seeds, rad or m.
        tol: Position tolerance, m.
        rot_tol: Orientation tolerance, rad.
        max_iter: Accepted-step limit per pose.

    Returns:
        ``(dof,)`` or ``(N, dof)`` joint positions.

    Raises:
        UnreachableError: A pose did not converge (``distance`` = its remaining position
            residual in m, an upper bound on the miss if the pose is unreachable; ``index``).
    """
    _check_options(tol, rot_tol, max_iter)
    Ta = check_poses(T)
    single = Ta.ndim == 2
    Tb = Ta.reshape(-1, 4, 4)
    seeds = np.broadcast_to(robot.check_q(q_seed, "q_seed"), (Tb.shape[0], robot.dof))
    out, resid, ok, _ = run_batch(
        robot, Tb, seeds, chain=False, tol=tol, rot_tol=rot_tol, max_iter=max_iter
    )
    if not np.all(ok):
        i = int(np.flatnonzero(~ok)[0])
        raise not_converged_error(robot, Tb[i], resid[i], None if single else i, "from its seed")
    return out[0] if single else out.reshape(*Ta.shape[:-2], robot.dof)


def solve_reference(
    robot: Robot,
    T: FloatArray,
    q_seed: FloatArray,
    *,
    tol: float = IK_POS_TOL,
    rot_tol: float = IK_ROT_TOL,
    max_iter: int = 100,
) -> tuple[FloatArray, bool]:
    """The same LM iteration as the kernel, in NumPy on ``Robot.fk``/``Robot.jacobian``.

    Args:
        robot: The robot.
        T: ``(4, 4)`` target pose.
        q_seed: ``(dof,)`` seed.
        tol: Position tolerance, m.
        rot_tol: Orientation tolerance, rad.
        max_iter: Accepted-step limit.

    Returns:
        ``(q (dof,), converged)``.
    """
    from scipy.spatial.transform import Rotation

    lo, hi = robot.q_lower, robot.q_upper

    def err_of(q: FloatArray) -> tuple[FloatArray, FloatArray]:
        Tq = robot.fk(q)
        e = np.concatenate(
            [T[:3, 3] - Tq[:3, 3], Rotation.from_matrix(T[:3, :3] @ Tq[:3, :3].T).as_rotvec()]
        )
        return e, robot.jacobian(q)

    q = np.clip(np.asarray(q_seed, float), lo, hi)
    e, J = err_of(q)
    lam = _LAMBDA0
    for _ in range(max_iter):
        if np.linalg.norm(e[:3]) <= tol and np.linalg.norm(e[3:]) <= rot_tol:
            return q, True
        while lam < _LAMBDA_MAX:
            dq = J.T @ np.linalg.solve(J @ J.T + lam * np.eye(6), e)
            big = np.max(np.abs(dq))
            if big > _MAX_STEP:
                dq *= _MAX_STEP / big
            q_try = np.clip(q + dq, lo, hi)
            e_try, J_try = err_of(q_try)
            if e_try @ e_try < e @ e:
                break
            lam *= 4.0
        else:
            return q, False
        q, e, J = q_try, e_try, J_try
        lam = max(lam / 3.0, _LAMBDA_MIN)
    return q, bool(np.linalg.norm(e[:3]) <= tol and np.linalg.norm(e[3:]) <= rot_tol)


# ---------------------------------------------------------------------------- polishing
def _pose_residual(robot: Robot, T: FloatArray, q: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Small-error pose residual ``e (N, 6) = [p* - p(q); vee(skew(R* R(q)ᵀ))]`` and ``|e|²``."""
    Tq = robot.fk(q)
    Re = T[:, :3, :3] @ np.swapaxes(Tq[:, :3, :3], 1, 2)
    e = np.empty((q.shape[0], 6))
    e[:, :3] = T[:, :3, 3] - Tq[:, :3, 3]
    e[:, 3] = 0.5 * (Re[:, 2, 1] - Re[:, 1, 2])
    e[:, 4] = 0.5 * (Re[:, 0, 2] - Re[:, 2, 0])
    e[:, 5] = 0.5 * (Re[:, 1, 0] - Re[:, 0, 1])
    return e, np.einsum("ni,ni->n", e, e)


def polish(robot: Robot, T: FloatArray, q: FloatArray) -> FloatArray:
    """Newton-refine converged IK solutions down to rounding level.

    The LM solver stops as soon as the residual is below ``IK_POS_TOL`` / ``IK_ROT_TOL``, so a
    solution carries an error of up to about 1e-9 rad that differs from pose to pose. A joint
    path interpolated between such knots turns that noise into rate errors of order
    ``1e-9 / h`` and ``1e-9 / h²`` (``h`` the knot spacing), which no refinement removes. Up to
    :data:`_POLISH_STEPS` undamped Gauss-Newton steps ``Δq = J⁺ e`` (``J⁻¹ e`` for six joints)
    bring the residual to rounding level (quadratic convergence from a residual of 1e-9); a step
    is kept for a pose only where it lowers ``|e|²`` (so near a singularity, where the step is
    ill-conditioned, the LM answer is kept) and the result stays within the joint limits.

    Args:
        robot: The robot.
        T: ``(N, 4, 4)`` target poses.
        q: ``(N, dof)`` solutions with a small residual.

    Returns:
        ``(N, dof)`` refined solutions (a new array).
    """
    q = np.array(q, dtype=float)
    if q.shape[0] == 0:
        return q
    lo, hi = robot.q_lower, robot.q_upper
    e, err = _pose_residual(robot, T, q)
    for _ in range(_POLISH_STEPS):
        active = err > 0.0
        if not np.any(active):
            break
        J = robot.jacobian(q)
        with np.errstate(all="ignore"):
            if robot.dof == 6:
                try:
                    dq = np.linalg.solve(J, e[..., None])[..., 0]
                except np.linalg.LinAlgError:  # an exactly singular J: per-pose least squares
                    dq = np.einsum("nij,nj->ni", np.linalg.pinv(J), e)
            else:
                dq = np.einsum("nij,nj->ni", np.linalg.pinv(J), e)
            q_try = np.clip(q + np.where(np.isfinite(dq), dq, 0.0), lo, hi)
        e_try, err_try = _pose_residual(robot, T, q_try)
        better = active & (err_try < err)
        if not np.any(better):
            break
        q[better], e[better], err[better] = q_try[better], e_try[better], err_try[better]
    return q


# ---------------------------------------------------------------------------- multi-start
def multistart_seeds(robot: Robot, q_seed: FloatArray, n: int = _N_STARTS) -> FloatArray:
    """Deterministic starts: ``q_seed`` then an unscrambled Halton set over the joint ranges.

    Each revolute joint's range is its limits clipped to ``[-π, π]`` (the full limits where that
    is empty); an unlimited prismatic joint uses ``[-1, 1]`` m.

    Returns:
        ``(n + 1, dof)`` seeds.
    """
    from scipy.stats import qmc

    lo = np.array(robot.q_lower, dtype=float)
    hi = np.array(robot.q_upper, dtype=float)
    rev = robot.is_revolute
    span = np.where(rev, math.pi, 1.0)
    clo, chi = np.maximum(lo, -span), np.minimum(hi, span)
    empty = clo >= chi
    clo, chi = np.where(empty, lo, clo), np.where(empty, hi, chi)
    u = qmc.Halton(d=robot.dof, scramble=False).random(n + 1)[1:]
    return np.vstack([np.clip(q_seed, lo, hi), clo + u * (chi - clo)])


def _dedup(robot: Robot, q: FloatArray) -> FloatArray:
    keep: list[FloatArray] = []
    for x in q:
        for y in keep:
            d = x - y
            d = np.where(robot.is_revolute, (d + math.pi) % (2 * math.pi) - math.pi, d)
            if np.max(np.abs(d)) < _DEDUP_TOL:
                break
        else:
            keep.append(x)
    return np.array(keep).reshape(-1, robot.dof)


def _starts(
    robot: Robot,
    T: FloatArray,
    q_seed: FloatArray,
    *,
    bounded: bool,
    tol: float,
    rot_tol: float,
    max_iter: int,
) -> tuple[FloatArray, FloatArray]:
    """Converged distinct solutions and the smallest residual reached.

    Returns ``(k, dof)`` solutions ordered by distance from ``q_seed``, and ``(2,)`` residuals.
    """
    seeds = multistart_seeds(robot, q_seed)
    Tb = np.broadcast_to(T, (seeds.shape[0], 4, 4))
    out, resid, ok, _ = run_batch(
        robot, Tb, seeds, chain=False, tol=tol, rot_tol=rot_tol, max_iter=max_iter, bounded=bounded
    )
    best = resid[int(np.argmin(resid[:, 0] + resid[:, 1]))]
    sols = out[ok]
    if sols.shape[0]:
        d = sols - q_seed
        d = np.where(robot.is_revolute, (d + math.pi) % (2 * math.pi) - math.pi, d)
        sols = sols[np.argsort(np.sum(d * d, axis=1), kind="stable")]
    return _dedup(robot, sols), best


def numeric_all(
    robot: Robot,
    T: FloatArray,
    q_seed: FloatArray,
    *,
    tol: float = IK_POS_TOL,
    rot_tol: float = IK_ROT_TOL,
    max_iter: int = 100,
) -> IKSolutions:
    """Every solution found by a deterministic multi-start (see :func:`multistart_seeds`).

    The starts run without joint limits so that solutions outside them are found and reported
    (``within_limits = False``) after 2π wrapping, like the closed form.

    Raises:
        UnreachableError: No start converged (``distance``: smallest position residual, m).
    """
    sols, best = _starts(
        robot, T, q_seed, bounded=False, tol=tol, rot_tol=rot_tol, max_iter=max_iter
    )
    if sols.shape[0] == 0:
        raise not_converged_error(robot, T, best, None, f"from {_N_STARTS + 1} starts")
    q, inside = wrap_into_limits(robot, sols)
    return IKSolutions(
        q=q,
        labels=tuple(f"numeric-{i + 1}" for i in range(q.shape[0])),
        within_limits=np.all(inside, axis=-1),
        singular=robot.singularity_measure(q) < SINGULAR_TOL,
        method=IKMethod.NUMERIC,
    )


def _one_pose(
    robot: Robot,
    T: FloatArray,
    q_near: FloatArray,
    index: int | None,
    *,
    tol: float,
    rot_tol: float,
    max_iter: int,
) -> FloatArray:
    """Nearest in-limit solution of one pose when the seeded solve failed.

    A bounded multi-start first, then (to tell a limit problem from an unreachable pose) an
    unbounded one.
    """
    sols, best = _starts(
        robot, T, q_near, bounded=True, tol=tol, rot_tol=rot_tol, max_iter=max_iter
    )
    if sols.shape[0]:
        q, inside = wrap_into_limits(robot, sols, q_near)
        ok = np.all(inside, axis=-1)
        d = np.where(ok, np.sum((q - q_near) ** 2, axis=-1), np.inf)
        return q[int(np.argmin(d))]
    free, best_free = _starts(
        robot, T, q_near, bounded=False, tol=tol, rot_tol=rot_tol, max_iter=max_iter
    )
    if free.shape[0]:
        q, inside = wrap_into_limits(robot, free, q_near)
        if np.any(np.all(inside, axis=-1)):  # pragma: no cover - bounded search missed it
            ok = np.all(inside, axis=-1)
            return q[int(np.argmax(ok))]
        raise limit_error(robot, q, inside, index, free.shape[0])
    raise not_converged_error(
        robot, T, np.minimum(best, best_free), index, f"from {_N_STARTS + 1} starts"
    )


def numeric_ik(
    robot: Robot,
    T: FloatArray,
    q_near: FloatArray,
    *,
    require_unique: bool = False,
    tol: float = IK_POS_TOL,
    rot_tol: float = IK_ROT_TOL,
    max_iter: int = 100,
) -> FloatArray:
    """``ik`` for robots without a closed form; see :func:`armtraj.robot.ik.ik`.

    A single pose is solved from ``q_near``; a batch from pose to pose, each seeded by the
    previous answer. Where a seeded solve fails, a bounded multi-start picks the in-limit
    solution nearest the seed, and the chain continues from it. The answers are then refined to
    rounding level by :func:`polish`, so that consecutive poses of a path carry no solver noise.
    """
    _check_options(tol, rot_tol, max_iter)
    single = T.ndim == 2
    Tb = np.ascontiguousarray(T.reshape(-1, 4, 4))
    n = Tb.shape[0]
    out = np.empty((n, robot.dof))
    start, prev = 0, q_near
    while start < n:
        seeds = np.empty((n - start, robot.dof))
        seeds[0] = prev
        sol, _, _, fail = run_batch(
            robot, Tb[start:], seeds, chain=True, tol=tol, rot_tol=rot_tol, max_iter=max_iter
        )
        stop = n if fail < 0 else start + fail
        out[start:stop] = sol[: stop - start]
        if fail < 0:
            break
        seed = out[stop - 1] if stop > 0 else q_near
        out[stop] = _one_pose(
            robot,
            Tb[stop],
            seed,
            None if single else stop,
            tol=tol,
            rot_tol=rot_tol,
            max_iter=max_iter,
        )
        start, prev = stop + 1, out[stop]
    out = polish(robot, Tb, out)
    if require_unique:
        meas = robot.singularity_measure(out)
        bad = np.flatnonzero(meas < SINGULAR_TOL)
        if bad.size:
            i = int(bad[0])
            raise singular_error(robot, out[i], None if single else i)
    return out[0] if single else out.reshape(*T.shape[:-2], robot.dof)
