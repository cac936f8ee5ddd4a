"""Tests of armtraj.sim.mjcf: the generated MuJoCo model against armtraj's kinematics/dynamics.

MuJoCo is an independent engine: its forward kinematics, mass matrix (mj_fullM), bias forces
(mj_rne) and inverse dynamics (mj_inverse) on the generated model must agree with
Robot.fk_all and armtraj.robot.dynamics to 1e-9 relative. Friction is compared where MuJoCo
models it the same way (viscous damping) and left out where it does not (Coulomb friction loss
is a soft constraint in MuJoCo).
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

import armtraj
from armtraj.errors import ArmtrajError
from armtraj.robot import dynamics as D
from armtraj.robot.model import LinkInertia, Payload, Robot
from armtraj.sim import mjcf
from armtraj.tolerances import MUJOCO_DYNAMICS_RTOL
from conftest import LIBRARY_ROBOTS, PUMA_PAYLOAD, random_general_robot

RTOL = MUJOCO_DYNAMICS_RTOL


def general_robot(seed: int = 3) -> Robot:
    """General joint form (random T_pre/T_post/axes/offsets), a prismatic joint, a tilted base,
    a tool, finite limits and torque limits on some joints, random drives, a payload.

    Armature and damping are drawn away from zero so that MuJoCo's are exercised."""
    return random_general_robot(
        seed, joint_limits=True, rotor_inertia=(1e-5, 1e-4), viscous=(1e-4, 1e-3)
    )


def _wall_mounted_puma() -> Robot:
    r = armtraj.load_robot("puma560").with_payload(PUMA_PAYLOAD)
    base = np.array(
        [[0.0, 0.0, 1.0, 0.2], [0.0, 1.0, 0.0, -0.1], [-1.0, 0.0, 0.0, 1.1], [0, 0, 0, 1]]
    )
    tool = np.eye(4)
    tool[:3, 3] = [0.0, 0.02, 0.15]
    return r.with_base(base).with_tool(tool)


ROBOTS = {**LIBRARY_ROBOTS, "puma560-wall": _wall_mounted_puma, "general": general_robot}


@pytest.fixture(params=list(ROBOTS), scope="module")
def robot(request: pytest.FixtureRequest) -> Robot:
    """The robot whose dynamics the plant has (Corke's PUMA link 3 made a valid rigid body)."""
    return mjcf.mujoco_compatible_robot(ROBOTS[request.param]())


def _states(robot: Robot, seed: int, n: int = 12) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    lo = np.maximum(robot.q_lower, -np.pi) + 1e-3
    hi = np.minimum(robot.q_upper, np.pi) - 1e-3
    q = rng.uniform(lo, hi, (n, robot.dof))
    qd = rng.uniform(-2.0, 2.0, (n, robot.dof))
    qdd = rng.uniform(-5.0, 5.0, (n, robot.dof))
    q[0] = np.clip(0.0, lo, hi)
    qd[0] = 0.0
    return q, qd, qdd


def _set(model: mujoco.MjModel, data: mujoco.MjData, q, qd, qacc) -> None:
    data.qpos[:] = q
    data.qvel[:] = qd
    data.qacc[:] = qacc


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(np.asarray(a) - b)) / max(np.max(np.abs(b)), 1e-300))


def _assert_mj_inverse_matches(
    m: mujoco.MjModel,
    d: mujoco.MjData,
    robot: Robot,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
) -> None:
    """mj_inverse on ``m, d`` equals ``D.inverse_dynamics(robot, ..., friction=False)`` to RTOL
    at every row of the ``(N, dof)`` states."""
    for k in range(q.shape[0]):
        _set(m, d, q[k], qd[k], qdd[k])
        mujoco.mj_inverse(m, d)
        ref = D.inverse_dynamics(robot, q[k], qd[k], qdd[k], friction=False)
        assert _rel(d.qfrc_inverse, ref) < RTOL, (q[k], qd[k], qdd[k])


# ---------------------------------------------------------------------------- kinematics
def test_body_frames_and_tool_site_equal_fk(robot: Robot) -> None:
    m = mjcf.build_model(robot)
    d = mujoco.MjData(m)
    assert m.nq == m.nv == m.nu == robot.dof
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, mjcf.TOOL_SITE)
    bodies = [
        mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, mjcf.link_body(i + 1))
        for i in range(robot.dof)
    ]
    q, _, _ = _states(robot, 1)
    for qk in q:
        d.qpos[:] = qk
        mujoco.mj_kinematics(m, d)
        frames = robot.fk_all(qk)
        for i, b in enumerate(bodies):
            np.testing.assert_allclose(d.xpos[b], frames[i + 1, :3, 3], atol=1e-12)
            np.testing.assert_allclose(d.xmat[b].reshape(3, 3), frames[i + 1, :3, :3], atol=1e-12)
        T = robot.fk(qk)
        np.testing.assert_allclose(d.site_xpos[site], T[:3, 3], atol=1e-12)
        np.testing.assert_allclose(d.site_xmat[site].reshape(3, 3), T[:3, :3], atol=1e-12)


# ---------------------------------------------------------------------------- dynamics
def test_mass_matrix_equals_mj_fullM(robot: Robot) -> None:
    m = mjcf.build_model(robot)
    d = mujoco.MjData(m)
    M = np.zeros((robot.dof, robot.dof))
    for qk in _states(robot, 2)[0]:
        d.qpos[:] = qk
        mujoco.mj_forward(m, d)
        mujoco.mj_fullM(m, d, M)
        assert _rel(M, D.mass_matrix(robot, qk)) < RTOL


def test_inverse_dynamics_equals_mj_inverse_without_friction(robot: Robot) -> None:
    m = mjcf.build_model(robot, friction=False)
    _assert_mj_inverse_matches(m, mujoco.MjData(m), robot, *_states(robot, 3))


def test_bias_equals_mj_rne(robot: Robot) -> None:
    """mj_rne without acceleration is C(q, qd) qd + g(q); with it, the rigid-body RNEA."""
    m = mjcf.build_model(robot, friction=False)
    d = mujoco.MjData(m)
    q, qd, qdd = _states(robot, 4)
    out = np.zeros(robot.dof)
    for k in range(q.shape[0]):
        _set(m, d, q[k], qd[k], qdd[k])
        mujoco.mj_forward(m, d)
        mujoco.mj_rne(m, d, 0, out)
        bias = D.coriolis_vector(robot, q[k], qd[k]) + D.gravity_torque(robot, q[k])
        assert _rel(out, bias) < RTOL
        d.qacc[:] = qdd[k]  # mj_forward overwrote it with the forward-dynamics result
        mujoco.mj_rne(m, d, 1, out)
        assert _rel(out, D.rnea(robot, q[k], qd[k], qdd[k])) < RTOL


def test_damping_term(robot: Robot) -> None:
    """With damping (Coulomb left to the plant) mj_inverse adds damping · qd, as armtraj does."""
    m = mjcf.build_model(robot, coulomb=mjcf.CoulombModel.NONE)
    d = mujoco.MjData(m)
    q, qd, qdd = _states(robot, 5)
    assert np.all(m.dof_frictionloss == 0.0)
    for k in range(q.shape[0]):
        _set(m, d, q[k], qd[k], qdd[k])
        mujoco.mj_inverse(m, d)
        ref = D.inverse_dynamics(robot, q[k], qd[k], qdd[k], friction=False)
        ref = ref + D.friction_torque(robot, qd[k], coulomb=False)
        assert _rel(d.qfrc_inverse, ref) < RTOL


def test_armature_term(robot: Robot) -> None:
    """Without armature MuJoCo's inverse dynamics lacks exactly armature · qdd."""
    m = mjcf.build_model(robot, friction=False, armature=False)
    assert np.all(m.dof_armature == 0.0)
    d = mujoco.MjData(m)
    q, qd, qdd = _states(robot, 6)
    arm = np.array([dr.armature for dr in robot.drives])
    for k in range(q.shape[0]):
        _set(m, d, q[k], qd[k], qdd[k])
        mujoco.mj_inverse(m, d)
        ref = D.inverse_dynamics(robot, q[k], qd[k], qdd[k], friction=False) - arm * qdd[k]
        assert _rel(d.qfrc_inverse, ref) < RTOL


def test_forward_dynamics_through_the_actuators(robot: Robot) -> None:
    """ctrl = τ(q, qd, qdd) from armtraj makes MuJoCo's forward dynamics produce qdd."""
    m = mjcf.build_model(robot, coulomb=mjcf.CoulombModel.NONE, joint_limits=False)
    d = mujoco.MjData(m)
    q, qd, qdd = _states(robot, 7)
    qdd = 0.2 * qdd  # keep within the torque limits of the robots that have them
    for k in range(q.shape[0]):
        tau = D.inverse_dynamics(robot, q[k], qd[k], qdd[k], friction=False)
        tau += D.friction_torque(robot, qd[k], coulomb=False)
        if np.any(np.abs(tau) > robot.torque_limit):
            continue
        d.qpos[:], d.qvel[:], d.ctrl[:] = q[k], qd[k], tau
        mujoco.mj_forward(m, d)
        np.testing.assert_allclose(d.qacc, qdd[k], rtol=0, atol=1e-8 * max(np.abs(qdd[k]).max(), 1))


def test_nominal_puma_differs_only_by_link3_inertia() -> None:
    """Link 1's completion (mass on the axis, inertia ⟂ the axis) leaves every joint torque
    unchanged: MuJoCo agrees with the nominal PUMA whose link 3 alone is made valid."""
    nominal = armtraj.load_robot("puma560")
    fixed = mjcf.mujoco_inertials(nominal)
    assert fixed[0][1] is not None and fixed[2][1] is not None
    assert all(note is None for _, note in fixed[1:2] + fixed[3:])
    only3 = nominal.replace(
        links=(nominal.links[0], nominal.links[1], fixed[2][0], *nominal.links[3:])
    )
    lam = np.linalg.eigvalsh(np.asarray(fixed[2][0].inertia))
    assert lam[0] + lam[1] >= lam[2]
    np.testing.assert_allclose(lam, [0.02, 0.066, 0.086], rtol=1e-8)
    m = mjcf.build_model(only3, friction=False)
    q, qd, qdd = _states(only3, 8)
    _assert_mj_inverse_matches(m, mujoco.MjData(m), only3, q, qd, qdd)
    # ... and the plant/model mismatch on the nominal PUMA is that inertia change, a small one
    tau_nom = D.inverse_dynamics(nominal, q, qd, qdd, friction=False)
    tau_fix = D.inverse_dynamics(only3, q, qd, qdd, friction=False)
    assert 0 < np.abs(tau_nom - tau_fix).max() < 0.02 * np.abs(tau_nom).max()


# ---------------------------------------------------------------------------- model contents
def test_drive_and_limit_attributes() -> None:
    r = armtraj.load_robot("puma560")
    m = mjcf.build_model(r)
    for i, dr in enumerate(r.drives):
        assert m.dof_armature[i] == pytest.approx(dr.armature, rel=1e-15)
        assert m.dof_damping[i] == pytest.approx(dr.damping, rel=1e-15)
        cp, cn = dr.coulomb
        assert m.dof_frictionloss[i] == pytest.approx(0.5 * (cp - cn), rel=1e-15)
        assert m.jnt_limited[i] == 1
        np.testing.assert_allclose(m.jnt_range[i], [r.q_lower[i], r.q_upper[i]], rtol=1e-15)
        assert m.actuator_ctrllimited[i] == 0  # PUMA: no torque limits in the sources
    assert mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, 0) == "j1"
    np.testing.assert_allclose(m.opt.gravity, r.gravity)
    assert m.opt.timestep == 0.001
    mf = mjcf.build_model(r, friction=False)
    assert np.all(mf.dof_damping == 0) and np.all(mf.dof_frictionloss == 0)
    ur5 = armtraj.load_robot("ur5")
    mu = mjcf.build_model(ur5, timestep=0.002, integrator=mjcf.Integrator.RK4)
    assert mu.opt.timestep == 0.002 and mu.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    for i in range(6):
        tl = ur5.torque_limit[i]
        assert mu.actuator_ctrllimited[i] == 1 and mu.actuator_forcelimited[i] == 1
        np.testing.assert_array_equal(mu.actuator_ctrlrange[i], [-tl, tl])
        np.testing.assert_array_equal(mu.actuator_forcerange[i], [-tl, tl])
        assert mu.actuator_trnid[i, 0] == i and mu.actuator_gear[i, 0] == 1.0
    g = general_robot()
    mg = mjcf.build_model(g)
    assert list(mg.jnt_limited) == [1, 0, 1, 0, 1, 0]
    assert mg.jnt_type[2] == mujoco.mjtJoint.mjJNT_SLIDE
    assert list(mg.actuator_ctrllimited) == [1, 0, 1, 0, 1, 0]
    assert list(mjcf.build_model(g, joint_limits=False).jnt_limited) == [0] * 6


def test_set_payload_changes_the_dynamics_like_the_robot(robot: Robot) -> None:
    """A load change at run time: set_payload on a compiled model matches robot.with_payload."""
    bare = robot.with_payload(None)
    m = mjcf.build_model(bare, friction=False)
    pid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, mjcf.PAYLOAD_BODY)
    assert m.body_mass[pid] == 0.0
    new = Payload(mass=2.5, com=[0.03, -0.01, 0.08], inertia=[3e-3, 4e-3, 5e-3, 1e-4, 2e-4, -1e-4])
    mjcf.set_payload(m, new)
    d = mujoco.MjData(m)
    heavy = bare.with_payload(new)
    q, qd, qdd = _states(robot, 9)
    _assert_mj_inverse_matches(m, d, heavy, q, qd, qdd)
    mjcf.set_payload(m, None)
    _assert_mj_inverse_matches(m, d, bare, q[1:2], qd[1:2], qdd[1:2])


def test_payload_option() -> None:
    r = armtraj.load_robot("puma560").with_payload(PUMA_PAYLOAD)
    m_on = mjcf.build_model(r)
    m_off = mjcf.build_model(r, payload=False)
    pid = mujoco.mj_name2id(m_on, mujoco.mjtObj.mjOBJ_BODY, mjcf.PAYLOAD_BODY)
    assert m_on.body_mass[pid] == 2.5 and m_off.body_mass[pid] == 0.0
    assert m_on.body_parentid[pid] == mujoco.mj_name2id(m_on, mujoco.mjtObj.mjOBJ_BODY, "link6")


def test_write_mjcf_round_trip(tmp_path: Path) -> None:
    r = armtraj.load_robot("puma560")
    path = mjcf.write_mjcf(r, tmp_path / "puma560.xml")
    assert path.exists() and not list(tmp_path.glob("*.tmp"))
    m = mujoco.MjModel.from_xml_path(str(path))
    text = path.read_text()
    assert "link3: principal inertias" in text and "link1: completed" in text
    ref = mjcf.build_model(r)
    for attr in ("body_mass", "body_inertia", "body_pos", "dof_armature", "jnt_range"):
        np.testing.assert_array_equal(getattr(m, attr), getattr(ref, attr))


def test_massless_robot_builds() -> None:
    """Default links (no inertia at all) still compile; the tiny masses are reported."""
    r = armtraj.load_robot("ur5")
    r = r.replace(links=tuple(LinkInertia() for _ in range(6)))
    text = mjcf.robot_to_mjcf(r)
    assert text.count("<!-- link") == 6
    m = mjcf.build_model(r)
    assert m.nv == 6
    assert np.max(m.body_mass) <= 1e-9


def test_invalid_input_raises() -> None:
    r = armtraj.load_robot("puma560")
    with pytest.raises(ArmtrajError, match="timestep must be a positive"):
        mjcf.robot_to_mjcf(r, timestep=0.0)
    with pytest.raises(ArmtrajError, match="timestep"):
        mjcf.robot_to_mjcf(r, timestep=math.nan)
    # an impossible inertia elsewhere is repaired (smallest moment raised), not rejected
    bad = r.replace(
        links=(
            r.links[0],
            r.links[1],
            LinkInertia(mass=1.0, inertia=[0.01, 0.01, 0.5]),
            *r.links[3:],
        )
    )
    link3, note = mjcf.mujoco_inertials(bad)[2]
    assert note is not None and "link3" in note
    np.testing.assert_allclose(np.linalg.eigvalsh(np.asarray(link3.inertia)), [0.01, 0.49, 0.5])
    assert mjcf.build_model(bad).nv == 6


# ---------------------------------------------------------------------------- simulation
@pytest.mark.parametrize("name", ["puma560+payload", "general"])
def test_simulated_motion_matches_integrated_dynamics(name: str) -> None:
    """MuJoCo stepping the generated model (RK4) follows the ODE M qdd = τ − C qd − g − B qd
    integrated by SciPy from armtraj's dynamics, under a constant torque, for 0.25 s."""
    from scipy.integrate import solve_ivp

    robot = mjcf.mujoco_compatible_robot(ROBOTS[name]())
    h = 2e-4
    m = mjcf.build_model(
        robot,
        coulomb=mjcf.CoulombModel.NONE,
        joint_limits=False,
        timestep=h,
        integrator=mjcf.Integrator.RK4,
    )
    d = mujoco.MjData(m)
    cd = D.CompiledDynamics(robot)
    rng = np.random.default_rng(10)
    q0 = rng.uniform(-1, 1, robot.dof)
    qd0 = rng.uniform(-1, 1, robot.dof)
    tau = 0.5 * cd.gravity(q0) + rng.uniform(-1, 1, robot.dof)
    n = robot.dof

    def rhs(_t: float, x: np.ndarray) -> np.ndarray:
        q, qd = x[:n], x[n:]
        bias = cd.inverse_dynamics(q, qd, np.zeros(n), friction=False) + cd.friction(qd)
        bias -= D.friction_torque(robot, qd, viscous=False)  # viscous only, as in the model
        return np.concatenate([qd, np.linalg.solve(cd.mass_matrix(q), tau - bias)])

    T = 0.25
    sol = solve_ivp(rhs, (0, T), np.concatenate([q0, qd0]), rtol=1e-11, atol=1e-12)
    d.qpos[:], d.qvel[:], d.ctrl[:] = q0, qd0, tau
    for _ in range(round(T / h)):
        mujoco.mj_step(m, d)
    np.testing.assert_allclose(d.qpos, sol.y[:n, -1], atol=1e-7)
    np.testing.assert_allclose(d.qvel, sol.y[n:, -1], atol=1e-6)
    assert np.abs(sol.y[:n, -1] - q0).max() > 1e-2  # the arm did move


@pytest.mark.parametrize(
    "inertia",
    [np.zeros(6), [0.0, 2e-3, 2e-3, 0.0, 0.0, 0.0], [1e-3, 1e-3, 2e-3, 0.0, 0.0, 0.0]],
    ids=["point-mass", "thin-rod", "flat-disc"],
)
def test_singular_payload_inertia_is_exact_in_mujoco(inertia: np.ndarray) -> None:
    """A payload with zero principal moments (point mass, rod) compiles and is exact.

    MuJoCo refuses such a tensor as ``fullinertia``; written by principal axes it is accepted
    on the welded payload body, and mj_inverse agrees with our dynamics, at build time and after
    set_payload at run time.
    """
    bare = mjcf.mujoco_compatible_robot(armtraj.load_robot("ur5"))
    pl = Payload(mass=2.0, com=[0.01, -0.02, 0.05], inertia=inertia)
    heavy = bare.with_payload(pl)
    assert mjcf.mujoco_compatible_robot(heavy) is heavy  # nothing changed: exact
    q, qd, qdd = _states(heavy, 21, n=6)
    m = mjcf.build_model(heavy, friction=False)
    _assert_mj_inverse_matches(m, mujoco.MjData(m), heavy, q, qd, qdd)
    m2 = mjcf.build_model(bare, friction=False)
    mjcf.set_payload(m2, pl)
    _assert_mj_inverse_matches(m2, mujoco.MjData(m2), heavy, q, qd, qdd)


def test_payload_breaking_the_triangle_inequality_is_completed_and_noted() -> None:
    """A positive semi-definite tensor no rigid body has: smallest moment raised, noted."""
    bare = mjcf.mujoco_compatible_robot(armtraj.load_robot("ur5"))
    r = bare.with_payload(Payload(mass=1.0, com=[0, 0, 0.05], inertia=[0.1, 0.01, 0.01, 0, 0, 0]))
    text = mjcf.robot_to_mjcf(r)
    assert "<!-- payload: principal inertias" in text
    fixed = mjcf.mujoco_compatible_robot(r)
    assert fixed.payload is not None
    lam = np.linalg.eigvalsh(fixed.payload.inertia)
    np.testing.assert_allclose(lam, [0.01, 0.09, 0.1], atol=1e-15)
    q, qd, qdd = _states(r, 5, n=4)
    m = mjcf.build_model(r, friction=False)
    _assert_mj_inverse_matches(m, mujoco.MjData(m), fixed, q, qd, qdd)
