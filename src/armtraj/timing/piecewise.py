"""Limits that change along the path: one stage constraint per stretch of s.

A chain of blended moves is timed as one path, but each move keeps its own limits (a slower
``speed:`` on one LIN, a ``velocity_scale`` on one PTP). :func:`piecewise_constraints` builds
the time-optimal solver's constraint set from limits given per stretch ``[b_i, b_{i+1})`` of s:
each limit of the registry becomes a :class:`PiecewiseConstraint` whose rows and checked ratios
at a point are those of the stretch the point lies in. The solver needs nothing else: a row is
a row wherever it comes from, and the dense check reads :meth:`StageConstraint.ratio`.

For the rows to line up, every stretch must limit the same quantities: a bound one stretch sets
and another leaves unset (``inf``) is, in the latter, set to :data:`UNSET_BOUND` times the
largest finite bound of any stretch, a bound that never binds (its ratio is below 1e-12).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from armtraj._typing import FloatArray
from armtraj.errors import ArmtrajError
from armtraj.limit_registry import SOLVER_ORDER, LimitKind
from armtraj.limits import Limits
from armtraj.timing.constraint_set import ConstraintSet
from armtraj.timing.constraints import (
    PathSamples,
    RowContext,
    StageConstraint,
    StageRows,
    build_constraints,
)

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.robot.model import Robot

__all__ = [
    "UNSET_BOUND",
    "PathAccelerationBound",
    "PathSpeedBound",
    "PiecewiseConstraint",
    "limits_equal",
    "path_bound_constraints",
    "piecewise_constraints",
]

#: How far above the largest finite bound a stretch's unset bound is put (module docstring).
UNSET_BOUND = 1e12


def _subset_ctx(ctx: RowContext, index: np.ndarray, k: int) -> RowContext:
    """The context of the points ``index`` (per-point arrays of length ``k`` are sliced)."""

    def cut(a: Any) -> Any:
        a = np.asarray(a)
        return a[index] if a.ndim == 1 and a.size == k else a

    return RowContext(cut(ctx.x_lin), cut(ctx.x_bound), cut(ctx.at_rest), ctx.viscous)


class PiecewiseConstraint(StageConstraint):
    """One limit whose bounds change along the path (see the module docstring).

    Args:
        breaks: ``(m + 1,)`` increasing s: stretch ``i`` is ``[breaks[i], breaks[i + 1])`` (the
            last includes its end; points outside fall in the first or last).
        parts: The distinct constraints, of one type and one set of checked quantities.
        which: ``(m,)`` the part of each stretch (default: part ``i`` for stretch ``i``). Rows
            and ratios are each part's on all the points, kept where its stretches are: a
            constraint's rows may depend on the whole sample set (the torque's friction rows
            do), so parts are not evaluated on subsets.

    Raises:
        ArmtrajError: The parts differ in type or quantities, or ``breaks`` does not fit.
    """

    def __init__(self, breaks: FloatArray, parts: Sequence[StageConstraint],
                 which: Sequence[int] | None = None) -> None:
        b = np.asarray(breaks, dtype=float)
        w = np.arange(len(parts)) if which is None else np.asarray(which, dtype=np.int64)
        if (len(parts) < 1 or b.shape != (w.size + 1,) or np.any(np.diff(b) < 0)
                or w.min() < 0 or w.max() >= len(parts)):
            raise ArmtrajError("piecewise constraint: breaks must be (m + 1,) increasing for "
                               f"m = {w.size} stretches, each naming one of {len(parts)} parts",
                               field="breaks")
        self.which = w
        first = parts[0]
        for p in parts[1:]:
            if type(p) is not type(first) or p.names != first.names:
                raise ArmtrajError(f"piecewise constraint: parts {type(first).__name__} "
                                   f"{first.names} and {type(p).__name__} {p.names} differ",
                                   field="parts")
        self.breaks = b
        self.parts = tuple(parts)
        self.names = first.names
        self.needs = tuple(dict.fromkeys(n for p in parts for n in p.needs))
        self.uses_speed_bound = first.uses_speed_bound
        self.friction_reversals = any(p.friction_reversals for p in parts)

    def _stretches(self, s: FloatArray) -> list[tuple[int, np.ndarray]]:
        """``(part, points)`` of each part some point's stretch names."""
        idx = np.clip(np.searchsorted(self.breaks, s, side="right") - 1, 0, self.which.size - 1)
        part = self.which[idx]
        return [(int(i), np.flatnonzero(part == i)) for i in np.unique(part)]

    @property
    def velocity_type(self) -> bool:
        """The parts' (they are of one type)."""
        return self.parts[0].velocity_type

    def joint_of(self, k: int) -> int | None:
        """The parts' joint of quantity ``k``."""
        return self.parts[0].joint_of(k)

    def has_viscous(self, ps: PathSamples, ng: int) -> bool:
        """Whether any part's rows carry a viscous term."""
        return any(p.has_viscous(ps, ng) for p in self.parts)

    def rows(self, ps: PathSamples, ctx: RowContext) -> StageRows:
        """Each point's rows from the part of its stretch."""
        got = [(index, self.parts[i].rows(ps, ctx)) for i, index in self._stretches(ps.s)]
        if len(got) == 1:
            return got[0][1]
        first = got[0][1]
        lin, ell = first.lin.copy(), first.ell.copy()
        for index, r in got[1:]:
            if r.lin.shape != lin.shape or r.ell.shape != ell.shape:
                raise ArmtrajError("piecewise constraint: parts give rows of different shapes",
                                   field="parts")  # pragma: no cover - the names agree
            lin[index] = r.lin[index]
            ell[index] = r.ell[index]
        return StageRows(lin, first.lin_group, ell, first.ell_group)

    def ratio(self, ps: PathSamples, x: FloatArray, u: FloatArray) -> FloatArray:
        """Each point's ratios from the part of its stretch."""
        out = np.zeros((ps.s.size, len(self.names)))
        for i, index in self._stretches(ps.s):
            out[index] = self.parts[i].ratio(ps, x, u)[index]
        return out

    def ratio_at_rest(self, ps: PathSamples, u: FloatArray) -> FloatArray | None:
        """Each point's ratio at rest from its part (``None`` if no part has one)."""
        out = None
        for i, index in self._stretches(ps.s):
            r = self.parts[i].ratio_at_rest(ps, u)
            if r is None:
                continue
            if out is None:
                out = self.ratio(ps, np.zeros(ps.s.size), u)
            out[index] = r[index]
        return out


def limits_equal(a: Limits, b: Limits) -> bool:
    """Whether two limits are equal, bound by bound."""
    return all(np.array_equal(np.asarray(getattr(a, f.name)), np.asarray(getattr(b, f.name)))
               for f in dataclasses.fields(a))


def _filled(items: Sequence[Limits]) -> list[Limits]:
    """The limits with every bound some stretch sets set in all (module docstring)."""
    out = [dataclasses.replace(x) for x in items]
    for spec in SOLVER_ORDER:
        for fld in spec.fields:
            vals = np.array([np.broadcast_to(np.asarray(getattr(x, fld), dtype=float),
                                             np.shape(getattr(items[0], fld)))
                             for x in items])
            finite = np.isfinite(vals)
            if finite.all() or not finite.any():
                continue
            big = UNSET_BOUND * np.max(np.abs(np.where(finite, vals, 0.0)), axis=0)
            big = np.where(big > 0, big, UNSET_BOUND)
            sign = -1.0 if fld.endswith("_min") else 1.0
            for k, x in enumerate(out):
                v = np.where(finite[k], vals[k], sign * big)
                new = float(v) if spec.kind is LimitKind.NORM else v
                changes: dict[str, Any] = {fld: new}
                out[k] = dataclasses.replace(x, **changes)
    return out


def piecewise_constraints(robot: Robot | None, breaks: Sequence[float],
                          limits: Sequence[Limits]) -> ConstraintSet:
    """The solver's constraint set of limits given per stretch of the path.

    Args:
        robot: The robot model (``None`` for joint limits only).
        breaks: ``(m + 1,)`` increasing s from 0 to the path's end.
        limits: ``m`` limits, one per stretch, of one dof.

    Returns:
        A :class:`~armtraj.timing.constraint_set.ConstraintSet` whose ``limits`` is the
        tightest of them, bound by bound (pass that object as the solver's ``limits``); it has
        no compiled dense check (the solver checks each constraint's ratios in NumPy).

    Raises:
        ArmtrajError: The counts do not match, or the limits need a robot.
    """
    if len(limits) < 1 or len(breaks) != len(limits) + 1:
        raise ArmtrajError(f"piecewise limits: {len(breaks)} breaks for {len(limits)} "
                           "stretches (need one more break than stretches)", field="breaks")
    env = Limits.tightest(limits)
    filled = _filled(limits)
    distinct: list[Limits] = []
    which = []
    for x in filled:  # stretches of equal limits share one constraint (usually a few differ)
        k = next((i for i, d in enumerate(distinct) if limits_equal(d, x)), None)
        if k is None:
            distinct.append(x)
            k = len(distinct) - 1
        which.append(k)
    per = [tuple(build_constraints(robot, x, SOLVER_ORDER)) for x in distinct]
    cons = tuple(PiecewiseConstraint(np.asarray(breaks, dtype=float), list(group), which)
                 for group in zip(*per, strict=True))
    return ConstraintSet.of_constraints(env, cons, compiled_check=False)


class PathSpeedBound(StageConstraint):
    """``ṡ <= V``: a bound on the path's own speed (one row ``0 u + x <= V²``).

    Args:
        limit: ``V``, (unit of s)/s, > 0 (``inf``: a bound that never binds).
    """

    names = ("path_speed",)

    def __init__(self, limit: float) -> None:
        self.limit = float(limit) if np.isfinite(limit) else UNSET_BOUND

    @property
    def velocity_type(self) -> bool:
        """True: the row bounds x alone."""
        return True

    def rows(self, ps: PathSamples, ctx: RowContext) -> StageRows:
        """``0 u + x <= V²`` at every point."""
        k = ps.s.size
        lin = np.zeros((k, 1, 4))
        lin[:, 0, 1] = 1.0
        lin[:, 0, 2] = self.limit ** 2
        return StageRows(lin, np.zeros(1, np.int64), np.zeros((k, 0, 4)), np.zeros(0, np.int64))

    def ratio(self, ps: PathSamples, x: FloatArray, u: FloatArray) -> FloatArray:
        """``ṡ / V``."""
        return (np.sqrt(np.maximum(x, 0.0)) / self.limit)[:, None]


class PathAccelerationBound(StageConstraint):
    """``|s̈| <= A``: a bound on the path's own acceleration (rows ``±u <= A``).

    Args:
        limit: ``A``, (unit of s)/s², > 0.
    """

    names = ("path_acceleration",)

    def __init__(self, limit: float) -> None:
        self.limit = float(limit) if np.isfinite(limit) else UNSET_BOUND

    def rows(self, ps: PathSamples, ctx: RowContext) -> StageRows:
        """``u <= A`` and ``-u <= A`` at every point."""
        k = ps.s.size
        lin = np.zeros((k, 2, 4))
        lin[:, 0, 0], lin[:, 1, 0] = 1.0, -1.0
        lin[:, :, 2] = self.limit
        return StageRows(lin, np.zeros(2, np.int64), np.zeros((k, 0, 4)), np.zeros(0, np.int64))

    def ratio(self, ps: PathSamples, x: FloatArray, u: FloatArray) -> FloatArray:
        """``|s̈| / A``."""
        return (np.abs(u) / self.limit)[:, None]


def path_bound_constraints(breaks: Sequence[float], bounds: Sequence[tuple[float, float]],
                           limits: Limits) -> ConstraintSet:
    """The constraint set of bounds ``(V, A)`` on ṡ and |s̈| per stretch of the path.

    The time-optimal scaling under it is the trapezoid (ramps at ``A``, cruise at ``V``) that
    each stretch's own bounds allow: what a classic trapezoid law does through the zones of a
    chain, slowing only where a stretch's bounds ask for it.

    Args:
        breaks: ``(m + 1,)`` increasing s from 0 to the path's end.
        bounds: ``m`` pairs ``(V, A)``, ``A`` finite and > 0.
        limits: The limits the bounds come from (the set's ``limits``, for the solver's
            messages).

    Raises:
        ArmtrajError: The counts do not match.
    """
    if len(bounds) < 1 or len(breaks) != len(bounds) + 1:
        raise ArmtrajError(f"path bounds: {len(breaks)} breaks for {len(bounds)} stretches "
                           "(need one more break than stretches)", field="breaks")
    b = np.asarray(breaks, dtype=float)
    pairs = sorted(set(bounds))
    which = [pairs.index(x) for x in bounds]
    cons = (PiecewiseConstraint(b, [PathSpeedBound(v) for v, _a in pairs], which),
            PiecewiseConstraint(b, [PathAccelerationBound(a) for _v, a in pairs], which))
    return ConstraintSet.of_constraints(limits, cons, compiled_check=False)
