"""Move types: PTP, LIN, CIRC and spline moves that build their own path and time law."""

from armtraj.motion.kinds import (
    CLASSIC_SAMPLES,
    Circ,
    Lin,
    MoveType,
    Profile,
    Ptp,
    Spline,
    chord_knots,
    classic_bounds,
    time_law,
)

__all__ = [
    "CLASSIC_SAMPLES",
    "Circ",
    "Lin",
    "MoveType",
    "Profile",
    "Ptp",
    "Spline",
    "chord_knots",
    "classic_bounds",
    "time_law",
]
