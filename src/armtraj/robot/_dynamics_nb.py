"""Numba kernels for the dynamics of one state at a time (control loops).

These kernels use the link-frame formulation (Featherstone, *Rigid Body Dynamics Algorithms*,
2008, §5.3 for the RNEA and §6.2 for the CRBA): each link's spatial inertia about its own frame
origin and its joint's motion subspace are constant in link coordinates, and the spatial
transform ``X_i`` from frame ``i-1`` to frame ``i`` carries velocities outwards and forces
inwards. The NumPy module :mod:`armtraj.robot.dynamics` uses base-frame coordinates instead, so
the two are independent implementations of the same equations; the tests compare them.

Model arrays (built once by :class:`CompiledDynamics`):

* ``C``: ``(3, dof, 4, 4)``, joint transform coefficients ``T_{i-1,i} = C0 + s C1 + c C2``.
* ``jp``: ``(dof, 2)``, ``[is_revolute, offset]``.
* ``S``: ``(dof, 6)``, joint motion subspaces in link coordinates ``[ω; v_O]``.
* ``P``: ``(dof, 10)``, inertial parameters about each link frame's origin
  ``[m, m c, Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` (payload merged into the last link).
* ``drv``: ``(dof, 4)``, ``[armature, damping, coulomb_pos, coulomb_neg]`` joint side.
* ``g0``: ``(3,)``, gravity in base-frame (frame 0) coordinates.
"""

from __future__ import annotations

import numba
import numpy as np

# ---------------------------------------------------------------------------- small helpers


@numba.njit(cache=True)
def _joint_rp(C: np.ndarray, jp: np.ndarray, q: np.ndarray, i: int, R: np.ndarray, p: np.ndarray):
    """Rotation ``R`` (3, 3) and translation ``p`` (3,) of ``T_{i-1,i}(q_i)``."""
    th = q[i] + jp[i, 1]
    if jp[i, 0] > 0.5:
        s = np.sin(th)
        c = 1.0 - np.cos(th)
    else:
        s = th
        c = 0.0
    for a in range(3):
        for b in range(3):
            R[a, b] = C[0, i, a, b] + s * C[1, i, a, b] + c * C[2, i, a, b]
        p[a] = C[0, i, a, 3] + s * C[1, i, a, 3] + c * C[2, i, a, 3]


@numba.njit(cache=True)
def _xm(R: np.ndarray, p: np.ndarray, v: np.ndarray, out: np.ndarray) -> None:
    """Motion vector ``v`` of the parent frame in the child frame (child pose ``R, p``)."""
    w0, w1, w2 = v[0], v[1], v[2]
    u0 = v[3] + w1 * p[2] - w2 * p[1]
    u1 = v[4] + w2 * p[0] - w0 * p[2]
    u2 = v[5] + w0 * p[1] - w1 * p[0]
    for a in range(3):
        out[a] = R[0, a] * w0 + R[1, a] * w1 + R[2, a] * w2
        out[3 + a] = R[0, a] * u0 + R[1, a] * u1 + R[2, a] * u2


@numba.njit(cache=True)
def _xf_add(R: np.ndarray, p: np.ndarray, f: np.ndarray, out: np.ndarray) -> None:
    """Add the child-frame force ``f`` to the parent-frame force ``out`` (``X_iᵀ f``)."""
    n0 = R[0, 0] * f[0] + R[0, 1] * f[1] + R[0, 2] * f[2]
    n1 = R[1, 0] * f[0] + R[1, 1] * f[1] + R[1, 2] * f[2]
    n2 = R[2, 0] * f[0] + R[2, 1] * f[1] + R[2, 2] * f[2]
    l0 = R[0, 0] * f[3] + R[0, 1] * f[4] + R[0, 2] * f[5]
    l1 = R[1, 0] * f[3] + R[1, 1] * f[4] + R[1, 2] * f[5]
    l2 = R[2, 0] * f[3] + R[2, 1] * f[4] + R[2, 2] * f[5]
    out[0] += n0 + p[1] * l2 - p[2] * l1
    out[1] += n1 + p[2] * l0 - p[0] * l2
    out[2] += n2 + p[0] * l1 - p[1] * l0
    out[3] += l0
    out[4] += l1
    out[5] += l2


@numba.njit(cache=True)
def _crm(v: np.ndarray, m: np.ndarray, out: np.ndarray) -> None:
    """``out = v ×ₘ m``."""
    w0, w1, w2, u0, u1, u2 = v[0], v[1], v[2], v[3], v[4], v[5]
    out[0] = w1 * m[2] - w2 * m[1]
    out[1] = w2 * m[0] - w0 * m[2]
    out[2] = w0 * m[1] - w1 * m[0]
    out[3] = w1 * m[5] - w2 * m[4] + u1 * m[2] - u2 * m[1]
    out[4] = w2 * m[3] - w0 * m[5] + u2 * m[0] - u0 * m[2]
    out[5] = w0 * m[4] - w1 * m[3] + u0 * m[1] - u1 * m[0]


@numba.njit(cache=True)
def _crf_add(v: np.ndarray, f: np.ndarray, scale: float, out: np.ndarray) -> None:
    """``out += scale · (v ×_f f)``."""
    w0, w1, w2, u0, u1, u2 = v[0], v[1], v[2], v[3], v[4], v[5]
    out[0] += scale * (w1 * f[2] - w2 * f[1] + u1 * f[5] - u2 * f[4])
    out[1] += scale * (w2 * f[0] - w0 * f[2] + u2 * f[3] - u0 * f[5])
    out[2] += scale * (w0 * f[1] - w1 * f[0] + u0 * f[4] - u1 * f[3])
    out[3] += scale * (w1 * f[5] - w2 * f[4])
    out[4] += scale * (w2 * f[3] - w0 * f[5])
    out[5] += scale * (w0 * f[4] - w1 * f[3])


@numba.njit(cache=True)
def _iapply(P: np.ndarray, x: np.ndarray, out: np.ndarray) -> None:
    """``out = I(P) x`` for inertial parameters ``P`` (10,) about the frame origin."""
    m, h0, h1, h2 = P[0], P[1], P[2], P[3]
    ixx, iyy, izz, ixy, iyz, ixz = P[4], P[5], P[6], P[7], P[8], P[9]
    w0, w1, w2, u0, u1, u2 = x[0], x[1], x[2], x[3], x[4], x[5]
    out[0] = ixx * w0 + ixy * w1 + ixz * w2 + h1 * u2 - h2 * u1
    out[1] = ixy * w0 + iyy * w1 + iyz * w2 + h2 * u0 - h0 * u2
    out[2] = ixz * w0 + iyz * w1 + izz * w2 + h0 * u1 - h1 * u0
    out[3] = m * u0 + w1 * h2 - w2 * h1
    out[4] = m * u1 + w2 * h0 - w0 * h2
    out[5] = m * u2 + w0 * h1 - w1 * h0


@numba.njit(cache=True)
def _imatrix(P: np.ndarray, out: np.ndarray) -> None:
    """The 6x6 spatial inertia of parameters ``P`` (10,)."""
    m, h0, h1, h2 = P[0], P[1], P[2], P[3]
    out[:, :] = 0.0
    out[0, 0], out[1, 1], out[2, 2] = P[4], P[5], P[6]
    out[0, 1] = out[1, 0] = P[7]
    out[1, 2] = out[2, 1] = P[8]
    out[0, 2] = out[2, 0] = P[9]
    # [[J, h×], [-h×, m 1]]
    out[0, 4], out[0, 5] = -h2, h1
    out[1, 3], out[1, 5] = h2, -h0
    out[2, 3], out[2, 4] = -h1, h0
    for a in range(3):  # lower-left block -h× is the transpose of the upper-right h×
        for b in range(3):
            out[3 + b, a] = out[a, 3 + b]
    out[3, 3] = out[4, 4] = out[5, 5] = m


@numba.njit(cache=True)
def _xmatrix(R: np.ndarray, p: np.ndarray, X: np.ndarray) -> None:
    """The 6x6 motion transform ``[[Rᵀ, 0], [-Rᵀ p×, Rᵀ]]`` of a child pose ``R, p``."""
    X[:, :] = 0.0
    for a in range(3):
        for b in range(3):
            X[a, b] = R[b, a]
            X[3 + a, 3 + b] = R[b, a]
    # lower-left block -Rᵀ p×, with p× = [[0, -p2, p1], [p2, 0, -p0], [-p1, p0, 0]]
    for a in range(3):
        X[3 + a, 0] = -(R[1, a] * p[2] - R[2, a] * p[1])
        X[3 + a, 1] = -(R[2, a] * p[0] - R[0, a] * p[2])
        X[3 + a, 2] = -(R[0, a] * p[1] - R[1, a] * p[0])


@numba.njit(cache=True, inline="always")
def _base_accel(g0: np.ndarray, gravity: bool | np.bool_) -> np.ndarray:
    """Spatial acceleration ``(6,)`` given to the base: ``-g`` with gravity, else zero."""
    a = np.zeros(6)
    if gravity:
        a[3], a[4], a[5] = -g0[0], -g0[1], -g0[2]
    return a


@numba.njit(cache=True, inline="always")
def _sdot(S: np.ndarray, i: int, x: np.ndarray) -> float:
    """``S_iᵀ x`` for a spatial vector ``x`` (6,)."""
    t = 0.0
    for k in range(6):
        t += S[i, k] * x[k]
    return t


@numba.njit(cache=True, inline="always")
def _xf_to_parent(R: np.ndarray, p: np.ndarray, f: np.ndarray, scratch: np.ndarray) -> None:
    """Replace the child-frame force ``f`` (6,) by ``X_iᵀ f`` in the parent frame."""
    scratch[:] = 0.0
    _xf_add(R, p, f, scratch)
    f[:] = scratch


@numba.njit(cache=True, inline="always")
def _ref_carry(
    R: np.ndarray,
    p: np.ndarray,
    S: np.ndarray,
    i: int,
    qd_i: float,
    qr_i: float,
    qdd_i: float,
    v: np.ndarray,
    vr: np.ndarray,
    a: np.ndarray,
    tmp: np.ndarray,
    tmp2: np.ndarray,
) -> None:
    """Carry ``v``, ``v_r`` and ``a_r`` (6,) from the parent frame into link ``i``, in place.

    ``v = X v + S qd``, ``v_r = X v_r + S qr`` and ``a_r = X a_r + S qdd + (v ×ₘ S) qr`` with
    ``X`` the motion transform of the link pose ``R, p``. ``tmp`` and ``tmp2`` are (6,) scratch.
    The caller computes the pose with :func:`_joint_rp`: folding that call in here as well
    made :func:`rnea_ref` and :func:`payload_regressor` about 30 % slower.
    """
    _xm(R, p, v, tmp)
    for k in range(6):
        v[k] = tmp[k] + S[i, k] * qd_i
    _xm(R, p, vr, tmp)
    for k in range(6):
        vr[k] = tmp[k] + S[i, k] * qr_i
    _xm(R, p, a, tmp)
    _crm(v, S[i], tmp2)
    for k in range(6):
        a[k] = tmp[k] + S[i, k] * qdd_i + tmp2[k] * qr_i


@numba.njit(cache=True, inline="always")
def _ref_force(
    P: np.ndarray,
    v: np.ndarray,
    vr: np.ndarray,
    a: np.ndarray,
    vxvr: np.ndarray,
    Iv: np.ndarray,
    Ivr: np.ndarray,
    tmp: np.ndarray,
    out: np.ndarray,
) -> None:
    """``out = I a_r + ½ (v ×_f I v_r + v_r ×_f I v − I (v ×ₘ v_r))`` for parameters ``P``.

    ``vxvr`` is ``v ×ₘ v_r``; ``Iv``, ``Ivr`` and ``tmp`` are (6,) scratch.
    """
    _iapply(P, a, out)
    _iapply(P, v, Iv)
    _iapply(P, vr, Ivr)
    _crf_add(v, Ivr, 0.5, out)
    _crf_add(vr, Iv, 0.5, out)
    _iapply(P, vxvr, tmp)
    for k in range(6):
        out[k] -= 0.5 * tmp[k]


@numba.njit(cache=True, inline="always")
def _project_forces(S: np.ndarray, Rs: np.ndarray, ps: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Inward pass: ``τ_i = S_iᵀ f_i``, then ``f_{i-1} += X_iᵀ f_i`` (``f`` (dof, 6) in place).

    Returns the ``(dof,)`` joint torques.
    """
    n = f.shape[0]
    tau = np.empty(n)
    for i in range(n - 1, -1, -1):
        tau[i] = _sdot(S, i, f[i])
        if i > 0:
            _xf_add(Rs[i], ps[i], f[i], f[i - 1])
    return tau


# ---------------------------------------------------------------------------- RNEA
@numba.njit(cache=True)
def rnea(
    C: np.ndarray,
    jp: np.ndarray,
    S: np.ndarray,
    P: np.ndarray,
    g0: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    gravity: bool | np.bool_,
) -> np.ndarray:
    """Link-frame RNEA for one state; links and payload only. Returns ``(dof,)`` torques."""
    n = q.shape[0]
    Rs = np.empty((n, 3, 3))
    ps = np.empty((n, 3))
    f = np.empty((n, 6))
    v = np.zeros(6)
    a = _base_accel(g0, gravity)
    tmp = np.empty(6)
    vj = np.empty(6)
    Iv = np.empty(6)
    for i in range(n):
        _joint_rp(C, jp, q, i, Rs[i], ps[i])
        _xm(Rs[i], ps[i], v, tmp)
        for k in range(6):
            vj[k] = S[i, k] * qd[i]
            v[k] = tmp[k] + vj[k]
        _xm(Rs[i], ps[i], a, tmp)
        _crm(v, vj, a)
        for k in range(6):
            a[k] += tmp[k] + S[i, k] * qdd[i]
        _iapply(P[i], a, f[i])
        _iapply(P[i], v, Iv)
        _crf_add(v, Iv, 1.0, f[i])
    return _project_forces(S, Rs, ps, f)


@numba.njit(cache=True)
def rnea_ref(
    C: np.ndarray,
    jp: np.ndarray,
    S: np.ndarray,
    P: np.ndarray,
    g0: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    qr: np.ndarray,
    qdd: np.ndarray,
    gravity: bool,
) -> np.ndarray:
    """``M_rb(q) qdd + C(q, qd) qr + g(q)`` (Christoffel ``C``) in one link-frame pass.

    Each body gets ``f = I a_r + ½ (v ×_f I v_r + v_r ×_f I v − I (v ×ₘ v_r))`` with
    ``a_r = Σ S qdd + Σ (v_j ×ₘ S_j) qr_j`` (Echeandia and Wensing 2021, eq. 18 applied to the
    vector ``qr``); with ``qr = qd`` it is the ordinary RNEA. No armature, no friction.
    """
    n = q.shape[0]
    Rs = np.empty((n, 3, 3))
    ps = np.empty((n, 3))
    f = np.empty((n, 6))
    v = np.zeros(6)
    vr = np.zeros(6)
    a = _base_accel(g0, gravity)
    tmp = np.empty(6)
    tmp2 = np.empty(6)
    Iv = np.empty(6)
    Ivr = np.empty(6)
    for i in range(n):
        _joint_rp(C, jp, q, i, Rs[i], ps[i])
        _ref_carry(Rs[i], ps[i], S, i, qd[i], qr[i], qdd[i], v, vr, a, tmp, tmp2)
        _crm(v, vr, tmp2)
        _ref_force(P[i], v, vr, a, tmp2, Iv, Ivr, tmp, f[i])
    return _project_forces(S, Rs, ps, f)


@numba.njit(cache=True)
def friction(drv: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """Viscous plus Coulomb friction torque, ``(dof,)``."""
    n = qd.shape[0]
    out = np.empty(n)
    for i in range(n):
        t = drv[i, 1] * qd[i]
        if qd[i] > 0.0:
            t += drv[i, 2]
        elif qd[i] < 0.0:
            t += drv[i, 3]
        out[i] = t
    return out


@numba.njit(cache=True)
def inverse_dynamics(
    C: np.ndarray,
    jp: np.ndarray,
    S: np.ndarray,
    P: np.ndarray,
    drv: np.ndarray,
    g0: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    gravity: bool | np.bool_,
    with_friction: bool | np.bool_,
) -> np.ndarray:
    """RNEA plus armature plus (optionally) friction, ``(dof,)``."""
    tau = rnea(C, jp, S, P, g0, q, qd, qdd, gravity)
    n = q.shape[0]
    for i in range(n):
        tau[i] += drv[i, 0] * qdd[i]
    if with_friction:
        fr = friction(drv, qd)
        for i in range(n):
            tau[i] += fr[i]
    return tau


@numba.njit(cache=True)
def inverse_dynamics_batch(
    C: np.ndarray,
    jp: np.ndarray,
    S: np.ndarray,
    P: np.ndarray,
    drv: np.ndarray,
    g0: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    gravity: bool,
    with_friction: bool,
) -> np.ndarray:
    """:func:`inverse_dynamics` for each row of ``(N, dof)`` arrays; returns ``(N, dof)``."""
    out = np.empty_like(q)
    for k in range(q.shape[0]):
        out[k] = inverse_dynamics(C, jp, S, P, drv, g0, q[k], qd[k], qdd[k], gravity, with_friction)
    return out


# ---------------------------------------------------------------------------- CRBA
@numba.njit(cache=True)
def mass_matrix(
    C: np.ndarray, jp: np.ndarray, S: np.ndarray, P: np.ndarray, drv: np.ndarray, q: np.ndarray
) -> np.ndarray:
    """Composite-rigid-body mass matrix for one state (armature on the diagonal)."""
    n = q.shape[0]
    Rs = np.empty((n, 3, 3))
    ps = np.empty((n, 3))
    X = np.empty((n, 6, 6))
    Ic = np.empty((n, 6, 6))
    for i in range(n):
        _joint_rp(C, jp, q, i, Rs[i], ps[i])
        _xmatrix(Rs[i], ps[i], X[i])
        _imatrix(P[i], Ic[i])
    for i in range(n - 1, 0, -1):
        Ic[i - 1] += X[i].T @ Ic[i] @ X[i]
    Mq = np.zeros((n, n))
    F = np.empty(6)
    Fp = np.empty(6)
    for i in range(n):
        for a in range(6):
            t = 0.0
            for b in range(6):
                t += Ic[i, a, b] * S[i, b]
            F[a] = t
        Mq[i, i] = _sdot(S, i, F) + drv[i, 0]
        j = i
        while j > 0:
            _xf_to_parent(Rs[j], ps[j], F, Fp)
            j -= 1
            t = _sdot(S, j, F)
            Mq[i, j] = t
            Mq[j, i] = t
    return Mq


# ---------------------------------------------------------------------------- payload regressor
@numba.njit(cache=True)
def payload_regressor(
    C: np.ndarray,
    jp: np.ndarray,
    S: np.ndarray,
    g0: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    qr: np.ndarray,
    gravity: bool | np.bool_,
) -> np.ndarray:
    """Payload regressor ``(dof, 10)`` in the Slotine-Li form (``qr`` the reference velocity).

    ``Y π = M_p qdd + C_p(q, qd) qr + g_p`` for the inertial parameters ``π`` of a body in the
    flange (last link) frame.
    """
    n = q.shape[0]
    Rs = np.empty((n, 3, 3))
    ps = np.empty((n, 3))
    v = np.zeros(6)
    vr = np.zeros(6)
    a = _base_accel(g0, gravity)
    tmp = np.empty(6)
    tmp2 = np.empty(6)
    for i in range(n):
        _joint_rp(C, jp, q, i, Rs[i], ps[i])
        _ref_carry(Rs[i], ps[i], S, i, qd[i], qr[i], qdd[i], v, vr, a, tmp, tmp2)
    vxvr = np.empty(6)
    _crm(v, vr, vxvr)
    F = np.zeros((10, 6))
    Pb = np.zeros(10)
    Iv = np.empty(6)
    Ivr = np.empty(6)
    for k in range(10):
        Pb[:] = 0.0
        Pb[k] = 1.0
        _ref_force(Pb, v, vr, a, vxvr, Iv, Ivr, tmp, F[k])
    Y = np.empty((n, 10))
    Fp = np.empty(6)
    for i in range(n - 1, -1, -1):
        for k in range(10):
            Y[i, k] = _sdot(S, i, F[k])
            if i > 0:
                _xf_to_parent(Rs[i], ps[i], F[k], Fp)
    return Y
