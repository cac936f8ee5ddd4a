"""LIN and CIRC joint paths on the UR5 (numerical IK): seeded random paths plus the reported case.

The UR5 has no spherical wrist, so the IK along a path is the numerical Levenberg-Marquardt
chain. Every path here is checked independently of the library's own knot checks:

* densely (far finer than the knots) the tool pose of the joint path lies within ``G_P`` /
  ``G_R`` of the Cartesian path;
* consecutive dense samples never move a joint by more than the path's speed allows: the
  IK-consistent joint rate ``|J⁻¹ ξ'|`` (from the Jacobian and the path tangent at both samples)
  times the step, with a margin;
* the joints agree with an independent continuation of the IK along the path by SciPy's
  ``least_squares`` (Levenberg-Marquardt of MINPACK) from the start configuration, so the path
  stays on the start's branch.

Random paths are drawn from seeded random start configurations and kept only when that SciPy
continuation shows them reachable, inside the joint limits and away from singularities
(singularity measure >= ``_MEASURE_MIN`` all along), which is exactly where a user expects LIN
and CIRC to work.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

import armtraj
from armtraj.path import CartesianArc, CartesianLine, joint_path_from_cartesian, rotation_angle
from armtraj.path.cartesian import CartesianPath
from armtraj.tolerances import G_P, G_R

#: The configuration of the bug report, rad.
Q_REPORT = np.array([0.5, -1.3, 1.6, -1.9, -1.4, 0.2])
#: Smallest singularity measure along a random path for it to count as non-singular.
_MEASURE_MIN = 0.03
#: Samples of the SciPy continuation, and dense samples of the check.
_N_ORACLE = 120
_N_DENSE = 3000


@pytest.fixture(scope="module")
def ur5() -> armtraj.Robot:
    return armtraj.load_robot("ur5")


def _pose_residual(robot: armtraj.Robot, q: np.ndarray, T: np.ndarray) -> np.ndarray:
    Tq = robot.fk(q)
    # A product of two rotations is a rotation to rounding: SciPy's re-orthogonalisation (which
    # gives the same bits here, at 6x the cost) is skipped; its quaternion is normalised anyway.
    rv = Rotation.from_matrix(T[:3, :3] @ Tq[:3, :3].T, assume_valid=True).as_rotvec()
    return np.concatenate([T[:3, 3] - Tq[:3, 3], rv])


def scipy_continuation(
    robot: armtraj.Robot, path: CartesianPath, q_start: np.ndarray, n: int = _N_ORACLE
) -> tuple[np.ndarray, np.ndarray] | None:
    """IK along ``path`` by SciPy least squares, each sample seeded by the previous one.

    Returns ``(s, q)`` or ``None`` when the path is not reachable on the start's branch away
    from singularities (no convergence, a joint step too large to be a continuation, a measure
    below ``_MEASURE_MIN`` or a joint limit).
    """
    s = np.linspace(0.0, path.s_end, n)
    T = path.evaluate_pose(s)
    q = np.empty((n, robot.dof))
    prev = np.asarray(q_start, dtype=float)
    for i in range(n):
        sol = least_squares(
            lambda x, Ti=T[i]: _pose_residual(robot, x, Ti),
            prev,
            method="lm",
            xtol=1e-15,
            ftol=1e-15,
            gtol=1e-15,
        )
        if np.linalg.norm(sol.fun) > 1e-10 or np.max(np.abs(sol.x - prev)) > 0.3:
            return None
        q[i] = prev = sol.x
    if np.min(robot.singularity_measure(q)) < _MEASURE_MIN or not np.all(robot.within_limits(q)):
        return None
    return s, q


def check_joint_path(
    robot: armtraj.Robot, path: CartesianPath, q_start: np.ndarray, oracle: tuple | None = None
) -> None:
    """Build the joint path and check it densely (pose, continuity, branch)."""
    jp = joint_path_from_cartesian(robot, path, q_start)
    np.testing.assert_array_equal(jp.evaluate(0.0).q[0], q_start)
    s = np.linspace(0.0, path.s_end, _N_DENSE)
    q = jp.evaluate(s).q
    true = path.evaluate(s)
    Tq = robot.fk(q)
    e_p = np.linalg.norm(Tq[:, :3, 3] - true.T_world_tool[:, :3, 3], axis=1)
    e_r = rotation_angle(Tq, true.T_world_tool)
    assert e_p.max() <= G_P, f"{path.kind}: position error {e_p.max():.3g} m > {G_P}"
    assert e_r.max() <= G_R, f"{path.kind}: orientation error {e_r.max():.3g} rad > {G_R}"
    assert np.all(robot.within_limits(q))
    # Continuity: |Δq| between samples bounded by the IK-consistent joint speed |J⁻¹ ξ'|.
    xi1 = np.concatenate([true.dp, true.omega], axis=1)
    rate = np.abs(np.linalg.solve(robot.jacobian(q), xi1[..., None])[..., 0])
    step = np.abs(np.diff(q, axis=0))
    bound = 1.5 * np.diff(s)[:, None] * np.maximum(rate[:-1], rate[1:]) + 1e-9
    worst = int(np.argmax(np.max(step / bound, axis=1)))
    assert np.all(step <= bound), (
        f"{path.kind}: joint jump {step[worst].max():.3g} rad between s = {s[worst]:.4g} and "
        f"{s[worst + 1]:.4g}, path speed allows {bound[worst].max():.3g}"
    )
    # Same branch as an independent continuation.
    if oracle is None:
        oracle = scipy_continuation(robot, path, q_start)
        assert oracle is not None, f"{path.kind}: the SciPy continuation fails along the path"
    s_o, q_o = oracle
    gap = np.max(np.abs(jp.evaluate(s_o).q - q_o))
    assert gap <= 1e-5, f"{path.kind}: joints differ from the SciPy continuation by {gap:.3g} rad"
    # d³q/ds³ against central differences of d²q/ds², away from the knots
    h = 1e-6 * path.s_end
    s3 = s[1:-1]
    s3 = s3[np.min(np.abs(s3[:, None] - jp.s_knots[None, :]), axis=1) > 4 * h]
    fd = (jp.evaluate(s3 + h).ddq - jp.evaluate(s3 - h).ddq) / (2 * h)
    err = np.abs(jp.evaluate(s3).dddq - fd).max()
    scale = max(1.0, float(np.abs(fd).max()))
    assert err <= 1e-5 * scale, f"{path.kind}: d3q/ds3 off its differences by {err:.3g}"


def _report_arcs(ur5: armtraj.Robot) -> list[CartesianPath]:
    T0 = ur5.fk(Q_REPORT)
    p = T0[:3, 3]
    arcs: list[CartesianPath] = []
    for axis, angle in (
        ([0.0, 0.0, 1.0], 2.0),
        ([1.0, 0.0, 0.0], -1.6),
        ([0.0, 1.0, 0.0], 3.0),
        ([0.0, 0.0, 1.0], 4.0),
        ([1.0, 0.0, 0.0], -3.0),
    ):
        ax = np.array(axis)
        u = np.cross(ax, [0.3, 0.5, 0.8])
        arcs.append(CartesianArc.about_centre(T0, p + 0.1 * u / np.linalg.norm(u), ax, angle))
    return arcs


def test_reported_case_circ_beyond_a_quarter_turn(ur5: armtraj.Robot) -> None:
    """The bug report: CIRC arcs > 90° (and > 180°) from q = [0.5, -1.3, 1.6, -1.9, -1.4, 0.2]."""
    for arc in _report_arcs(ur5):
        check_joint_path(ur5, arc, Q_REPORT)


def test_reported_case_arc_through_points_and_line(ur5: armtraj.Robot) -> None:
    T0 = ur5.fk(Q_REPORT)
    p = T0[:3, 3]
    c = p + np.array([0.0, 0.08, 0.0])
    ang = np.radians([0.0, 100.0, 200.0])
    pts = c + 0.08 * np.stack([np.sin(ang), -np.cos(ang), np.zeros(3)], axis=1)
    R1 = Rotation.from_rotvec([0.0, 0.0, 0.4]).as_matrix() @ T0[:3, :3]
    T1 = np.eye(4)
    T1[:3, :3], T1[:3, 3] = R1, pts[2]
    arc = CartesianArc.through(T0, pts[1], T1)
    assert arc.sweep > math.pi
    check_joint_path(ur5, arc, Q_REPORT)
    T2 = T0.copy()
    T2[:3, 3] += [0.1, -0.15, 0.1]
    T2[:3, :3] = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_matrix() @ T0[:3, :3]
    check_joint_path(ur5, CartesianLine(T0, T2), Q_REPORT)


def test_start_with_solver_level_residual(ur5: armtraj.Robot) -> None:
    """q_start whose pose is off by ~1e-9 (the IK solver's tolerance) still gives a joint path.

    Such a start cannot be the first knot (its residual would become a rate error that finer
    knots only enlarge); the path starts at the IK solution next to it instead.
    """
    q_start = Q_REPORT + 3e-9
    arc = _report_arcs(ur5)[0]
    jp = joint_path_from_cartesian(ur5, arc, q_start)
    assert np.max(np.abs(jp.evaluate(0.0).q[0] - q_start)) < 1e-6
    s = np.linspace(0.0, arc.s_end, 500)
    e_p = np.linalg.norm(ur5.fk(jp.evaluate(s).q)[:, :3, 3] - arc.evaluate_pose(s)[:, :3, 3], 1)
    assert e_p.max() <= G_P


def _random_start(ur5: armtraj.Robot, rng: np.random.Generator) -> np.ndarray:
    while True:
        q = rng.uniform(-math.pi, math.pi, 6)
        q[1] = rng.uniform(-2.6, -0.5)
        q[2] = rng.choice([-1.0, 1.0]) * rng.uniform(0.6, 2.4)
        if ur5.singularity_measure(q) >= 0.1:
            return q


def _random_path(
    ur5: armtraj.Robot, rng: np.random.Generator, q: np.ndarray, kind: str
) -> CartesianPath:
    T0 = ur5.fk(q)
    if kind == "LIN":
        T1 = T0.copy()
        d = rng.normal(size=3)
        T1[:3, 3] += rng.uniform(0.05, 0.25) * d / np.linalg.norm(d)
        T1[:3, :3] = Rotation.from_rotvec(rng.normal(size=3) * 0.4).as_matrix() @ T0[:3, :3]
        return CartesianLine(T0, T1)
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    u = np.cross(n, rng.normal(size=3))
    centre = T0[:3, 3] + rng.uniform(0.03, 0.1) * u / np.linalg.norm(u)
    sweep = rng.choice([-1.0, 1.0]) * rng.uniform(0.5 * math.pi, 1.8 * math.pi)
    R_end = None
    if kind == "CIRC-turn":
        R_end = Rotation.from_rotvec(rng.normal(size=3) * 0.4).as_matrix() @ T0[:3, :3]
    return CartesianArc.about_centre(T0, centre, n, sweep, R_end=R_end)


@pytest.mark.parametrize("kind", ["LIN", "CIRC", "CIRC-turn"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_paths_on_the_ur5(ur5: armtraj.Robot, kind: str, seed: int) -> None:
    """Seeded random LINs and CIRCs (sweeps 90°-324°) from random non-singular starts.

    Draws until two paths pass the SciPy reachability screen (at most 40 draws); each must then
    give a joint path that passes :func:`check_joint_path`.
    """
    rng = np.random.default_rng(1000 * seed + {"LIN": 1, "CIRC": 2, "CIRC-turn": 3}[kind])
    checked = 0
    for _ in range(40):
        q = _random_start(ur5, rng)
        path = _random_path(ur5, rng, q, kind)
        oracle = scipy_continuation(ur5, path, q)
        if oracle is None:
            continue
        check_joint_path(ur5, path, q, oracle)
        checked += 1
        if checked == 2:
            break
    assert checked == 2, f"only {checked} reachable {kind} paths in 40 draws"


def test_numeric_ik_answers_are_polished_to_rounding(ur5: armtraj.Robot) -> None:
    """``ik`` on the UR5 returns solutions exact to rounding, not just to the LM tolerance.

    The raw LM kernel (``ik_numeric.solve``) stops anywhere below 1e-9; ``ik`` (batched or not)
    refines its answers with Newton steps, which the knots of a joint path need.
    """
    from armtraj.robot import ik_numeric
    from armtraj.robot.ik import ik

    rng = np.random.default_rng(7)
    q_true = np.array([_random_start(ur5, rng) for _ in range(20)])
    T = ur5.fk(q_true)
    seeds = q_true + rng.normal(scale=0.05, size=q_true.shape)
    raw = ik_numeric.solve(ur5, T, seeds)
    res_raw = np.array([np.linalg.norm(_pose_residual(ur5, raw[i], T[i])) for i in range(20)])
    assert res_raw.max() <= 2e-9
    for i in range(20):
        q = ik(ur5, T[i], seeds[i])
        assert np.linalg.norm(_pose_residual(ur5, q, T[i])) <= 1e-13
    arc = _report_arcs(ur5)[0]
    arc_T = arc.evaluate_pose(np.linspace(0.0, arc.s_end, 40))
    chain = ik(ur5, arc_T, Q_REPORT)
    res = [np.linalg.norm(_pose_residual(ur5, chain[i], arc_T[i])) for i in range(40)]
    assert max(res) <= 1e-13
