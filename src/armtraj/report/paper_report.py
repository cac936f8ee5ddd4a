"""``armtraj reproduce``: the paper's experiment end to end, and its outputs.

The experiment itself (Meng 2022, section 4, Table 1) is :func:`armtraj.paper.run`: the Table 1
line planned time-optimally and with the trapezoidal baseline under the same limits, and the
second experiment's target, which is out of reach. The tracking run is the sim layer's
:func:`armtraj.sim.simulate.paper_tracking_scenario` on the time-optimal trajectory.

Outputs: ``summary.json`` (the experiment's own summary, with ``optimal.duration_s``,
``trapezoid.duration_s`` and ``ratio`` = trapezoid / time-optimal, plus the tracking metrics
and the peaks of joints 1-3), ``plots/`` (Figures 6-8 redrawn: joint angles, velocities and
accelerations of joints 1-3 against time with their limits and the active constraint marked;
tool path; tool speed of both profiles; the active constraint along s; tracking errors),
``tracking.json``, the time-optimal motion's ``trajectory.csv`` and ``trajectory_ros2.yaml`` at
the paper's 0.1 s period, and ``report.html`` with the comparison against the paper's claims.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from armtraj.report.data import ActiveConstraints
from armtraj.report.files import write_json, write_ros2_trajectory, write_trajectory_csv
from armtraj.report.html import Image, Section, Table, write_html
from armtraj.report.plan_report import PLOT_SAMPLES, motion_data
from armtraj.report.plots import (
    plot_active_constraints,
    plot_compare_speed,
    plot_joint_quantity,
    plot_tool_path_3d,
    save_png,
)
from armtraj.robot.model import Robot

__all__ = ["PaperRun", "paper_summary", "run_paper", "write_paper_outputs"]

#: The paper's claims the report compares with (section 4 and the abstract).
CLAIMS = (
    "the multi-constraint (time-optimal) motion is shorter than the trapezoidal one under the "
    "same joint limits",
    "joint angles, velocities and accelerations stay smooth and within their limits",
    "each joint comes close to its limit at a different time",
    "tracking control copes with load change, friction and disturbance (errors within g_p, g_v)",
    "second experiment: a line to P2 = (4.7556, 0.6000, -2.5728) m",
)


@dataclass(frozen=True)
class PaperRun:
    """What the report needs of the paper's experiment.

    Args:
        robot: The PUMA 560.
        limits: The Table 1 limits.
        optimal: The time-optimal ``Trajectory``.
        trapezoid: The trapezoidal baseline ``Trajectory``.
        optimal_check: Dense ``CheckReport`` of ``optimal`` under ``limits``.
        trapezoid_check: Dense ``CheckReport`` of ``trapezoid``.
        optimal_result: The ``TimeOptimalResult`` (its grid, ṡ and active constraints).
        second: The second experiment: ``target_m``, ``reachable``, ``distance_m`` (how far the
            target misses the workspace), ``message``.
        tracking: ``{controller: TrackingResult}`` on the time-optimal trajectory.
        summary: The experiment's own summary (``armtraj.paper.PaperResults.summary()``).
        period: Interpolation period, s.
        g_p: Position tolerance, m.
        g_v: Velocity tolerance, m/s.
    """

    robot: Robot
    limits: Any
    optimal: Any
    trapezoid: Any
    optimal_check: Any
    trapezoid_check: Any
    optimal_result: Any
    second: Mapping[str, Any]
    tracking: Mapping[str, Any] = field(default_factory=dict)
    summary: Mapping[str, Any] = field(default_factory=dict)
    period: float = 0.1
    g_p: float = 0.0025
    g_v: float = 0.01


def run_paper(*, progress: Callable[[float, str], None] | None = None) -> PaperRun:
    """Run :func:`armtraj.paper.run`, then the tracking scenario on its time-optimal motion.

    Args:
        progress: Called with (fraction, label) as the stages start.
    """
    from armtraj import paper
    from armtraj.sim.simulate import paper_tracking_scenario

    stages = iter((0.02, 0.2, 0.3, 0.4))

    def say(label: str) -> None:
        if progress is not None:
            progress(next(stages, 0.5), label)

    res = paper.run(tracking=False, progress=say)
    if progress is not None:
        progress(0.5, "tracking simulation")
    tracking = paper_tracking_scenario(
        res.optimal_trajectory, robot=res.robot, setpoint_period=paper.PERIOD
    )
    sec = res.second
    second = {
        "target_m": list(sec.target),
        "reachable": bool(sec.reachable),
        "distance_m": float(sec.distance_m),
        "distance_from_base_m": float(np.linalg.norm(sec.target)),
        "reach_m": float(res.robot.reach),
        "message": " ".join(str(sec.message).split()),
    }
    from armtraj.tolerances import G_P, G_V

    return PaperRun(
        robot=res.robot,
        limits=res.limits,
        optimal=res.optimal_trajectory,
        trapezoid=res.baseline.trajectory,
        optimal_check=res.optimal_check,
        trapezoid_check=res.baseline_check,
        optimal_result=res.optimal,
        second=second,
        tracking=dict(tracking),
        summary=res.summary(),
        period=float(paper.PERIOD),
        g_p=G_P,
        g_v=G_V,
    )


def _joint_peaks(run: PaperRun) -> list[dict[str, Any]]:
    rows = []
    for e in run.optimal_check.entries:
        if (
            e.joint is not None
            and e.joint <= 3
            and e.quantity in ("joint_velocity", "joint_acceleration")
        ):
            rows.append(e.to_dict())
    return rows


def paper_summary(run: PaperRun) -> dict[str, Any]:
    """The content of ``summary.json``: the experiment's summary plus tracking and peaks."""
    out = dict(run.summary)
    out.setdefault("optimal", {})
    out.setdefault("trapezoid", {})
    out["optimal"] = dict(out["optimal"], duration_s=float(run.optimal.duration))
    out["trapezoid"] = dict(out["trapezoid"], duration_s=float(run.trapezoid.duration))
    out["optimal"]["check_ok"] = bool(run.optimal_check.ok)
    out["trapezoid"]["check_ok"] = bool(run.trapezoid_check.ok)
    w = run.optimal_check.worst
    out["optimal"]["worst_limit"] = None if w is None else w.to_dict()
    out["ratio"] = float(run.trapezoid.duration / run.optimal.duration)
    out["ratio_definition"] = "trapezoid.duration_s / optimal.duration_s"
    out["joint_peaks_1_3"] = _joint_peaks(run)
    out["tracking"] = {n: r.metrics(g_p=run.g_p, g_v=run.g_v) for n, r in run.tracking.items()}
    out["second_experiment"] = dict(out.get("second_experiment", {}), **run.second)
    return out


def _claims(summary: dict[str, Any]) -> Table:
    opt, trap = summary["optimal"], summary["trapezoid"]
    rows, status = [], []
    shorter = opt["duration_s"] < trap["duration_s"]
    rows.append(
        [
            CLAIMS[0],
            f"time-optimal {opt['duration_s']:.3f} s, trapezoid {trap['duration_s']:.3f} s "
            f"(trapezoid / optimal = {summary['ratio']:.3f}; "
            f"{100 * (1 - 1 / summary['ratio']):.1f} % shorter)",
            "reproduced" if shorter else "not reproduced",
        ]
    )
    status.append("ok" if shorter else "bad")
    w = opt["worst_limit"]
    within = opt["check_ok"]
    rows.append(
        [
            CLAIMS[1],
            ("dense check (1 ms) passes" if within else "dense check FAILS")
            + "; largest use "
            + (
                f"{w['quantity']}{'' if w['joint'] is None else '[' + str(w['joint']) + ']'} at "
                f"{w['ratio']:.4f} of its limit"
                if w
                else "none"
            ),
            "reproduced" if within else "not reproduced",
        ]
    )
    status.append("ok" if within else "bad")
    near = [p for p in summary["joint_peaks_1_3"] if p["ratio"] is not None and p["ratio"] >= 0.98]
    times = sorted({round(p["t"], 2) for p in near})
    rows.append(
        [
            CLAIMS[2],
            "; ".join(
                f"{p['quantity'].removeprefix('joint_')} j{p['joint']}: {p['ratio']:.3f} "
                f"at t = {p['t']:.2f} s"
                for p in summary["joint_peaks_1_3"]
            ),
            f"{len(near)} limits reached at {len(times)} different times",
        ]
    )
    status.append("ok" if len(times) > 1 else "warn")
    trk = summary["tracking"]
    if trk:
        passed = [n for n, m in trk.items() if m.get("passed")]
        text = "; ".join(
            f"{n}: {m['max_position_error_mm']:.3g} mm, {m['max_velocity_error_m_s']:.3g} m/s"
            for n, m in trk.items()
        )
        rows.append(
            [CLAIMS[3], text, f"{len(passed)} of {len(trk)} controllers within g_p and g_v"]
        )
        status.append("ok" if passed else "bad")
    sec = summary["second_experiment"]
    if sec:
        if sec.get("reachable") is False:
            text = (
                f"unreachable: P2 is {sec.get('distance_from_base_m', math.nan):.3f} m from the "
                f"base and misses the workspace by {sec['distance_m']:.3f} m"
            )
            verdict = "cannot be run: the target is out of the PUMA 560's reach"
        else:
            text, verdict = "the target was reached", "runs"
        rows.append([CLAIMS[4], text, verdict])
        status.append("warn")
    return Table(
        header=["paper's claim", "our result", "verdict"],
        rows=rows,
        status=status,
        caption="Comparison with the paper's claims",
    )


def _second_text(sec: Mapping[str, Any]) -> str:
    head = "The paper's second experiment ends at P2 = (4.7556, 0.6000, -2.5728) m. "
    if sec.get("reachable") is not False:
        return head + "The target was reached."
    far = sec.get("distance_from_base_m", math.nan)
    reach = sec.get("reach_m", math.nan)
    return (
        head + f"That point is {far:.3f} m from the base; no point of the PUMA 560's workspace is "
        f"farther than {reach:.2f} m (the sum of its link lengths), "
        f"so the target misses the workspace by {sec['distance_m']:.3f} m and the motion "
        f"cannot be planned. The library says: {sec.get('message', '')}"
    )


def _worst(rep: Any) -> str:
    w = rep.worst
    return "" if w is None else f"{w.name} at {w.ratio:.4f}"


def _tracking_options(run: PaperRun) -> dict[str, Any]:
    """The tracking scenario's settings, for the report's table."""
    from armtraj.control.tuning import equivalent_pid_bandwidth
    from armtraj.sim.simulate import SCENARIO_BANDWIDTH_HZ

    first = next(iter(run.tracking.values()))
    return {
        "scenario": "armtraj.sim.simulate.paper_tracking_scenario",
        "controllers": list(run.tracking),
        "bandwidth_hz": SCENARIO_BANDWIDTH_HZ,
        "pid_bandwidth_hz (same loop crossover)": round(
            equivalent_pid_bandwidth(SCENARIO_BANDWIDTH_HZ), 4
        ),
        "disturbances": [d.get("type", "") for d in first.disturbances],
        "hold_time_s": first.settings.get("hold_time_s"),
        "settle_time_s": first.settings.get("settle_time_s"),
    }


def write_paper_outputs(run: PaperRun, out: str | Path) -> dict[str, Any]:
    """Write summary.json, tracking.json, trajectory files, plots/ and report.html.

    Returns:
        The summary written to summary.json.
    """
    out = Path(out)
    plots = out / "plots"
    plots.mkdir(exist_ok=True)
    opt, trap = run.optimal, run.trapezoid
    robot = run.robot
    summary = paper_summary(run)
    write_json(out / "summary.json", summary)
    from armtraj.trajectory.trajectory import time_grid

    setpoints = motion_data(robot, opt, time_grid(opt.duration, run.period))
    write_trajectory_csv(out / "trajectory.csv", setpoints)
    write_ros2_trajectory(out / "trajectory_ros2.yaml", setpoints)
    dense = motion_data(robot, opt, np.linspace(0.0, opt.duration, PLOT_SAMPLES))
    dense_t = motion_data(robot, trap, np.linspace(0.0, trap.duration, PLOT_SAMPLES))
    lim = run.limits
    figs = [
        (
            "fig6_joint_angles.png",
            "Figure 6 redrawn: joint angles of joints 1-3 (time-optimal).",
            plot_joint_quantity(
                dense,
                "position",
                joints=(0, 1, 2),
                q_lower=np.asarray(robot.q_lower),
                q_upper=np.asarray(robot.q_upper),
                title="Fig. 6: joint angles",
            ),
        ),
        (
            "fig7_joint_velocities.png",
            "Figure 7 redrawn: joint velocities of joints 1-3 with "
            "their limits; red dots mark where a limit is active.",
            plot_joint_quantity(
                dense, "velocity", joints=(0, 1, 2), limits=lim, title="Fig. 7: joint velocities"
            ),
        ),
        (
            "fig8_joint_accelerations.png",
            "Figure 8 redrawn: joint accelerations of joints 1-3 "
            "with their limits; red dots mark where a limit is active.",
            plot_joint_quantity(
                dense,
                "acceleration",
                joints=(0, 1, 2),
                limits=lim,
                title="Fig. 8: joint accelerations",
            ),
        ),
        (
            "tool_speed_compare.png",
            "Tool speed: time-optimal against the trapezoidal profile under the same limits.",
            plot_compare_speed([("time-optimal", dense), ("trapezoid", dense_t)], limits=lim),
        ),
        (
            "tool_path_3d.png",
            "The tool path (a straight line), coloured by speed.",
            plot_tool_path_3d(dense, title="tool path P0 -> P1"),
        ),
    ]
    res = run.optimal_result
    if res is not None:
        active = ActiveConstraints(
            s=np.asarray(res.grid, dtype=float),
            sd=np.asarray(res.sd, dtype=float),
            active=tuple(str(a) for a in res.active),
            label="Table 1 line P0 -> P1",
            s_unit="m",
        )
        figs.append(
            (
                "active_constraints.png",
                "Path speed ṡ along the line; each band names the constraint that binds.",
                plot_active_constraints([active]),
            )
        )
    images = []
    for name, caption, fig in figs:
        save_png(fig, plots / name)
        images.append(Image((plots / name).read_bytes(), caption))
    sections = [
        Section(
            "Comparison with the paper",
            [
                "The experiment of section 4 (Table 1): the PUMA 560 (Corke's standard DH, base "
                "frame at the shoulder) moves its tool along a straight line from P0 = FK(qn) to "
                "P1 = (0.3963, 0.3500, -0.0144) m with the orientation held, under V = 0.25 m/s, "
                "A = 0.25 m/s² and the joint limits of joints 1-3.",
                _claims(summary),
            ],
        ),
        Section(
            "Table 1 line",
            [
                Table(
                    header=["profile", "duration [s]", "dense check passes", "largest limit use"],
                    rows=[
                        [
                            "time-optimal",
                            opt.duration,
                            run.optimal_check.ok,
                            _worst(run.optimal_check),
                        ],
                        [
                            "trapezoid",
                            trap.duration,
                            run.trapezoid_check.ok,
                            _worst(run.trapezoid_check),
                        ],
                        ["trapezoid / time-optimal", summary["ratio"], "", ""],
                    ],
                )
            ],
        ),
        Section("Figures", images),
    ]
    if run.tracking:
        from armtraj.report.tracking_report import tracking_outputs

        tsec, _ = tracking_outputs(
            run.tracking,
            out,
            g_p=run.g_p,
            g_v=run.g_v,
            options=_tracking_options(run),
        )
        sections.extend(tsec)
    sec = summary["second_experiment"]
    if sec:
        sections.append(Section("Second experiment", [_second_text(sec)]))
    write_html(
        out / "report.html",
        "armtraj reproduce: Meng 2022, Table 1",
        sections,
        subtitle=f"time-optimal {opt.duration:.3f} s vs trapezoid {trap.duration:.3f} s",
    )
    return summary
