"""Closed-loop tracking on a MuJoCo plant: the plant, disturbances, metrics and the servo loop.

Importing this package does no work; MuJoCo is imported when a plant is built.
"""

from armtraj.sim.disturbances import (
    Disturbance,
    EncoderQuantization,
    JointTorqueNoise,
    PayloadChange,
    ToolWrench,
    UnmodelledFriction,
    WrenchProfile,
)
from armtraj.sim.metrics import (
    TrackingResult,
    tracking_metrics,
    tracking_table,
    write_tracking_json,
)
from armtraj.sim.mjcf import build_model, robot_to_mjcf, write_mjcf
from armtraj.sim.plant import Plant
from armtraj.sim.simulate import (
    SCENARIO_BANDWIDTH_HZ,
    paper_joint_reference,
    paper_tracking_scenario,
    scenario_controllers,
    scenario_payload,
    simulate,
)

__all__ = [
    "SCENARIO_BANDWIDTH_HZ",
    "Disturbance",
    "EncoderQuantization",
    "JointTorqueNoise",
    "PayloadChange",
    "Plant",
    "ToolWrench",
    "TrackingResult",
    "UnmodelledFriction",
    "WrenchProfile",
    "build_model",
    "paper_joint_reference",
    "paper_tracking_scenario",
    "robot_to_mjcf",
    "scenario_controllers",
    "scenario_payload",
    "simulate",
    "tracking_metrics",
    "tracking_table",
    "write_mjcf",
    "write_tracking_json",
]
