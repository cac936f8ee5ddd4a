"""The MuJoCo plant, the disturbances, the metrics on synthetic data with known values, and the
closed-loop simulation (reproducibility by seed, the paper scenario)."""

from __future__ import annotations

import dataclasses
import json
import math

import mujoco
import numpy as np
import pytest

import armtraj
from armtraj.control import (
    AdaptiveController,
    ComputedTorqueController,
    JointReference,
    PIDController,
)
from armtraj.errors import ArmtrajError
from armtraj.robot import dynamics
from armtraj.robot.model import Payload
from armtraj.sim.disturbances import (
    EncoderQuantization,
    JointTorqueNoise,
    PayloadChange,
    ToolWrench,
    UnmodelledFriction,
    WrenchProfile,
)
from armtraj.sim.metrics import (
    TrackingResult,
    orientation_error,
    tracking_table,
    write_tracking_json,
)
from armtraj.sim.mjcf import PAYLOAD_BODY, CoulombModel
from armtraj.sim.plant import Plant
from armtraj.sim.simulate import paper_tracking_scenario, scenario_payload, simulate
from armtraj.tolerances import G_P, G_V
from conftest import Q_PAPER


def _hold(plant: Plant, tau: np.ndarray, seconds: float) -> float:
    """Apply a constant torque from rest and return the largest joint drift, rad."""
    q0 = plant.q.copy()
    drift = 0.0
    for _ in range(int(round(seconds / plant.dt))):
        plant.step(tau)
        drift = max(drift, float(np.abs(plant.q - q0).max()))
    return drift


# ---------------------------------------------------------------------------- plant
def test_plant_holds_with_the_gravity_torque(puma):
    # MuJoCo and our RNEA agree: the model's gravity torque holds the arm (friction off so that
    # stiction cannot hide an error); a torque 1 % off lets it drift
    plant = Plant(puma.replace(drives=()), rate_hz=1000)
    plant.reset(Q_PAPER)
    g = dynamics.gravity_torque(puma, Q_PAPER)
    assert _hold(plant, g, 0.3) < 1e-9
    plant.reset(Q_PAPER)
    assert _hold(plant, 1.01 * g, 0.3) > 1e-4


def test_plant_tool_site_is_the_fk_tool_point(puma):
    plant = Plant(puma)
    rng = np.random.default_rng(2)
    for _ in range(5):
        q = rng.uniform(puma.q_lower, puma.q_upper)
        plant.reset(q)
        np.testing.assert_allclose(plant.data.site_xpos[plant.tool_site], puma.fk(q)[:3, 3],
                                   atol=1e-12)


def test_plant_clips_to_its_torque_limits(puma):
    plant = Plant(puma, torque_limit=[10, 20, 30, 1, 1, 1])
    tau, sat = plant.clip(np.array([15.0, -25.0, 5.0, 0.5, -2.0, 1.0]))
    np.testing.assert_allclose(tau, [10, -20, 5, 0.5, -1, 1])
    np.testing.assert_array_equal(sat, [True, True, False, False, True, False])
    with pytest.raises(ArmtrajError, match="rate_hz"):
        Plant(puma, rate_hz=0)
    with pytest.raises(ArmtrajError, match="substeps"):
        Plant(puma, substeps=0)


def test_tool_force_is_applied_at_the_tool_point(puma):
    # holding against a tool force F needs tau = g(q) - J_v(q)^T F (and against a torque M,
    # tau = g - J_w^T M), with our Jacobian and gravity: MuJoCo stays put
    robot = puma.replace(drives=())
    q = Q_PAPER + np.array([0.2, -0.1, 0.3, 0.4, -0.2, 0.5])
    J = robot.jacobian(q)
    g = dynamics.gravity_torque(robot, q)
    for w in ([5.0, -20.0, 8.0, 0, 0, 0], [0, 0, 0, 1.0, -2.0, 0.5]):
        w = np.array(w)
        plant = Plant(robot)
        plant.reset(q)
        plant.set_tool_wrench(w)
        assert _hold(plant, g - J.T @ w, 0.2) < 1e-6
        plant.reset(q)
        plant.set_tool_wrench(w)
        assert _hold(plant, g, 0.2) > 1e-4  # the force does act


# ---------------------------------------------------------------------------- disturbances
def test_payload_change_at_its_time(puma):
    p = scenario_payload()
    d = PayloadChange(0.0104, p)
    t = np.arange(20) * 1e-3
    (k, action), = d.events(t)
    assert k == 11  # first tick at or after 10.4 ms
    plant = Plant(puma.replace(drives=()))
    action(plant.model)
    bid = mujoco.mj_name2id(plant.model, mujoco.mjtObj.mjOBJ_BODY, PAYLOAD_BODY)
    assert plant.model.body_mass[bid] == pytest.approx(2.5)
    plant.reset(Q_PAPER)
    # the arm now needs the gravity torque of the robot carrying the payload
    g = dynamics.gravity_torque(puma.with_payload(p), Q_PAPER)
    assert _hold(plant, g, 0.2) < 1e-9
    assert d.describe()["mass_kg"] == 2.5 and d.describe()["type"] == "payload_change"
    assert PayloadChange(1.0, p).events(t) == []


def test_unmodelled_friction_changes_the_model(puma):
    plant = Plant(puma)
    damp0, loss0 = plant.model.dof_damping.copy(), plant.model.dof_frictionloss.copy()
    f = UnmodelledFriction.scaled(puma, 0.5)
    f.modify_model(plant.model, puma)
    np.testing.assert_allclose(plant.model.dof_damping, 1.5 * damp0, rtol=1e-12)
    np.testing.assert_allclose(plant.model.dof_frictionloss, 1.5 * loss0, rtol=1e-12)
    assert f.describe()["type"] == "unmodelled_friction"
    with pytest.raises(ArmtrajError, match="viscous"):
        UnmodelledFriction(viscous=[1, 2]).check(puma)
    with pytest.raises(ArmtrajError, match=r"coulomb\[2\] = -1"):
        UnmodelledFriction(coulomb=[0, 0, -1, 0, 0, 0]).check(puma)


def test_friction_slows_a_coasting_joint(puma):
    # viscous damping b: a free joint's velocity decays; the extra friction must decay it faster
    robot = puma.replace(drives=())
    out = []
    for extra in (0.0, 2.0):
        plant = Plant(robot)
        UnmodelledFriction(viscous=[extra, 0, 0, 0, 0, 0]).modify_model(plant.model, robot)
        plant.reset(Q_PAPER, [0.5, 0, 0, 0, 0, 0])
        for _ in range(100):
            plant.step(dynamics.gravity_torque(robot, plant.q))
        out.append(plant.qd[0])
    assert out[1] < out[0] - 1e-3


def test_wrench_profiles():
    t = np.arange(0, 1.0, 1e-3)
    rng = np.random.default_rng(0)
    step = ToolWrench(force=(0, 0, -20), start=0.25, stop=0.75).tool_wrench(t, rng)
    on = (t >= 0.25) & (t < 0.75)
    np.testing.assert_array_equal(step[on, 2], -20.0)
    assert not step[~on].any() and not step[:, :2].any() and not step[:, 3:].any()
    sine = ToolWrench(force=(3, 0, 0), profile=WrenchProfile.SINE, start=0.1,
                      frequency_hz=2.0).tool_wrench(t, rng)
    np.testing.assert_allclose(sine[t >= 0.1, 0], 3 * np.sin(4 * np.pi * (t[t >= 0.1] - 0.1)),
                               atol=1e-12)
    assert not sine[t < 0.1].any()
    w = ToolWrench(force=(2, 0, 0), torque=(0, 0, 0.5), profile=WrenchProfile.NOISE)
    a = w.tool_wrench(t, np.random.default_rng(7))
    b = w.tool_wrench(t, np.random.default_rng(7))
    c = w.tool_wrench(t, np.random.default_rng(8))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert abs(a[:, 0].std() - 2.0) < 0.15 and abs(a[:, 5].std() - 0.5) < 0.04
    assert not a[:, 1].any()
    with pytest.raises(ArmtrajError, match="stop"):
        ToolWrench(force=(1, 0, 0), start=1.0, stop=0.5)
    with pytest.raises(ArmtrajError, match="frequency_hz"):
        ToolWrench(profile=WrenchProfile.SINE, frequency_hz=0.0)


def test_joint_torque_noise_by_seed():
    t = np.arange(4000) * 1e-3
    n = JointTorqueNoise(std=[1.0, 0.5, 0, 0, 0, 2.0])
    a = n.joint_torque(t, 6, np.random.default_rng(3))
    np.testing.assert_array_equal(a, n.joint_torque(t, 6, np.random.default_rng(3)))
    assert not np.array_equal(a, n.joint_torque(t, 6, np.random.default_rng(4)))
    np.testing.assert_allclose(a.std(axis=0), [1.0, 0.5, 0, 0, 0, 2.0], rtol=0.05, atol=1e-12)


def test_encoder_quantisation(puma):
    enc = EncoderQuantization(counts_per_rev=1000, motor_side=True, velocity_cutoff_hz=50.0)
    sensor = enc.sensor(puma, 1e-3)
    res = 2 * np.pi / (1000 * np.abs([d.gear_ratio for d in puma.drives]))
    np.testing.assert_allclose(sensor.resolution, res)
    rng = np.random.default_rng(1)
    v = np.full(6, 0.2)
    for k in range(400):
        q = Q_PAPER + v * k * 1e-3 + rng.uniform(-1e-9, 1e-9, 6)
        qm, vm = sensor.measure(q, v)
        assert np.all(np.abs(qm - q) <= res / 2 + 1e-12)
        np.testing.assert_allclose(qm / res, np.round(qm / res), atol=1e-6)
    np.testing.assert_allclose(vm, v, rtol=0.05)  # the filtered difference finds the speed
    with pytest.raises(ArmtrajError, match="counts_per_rev"):
        EncoderQuantization(counts_per_rev=0).check(puma)


# ---------------------------------------------------------------------------- metrics
def _result(robot, t, q, qd, q_ref, qd_ref, tau, sat) -> TrackingResult:
    return TrackingResult(robot=robot, t=t, q=q, qd=qd, q_ref=q_ref, qd_ref=qd_ref, q_cmd=q_ref,
                          qd_cmd=qd_ref, q_meas=q, tau=tau, saturated=sat,
                          controller={"name": "synthetic"}, wall_time_s=0.01)


def test_metrics_on_synthetic_data(puma):
    N, dt = 1000, 1e-3
    t = np.arange(N) * dt
    q_ref = np.tile(Q_PAPER, (N, 1))
    qd_ref = np.zeros((N, 6))
    delta = 1e-3  # joint 1 (vertical axis) offset by delta: the tool turns about z
    q = q_ref.copy()
    q[:, 0] += delta
    qd = np.zeros((N, 6))
    omega = 0.01  # and joint 1 moves at omega in the second half (not integrated: synthetic)
    qd[N // 2:, 0] = omega
    tau = np.zeros((N, 6))
    tau[:, 1] = 7.0 * np.sin(2 * np.pi * 5 * t)  # 5 whole periods
    sat = np.zeros((N, 6), dtype=bool)
    sat[100:150, 2] = True
    sat[120:200, 4] = True  # union: ticks 100..199
    p = puma.fk(Q_PAPER)[:3, 3]
    r = math.hypot(p[0], p[1])  # distance of the tool point from the joint-1 axis
    m = _result(puma, t, q, qd, q_ref, qd_ref, tau, sat).metrics()
    assert m["max_position_error_m"] == pytest.approx(2 * r * math.sin(delta / 2), rel=1e-9)
    assert m["max_position_error_mm"] == pytest.approx(2e3 * r * math.sin(delta / 2), rel=1e-9)
    assert m["max_orientation_error_rad"] == pytest.approx(delta, rel=1e-6)
    # the tool speed about the joint-1 axis at q (offset by delta): omega * r
    assert m["max_velocity_error_m_s"] == pytest.approx(omega * r, rel=1e-9)
    assert m["time_of_max_velocity_error_s"] == pytest.approx(t[N // 2])
    assert m["max_joint_error_rad"] == pytest.approx(delta)
    assert m["rms_joint_error_rad"] == pytest.approx(delta / math.sqrt(6))
    assert m["peak_torque_nm"] == pytest.approx(7.0, rel=1e-6)
    assert m["rms_torque_nm_per_joint"][1] == pytest.approx(7.0 / math.sqrt(2), rel=1e-9)
    assert m["rms_torque_nm"] == pytest.approx(7.0 / math.sqrt(2 * 6), rel=1e-9)
    assert m["saturation_time_s"] == pytest.approx(100 * dt)
    assert m["saturation_time_s_per_joint"][2] == pytest.approx(50 * dt)
    assert m["realtime_factor"] == pytest.approx(1.0 / 0.01)
    assert m["passed"] == (m["max_position_error_m"] <= G_P and m["max_velocity_error_m_s"] <= G_V)
    tight = _result(puma, t, q, qd, q_ref, qd_ref, tau, sat).metrics(g_p=1e-5, g_v=1.0)
    assert not tight["within_g_p"] and tight["within_g_v"] and not tight["passed"]
    assert tight["verdict"] == "FAIL" and m["verdict"] == ("PASS" if m["passed"] else "FAIL")


def test_orientation_error_angle():
    rng = np.random.default_rng(6)
    ang = rng.uniform(0, np.pi, 50)
    axis = rng.normal(size=(50, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    K = np.zeros((50, 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -axis[:, 2], axis[:, 1], -axis[:, 0]
    K -= np.swapaxes(K, 1, 2)
    R = np.eye(3) + np.sin(ang)[:, None, None] * K + (1 - np.cos(ang))[:, None, None] * K @ K
    R0 = np.broadcast_to(np.eye(3), R.shape)
    np.testing.assert_allclose(orientation_error(R0, R), ang, atol=1e-9)


def test_write_tracking_json(puma, tmp_path):
    N = 10
    t = np.arange(N) * 1e-3
    z = np.zeros((N, 6))
    q = np.tile(Q_PAPER, (N, 1))
    a = _result(puma, t, q, z, q, z, z, z.astype(bool))
    b = dataclasses.replace(a, controller={"name": "other"}, wall_time_s=math.nan)
    doc = write_tracking_json([a, b], tmp_path / "out" / "tracking.json")
    text = (tmp_path / "out" / "tracking.json").read_text()
    loaded = json.loads(text)
    assert loaded == doc
    assert set(loaded["controllers"]) == {"synthetic", "other"}
    entry = loaded["controllers"]["synthetic"]
    for key in ("max_position_error_m", "max_velocity_error_m_s", "max_orientation_error_rad",
                "rms_joint_error_rad", "max_joint_error_rad", "peak_torque_nm", "rms_torque_nm",
                "saturation_time_s", "realtime_factor", "passed", "disturbances"):
        assert key in entry
    assert loaded["controllers"]["other"]["realtime_factor"] is None  # nan written as null
    assert not list((tmp_path / "out").glob(".tracking-*"))  # no temporary left behind
    with pytest.raises(ArmtrajError, match="distinct"):
        write_tracking_json([a, a], tmp_path / "x.json")


# ---------------------------------------------------------------------------- simulate
@pytest.fixture(scope="module")
def move():
    return JointReference(Q_PAPER, Q_PAPER + np.array([0.25, -0.1, 0.2, 0.3, -0.2, 0.3]), 0.6)


def test_simulation_is_reproducible_by_seed(puma, move):
    dist = (JointTorqueNoise(std=0.5), ToolWrench(force=(1, 1, 1), profile=WrenchProfile.NOISE),
            EncoderQuantization(counts_per_rev=1000, motor_side=True))
    kw = dict(disturbances=dist, settle_time=0.0)
    a = simulate(puma, move, PIDController(puma, bandwidth_hz=10.0), seed=5, **kw)
    b = simulate(puma, move, PIDController(puma, bandwidth_hz=10.0), seed=5, **kw)
    c = simulate(puma, move, PIDController(puma, bandwidth_hz=10.0), seed=6, **kw)
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.tau, b.tau)
    assert not np.array_equal(a.q, c.q)
    # the controller saw the quantised encoder, not the true joints
    assert np.any(a.q_meas != a.q)
    assert [d["type"] for d in a.metrics()["disturbances"]] == [
        "joint_torque_noise", "tool_wrench", "encoder_quantization"]


def test_simulate_records_and_validates(puma, move):
    res = simulate(puma, move, ComputedTorqueController(puma), hold_time=0.1, settle_time=0.1)
    n = int(round(0.7 / 1e-3)) + 1
    assert res.t.shape == (n,) and res.q.shape == (n, 6)
    assert res.t[0] == 0.0 and res.t[-1] == pytest.approx(0.7)
    np.testing.assert_allclose(res.q_ref[0], Q_PAPER)
    np.testing.assert_allclose(res.q_ref[-1], move.q1)
    assert not res.q.flags.writeable
    assert res.settings["hold_time_s"] == pytest.approx(0.1)
    assert res.realtime_factor > 1.0
    ur5 = armtraj.load_robot("ur5")
    five = ur5.replace(joints=ur5.joints[:5], links=ur5.links[:5], drives=ur5.drives[:5], dh=None)
    with pytest.raises(ArmtrajError, match="joint counts"):
        simulate(puma, move, ComputedTorqueController(five))
    with pytest.raises(ArmtrajError, match="reference gives joint arrays"):
        simulate(puma, JointReference([0.0, 0.0], [1.0, 1.0], 1.0), ComputedTorqueController(puma))
    with pytest.raises(ArmtrajError, match="hold_time"):
        simulate(puma, move, ComputedTorqueController(puma), hold_time=-1.0)


def test_unknown_payload_and_force_cost_accuracy(puma, move):
    clean = simulate(puma, move, ComputedTorqueController(puma, bandwidth_hz=10.0)).metrics()
    dist = (PayloadChange(0.3, scenario_payload()), UnmodelledFriction.scaled(puma, 1.0),
            ToolWrench(force=(0, 0, -20), start=0.15))
    hit = simulate(puma, move, ComputedTorqueController(puma, bandwidth_hz=10.0),
                   disturbances=dist).metrics()
    assert hit["max_position_error_m"] > 2 * clean["max_position_error_m"]
    assert len(hit["disturbances"]) == 3


def test_paper_scenario_runs_and_reports(puma, tmp_path):
    ref = JointReference(Q_PAPER, Q_PAPER + np.array([0.3, 0.05, -0.1, 0.3, 0.1, -0.2]), 1.0)
    res = paper_tracking_scenario(ref, settle_time=0.2, hold_time=0.2, bandwidth_hz=20.0)
    assert list(res) == ["pid", "pd_gravity", "computed_torque", "adaptive", "sliding_mode"]
    from armtraj.control.tuning import equivalent_pid_bandwidth, tune_pid

    expected_kp = tune_pid(puma, equivalent_pid_bandwidth(20.0), q=Q_PAPER).kp  # equal crossover
    np.testing.assert_allclose(res["pid"].controller["kp_nm_per_rad"], expected_kp, rtol=1e-12)
    doc = write_tracking_json(res, tmp_path / "tracking.json")
    types = [d["type"] for d in doc["controllers"]["adaptive"]["disturbances"]]
    assert types == ["payload_change", "unmodelled_friction", "tool_wrench"]
    pc = doc["controllers"]["adaptive"]["disturbances"][0]
    assert pc["time_s"] == pytest.approx(0.5) and pc["mass_kg"] == 2.5
    table = tracking_table(res).splitlines()
    assert len(table) == 2 + 5 and table[2].startswith("| pid | ")
    # the adaptive estimate picked up load (payload plus the downward force's equivalent)
    assert res["adaptive"].final_state["payload_mass_kg"] > 1.0
    for r in res.values():
        assert r.metrics()["max_position_error_m"] < G_P


def test_adaptive_controller_name_is_unique(puma):
    ref = JointReference(Q_PAPER, Q_PAPER + 0.1, 0.2)
    with pytest.raises(ArmtrajError, match="two controllers"):
        paper_tracking_scenario(ref, controllers=[AdaptiveController(puma),
                                                  AdaptiveController(puma)])


def test_payload_body_mass_is_restored_per_run(puma, move):
    # each run builds a fresh plant: a load change in one run does not leak into the next
    p = Payload(mass=5.0, com=(0, 0, 0.0), inertia=(1e-3, 1e-3, 1e-3))
    a = simulate(puma, move, ComputedTorqueController(puma), disturbances=[PayloadChange(0.0, p)])
    b = simulate(puma, move, ComputedTorqueController(puma))
    c = simulate(puma, move, ComputedTorqueController(puma))
    np.testing.assert_array_equal(b.q, c.q)
    assert not np.array_equal(a.q, b.q)
    assert CoulombModel.FRICTIONLOSS.value == b.settings["coulomb_model"]


def test_runtime_payload_change_equals_a_model_built_with_it(puma):
    # the load change writes the payload body at run time; MuJoCo's forward dynamics must then
    # equal those of a model compiled with the payload from the start (random states, moving,
    # with friction: MuJoCo's friction loss is a soft constraint scaled by compile-time weights,
    # which the change recomputes)
    p = Payload(mass=2.5, com=(0.01, -0.02, 0.05), inertia=[[3e-3, 2e-4, 0], [2e-4, 4e-3, 1e-4],
                                                             [0, 1e-4, 2e-3]])  # fmt: skip
    changed = Plant(puma)
    (_, action), = PayloadChange(0.0, p).events(np.zeros(1))
    action(changed.model)
    built = Plant(puma.with_payload(p))
    rng = np.random.default_rng(12)
    for _ in range(5):
        q = rng.uniform(puma.q_lower, puma.q_upper)
        qd = rng.uniform(-1, 1, 6)
        tau = rng.uniform(-20, 20, 6)
        acc = []
        for plant in (changed, built):
            plant.reset(q, qd)
            plant.data.ctrl[:] = tau
            mujoco.mj_forward(plant.model, plant.data)
            acc.append(plant.data.qacc.copy())
        np.testing.assert_allclose(acc[0], acc[1], rtol=1e-9, atol=1e-9)


def test_servo_rate_and_substeps_converge(puma, move):
    # the same loop at 1 kHz with 1 or 4 MuJoCo steps per period, and at 2 kHz: the tool error
    # changes little (the plant integration is not what the error measures)
    kw = dict(settle_time=0.1)
    base = simulate(puma, move, ComputedTorqueController(puma, bandwidth_hz=15), **kw)
    fine = simulate(puma, move, ComputedTorqueController(puma, bandwidth_hz=15), substeps=4, **kw)
    fast = simulate(puma, move, ComputedTorqueController(puma, bandwidth_hz=15), rate_hz=2000,
                    **kw)  # fmt: skip
    e = [r.metrics()["max_position_error_m"] for r in (base, fine, fast)]
    assert abs(e[1] - e[0]) < 0.2 * e[0] and abs(e[2] - e[0]) < 0.3 * e[0]
    np.testing.assert_allclose(fine.q[::1], base.q, atol=2e-4)
    assert fast.t.size == 2 * (base.t.size - 1) + 1


def test_zero_length_motion_holds(puma):
    # a hard case: no motion at all; every controller holds the start against gravity
    ref = JointReference(Q_PAPER, Q_PAPER, 0.5)
    for c in (PIDController(puma, bandwidth_hz=15, q_tune=Q_PAPER),
              ComputedTorqueController(puma, bandwidth_hz=15),
              AdaptiveController(puma, bandwidth_hz=15, q_tune=Q_PAPER)):
        m = simulate(puma, ref, c, hold_time=0.3).metrics()
        assert m["max_position_error_m"] < 2e-4, (c.name, m["max_position_error_m"])
        assert m["max_velocity_error_m_s"] < 2e-3


def test_interpolation_options_in_the_loop(puma, move):
    from armtraj.control import Interpolation

    out = {}
    for mode in Interpolation:
        r = simulate(puma, move, ComputedTorqueController(puma, bandwidth_hz=15),
                     interpolation=mode, setpoint_period=0.1)
        out[mode] = r
        assert r.settings["interpolation"] == mode.value
    # the controller got the exact reference in EXACT mode, and the quintic Hermite of the
    # quintic stand-in reproduces it too
    np.testing.assert_allclose(out[Interpolation.EXACT].q_cmd, out[Interpolation.EXACT].q_ref,
                               atol=1e-15)
    np.testing.assert_allclose(out[Interpolation.QUINTIC].q_cmd, out[Interpolation.EXACT].q_ref,
                               atol=1e-12)
    cub = out[Interpolation.CUBIC]
    assert 0 < np.abs(cub.qd_cmd - cub.qd_ref).max() < 0.05


def test_paper_joint_reference_ends_at_p0_and_p1(puma):
    # the stand-in starts and ends where the paper's line does (section 4), orientation held
    from armtraj.sim.simulate import paper_joint_reference

    ref = paper_joint_reference(puma, 4.0)
    T = puma.fk(ref.sample(np.array([0.0, 4.0])).q)
    np.testing.assert_allclose(T[0, :3, 3], [0.5963, -0.1500, -0.0144], atol=1e-9)
    np.testing.assert_allclose(T[1, :3, 3], [0.3963, 0.3500, -0.0144], atol=1e-9)
    np.testing.assert_allclose(T[1, :3, :3], T[0, :3, :3], atol=1e-9)
    np.testing.assert_allclose(T[0, :3, :3], [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-3)
    qd = ref.sample(np.linspace(0, 4, 401)).qd
    assert np.abs(qd[:, 0]).max() == pytest.approx(1.875 * abs(ref.q1[0] - ref.q0[0]) / 4.0,
                                                   rel=1e-6)
