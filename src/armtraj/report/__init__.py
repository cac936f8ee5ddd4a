"""Outputs: setpoint CSV, JSON summaries, ROS 2 trajectories, figures and the HTML report."""

from armtraj.report.data import ActiveConstraints, MotionData
from armtraj.report.files import write_json, write_ros2_trajectory, write_trajectory_csv
from armtraj.report.html import Image, Section, Table, render_html, write_html
from armtraj.report.output_dir import MARKER, OutputDir, atomic_output_dir

__all__ = [
    "ActiveConstraints",
    "Image",
    "MARKER",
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
