"""armtraj: time-optimal, limit-true motions and closed-loop tracking for 6-axis arms.

The public names below are loaded on first use (PEP 562), so that ``import armtraj`` and the
command line's ``--help`` stay fast: NumPy, SciPy and the compiled kernels are imported only
when something needs them.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

from armtraj._lazy import lazy_names
from armtraj.errors import (
    ArmtrajError,
    BudgetError,
    InfeasibleError,
    JointLimitError,
    OutputError,
    ProgramError,
    SimulationError,
    SingularityError,
    UnlimitedMotionError,
    UnreachableError,
)

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.budget import Budget
    from armtraj.limits import Limits
    from armtraj.retiming import retime
    from armtraj.robot import Robot, list_robots, load_robot

logging.getLogger(__name__).addHandler(logging.NullHandler())

__version__ = "0.1.0"

#: Public name -> the module that defines it (imported on first access).
_LAZY = {
    "Budget": "armtraj.budget",
    "Limits": "armtraj.limits",
    "Robot": "armtraj.robot",
    "list_robots": "armtraj.robot",
    "load_robot": "armtraj.robot",
    "retime": "armtraj.retiming",
}

__all__ = [
    "ArmtrajError",
    "Budget",
    "BudgetError",
    "InfeasibleError",
    "JointLimitError",
    "Limits",
    "OutputError",
    "ProgramError",
    "Robot",
    "SimulationError",
    "SingularityError",
    "UnlimitedMotionError",
    "UnreachableError",
    "list_robots",
    "load_robot",
    "retime",
]


__getattr__, __dir__ = lazy_names('armtraj', _LAZY, globals())
