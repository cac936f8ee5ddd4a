"""The tracking part of the outputs: tracking.json, the tracking figure, and report sections."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from armtraj.report.html import Image, Section, Table
from armtraj.report.plots import TrackingSeries, plot_tracking, save_png

__all__ = ["tracking_figure", "tracking_outputs", "tracking_table"]

_ROWS = (
    ("max_position_error_mm", "largest tool position error [mm]"),
    ("rms_position_error_m", "RMS tool position error [m]"),
    ("max_velocity_error_m_s", "largest tool velocity error [m/s]"),
    ("max_orientation_error_rad", "largest tool orientation error [rad]"),
    ("max_joint_error_rad", "largest joint error [rad]"),
    ("peak_torque_nm", "peak torque [N·m]"),
    ("saturation_time_s", "time at a torque limit [s]"),
    ("within_g_p", "position error within g_p"),
    ("within_g_v", "velocity error within g_v"),
    ("verdict", "verdict (PASS: within g_p and g_v)"),
)


def tracking_figure(result: Any, *, g_p: float, g_v: float, title: str = "") -> Any:
    """Tool position and velocity errors and joint errors of one run, with g_p and g_v."""
    pos, vel, _ = result.tool_errors()
    events = []
    for d in result.disturbances:
        t = d.get("time", d.get("time_s", d.get("start", d.get("start_s"))))
        if isinstance(t, int | float) and np.isfinite(t):
            events.append((float(t), str(d.get("type", "event"))))
    series = TrackingSeries(
        result.t,
        pos,
        vel,
        joint_error=np.asarray(result.q_ref) - np.asarray(result.q),
        g_p=g_p,
        g_v=g_v,
        events=events,
    )
    return plot_tracking(
        series, title=title or f"tracking errors: {result.controller.get('name', '')}"
    )


def tracking_table(metrics: Mapping[str, Mapping[str, Any]]) -> Table:
    """One column per controller, one row per metric."""
    names = list(metrics)
    rows, status = [], []
    for key, label in _ROWS:
        rows.append([label] + [metrics[n].get(key) for n in names])
        if key in ("within_g_p", "within_g_v"):
            status.append("ok" if all(metrics[n].get(key) for n in names) else "bad")
        elif key == "verdict":
            status.append("ok" if all(metrics[n].get("passed") for n in names) else "bad")
        else:
            status.append("")
    return Table(header=["metric"] + names, rows=rows, caption="Tracking metrics", status=status)


def tracking_outputs(
    results: Mapping[str, Any],
    out: str | Path,
    *,
    g_p: float,
    g_v: float,
    options: Mapping[str, Any],
    plots: bool = True,
) -> tuple[list[Section], dict[str, Any]]:
    """Write tracking.json and plots/tracking_<controller>.png; return report sections.

    Args:
        results: ``{controller name: TrackingResult}``.
        out: Output folder (``plots/`` is created in it).
        g_p: Position pass threshold, m.
        g_v: Velocity pass threshold, m/s.
        options: The simulation options, for the report.
        plots: Draw and write the figures (``False``: tracking.json and the tables only).

    Returns:
        The report sections, and ``{controller: metrics}`` as written to tracking.json.
    """
    from armtraj.sim.metrics import write_tracking_json

    out = Path(out)
    doc = write_tracking_json(dict(results), out / "tracking.json", g_p=g_p, g_v=g_v)
    per: dict[str, Any] = doc["controllers"]
    images = []
    for name, res in results.items() if plots else ():
        folder = out / "plots"
        folder.mkdir(exist_ok=True)
        fig = tracking_figure(res, g_p=g_p, g_v=g_v)
        path = folder / f"tracking_{name}.png"
        save_png(fig, path)
        images.append(
            Image(
                path.read_bytes(),
                f"Tracking errors of {name}: tool position and "
                "velocity errors with g_p and g_v, and the joint errors.",
            )
        )
    opts = Table(
        header=["option", "value"],
        rows=[
            [k, v if not isinstance(v, list | tuple) else ", ".join(map(str, v))]
            for k, v in options.items()
        ],
        caption="Simulation settings",
    )
    disturb = []
    for res in list(results.values())[:1]:
        for d in res.disturbances:
            disturb.append(", ".join(f"{k}: {v}" for k, v in d.items()))
    blocks: list[Any] = [
        "Closed-loop tracking on a MuJoCo plant generated from the robot model; the controller "
        "knows only the nominal model, not the disturbances below.",
        opts,
        tracking_table(per),
    ]
    if disturb:
        blocks.append("Disturbances: " + "; ".join(disturb))
    blocks.extend(images)
    return [Section("Tracking", blocks)], per
