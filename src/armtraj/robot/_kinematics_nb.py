"""Compiled (Numba) kernels for the tool pose, twist and classical acceleration of a batch.

The kernels are the batch twins of the NumPy forward recursion in
:func:`armtraj.robot.kinematics._propagate` (their reference, which the tests compare against).
They work on blocks of :data:`BLOCK` samples laid out sample-innermost, so that every step is a
loop over samples that LLVM vectorises:

1. the block's joint angles and their sines and cosines (vectorised,
   :mod:`armtraj.robot._trig_nb`);
2. the chain's ``z_frames`` (:class:`~armtraj.robot.chain.KinematicChain`): fixed frames ``F_i``
   between motions about (or along) the local z axis. In the running product ``F_0 Z(θ_1) ...
   F_{i-1}`` the z column is joint ``i``'s axis ``z_i`` and the origin a point ``p_i`` on it
   (world frame); a rotation about z only mixes two columns, a translation along z only
   moves the origin, and a DH link's frame (``[[1, 0, 0, a], [0, c, -s, 0], [0, s, c, d]]``)
   multiplies only its non-zero terms;
3. the velocity/acceleration recursion over the joints, from ``z_i``, ``p_i`` and the tool
   point ``p_n``. With ``r = p_{i+1} - p_i`` and ``ż_i = ω_{i-1} × z_i``:

   - revolute: ``α_i = α_{i-1} + z q̈ + ż q̇``, ``ω_i = ω_{i-1} + z q̇``,
     ``a_{i+1} = a_i + α_i × r + ω_i × (ω_i × r)``, ``v_{i+1} = v_i + ω_i × r``;
   - prismatic: ``a_{i+1} = a_i + α_i × r + ω_i × (ω_i × r) + 2 ż q̇ + z q̈``,
     ``v_{i+1} = v_i + ω_i × r + z q̇``, ``ω`` and ``α`` unchanged;
   - where ``F_{i+1}`` does not translate, ``r = 0`` exactly (a spherical wrist, a tool at the
     flange) and only ``ω`` and ``α`` are updated.

   The specialisations drop terms that are exact zeros: the values are the general formulas'
   bit for bit.

Both public kernels run the same core (:func:`_tool_core`), so their common outputs are equal to
the last bit; no floating-point contraction or reordering is allowed, so a sample's result does
not depend on its place in the batch (the vectorised body and the scalar remainder agree).
"""

from __future__ import annotations

import numba
import numpy as np

from armtraj import _kernel_cache
from armtraj._typing import FloatArray
from armtraj.robot import _trig_nb
from armtraj.robot._trig_nb import sincos_into

__all__ = ["BLOCK", "tool_path_kernel", "tool_state_kernel"]

#: Samples per block (the scratch of one block stays in the first-level cache).
BLOCK = 64


@numba.njit(cache=True)
def _tool_core(
    q: FloatArray, qd: FloatArray, qdd: FloatArray, F: FloatArray, rev: np.ndarray,
    off: FloatArray, T_out: FloatArray, v_out: FloatArray, w_out: FloatArray,
    a_out: FloatArray, al_out: FloatArray,
) -> None:  # pragma: no cover - compiled
    """Tool twist ``(v, ω)`` and acceleration ``(a, α)`` per sample; the pose too if asked.

    The pose is written unless ``T_out`` is empty. That is read from its length rather than
    passed as a constant: both public kernels then call one compiled core (a literal flag
    would compile it twice).
    """
    n_s, dof = q.shape
    want_pose = T_out.shape[0] > 0
    # block scratch only (a few tens of kB, whatever the batch size)
    th = np.empty((dof, BLOCK))
    dqv = np.empty((dof, BLOCK))
    ddqv = np.empty((dof, BLOCK))
    sn = np.empty((dof, BLOCK))
    cs = np.empty((dof, BLOCK))
    t = np.empty((12, BLOCK))  # running 3x4 product, row-major entries
    zz = np.empty((dof, 3, BLOCK))
    pp = np.empty((dof + 1, 3, BLOCK))
    st = np.empty((12, BLOCK))  # v, ω, a, α
    same = np.zeros(dof, dtype=np.bool_)  # p_{i+1} = p_i exactly: F_{i+1} does not translate
    for i in range(dof):
        same[i] = F[i + 1, 0, 3] == 0.0 and F[i + 1, 1, 3] == 0.0 and F[i + 1, 2, 3] == 0.0
    dh = np.zeros(dof, dtype=np.bool_)
    for i in range(1, dof):
        dh[i] = (F[i, 0, 0] == 1.0 and F[i, 0, 1] == 0.0 and F[i, 0, 2] == 0.0
                 and F[i, 1, 0] == 0.0 and F[i, 2, 0] == 0.0 and F[i, 1, 3] == 0.0)
    for start in range(0, n_s, BLOCK):
        m = min(BLOCK, n_s - start)
        for k in range(m):
            for i in range(dof):
                th[i, k] = q[start + k, i] + off[i]
                dqv[i, k] = qd[start + k, i]
                ddqv[i, k] = qdd[start + k, i]
        if m < BLOCK:  # the tail of the last block: defined values for the vector kernel
            for i in range(dof):
                for k in range(m, BLOCK):
                    th[i, k] = 0.0
        sincos_into(th.ravel(), sn.ravel(), cs.ravel())
        for r in range(12):
            fr = F[0, r // 4, r % 4]
            for k in range(m):
                t[r, k] = fr
        # --- the chain
        for i in range(dof):
            if i > 0 and dh[i]:
                # F = [[1, 0, 0, a], [0, c, -s, 0], [0, s, c, d]] (a DH link): the general
                # product below with its zero terms left out (bit for bit the same values)
                f11, f12, f21, f22 = F[i, 1, 1], F[i, 1, 2], F[i, 2, 1], F[i, 2, 2]
                f03, f23 = F[i, 0, 3], F[i, 2, 3]
                for rr in range(3):
                    for k in range(m):
                        e0, e1, e2 = t[4 * rr, k], t[4 * rr + 1, k], t[4 * rr + 2, k]
                        e3 = t[4 * rr + 3, k]
                        t[4 * rr + 1, k] = e1 * f11 + e2 * f21
                        t[4 * rr + 2, k] = e1 * f12 + e2 * f22
                        t[4 * rr + 3, k] = e0 * f03 + e2 * f23 + e3
            elif i > 0:
                f00, f01, f02, f03 = F[i, 0, 0], F[i, 0, 1], F[i, 0, 2], F[i, 0, 3]
                f10, f11, f12, f13 = F[i, 1, 0], F[i, 1, 1], F[i, 1, 2], F[i, 1, 3]
                f20, f21, f22, f23 = F[i, 2, 0], F[i, 2, 1], F[i, 2, 2], F[i, 2, 3]
                for rr in range(3):
                    for k in range(m):
                        e0, e1, e2 = t[4 * rr, k], t[4 * rr + 1, k], t[4 * rr + 2, k]
                        e3 = t[4 * rr + 3, k]
                        t[4 * rr, k] = e0 * f00 + e1 * f10 + e2 * f20
                        t[4 * rr + 1, k] = e0 * f01 + e1 * f11 + e2 * f21
                        t[4 * rr + 2, k] = e0 * f02 + e1 * f12 + e2 * f22
                        t[4 * rr + 3, k] = e0 * f03 + e1 * f13 + e2 * f23 + e3
            for rr in range(3):
                for k in range(m):
                    zz[i, rr, k] = t[4 * rr + 2, k]
                    pp[i, rr, k] = t[4 * rr + 3, k]
            if rev[i]:
                for rr in range(3):
                    for k in range(m):
                        c, s = cs[i, k], sn[i, k]
                        e0, e1 = t[4 * rr, k], t[4 * rr + 1, k]
                        t[4 * rr, k] = c * e0 + s * e1
                        t[4 * rr + 1, k] = c * e1 - s * e0
            else:
                for rr in range(3):
                    for k in range(m):
                        t[4 * rr + 3, k] += th[i, k] * t[4 * rr + 2, k]
        # --- the tool frame F_n (its origin is the tool point)
        for rr in range(3):
            for k in range(m):
                e0, e1, e2, e3 = t[4 * rr, k], t[4 * rr + 1, k], t[4 * rr + 2, k], t[4 * rr + 3, k]
                pp[dof, rr, k] = e0 * F[dof, 0, 3] + e1 * F[dof, 1, 3] + e2 * F[dof, 2, 3] + e3
                if want_pose:
                    n = start + k
                    for c4 in range(3):
                        T_out[n, rr, c4] = (e0 * F[dof, 0, c4] + e1 * F[dof, 1, c4]
                                            + e2 * F[dof, 2, c4])
                    T_out[n, rr, 3] = pp[dof, rr, k]
        # --- the rate recursion
        for r in range(12):
            for k in range(m):
                st[r, k] = 0.0
        for i in range(dof):
            isrev = rev[i]
            if isrev and same[i]:
                # the next point coincides with this axis' point (r = 0, e.g. a spherical
                # wrist): only the angular rates change, the cross products with r vanish
                for k in range(m):
                    qdi = dqv[i, k]
                    qddi = ddqv[i, k]
                    zx, zy, zc = zz[i, 0, k], zz[i, 1, k], zz[i, 2, k]
                    wx, wy, wz = st[3, k], st[4, k], st[5, k]
                    st[9, k] += zx * qddi + (wy * zc - wz * zy) * qdi
                    st[10, k] += zy * qddi + (wz * zx - wx * zc) * qdi
                    st[11, k] += zc * qddi + (wx * zy - wy * zx) * qdi
                    st[3, k] = wx + zx * qdi
                    st[4, k] = wy + zy * qdi
                    st[5, k] = wz + zc * qdi
                continue
            for k in range(m):
                vx, vy, vz = st[0, k], st[1, k], st[2, k]
                wx, wy, wz = st[3, k], st[4, k], st[5, k]
                ax, ay, az = st[6, k], st[7, k], st[8, k]
                lx, ly, lz = st[9, k], st[10, k], st[11, k]
                zx, zy, zc = zz[i, 0, k], zz[i, 1, k], zz[i, 2, k]
                qdi = dqv[i, k]
                qddi = ddqv[i, k]
                # axis i is fixed in link i - 1: ż = ω_{i-1} × z
                dx = wy * zc - wz * zy
                dy = wz * zx - wx * zc
                dz = wx * zy - wy * zx
                rx = pp[i + 1, 0, k] - pp[i, 0, k]
                ry = pp[i + 1, 1, k] - pp[i, 1, k]
                rz = pp[i + 1, 2, k] - pp[i, 2, k]
                if isrev:
                    lx += zx * qddi + dx * qdi
                    ly += zy * qddi + dy * qdi
                    lz += zc * qddi + dz * qdi
                    wx += zx * qdi
                    wy += zy * qdi
                    wz += zc * qdi
                # ω × r, α × r and ω × (ω × r) with the (updated) link-i rates
                cx = wy * rz - wz * ry
                cy = wz * rx - wx * rz
                cz = wx * ry - wy * rx
                ax += (ly * rz - lz * ry) + (wy * cz - wz * cy)
                ay += (lz * rx - lx * rz) + (wz * cx - wx * cz)
                az += (lx * ry - ly * rx) + (wx * cy - wy * cx)
                vx += cx
                vy += cy
                vz += cz
                if not isrev:
                    ax += 2.0 * dx * qdi + zx * qddi
                    ay += 2.0 * dy * qdi + zy * qddi
                    az += 2.0 * dz * qdi + zc * qddi
                    vx += zx * qdi
                    vy += zy * qdi
                    vz += zc * qdi
                st[0, k], st[1, k], st[2, k] = vx, vy, vz
                st[3, k], st[4, k], st[5, k] = wx, wy, wz
                st[6, k], st[7, k], st[8, k] = ax, ay, az
                st[9, k], st[10, k], st[11, k] = lx, ly, lz
        for k in range(m):
            n = start + k
            for r in range(3):
                v_out[n, r] = st[r, k]
                w_out[n, r] = st[3 + r, k]
                a_out[n, r] = st[6 + r, k]
                al_out[n, r] = st[9 + r, k]


@numba.njit(cache=True)
def tool_state_kernel(
    q: FloatArray,
    qd: FloatArray,
    qdd: FloatArray,
    F: FloatArray,
    rev: np.ndarray,
    off: FloatArray,
    T_out: FloatArray,
    twist_out: FloatArray,
    accel_out: FloatArray,
) -> None:  # pragma: no cover - compiled
    """Tool pose, twist ``[v; ω]`` and classical acceleration ``[a; α]`` for each sample.

    Args:
        q: ``(N, dof)`` joint positions, rad or m.
        qd: ``(N, dof)`` joint rates, rad/s or m/s.
        qdd: ``(N, dof)`` joint accelerations, rad/s² or m/s².
        F: ``(dof + 1, 3, 4)`` ``robot.chain.z_frames`` (base and tool folded in).
        rev: ``(dof,)`` bool, revolute joints.
        off: ``(dof,)`` joint offsets, rad or m.
        T_out: ``(N, 4, 4)`` output tool poses, m.
        twist_out: ``(N, 6)`` output ``[v; ω]``, m/s and rad/s.
        accel_out: ``(N, 6)`` output ``[a; α]``, m/s² and rad/s².
    """
    n_s = q.shape[0]
    v, w, a, al = np.empty((n_s, 3)), np.empty((n_s, 3)), np.empty((n_s, 3)), np.empty((n_s, 3))
    _tool_core(q, qd, qdd, F, rev, off, T_out, v, w, a, al)
    for n in range(n_s):
        T_out[n, 3, 0] = 0.0
        T_out[n, 3, 1] = 0.0
        T_out[n, 3, 2] = 0.0
        T_out[n, 3, 3] = 1.0
        for r in range(3):
            twist_out[n, r] = v[n, r]
            twist_out[n, 3 + r] = w[n, r]
            accel_out[n, r] = a[n, r]
            accel_out[n, 3 + r] = al[n, r]


@numba.njit(cache=True)
def tool_path_kernel(
    q: FloatArray,
    qd: FloatArray,
    qdd: FloatArray,
    F: FloatArray,
    rev: np.ndarray,
    off: FloatArray,
    v_out: FloatArray,
    w_out: FloatArray,
    a_out: FloatArray,
    al_out: FloatArray,
) -> None:  # pragma: no cover - compiled
    """The tool twist and acceleration of :func:`tool_state_kernel`, without the pose.

    The same core (so the results are identical to the last bit), with the four 3-vectors
    written to separate contiguous arrays. With ``(q, q', q'')`` as input the outputs are the
    tool path derivatives ``p'``, ``ω'``, ``p''``, ``ω''`` with respect to ``s`` that the
    time-optimal solver's rows need.

    Args:
        q: ``(N, dof)`` joint positions, rad or m.
        qd: ``(N, dof)`` joint rates (or ``q'``).
        qdd: ``(N, dof)`` joint accelerations (or ``q''``).
        F: ``(dof + 1, 3, 4)`` ``robot.chain.z_frames``.
        rev: ``(dof,)`` bool, revolute joints.
        off: ``(dof,)`` joint offsets, rad or m.
        v_out: ``(N, 3)`` output linear velocity ``v`` (``p'``).
        w_out: ``(N, 3)`` output angular velocity ``ω`` (``ω'``).
        a_out: ``(N, 3)`` output classical linear acceleration ``a`` (``p''``).
        al_out: ``(N, 3)`` output angular acceleration ``α`` (``ω''``).
    """
    _tool_core(q, qd, qdd, F, rev, off, np.empty((0, 4, 4)), v_out, w_out, a_out, al_out)


# Every kernel here calls armtraj.robot._trig_nb: their disk cache is renewed when it changes.
for _kernel in (_tool_core, tool_state_kernel, tool_path_kernel):
    _kernel_cache.depends_on(_kernel, _trig_nb)
del _kernel
