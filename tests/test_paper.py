"""The paper's experiment (section 4, Table 1) end to end, and the tracking of `reproduce`."""

import math

import numpy as np
import pytest

from armtraj import paper
from armtraj.tolerances import G_P, LIMIT_RTOL


@pytest.fixture(scope="module")
def results():
    return paper.run(tracking=False, smoothed=False)  # the smoothed part: test_paper_smoothed.py


def test_start_pose_is_the_paper_start_point(results):
    T = results.robot.fk(results.path.evaluate(0.0).q[0])
    np.testing.assert_allclose(T[:3, 3], paper.P0, atol=1e-9)
    np.testing.assert_allclose(T[:3, :3], paper.R_TOOL, atol=1e-9)
    T1 = results.robot.fk(results.path.evaluate(results.path.s_end).q[0])
    np.testing.assert_allclose(T1[:3, 3], paper.P1, atol=1e-9)
    # Line length from eq. (14).
    assert results.path.s_end == pytest.approx(math.dist(paper.P0, paper.P1), rel=1e-12)


def test_both_profiles_respect_every_limit_densely(results):
    for rep in (results.optimal_check, results.baseline_check):
        assert rep.ok, rep.summary()
        worst = rep.worst
        assert worst is not None and worst.ratio <= 1.0 + LIMIT_RTOL
        assert abs(rep.get("path_position_deviation").value) <= G_P


def test_time_optimal_is_shorter_than_the_trapezoid(results):
    # The paper's claim: shorter than the trapezoid under the same joint limits.
    assert results.ratio > 1.05
    s = results.summary()
    assert s["optimal"]["duration_s"] == pytest.approx(results.optimal.duration)
    assert s["trapezoid"]["duration_s"] == pytest.approx(results.baseline.trajectory.duration)
    assert s["ratio"] == pytest.approx(s["trapezoid"]["duration_s"] / s["optimal"]["duration_s"])


def test_optimum_touches_its_limits(results):
    # A time-optimal profile is bang-bang: some limit is active (ratio 1) almost everywhere.
    rep = results.optimal_check
    assert rep.worst.ratio > 1.0 - 1e-3
    active = set(results.optimal.active)
    assert active & {"joint_velocity[2]", "joint_acceleration[1]", "joint_acceleration[3]"}


def test_baseline_override_is_the_largest_that_holds(results):
    # At the chosen override some joint limit is reached (ratio ~ 1) and none is exceeded.
    rep = results.baseline_check
    joint = [e for e in rep.entries if e.quantity in ("joint_velocity", "joint_acceleration")]
    assert max(e.ratio for e in joint) == pytest.approx(1.0, abs=1e-6)
    assert results.baseline.override < 1.0


def test_second_experiment_is_out_of_reach(results):
    sec = results.second
    assert not sec.reachable
    # |P2| from the shoulder is 5.44 m and the PUMA 560 reaches under 0.9 m.
    assert sec.distance_m > math.hypot(*paper.P2) - 0.9
    assert "out of reach" in sec.message


# ---------------------------------------------------------------------------- tracking (reproduce)
_README_NAMES = {
    "independent-joint PID": "pid",
    "PD + gravity": "pd_gravity",
    "computed torque": "computed_torque",
    "adaptive": "adaptive",
    "sliding mode": "sliding_mode",
}


def _readme_tracking_rows() -> dict[str, tuple[str, str, str]]:
    """The README's tracking table: ``{controller: (position mm, velocity m/s, within)}``."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
    head = "| controller | max position error (mm) | max velocity error (m/s) | within g_p"
    lines = text[text.index(head):].splitlines()[2:]
    rows = {}
    for line in lines:
        if not line.startswith("|"):
            break
        label, pos, vel, within = (c.strip() for c in line.strip("|").split("|"))
        name = next(v for k, v in _README_NAMES.items() if label.startswith(k))
        rows[name] = (pos, vel, within)
    return rows


@pytest.fixture(scope="module")
def reproduce_tracking(paper_reproduced):
    """tracking.json as ``armtraj reproduce`` writes it (the session's run, tests/conftest.py)."""
    import json

    return json.loads((paper_reproduced.out / "tracking.json").read_text())


def test_reproduce_tracking_holds_the_readme_table(reproduce_tracking):
    """Every controller of the README's tracking table, with the numbers it prints."""
    rows = _readme_tracking_rows()
    got = reproduce_tracking["controllers"]
    assert list(got) == list(rows) == list(_README_NAMES.values())
    for name, (pos, vel, within) in rows.items():
        m = got[name]
        assert f"{m['max_position_error_mm']:.3f}" == pos, name
        assert f"{m['max_velocity_error_m_s']:.4f}" == vel, name
        assert ("yes" if m["passed"] else "no") == within and m["verdict"] == "PASS", name
        assert m["settings"]["hold_time_s"] == 0.5 and m["settings"]["mujoco_warnings"] == 0
