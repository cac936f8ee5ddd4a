"""The part of a time scaling between two of its times: one move's share of a chain's timing."""

from __future__ import annotations

import numpy as np

from armtraj._typing import ArrayLike, FloatArray
from armtraj.errors import ArmtrajError
from armtraj.timing.base import ScalingSample, TimeScaling

__all__ = ["ScalingWindow", "times_at"]


def times_at(scaling: TimeScaling, s: ArrayLike) -> FloatArray:
    """The times at which a monotone scaling reaches the path parameters ``s``.

    Bisection on ``[0, duration]`` for all values at once, to 1e-13 of the duration (60
    halvings); where the scaling dwells at one ``s`` the earliest time is returned.

    Args:
        scaling: The scaling.
        s: ``(N,)`` parameters in ``[0, scaling.s_end]``.

    Returns:
        ``(N,)`` times, s.
    """
    sa = np.atleast_1d(np.asarray(s, dtype=float))
    lo = np.zeros_like(sa)
    hi = np.full_like(sa, float(scaling.duration))
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        below = scaling.evaluate(mid).s < sa
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    out = hi
    out[sa <= 0.0] = 0.0
    out[sa >= scaling.s_end] = scaling.duration
    return out


class ScalingWindow(TimeScaling):
    """A scaling's part ``[t0, t1]``, shifted to start at 0 and at ``s = 0``.

    ``s(t) = parent.s(t0 + t) - s0`` for ``t`` in ``[0, t1 - t0]``; the speeds and
    accelerations are the parent's (a move inside a chain starts and ends moving).

    Args:
        parent: The whole scaling.
        t0: Start time on the parent, s.
        t1: End time, ``t0 < t1 <= parent.duration``.
        s0: The parent's ``s`` at ``t0`` (subtracted).
        s1: The parent's ``s`` at ``t1`` (the part's ``s_end`` is ``s1 - s0``).
    """

    def __init__(self, parent: TimeScaling, t0: float, t1: float, s0: float,
                 s1: float) -> None:
        if not (0.0 <= t0 < t1 <= parent.duration * (1 + 1e-12)):
            raise ArmtrajError(f"scaling window [{t0}, {t1}] s must lie in [0, "
                               f"{parent.duration}] s and be non-empty", field="window")
        self.parent, self.t0, self.s0 = parent, float(t0), float(s0)
        self.duration = float(min(t1, parent.duration)) - self.t0
        self.s_end = float(s1) - self.s0
        cuts = getattr(parent, "breakpoints", ())
        self.breakpoints = tuple(float(c) - self.t0 for c in cuts
                                 if self.t0 < float(c) < self.t0 + self.duration)

    def _evaluate(self, t: FloatArray) -> ScalingSample:
        sc = self.parent.evaluate(t + self.t0)
        return ScalingSample(np.clip(sc.s - self.s0, 0.0, self.s_end), sc.sd, sc.sdd, sc.sddd)
