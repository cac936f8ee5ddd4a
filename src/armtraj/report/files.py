"""File writers: setpoint CSV, JSON and ROS 2 JointTrajectory YAML (output folders: ``output_dir``).

The CSV and the ROS 2 YAML are written as text chunks: :func:`csv_rows` and :func:`ros2_points`
format one block of samples each, so a long motion can be sampled and written a block at a time
(:class:`SetpointWriter`) and never held in memory whole. The one-shot writers
(:func:`write_trajectory_csv`, :func:`write_ros2_trajectory`) use the same formatters, so a file
written in blocks is byte for byte the file written at once.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Sequence
from pathlib import Path
from types import TracebackType
from typing import IO, Any

import numpy as np

from armtraj.report.data import MotionData
from armtraj.spatial.quaternion import matrix_to_quat

__all__ = [
    "DEFAULT_FRAME_ID",
    "SetpointWriter",
    "csv_header",
    "csv_rows",
    "jsonable",
    "ros2_header",
    "ros2_points",
    "write_json",
    "write_ros2_trajectory",
    "write_trajectory_csv",
]

#: The ROS 2 header's ``frame_id`` unless another is given (the usual name of a robot's base link
#: in ROS, e.g. in the ROS-Industrial and Universal Robots descriptions).
DEFAULT_FRAME_ID = "base_link"

#: First line of the ROS 2 YAML file.
_ROS2_COMMENT = (
    "# trajectory_msgs/msg/JointTrajectory (ROS 2), SI units: rad, rad/s, rad/s^2, N*m\n"
)


def csv_header(dof: int) -> list[str]:
    """``t, q1..qn, qd1..qdn, qdd1..qddn, x, y, z, qw, qx, qy, qz`` (joints counted from 1)."""
    cols = ["t"]
    for prefix in ("q", "qd", "qdd"):
        cols += [f"{prefix}{i + 1}" for i in range(dof)]
    return cols + ["x", "y", "z", "qw", "qx", "qy", "qz"]


def csv_rows(data: MotionData) -> str:
    """The CSV rows of a block of samples (no header), ``%.10g`` per value, one line per sample.

    Args:
        data: ``N`` samples; the tool quaternion ``(w, x, y, z)`` with ``w >= 0`` is taken from
            ``data.T_world_tool``.

    Returns:
        ``N`` lines, each ending in a newline.
    """
    quat = matrix_to_quat(data.T_world_tool[:, :3, :3])  # (N, 4)
    table = np.column_stack([data.t, data.q, data.qd, data.qdd, data.T_world_tool[:, :3, 3], quat])
    line = ",".join(["%.10g"] * table.shape[1]) + "\n"
    return "".join(map(line.__mod__, map(tuple, table.tolist())))


def write_trajectory_csv(path: str | Path, data: MotionData) -> None:
    """Write setpoints as CSV (SI units, tool quaternion ``(w, x, y, z)`` with ``w >= 0``).

    Args:
        path: Output file.
        data: The setpoints (one row per sample).
    """
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write(",".join(csv_header(data.dof)) + "\n")
        f.write(csv_rows(data))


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


def _yaml_str(s: str) -> str:
    """A YAML scalar that reads back as the string ``s`` (JSON quoting is valid YAML)."""
    return json.dumps(s, ensure_ascii=False)


def ros2_header(joint_names: Sequence[str], *, frame_id: str = DEFAULT_FRAME_ID) -> str:
    """The file's start: the comment line, ``header``, ``joint_names`` and ``points:``.

    Args:
        joint_names: The joints' names, in the order of the columns.
        frame_id: The header's frame.
    """
    names = ", ".join(_yaml_str(n) for n in joint_names)
    return (
        _ROS2_COMMENT
        + "header:\n"
        + "  stamp: {sec: 0, nanosec: 0}\n"
        + f"  frame_id: {_yaml_str(frame_id)}\n"
        + f"joint_names: [{names}]\n"
        + "points:\n"
    )


# A float repr without a dot before its exponent ("1e-05") is a string to YAML 1.1 (PyYAML);
# "1.0e-05" is a float. The shortest repr has a bare exponent only after a one-digit mantissa,
# which follows "[", " " or "-" in the points' text ("2.5e-05" is left as it is).
_BARE_EXPONENT = re.compile(r"([ \[-]\d)e")
_INF = re.compile(r"(?<![\w.])(-?)inf\b")
_NAN = re.compile(r"(?<![\w.])nan\b")


def _yaml_floats(text: str, *, finite: bool) -> str:
    """Python float reprs in ``text`` made YAML 1.1 floats (``1.0e-05``, ``.inf``, ``.nan``)."""
    text = _BARE_EXPONENT.sub(r"\1.0e", text)
    if not finite:
        text = _NAN.sub(".nan", _INF.sub(r"\1.inf", text))
    return text


def ros2_points(data: MotionData, *, t0: float = 0.0) -> str:
    """The ``points`` entries of a block of samples, as YAML list items.

    Every number is the shortest decimal that reads back as the same double (``repr``), with
    ``-0.0`` written as ``0.0``.

    Args:
        data: ``N`` samples; efforts are written when ``data.tau`` is set, else ``effort: []``.
        t0: Time of the trajectory's start, s: ``time_from_start`` is ``t - t0``, rounded to
            whole nanoseconds.

    Returns:
        The YAML text of ``N`` points.
    """
    dof = data.dof
    ns = np.rint((np.asarray(data.t, dtype=float) - t0) * 1e9).astype(np.int64)
    sec, nanosec = np.divmod(ns, 1_000_000_000)
    vec = "[" + ", ".join(["%r"] * dof) + "]"
    effort = "[]" if data.tau is None else vec
    point = (
        f"- positions: {vec}\n  velocities: {vec}\n  accelerations: {vec}\n"
        f"  effort: {effort}\n  time_from_start: {{sec: %d, nanosec: %d}}\n"
    )
    cols = [data.q + 0.0, data.qd + 0.0, data.qdd + 0.0]  # + 0.0 turns -0.0 into 0.0
    if data.tau is not None:
        cols.append(data.tau + 0.0)
    values = np.column_stack(cols)
    finite = bool(np.isfinite(values).all())
    rows = [
        (*r, s, n) for r, s, n in zip(values.tolist(), sec.tolist(), nanosec.tolist(), strict=True)
    ]
    return _yaml_floats("".join(map(point.__mod__, rows)), finite=finite)


def write_ros2_trajectory(
    path: str | Path, data: MotionData, *, frame_id: str = DEFAULT_FRAME_ID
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
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write(ros2_header(data.joint_names, frame_id=frame_id))
        f.write(ros2_points(data, t0=float(data.t[0])))


class SetpointWriter:
    """Writes ``trajectory.csv`` and/or ``trajectory_ros2.yaml`` a block of samples at a time.

    Use as a context manager; call :meth:`write` with consecutive blocks in time order. Either
    path may be ``None`` to skip that file. The result is identical to the one-shot writers
    applied to all blocks at once.

    Args:
        csv_path: The CSV file, or ``None``.
        ros2_path: The ROS 2 YAML file, or ``None``.
        dof: Number of joints.
        joint_names: The joints' names (ROS 2 ``joint_names``).
        frame_id: The ROS 2 header's frame.
        t0: Time of the first setpoint, s (``time_from_start`` is ``t - t0``).
    """

    def __init__(
        self,
        csv_path: str | Path | None,
        ros2_path: str | Path | None,
        *,
        dof: int,
        joint_names: Sequence[str],
        frame_id: str = DEFAULT_FRAME_ID,
        t0: float = 0.0,
    ) -> None:
        self._paths = (csv_path, ros2_path)
        self._dof = dof
        self._names = tuple(joint_names)
        self._frame_id = frame_id
        self._t0 = float(t0)
        self._csv: IO[str] | None = None
        self._ros2: IO[str] | None = None
        self.n_samples = 0

    def __enter__(self) -> SetpointWriter:
        csv_path, ros2_path = self._paths
        if csv_path is not None:
            self._csv = open(csv_path, "w", encoding="utf-8", newline="\n")  # noqa: SIM115
            self._csv.write(",".join(csv_header(self._dof)) + "\n")
        if ros2_path is not None:
            self._ros2 = open(ros2_path, "w", encoding="utf-8", newline="\n")  # noqa: SIM115
            self._ros2.write(ros2_header(self._names, frame_id=self._frame_id))
        return self

    def write(self, block: MotionData) -> None:
        """Append a block of samples (times after those of the previous block)."""
        if self._csv is not None:
            self._csv.write(csv_rows(block))
        if self._ros2 is not None:
            self._ros2.write(ros2_points(block, t0=self._t0))
        self.n_samples += int(block.t.size)

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        for f in (self._csv, self._ros2):
            if f is not None:
                f.close()
