"""The time-scaling interface: t -> s(t), ṡ(t), s̈(t), s⃛(t)."""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np

from armtraj._typing import ArrayLike, FloatArray
from armtraj.errors import ArmtrajError

__all__ = ["SDDD_NOT_GIVEN", "ScalingSample", "TimeScaling", "positive"]

#: The marker a scaling's ``_evaluate`` leaves in :attr:`ScalingSample.sddd` when it does not
#: compute s⃛ itself (the default of the field); :meth:`TimeScaling.evaluate` replaces it with
#: :meth:`TimeScaling._evaluate_sddd`. A read-only empty array, compared by identity.
SDDD_NOT_GIVEN: FloatArray = np.empty(0)
SDDD_NOT_GIVEN.setflags(write=False)


class ScalingSample(NamedTuple):
    """A time scaling evaluated at ``N`` times.

    Attributes:
        s: ``(N,)`` path parameter (unit of s).
        sd: ``(N,)`` ṡ, (unit of s)/s.
        sdd: ``(N,)`` s̈, (unit of s)/s².
        sddd: ``(N,)`` s⃛, (unit of s)/s³. Always an ``(N,)`` array in what
            :meth:`TimeScaling.evaluate` returns; a scaling's ``_evaluate`` may leave it out
            (then it is :data:`SDDD_NOT_GIVEN` until ``evaluate`` fills it).
    """

    s: FloatArray
    sd: FloatArray
    sdd: FloatArray
    sddd: FloatArray = SDDD_NOT_GIVEN


class TimeScaling(ABC):
    """A monotone time scaling ``s(t)`` from ``s(0) = 0`` to ``s(duration) = s_end``.

    Outside ``[0, duration]`` the scaling holds its end states (s̈ = s⃛ = 0 and ṡ at its end
    value).

    Subclasses implement :meth:`_evaluate` (``s``, ``ṡ``, ``s̈`` and, if they know it, ``s⃛``).
    One that leaves ``sddd`` out gets :meth:`_evaluate_sddd`, which by default is zero: right
    for a scaling whose s̈ is piecewise constant (a trapezoid, the time-optimal scaling with
    one s̈ per grid interval), where s⃛ is 0 inside every interval and an impulse, not a
    number, at the switches. A scaling whose s̈ varies continuously overrides one of the two.
    """

    #: Total time, s.
    duration: float
    #: Path parameter reached at ``duration``.
    s_end: float

    def evaluate(self, t: ArrayLike) -> ScalingSample:
        """Evaluate the scaling and its first three time derivatives.

        Args:
            t: Scalar or ``(N,)`` times, s (outside ``[0, duration]`` the end states are held).

        Returns:
            A :class:`ScalingSample` of ``(N,)`` arrays (``N = 1`` for a scalar).

        Raises:
            ArmtrajError: ``t`` is not a finite scalar or 1-D array.
        """
        ta = np.atleast_1d(np.asarray(t, dtype=float))
        if ta.ndim != 1 or not np.all(np.isfinite(ta)):
            raise ArmtrajError(f"time t must be a finite 1-D array, got shape {ta.shape}")
        tc = np.clip(ta, 0.0, self.duration)
        out = self._evaluate(tc)
        if out.sddd is SDDD_NOT_GIVEN:
            out = out._replace(sddd=self._evaluate_sddd(tc, out))
        outside = (ta < 0.0) | (ta > self.duration)
        if np.any(outside):
            out = ScalingSample(
                out.s, out.sd, np.where(outside, 0.0, out.sdd), np.where(outside, 0.0, out.sddd)
            )
        return out

    @abstractmethod
    def _evaluate(self, t: FloatArray) -> ScalingSample:
        """Evaluate at ``t`` ``(N,)`` already clipped to ``[0, duration]``, s."""

    def _evaluate_sddd(self, t: FloatArray, sample: ScalingSample) -> FloatArray:
        """s⃛ at ``t`` when :meth:`_evaluate` does not give it: 0 (piecewise-constant s̈).

        Args:
            t: ``(N,)`` times in ``[0, duration]``, s.
            sample: What :meth:`_evaluate` returned at ``t``.

        Returns:
            ``(N,)`` s⃛, (unit of s)/s³.
        """
        return np.zeros_like(sample.sd)


def positive(name: str, value: float, unit: str, *, allow_inf: bool = False) -> float:
    """``value`` as a float, checked ``> 0`` (finite unless ``allow_inf``): a time law's bound.

    Raises:
        ArmtrajError: It is not, naming ``name``, the range and ``unit``.
    """
    v = float(value)
    if math.isnan(v) or v <= 0 or (math.isinf(v) and not allow_inf):
        rng = "> 0" if allow_inf else "finite and > 0"
        raise ArmtrajError(f"{name} must be {rng} {unit}, got {value}", field=name, value=value)
    return v
