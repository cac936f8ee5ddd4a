"""File writers: setpoint CSV, JSON and ROS 2 JointTrajectory YAML (output folders: ``output_dir``)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from armtraj.report.data import MotionData
from armtraj.spatial.quaternion import matrix_to_quat

__all__ = [
    "csv_header",
    "jsonable",
    "write_json",
    "write_ros2_trajectory",
    "write_trajectory_csv",
]


def csv_header(dof: int) -> list[str]:
    """``t, q1..qn, qd1..qdn, qdd1..qddn, x, y, z, qw, qx, qy, qz``."""
    cols = ["t"]
    for prefix in ("q", "qd", "qdd"):
        cols += [f"{prefix}{i + 1}" for i in range(dof)]
    return cols + ["x", "y", "z", "qw", "qx", "qy", "qz"]


def write_trajectory_csv(path: str | Path, data: MotionData) -> None:
    """Write setpoints as CSV (SI units, tool quaternion ``(w, x, y, z)`` with ``w >= 0``).

    Args:
        path: Output file.
        data: The setpoints (one row per sample).
    """
    quat = matrix_to_quat(data.T_base_tool[:, :3, :3])  # (N, 4)
    table = np.column_stack([data.t, data.q, data.qd, data.qdd, data.T_base_tool[:, :3, 3], quat])
    np.savetxt(
        path,
        table,
        delimiter=",",
        header=",".join(csv_header(data.dof)),
        comments="",
        fmt="%.10g",
    )


def jsonable(obj: Any) -> Any:
    """Convert NumPy values to plain Python, and non-finite floats to ``None`` (JSON has none)."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, float | np.floating):
        x = float(obj)
        return x if math.isfinite(x) else None
    if hasattr(obj, "value") and hasattr(obj, "name") and not isinstance(obj, str | int):
        return jsonable(obj.value)  # enums
    return obj


def write_json(path: str | Path, obj: Any) -> None:
    """Write ``obj`` as indented JSON (non-finite numbers as ``null``)."""
    Path(path).write_text(json.dumps(jsonable(obj), indent=2, allow_nan=False) + "\n", "utf-8")


def _duration_msg(t: float) -> dict[str, int]:
    """A ``builtin_interfaces/Duration``: whole seconds and nanoseconds in [0, 1e9)."""
    ns = round(t * 1e9)
    sec, nanosec = divmod(ns, 1_000_000_000)
    return {"sec": int(sec), "nanosec": int(nanosec)}


def write_ros2_trajectory(
    path: str | Path, data: MotionData, *, frame_id: str = "base_link"
) -> None:
    """Write a ROS 2 ``trajectory_msgs/msg/JointTrajectory`` as YAML.

    The layout is the message's field layout as ``ros2 topic echo`` prints it and
    ``ros2 topic pub`` reads it: ``header``, ``joint_names`` and ``points`` with ``positions``,
    ``velocities``, ``accelerations``, ``effort`` and ``time_from_start {sec, nanosec}``.

    Args:
        path: Output file.
        data: The setpoints; ``time_from_start`` is ``t - t[0]``. Efforts are written when
            ``data.tau`` is set.
        frame_id: The header's frame.
    """
    import yaml

    t0 = float(data.t[0])

    def row(x: np.ndarray) -> list[float]:
        return [float(v) for v in x + 0.0]  # + 0.0 turns -0.0 into 0.0

    points = []
    for k in range(data.t.size):
        points.append(
            {
                "positions": row(data.q[k]),
                "velocities": row(data.qd[k]),
                "accelerations": row(data.qdd[k]),
                "effort": [] if data.tau is None else row(data.tau[k]),
                "time_from_start": _duration_msg(float(data.t[k]) - t0),
            }
        )
    msg = {
        "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": frame_id},
        "joint_names": list(data.joint_names),
        "points": points,
    }
    text = "# trajectory_msgs/msg/JointTrajectory (ROS 2), SI units: rad, rad/s, rad/s^2, N*m\n"
    text += yaml.safe_dump(msg, sort_keys=False, default_flow_style=None, width=1000)
    Path(path).write_text(text, "utf-8")
