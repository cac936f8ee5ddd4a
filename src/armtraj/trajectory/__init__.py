"""Trajectories: a path composed with a time scaling, sequences of moves, and the dense check."""

from armtraj.trajectory.check import CheckEntry, CheckReport, check
from armtraj.trajectory.moves import circ_move, lin_move, ptp_move
from armtraj.trajectory.sequence import TrajectorySequence
from armtraj.trajectory.trajectory import (
    JointSample,
    Trajectory,
    TrajectorySample,
    TrajectoryState,
    time_grid,
)

__all__ = [
    "CheckEntry",
    "CheckReport",
    "JointSample",
    "Trajectory",
    "TrajectorySample",
    "TrajectorySequence",
    "TrajectoryState",
    "check",
    "circ_move",
    "lin_move",
    "ptp_move",
    "time_grid",
]
