"""The numerical IK, at its former path: see :mod:`armtraj.robot.ik.numeric`."""

from __future__ import annotations

from armtraj.robot.ik.numeric import (
    multistart_seeds,
    numeric_all,
    numeric_ik,
    polish,
    run_batch,
    solve,
    solve_reference,
)

__all__ = [
    "multistart_seeds",
    "numeric_all",
    "numeric_ik",
    "polish",
    "run_batch",
    "solve",
    "solve_reference",
]

#: The former private name of :func:`run_batch`, used by ``benchmarks/bench_kinematics.py``.
_run = run_batch
