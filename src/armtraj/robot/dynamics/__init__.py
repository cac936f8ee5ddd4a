"""Rigid-body dynamics of a serial chain, by concern.

==============  ===============================================================================
module          holds
==============  ===============================================================================
``reference``   the batched NumPy implementation: RNEA, CRBA mass matrix, Coriolis matrix,
                gravity, friction, torque coefficients along a path (frames and drive model in
                its docstring)
``regressor``   the payload's inertial parameters and torque regressor
``compiled``    :class:`CompiledDynamics`, the Numba kernels of one robot for one state at a
                time (kernels in :mod:`armtraj.robot._dynamics_nb`)
==============  ===============================================================================

Every name is importable from here (``from armtraj.robot.dynamics import inverse_dynamics``).
"""

from armtraj.robot.dynamics.compiled import CompiledDynamics
from armtraj.robot.dynamics.reference import (
    PathTorqueCoefficients,
    coriolis,
    coriolis_vector,
    friction_torque,
    gravity_torque,
    inverse_dynamics,
    kinetic_energy,
    mass_matrix,
    path_torque_coefficients,
    rnea,
    slotine_li_torque,
)
from armtraj.robot.dynamics.regressor import (
    N_INERTIAL_PARAMETERS,
    inertia_parameters,
    payload_regressor,
)

__all__ = [
    "N_INERTIAL_PARAMETERS",
    "CompiledDynamics",
    "PathTorqueCoefficients",
    "coriolis",
    "coriolis_vector",
    "friction_torque",
    "gravity_torque",
    "inertia_parameters",
    "inverse_dynamics",
    "kinetic_energy",
    "mass_matrix",
    "path_torque_coefficients",
    "payload_regressor",
    "rnea",
    "slotine_li_torque",
]
