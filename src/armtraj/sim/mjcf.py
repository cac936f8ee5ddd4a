"""MuJoCo model (MJCF) generated from a :class:`~armtraj.robot.model.Robot`.

The generated model is the plant of the tracking simulation: an engine nobody on this project
wrote computes its dynamics, so it also checks :mod:`armtraj.robot.dynamics`.

Layout (names are module constants)::

    worldbody
      body "base"            at robot.base (fixed, no joint)
        body "link1"         at T_01(0); hinge/slide joint 1; link 1's inertial
          ...
            body "link<n>"   at T_{n-1,n}(0); joint n; link n's inertial
              site "tool"    at robot.tool (T_flange_tool)
              body "payload" welded to the flange; the payload's inertial (mass 0 if none)
    actuator: one "motor" per joint, gear 1, ctrlrange/forcerange = the torque limit if finite

Joint placement. Joint ``i``'s general form ``T_pre · Motion(axis, q + offset) · T_post`` is
folded into body ``i``'s fixed placement ``T_{i-1,i}(0)`` (so the offset is part of the body
transform and ``ref = 0``), and the joint is placed in body ``i``'s frame at
``-R_postᵀ p_post`` with axis ``R_postᵀ axis``. Hence MuJoCo's ``qpos[i]`` equals ``q[i]`` and
every body frame equals :meth:`Robot.fk_all` frame ``i``.

Drives. ``armature = G² Jm`` (MuJoCo adds it to the diagonal of the mass matrix, the same
approximation as :mod:`armtraj.robot.dynamics`: no gyroscopic rotor coupling), ``damping =
G² B`` (passive ``-damping · qvel``). Coulomb friction (:class:`CoulombModel`): MuJoCo's joint
``frictionloss`` is symmetric and is a soft constraint (it also holds the joint at rest like
static friction), so with :attr:`CoulombModel.FRICTIONLOSS` the joint gets the mean magnitude
``(Tc⁺ − Tc⁻) / 2``; the asymmetric remainder ``(Tc⁺ + Tc⁻) / 2`` (a constant bias while moving)
is not represented. With :attr:`CoulombModel.NONE` there is no frictionloss and the plant is
expected to apply the exact asymmetric sign model itself, e.g.
``data.qfrc_applied -= friction_torque(robot, qvel, viscous=False)``.

Inertials. MuJoCo requires every moving body to have mass and principal inertias above
``mjMINVAL`` and the principal inertias to satisfy the triangle inequality. Link 1 of a chain
whose first joint is revolute only ever rotates about that fixed axis ``a``; adding inertia
``δ (1 − a aᵀ)`` or a mass on the axis changes none of the joint torques, so such a link is made
valid that way, exactly (Corke's PUMA 560 link 1 has mass 0 and inertia ``diag(0, 0.35, 0)``).
Any other link that MuJoCo would refuse is changed as little as possible: its mass is raised to
:data:`~armtraj.tolerances.MJCF_MIN_MASS`, its principal inertias to
:data:`~armtraj.tolerances.MJCF_MIN_INERTIA`, and the smallest principal moment is raised until
the triangle inequality holds (Corke's PUMA 560 link 3, whose moments 0.0125, 0.066, 0.086
kg·m² no rigid body can have, gets 0.020 instead of 0.0125). A comment in the XML lists every
change, and :func:`mujoco_compatible_robot` returns the :class:`Robot` with exactly the
inertials of the plant, so a study can state (or remove) the plant/model mismatch.
"""

from __future__ import annotations

import enum
import math
import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any
from xml.sax.saxutils import quoteattr

import numpy as np

from armtraj._typing import FloatArray
from armtraj.errors import ArmtrajError
from armtraj.robot.model import Joint, JointKind, LinkInertia, Payload, Robot
from armtraj.tolerances import MJCF_MIN_INERTIA, MJCF_MIN_MASS

if TYPE_CHECKING:  # pragma: no cover
    import mujoco

__all__ = [
    "BASE_BODY",
    "PAYLOAD_BODY",
    "TOOL_SITE",
    "CoulombModel",
    "Integrator",
    "build_model",
    "joint_names",
    "link_body",
    "mujoco_compatible_robot",
    "mujoco_inertials",
    "payload_principal_inertia",
    "robot_to_mjcf",
    "set_payload",
    "write_mjcf",
]

#: Name of the fixed base body.
BASE_BODY = "base"
#: Name of the body that carries the payload (welded to the flange).
PAYLOAD_BODY = "payload"
#: Name of the site at the tool centre point (``robot.tool`` in the flange frame).
TOOL_SITE = "tool"


def link_body(i: int) -> str:
    """Name of the body of link ``i`` (1-based), e.g. ``"link3"``."""
    return f"link{i}"


class CoulombModel(enum.Enum):
    """How Coulomb friction enters the MuJoCo model."""

    #: Joint ``frictionloss`` with the mean magnitude ``(Tc⁺ − Tc⁻) / 2`` (symmetric).
    FRICTIONLOSS = "frictionloss"
    #: No Coulomb friction in the model; the plant applies it (e.g. via ``qfrc_applied``).
    NONE = "none"


class Integrator(enum.Enum):
    """MuJoCo's numerical integrator (``<option integrator=...>``)."""

    EULER = "Euler"
    RK4 = "RK4"
    IMPLICIT = "implicit"
    IMPLICITFAST = "implicitfast"


def joint_names(robot: Robot) -> list[str]:
    """The MJCF joint names: the robot's joint names, made unique; ``joint<i>`` where empty."""
    out: list[str] = []
    for i, j in enumerate(robot.joints):
        name = j.name.strip() or f"joint{i + 1}"
        if name in out or name in (BASE_BODY, PAYLOAD_BODY, TOOL_SITE):
            name = f"{name}_{i + 1}"
        out.append(name)
    return out


# ---------------------------------------------------------------------------- formatting
def _f(x: float) -> str:
    """Shortest round-trip text of a float (so the model keeps every bit)."""
    v = float(x)
    if v == 0.0:
        return "0"
    return repr(v)


def _vec(v: Any) -> str:
    return " ".join(_f(x) for x in np.asarray(v, dtype=float).ravel())


def _pose_attrs(T: FloatArray) -> str:
    """``pos`` and ``xyaxes`` attributes of a transform (xyaxes keeps the matrix exactly)."""
    T = np.asarray(T, dtype=float)
    R = T[:3, :3]
    out = f'pos="{_vec(T[:3, 3])}"'
    if not np.array_equal(R, np.eye(3)):
        out += f' xyaxes="{_vec(R[:, 0])} {_vec(R[:, 1])}"'
    return out


# ---------------------------------------------------------------------------- inertials
def _mj_valid(mass: float, inertia: FloatArray) -> bool:
    """Whether MuJoCo's compiler accepts a moving body's mass and inertia about its com."""
    lam = np.linalg.eigvalsh(0.5 * (inertia + inertia.T))
    tol = 1e-12 * max(float(lam[-1]), 1.0)
    return (
        mass > MJCF_MIN_MASS * 0.5
        and float(lam[0]) > MJCF_MIN_INERTIA * 0.5
        and float(lam[0] + lam[1]) >= float(lam[2]) + tol
    )


def _fixed_axis_inertial(
    body: LinkInertia, axis: FloatArray, point: FloatArray
) -> tuple[float, FloatArray, FloatArray]:
    """Make a link that only rotates about a fixed axis valid without changing its dynamics.

    ``axis``/``point`` are the joint axis (unit) and a point on it, in the link frame. A mass
    on the axis and inertia ``δ (1 − a aᵀ)`` contribute nothing to the joint torque when the
    angular velocity and acceleration are always along ``a`` (and the axis point never moves).
    """
    m, c, Ic = float(body.mass), np.asarray(body.com, float), np.asarray(body.inertia, float)
    if m < MJCF_MIN_MASS:
        # put the (dynamically inert) mass on the axis, at the com's projection; a tiny mass
        # that was off the axis changes the torques by at most its weight times its distance
        c = point + float(np.dot(c - point, axis)) * axis
        m = MJCF_MIN_MASS
    P = np.eye(3) - np.outer(axis, axis)
    along = float(axis @ Ic @ axis)
    if along < MJCF_MIN_INERTIA:  # nothing to turn about the axis: add MuJoCo's minimum there
        Ic = Ic + (MJCF_MIN_INERTIA - along) * np.outer(axis, axis)
    lam = np.linalg.eigvalsh(Ic)
    delta = max(0.5 * (float(lam[-1]) - float(lam[0]) - float(lam[1])), 0.0)
    delta = max(delta * (1.0 + 1e-9), MJCF_MIN_INERTIA)
    for _ in range(60):
        if _mj_valid(m, Ic + delta * P):
            return m, c, Ic + delta * P
        delta *= 2.0
    raise ArmtrajError(  # pragma: no cover - only if the axis inertia itself is invalid
        "mjcf: link 1 inertia cannot be made valid for MuJoCo without changing its dynamics",
        value=Ic,
    )


def _link_inertial(
    robot: Robot, i: int, body: LinkInertia
) -> tuple[float, FloatArray, FloatArray, str | None]:
    """Mass, com and inertia (about com, link axes) MuJoCo gets for link ``i`` (0-based).

    Returns the values and a note saying what was changed (``None`` when nothing was).
    """
    m, c, Ic = float(body.mass), np.asarray(body.com, float), np.asarray(body.inertia, float)
    if _mj_valid(m, Ic):
        return m, c, Ic, None
    j = robot.joints[i]
    if i == 0 and j.kind is JointKind.REVOLUTE:
        Rp, pp = np.asarray(j.T_post)[:3, :3], np.asarray(j.T_post)[:3, 3]
        axis, point = Rp.T @ np.asarray(j.axis), -Rp.T @ pp
        m2, c2, I2 = _fixed_axis_inertial(body, axis, point)
        along = float(axis @ Ic @ axis)
        tail = (
            "joint torques unchanged"
            if along >= MJCF_MIN_INERTIA
            else f"inertia about the axis {_f(along)} -> {_f(MJCF_MIN_INERTIA)}"
        )
        note = (
            f"link1: completed about the fixed joint-1 axis (mass {_f(m)} -> {_f(m2)} on the "
            f"axis, inertia + delta (1 - a a^T)); {tail}"
        )
        return m2, c2, I2, note
    lam, V = np.linalg.eigh(0.5 * (Ic + Ic.T))
    lam2 = lam.copy()
    # triangle inequality: raise the smallest principal moment until l1 + l2 >= l3
    tol = 1e-12 * max(float(lam[2]), 1.0)
    if float(lam2[0] + lam2[1]) < float(lam2[2]) + tol:
        lam2[0] = float(lam2[2] - lam2[1]) + 2.0 * tol
    lam2 = np.maximum(lam2, MJCF_MIN_INERTIA)
    if float(lam2[0] + lam2[1]) < float(lam2[2]) + tol:
        lam2[0] = lam2[1] = max(float(lam2[1]), 0.5 * float(lam2[2]) + tol)
    I2 = Ic + V @ np.diag(lam2 - lam) @ V.T
    m2 = max(m, MJCF_MIN_MASS)
    mass_text = f"mass {_f(m)} -> {_f(m2)}, " if m2 != m else ""
    note = (
        f"link{i + 1}: {mass_text}principal inertias {_vec(lam)} -> {_vec(lam2)} (MuJoCo needs "
        "mass > 0, inertias > 0 and the triangle inequality); mujoco_compatible_robot() gives "
        "the matching Robot"
    )
    return m2, c, I2, note


def mujoco_inertials(robot: Robot) -> list[tuple[LinkInertia, str | None]]:
    """Each link's inertial as written to the MJCF, with a note where it had to change.

    Args:
        robot: The robot model.

    Returns:
        One ``(LinkInertia, note)`` per link; ``note`` is ``None`` where the link is unchanged.
    """
    out: list[tuple[LinkInertia, str | None]] = []
    for i, link in enumerate(robot.links):
        m, c, Ic, note = _link_inertial(robot, i, link)
        out.append((link if note is None else LinkInertia(mass=m, com=c, inertia=Ic), note))
    return out


def payload_principal_inertia(payload: Payload) -> tuple[FloatArray, FloatArray, str | None]:
    """The payload's principal moments and axes as the MuJoCo plant gets them.

    The payload body is welded to the flange, so MuJoCo accepts zero principal moments there
    (an exact point mass or a thin rod); it still needs the triangle inequality of a rigid
    body. A payload whose moments break it (a tensor no rigid body has) gets its smallest
    moment raised until it holds, as the links do, and a note says so.

    Args:
        payload: The payload (inertia about its com, flange axes, kg·m²).

    Returns:
        ``(moments (3,) kg·m² ascending, >= 0; axes (3, 3) rotation whose columns are the
        principal axes in the flange frame; note or None)``.
    """
    lam, V = np.linalg.eigh(0.5 * (np.asarray(payload.inertia, float) + np.asarray(
        payload.inertia, float).T))  # fmt: skip
    if np.linalg.det(V) < 0:
        V[:, 0] = -V[:, 0]
    lam = np.maximum(lam, 0.0)
    tol = 1e-12 * max(float(lam[2]), 1.0)
    note = None
    if float(lam[0] + lam[1]) < float(lam[2]) - tol:
        new = lam.copy()
        new[0] = float(lam[2] - lam[1])
        note = (f"payload: principal inertias {_vec(lam)} -> {_vec(new)} (no rigid body has "
                "moments that break the triangle inequality; MuJoCo refuses them)")  # fmt: skip
        lam = new
    return lam, V, note


def mujoco_compatible_robot(robot: Robot) -> Robot:
    """The robot with exactly the link inertials of its generated MuJoCo model.

    Corke's PUMA 560, for instance, has link inertias that no rigid body can have (link 3's
    principal moments break the triangle inequality), which MuJoCo refuses; the model gets the
    nearest valid inertia (smallest moment raised) instead. This returns the robot whose
    dynamics the MuJoCo plant has, e.g. to compare the engines, or to state the plant/model
    mismatch of a tracking study.

    Args:
        robot: The robot model.

    Returns:
        ``robot`` itself when nothing changes, else a copy with the adjusted links (and payload,
        see :func:`payload_principal_inertia`).
    """
    fixed = mujoco_inertials(robot)
    out = robot
    if any(note is not None for _, note in fixed):
        out = out.replace(links=tuple(link for link, _ in fixed))
    pl = robot.payload
    if pl is not None and pl.mass > 0:
        lam, V, note = payload_principal_inertia(pl)
        if note is not None:
            inertia = V @ np.diag(lam) @ V.T
            out = out.with_payload(Payload(mass=pl.mass, com=pl.com, inertia=inertia))
    return out


def _joint_transform_at_zero(j: Joint) -> FloatArray:
    """``T_{i-1,i}(q = 0) = T_pre · Motion(axis, offset) · T_post`` (the offset included)."""
    C0, C1, C2 = j.coefficients()
    if j.kind is JointKind.REVOLUTE:
        return C0 + math.sin(j.offset) * C1 + (1.0 - math.cos(j.offset)) * C2
    return C0 + j.offset * C1


def _inertial_xml(m: float, c: FloatArray, Ic: FloatArray) -> str:
    # MuJoCo's fullinertia order: Ixx Iyy Izz Ixy Ixz Iyz
    fi = [Ic[0, 0], Ic[1, 1], Ic[2, 2], Ic[0, 1], Ic[0, 2], Ic[1, 2]]
    if m == 0.0 and not np.any(Ic):
        return f'<inertial pos="{_vec(c)}" mass="0" diaginertia="0 0 0"/>'
    return f'<inertial pos="{_vec(c)}" mass="{_f(m)}" fullinertia="{_vec(fi)}"/>'


# ---------------------------------------------------------------------------- generator
def robot_to_mjcf(
    robot: Robot,
    *,
    friction: bool = True,
    coulomb: CoulombModel = CoulombModel.FRICTIONLOSS,
    armature: bool = True,
    payload: bool = True,
    joint_limits: bool = True,
    timestep: float = 0.001,
    integrator: Integrator = Integrator.EULER,
    visual: bool = True,
) -> str:
    """MJCF text of a robot (see the module docstring for the layout and the choices).

    Args:
        robot: The robot model.
        friction: Include viscous damping (``G² B``) and Coulomb friction (per ``coulomb``).
        coulomb: How Coulomb friction is modelled when ``friction`` is on.
        armature: Include the reflected rotor inertia ``G² Jm`` as joint armature.
        payload: Give the ``"payload"`` body the robot's payload (mass 0 when off or when the
            robot has none; the body exists either way so :func:`set_payload` can change it).
        joint_limits: Make joints limited where the robot's position limits are finite.
        timestep: Simulation time step, s (> 0).
        integrator: MuJoCo's integrator.
        visual: Add collision-free capsule geoms along the links for MuJoCo's viewer (they have
            no mass: the compiler never takes inertia from geoms here).

    Returns:
        The MJCF document, a string.

    Raises:
        ArmtrajError: ``timestep`` is not positive and finite, or a link's inertia cannot be
            represented in MuJoCo.
    """
    if not (math.isfinite(timestep) and timestep > 0):
        raise ArmtrajError(
            f"mjcf: timestep must be a positive finite number of seconds, got {timestep}",
            field="timestep",
            value=timestep,
        )
    names = joint_names(robot)
    inertials = mujoco_inertials(robot)
    notes: list[str] = []
    lines: list[str] = []
    ind = "  "

    def emit(depth: int, text: str) -> None:
        lines.append(ind * depth + text)

    emit(0, f"<mujoco model={quoteattr(robot.name)}>")
    emit(1, '<compiler angle="radian" inertiafromgeom="false" autolimits="false"/>')
    emit(
        1,
        f'<option timestep="{_f(timestep)}" gravity="{_vec(robot.gravity)}" '
        f'integrator="{integrator.value}"/>',
    )
    emit(1, '<visual><global offwidth="1280" offheight="960"/></visual>')
    emit(1, "<worldbody>")
    emit(2, '<light name="top" pos="0 0 3" dir="0 0 -1" directional="true"/>')
    emit(2, f'<body name="{BASE_BODY}" {_pose_attrs(robot.base)}>')
    if visual:
        emit(
            3,
            '<geom name="base_geom" type="cylinder" size="0.08 0.02" pos="0 0 -0.02" '
            'contype="0" conaffinity="0" rgba="0.3 0.3 0.3 1"/>',
        )
    depth = 3
    for i, (j, drive) in enumerate(zip(robot.joints, robot.drives, strict=True)):
        T0 = _joint_transform_at_zero(j)
        emit(depth, f'<body name="{link_body(i + 1)}" {_pose_attrs(T0)}>')
        d = depth + 1
        Rp, pp = np.asarray(j.T_post)[:3, :3], np.asarray(j.T_post)[:3, 3]
        axis, point = Rp.T @ np.asarray(j.axis), -Rp.T @ pp
        jtype = "hinge" if j.kind is JointKind.REVOLUTE else "slide"
        attrs = [f'name="{names[i]}"', f'type="{jtype}"', f'pos="{_vec(point)}"']
        attrs.append(f'axis="{_vec(axis)}"')
        if joint_limits and math.isfinite(j.lower) and math.isfinite(j.upper):
            attrs.append(f'limited="true" range="{_f(j.lower)} {_f(j.upper)}"')
        else:
            attrs.append('limited="false"')
        if armature and drive.armature > 0:
            attrs.append(f'armature="{_f(drive.armature)}"')
        if friction and drive.damping > 0:
            attrs.append(f'damping="{_f(drive.damping)}"')
        if friction and coulomb is CoulombModel.FRICTIONLOSS:
            cp, cn = drive.coulomb
            loss = 0.5 * (cp - cn)
            if loss > 0:
                attrs.append(f'frictionloss="{_f(loss)}"')
        emit(d, f"<joint {' '.join(attrs)}/>")
        fixed, note = inertials[i]
        if note is not None:
            notes.append(note)
        emit(d, _inertial_xml(fixed.mass, np.asarray(fixed.com), np.asarray(fixed.inertia)))
        if visual:
            length = float(np.linalg.norm(point))
            emit(
                d,
                f'<geom name="{link_body(i + 1)}_joint" type="sphere" size="0.045" '
                f'pos="{_vec(point)}" contype="0" conaffinity="0" rgba="0.9 0.5 0.1 1"/>',
            )
            if length > 1e-6:
                emit(
                    d,
                    f'<geom name="{link_body(i + 1)}_geom" type="capsule" size="0.035" '
                    f'fromto="{_vec(point)} 0 0 0" contype="0" conaffinity="0" '
                    'rgba="0.7 0.7 0.75 1"/>',
                )
        depth = d
    emit(depth, f'<site name="{TOOL_SITE}" {_pose_attrs(robot.tool)} size="0.01" rgba="1 0 0 1"/>')
    pl = robot.payload if payload else None
    emit(depth, f'<body name="{PAYLOAD_BODY}" pos="0 0 0">')
    if pl is None or pl.mass == 0.0:
        emit(depth + 1, _inertial_xml(0.0, np.zeros(3), np.zeros((3, 3))))
    else:
        lam, V, note = payload_principal_inertia(pl)
        if note is not None:
            notes.append(note)
        if float(lam[0]) > MJCF_MIN_INERTIA and note is None:
            emit(depth + 1, _inertial_xml(pl.mass, np.asarray(pl.com), np.asarray(pl.inertia)))
        else:  # principal axes: MuJoCo accepts zero moments (a point mass) in this form only
            emit(depth + 1, f'<inertial pos="{_vec(pl.com)}" mass="{_f(pl.mass)}" '
                            f'diaginertia="{_vec(lam)}" xyaxes="{_vec(V[:, 0])} {_vec(V[:, 1])}"/>')
    emit(depth, "</body>")
    for _ in range(robot.dof):
        depth -= 1
        emit(depth, "</body>")
    emit(2, "</body>")
    emit(1, "</worldbody>")
    emit(1, "<actuator>")
    for i, name in enumerate(names):
        tl = float(robot.torque_limit[i])
        if math.isfinite(tl):
            lim = (
                f'ctrllimited="true" ctrlrange="{_f(-tl)} {_f(tl)}" '
                f'forcelimited="true" forcerange="{_f(-tl)} {_f(tl)}"'
            )
        else:
            lim = 'ctrllimited="false" forcelimited="false"'
        emit(2, f'<motor name="motor_{name}" joint="{name}" gear="1" {lim}/>')
    emit(1, "</actuator>")
    emit(0, "</mujoco>")
    header = [
        f"<!-- generated by armtraj from robot {robot.name!r}: qpos[i] = q[i] (SI units, rad) -->"
    ]
    header += [f"<!-- {n} -->" for n in notes]
    return "\n".join(header + lines) + "\n"


def build_model(robot: Robot, **options: Any) -> mujoco.MjModel:
    """Compile the generated MJCF into a :class:`mujoco.MjModel`.

    Args:
        robot: The robot model.
        **options: Passed to :func:`robot_to_mjcf`.

    Returns:
        The compiled model; ``model.nq == robot.dof`` and ``qpos[i]`` is ``q[i]``.

    Raises:
        ArmtrajError: The options are invalid or MuJoCo rejects the model.
    """
    import mujoco

    xml = robot_to_mjcf(robot, **options)
    try:
        return mujoco.MjModel.from_xml_string(xml)
    except ValueError as exc:  # MuJoCo reports compile errors as ValueError
        raise ArmtrajError(f"mjcf: MuJoCo rejected the model of {robot.name}: {exc}") from exc


def write_mjcf(robot: Robot, path: str | os.PathLike[str], **options: Any) -> Path:
    """Write the MJCF of a robot to ``path`` (atomically), e.g. to open it in MuJoCo's viewer.

    ``python -m mujoco.viewer --mjcf=<path>`` shows it.

    Args:
        robot: The robot model.
        path: Output file.
        **options: Passed to :func:`robot_to_mjcf`.

    Returns:
        The path written.
    """
    xml = robot_to_mjcf(robot, **options)
    out = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=out.name + ".", suffix=".tmp", dir=out.parent or ".")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(xml)
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return out


def set_payload(model: mujoco.MjModel, payload: Payload | None) -> None:
    """Change the payload of a compiled model in place (e.g. a load change during a run).

    Writes ``body_mass``, ``body_ipos``, ``body_iquat``, ``body_inertia`` (and clears
    ``body_sameframe``) of the ``"payload"`` body; MuJoCo recomputes the composite inertias
    from them at the next ``mj_step``/``mj_forward``. Quantities the compiler derives once
    (``body_subtreemass``, ``dof_invweight0``, ...) are not refreshed; call
    ``mujoco.mj_setConst(model, data)`` if they matter to you (the dynamics do not use them).

    Args:
        model: A model from :func:`build_model`.
        payload: The new payload (com and inertia in the flange frame), or ``None`` for none.

    Raises:
        ArmtrajError: The model has no payload body.
    """
    import mujoco

    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, PAYLOAD_BODY)
    if bid < 0:
        raise ArmtrajError(f"mjcf: model has no body named {PAYLOAD_BODY!r}")
    if payload is None or payload.mass == 0.0:
        model.body_mass[bid] = 0.0
        model.body_ipos[bid] = 0.0
        model.body_iquat[bid] = (1.0, 0.0, 0.0, 0.0)
        model.body_inertia[bid] = 0.0
        return
    lam, V, _ = payload_principal_inertia(payload)
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(V).ravel())
    model.body_mass[bid] = payload.mass
    model.body_ipos[bid] = np.asarray(payload.com, dtype=float)
    model.body_iquat[bid] = quat
    model.body_inertia[bid] = lam
    # the compiler marked the empty payload's inertial frame as the body frame; with the new
    # com/axes MuJoCo must compose body_ipos/body_iquat again
    model.body_sameframe[bid] = mujoco.mjtSameFrame.mjSAMEFRAME_NONE
