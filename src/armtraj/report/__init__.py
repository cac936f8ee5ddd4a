"""Outputs: setpoint CSV, JSON summaries, ROS 2 trajectories, figures and the HTML report.

The names below are loaded on first use (PEP 562): the command line checks its output folder
(:mod:`armtraj.report.output_dir`) before planning without importing Matplotlib.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from armtraj._lazy import lazy_names

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.report.data import ActiveConstraints, MotionData
    from armtraj.report.files import write_json, write_ros2_trajectory, write_trajectory_csv
    from armtraj.report.html import Image, Section, Table, render_html, write_html
    from armtraj.report.output_dir import MARKER, OutputDir, atomic_output_dir

_LAZY = {
    "ActiveConstraints": "armtraj.report.data",
    "MotionData": "armtraj.report.data",
    "write_json": "armtraj.report.files",
    "write_ros2_trajectory": "armtraj.report.files",
    "write_trajectory_csv": "armtraj.report.files",
    "Image": "armtraj.report.html",
    "Section": "armtraj.report.html",
    "Table": "armtraj.report.html",
    "render_html": "armtraj.report.html",
    "write_html": "armtraj.report.html",
    "MARKER": "armtraj.report.output_dir",
    "OutputDir": "armtraj.report.output_dir",
    "atomic_output_dir": "armtraj.report.output_dir",
}

__all__ = [
    "MARKER",
    "ActiveConstraints",
    "Image",
    "MotionData",
    "OutputDir",
    "Section",
    "Table",
    "atomic_output_dir",
    "render_html",
    "write_html",
    "write_json",
    "write_ros2_trajectory",
    "write_trajectory_csv",
]


__getattr__, __dir__ = lazy_names('armtraj.report', _LAZY, globals())
