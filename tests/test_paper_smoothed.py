"""The paper's line smoothed: joint jerk J = k·A on joints 1-3 in `armtraj reproduce` (issue 11)."""

import json
import math

import numpy as np
import pytest

import armtraj
from armtraj import paper
from armtraj.report.paper_report import SECOND_ORDER, SMOOTHED_PLOT
from armtraj.tolerances import LIMIT_RTOL


@pytest.fixture(scope="module")
def reproduced(paper_reproduced):
    """`armtraj reproduce`'s run and outputs: (PaperRun, summary.json, folder).

    The session's one run of the command (``paper_reproduced``, tests/conftest.py).
    """
    out = paper_reproduced.out
    return paper_reproduced.run, json.loads((out / "summary.json").read_text()), out


def test_the_jerk_limits_are_k_times_the_acceleration_limits_on_joints_1_to_3(reproduced):
    run, _, _ = reproduced
    assert [m.k for m in run.smoothed] == list(paper.JERK_FACTORS) == [10.0, 3.0, 1.0]
    base = paper.paper_limits()
    for m in run.smoothed:
        jerk = np.asarray(m.limits.joint_jerk)
        np.testing.assert_allclose(jerk[:3], m.k * np.array(paper.QDD_MAX_123), rtol=1e-15)
        assert np.all(np.isinf(jerk[3:]))
        # Every limit of the second-order optimum is kept (tool V and A, joints 1-3).
        assert m.limits.tool_speed == base.tool_speed == paper.V_MAX
        assert m.limits.tool_acceleration == base.tool_acceleration == paper.A_MAX
        np.testing.assert_array_equal(m.limits.joint_velocity, base.joint_velocity)
        np.testing.assert_array_equal(m.limits.joint_acceleration, base.joint_acceleration)


def test_smoothed_durations_are_above_the_second_order_optimum_and_fall_with_k(reproduced):
    run, _, _ = reproduced
    t2 = run.optimal.duration
    durations = []
    for m in run.smoothed:
        # The solver's own second-order optimum is the one reproduce reports (same limits).
        assert m.result.second_order_duration == pytest.approx(t2, rel=1e-9)
        assert m.trajectory.duration > t2
        assert m.ratio == pytest.approx(m.trajectory.duration / t2, rel=1e-9)
        durations.append(m.trajectory.duration)
    # k = 10, 3, 1: a tighter jerk limit, a longer motion.
    assert durations[0] < durations[1] < durations[2]


def test_each_smoothed_motion_is_clean_under_the_dense_check_with_jerk(reproduced):
    run, _, _ = reproduced
    for m in run.smoothed:
        rep = armtraj.check(m.trajectory, m.limits, dt=1e-3)
        assert rep.ok, rep.summary()
        jerk = [e for e in rep.entries if e.quantity == "joint_jerk" and e.joint in (1, 2, 3)]
        assert len(jerk) == 3
        assert max(e.ratio for e in jerk) <= 1.0 + LIMIT_RTOL
        # The jerk limit binds somewhere (the motion is time-optimal, not merely slow).
        assert max(e.ratio for e in jerk) > 0.99
        assert rep.worst.ratio <= 1.0 + LIMIT_RTOL
        assert m.check.ok and m.result.max_ratio <= 1.0 + LIMIT_RTOL


def test_accelerations_are_continuous_with_a_jerk_limit_and_step_without(reproduced):
    run, summary, _ = reproduced
    sm = summary["smoothed"]
    dt = sm["acceleration_step_dt_s"]
    for m, d in zip(run.smoothed, sm["motions"], strict=True):
        # In dt the acceleration changes by at most J dt.
        limit = m.k * np.array(paper.QDD_MAX_123) * dt
        assert np.all(np.array(d["acceleration_step_rad_s2"]) <= limit * (1 + 1e-6))
    # The bang-bang optimum steps joint 1's acceleration by most of its 0.3 rad/s² range.
    assert sm["second_order"]["acceleration_step_rad_s2"][0] > 0.1


def test_the_summary_has_the_smoothed_sections(reproduced):
    run, s, _ = reproduced
    sm = s["smoothed"]
    assert sm["jerk_factors_per_s"] == [10.0, 3.0, 1.0]
    assert sm["second_order"]["duration_s"] == pytest.approx(s["optimal"]["duration_s"])
    for m, d in zip(run.smoothed, sm["motions"], strict=True):
        assert d["k_per_s"] == m.k
        assert d["duration_s"] == pytest.approx(m.trajectory.duration)
        assert d["ratio_to_second_order"] == pytest.approx(
            d["duration_s"] / s["optimal"]["duration_s"], rel=1e-9
        )
        assert d["ratio_to_second_order"] > 1.0
        assert d["check_ok"] is True and d["check_dt_s"] == 1e-3
        assert d["solver_max_ratio"] <= 1.0 + LIMIT_RTOL
        assert {e["joint"] for e in d["jerk_peaks_1_3"]} == {1, 2, 3}
    st = s["smoothed_tracking"]
    assert st["bandwidth_hz"] == paper.SMOOTHED_BANDWIDTH_HZ == 20.0
    labels = [mo["motion"] for mo in st["motions"]]
    assert labels == [SECOND_ORDER] + [m.label for m in run.smoothed]
    names = {"pid", "pd_gravity", "computed_torque", "adaptive", "sliding_mode"}
    for mo in st["motions"]:
        assert set(mo["controllers"]) == names
        for m in mo["controllers"].values():
            assert math.isfinite(m["max_position_error_mm"])
            assert math.isfinite(m["max_velocity_error_m_s"])
            assert isinstance(m["passed"], bool)
    assert isinstance(st["verdict_changes"], list)


def test_the_20_hz_second_order_row_is_the_bandwidth_sweep_of_docs_tracking(reproduced):
    """The second-order motion at 20 Hz repeats docs/tracking.md's sweep row (same scenario)."""
    from pathlib import Path

    _, s, _ = reproduced
    doc = (Path(__file__).resolve().parents[1] / "docs" / "tracking.md").read_text("utf-8")
    head = "| bandwidth (Hz) | pid | pd_gravity | computed_torque | adaptive | sliding_mode |"
    rows = doc[doc.index(head) :].splitlines()
    row = next(r for r in rows if r.startswith("| 20 |"))
    cells = [c.strip().rstrip("*").strip() for c in row.strip("|").split("|")][1:]
    got = s["smoothed_tracking"]["motions"][0]["controllers"]
    for name, cell in zip(head.strip("|").split("|")[1:], cells, strict=True):
        vel, pos = (float(v) for v in cell.split("/"))
        m = got[name.strip()]
        assert m["max_velocity_error_m_s"] == pytest.approx(vel, abs=1.5e-4), name
        assert m["max_position_error_mm"] == pytest.approx(pos, abs=0.01), name


def test_the_plot_and_the_report_sections_are_written(reproduced):
    _, _, out = reproduced
    png = out / "plots" / SMOOTHED_PLOT
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    html = (out / "report.html").read_text()
    assert "Smoothed: jerk-limited time-optimal motion" in html
    assert "Tracking the jerk-limited motions (20 Hz crossover)" in html
    assert html.count("data:image/png;base64,") == len(list((out / "plots").glob("*.png")))


def test_the_readme_smoothed_table_gives_the_durations_reproduce_finds(reproduced):
    """The README's table of the smoothed line is what this run measures (to its 4 digits)."""
    import re
    from pathlib import Path

    run, _, _ = reproduced
    text = (Path(__file__).resolve().parent.parent / "README.md").read_text()
    rows = {float(m.group(1)): (float(m.group(2)), float(m.group(3))) for m in re.finditer(
        r"^\| J = (\d+)·A \| [^|]+ \| ([\d.]+) s \| ([\d.]+) \|", text, re.M)}
    assert sorted(rows) == [1.0, 3.0, 10.0]
    for m in run.smoothed:
        duration, ratio = rows[m.k]
        assert m.trajectory.duration == pytest.approx(duration, abs=5e-4)
        assert m.ratio == pytest.approx(ratio, abs=5e-4)
