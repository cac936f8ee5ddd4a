"""Time-optimal time scaling under joint, tool and torque limits (TOPP by reachability analysis).

The solver (Pham & Pham, "A New Approach to Time-Optimal Path Parameterization based on
Reachability Analysis", IEEE T-RO 2018) works on a grid ``s_0 < ... < s_N`` with the state
``x_i = ṡ²(s_i)`` and a constant path acceleration ``u_i`` on each interval, so that
``x(s) = x_i + 2 u_i (s - s_i)`` is linear in s between grid points (eq. 4) and the time scaling
is exactly piecewise-constant in ``s̈``. What holds between grid points is designed, not hoped:

1. Each interval's constraints are imposed at both of its ends, from the interval's own state:
   at ``s = s_i + τ Δ_i`` the state is ``(u_i, x_i + 2 τ Δ_i u_i)``, still linear in the stage
   unknowns ``(u_i, x_i)``, so a row ``α u + β x <= γ`` there becomes
   ``(α + 2 τ Δ_i β) u + β x_i <= γ`` and an ellipse row keeps its form.
2. Limits are enforced at ``1 - TOPP_LIMIT_MARGIN`` of their value; speed bounds are
   pre-tightened by their curvature over the interval (``_Setup.assemble``); the grid holds the
   path's knots and the friction reversals (``_with_reversals``).
3. The solver's final step is its own dense check of the result (:func:`_dense_check`): every
   quantity is evaluated exactly at ``sub_samples`` points per interval and a bound on what lies
   between samples (from second differences) is added. Intervals that exceed a limit are split
   (into as many parts as the excess asks for, plus a point where the excess peaks) or, for
   excesses below ``TOPP_SPLIT_RTOL``, their limits are tightened by the measured excess; then
   the problem is solved again (only the affected stages when only limits were tightened). The
   loop ends only when the check is clean (every bound <= 1 + ``TOPP_ACCEPT_RTOL``).

See ``docs/time-optimal.md`` for the formulation, the guarantee and how to add a constraint.

Infeasible problems raise :class:`armtraj.errors.InfeasibleError` naming the constraint, the
joint, s, the pose, the smallest factor on every limit that makes the problem feasible (and,
under torque limits with a payload, the largest feasible fraction of the payload).
"""

from __future__ import annotations

import enum
import logging
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from armtraj._typing import FloatArray
from armtraj.errors import ArmtrajError, InfeasibleError, UnlimitedMotionError
from armtraj.limits import Limits, unlimited_message
from armtraj.timing import _topp_kernels as K
from armtraj.timing.base import ScalingSample, TimeScaling
from armtraj.timing.constraint_set import CompiledCheck, ConstraintSet
from armtraj.timing.constraints import PathSamples, RowContext, StageConstraint, StageRows
from armtraj.tolerances import TOPP_LIMIT_MARGIN, TOPP_SPEED_CAP, ZERO_MOTION_TOL

if TYPE_CHECKING:  # pragma: no cover
    from armtraj.path.base import JointPath
    from armtraj.robot.model import Robot

__all__ = [
    "Backend",
    "TOPP_ACCEPT_RTOL",
    "TOPP_SPLIT_RTOL",
    "TimeOptimalResult",
    "TimeOptimalScaling",
    "solve_time_optimal",
]

log = logging.getLogger(__name__)

#: Dense-check acceptance inside the solver: every quantity at or below (1 + this) times its
#: limit at the check points (the public guarantee, LIMIT_RTOL = 1e-6, leaves 100x headroom for
#: points between the check points).
TOPP_ACCEPT_RTOL: float = 1e-8
#: Excess ratio above which a violating interval is split rather than tightened.
TOPP_SPLIT_RTOL: float = 1e-5

#: Largest number of re-linearisations of the viscous torque term.
_MAX_RELINEARISATIONS = 6

#: Optimality refinement (at most _LOSS_ROUNDS rounds): see _loss_split.
_LOSS_RTOL = 2e-3
_LOSS_SHARE = 0.8
_LOSS_ROUNDS = 2
#: Geometric grading levels of the end intervals that start or stop at rest.
_GRADE_LEVELS = 12
_GRADE_FRACTIONS: FloatArray = np.ldexp(1.0, -np.arange(1, _GRADE_LEVELS + 1))
_GRADE_FRACTIONS.setflags(write=False)
#: Intervals shorter than this fraction of the path are never split.
_MIN_DELTA = 1e-10

#: Default number of grid points when none is given.
DEFAULT_GRID_POINTS = 1000


class Backend(enum.Enum):
    """Implementation of the sequential passes."""

    NUMBA = "numba"  # compiled kernel (default)
    PYTHON = "python"  # plain-Python reference (slow; for tests)


class TimeOptimalScaling(TimeScaling):
    """The time-optimal scaling: piecewise-constant s̈ between grid points, x = ṡ² linear in s.

    Args:
        grid: ``(N + 1,)`` grid in s, increasing, ``grid[0] = 0``.
        x: ``(N + 1,)`` ``ṡ²`` at the grid points, >= 0.
        u: ``(N,)`` s̈ on each interval, with ``x[i+1] = x[i] + 2 u[i] (grid[i+1] - grid[i])``.

    Raises:
        InfeasibleError: An interval would take infinite time (ṡ = 0 at both of its ends).
    """

    def __init__(self, grid: FloatArray, x: FloatArray, u: FloatArray) -> None:
        self.grid = np.ascontiguousarray(grid, dtype=float)
        self.u = np.asarray(u, dtype=float)
        # x clipped at 0, ṡ and the time of every grid point (dt = 2 Δ / (ṡ_i + ṡ_{i+1}))
        self.x, self.sd_grid, self.t_grid, i = K.scaling_times(
            self.grid, np.ascontiguousarray(x, dtype=float))
        if i >= 0:
            raise InfeasibleError(
                f"time-optimal: the path speed is 0 on the whole interval s = [{self.grid[i]:.6g}, "
                f"{self.grid[i + 1]:.6g}]: the motion cannot pass it",
                constraint="path_speed",
                s=float(self.grid[i]),
            )
        self.duration = float(self.t_grid[-1])
        self.s_end = float(self.grid[-1])
        for arr in (self.grid, self.x, self.u, self.sd_grid, self.t_grid):
            arr.setflags(write=False)

    def _evaluate(self, t: FloatArray) -> ScalingSample:
        n = self.u.size
        i = np.clip(np.searchsorted(self.t_grid, t, side="right") - 1, 0, n - 1)
        tau = t - self.t_grid[i]
        sd0 = self.sd_grid[i]
        ui = self.u[i]
        s = np.clip(self.grid[i] + sd0 * tau + 0.5 * ui * tau * tau, self.grid[i], self.grid[i + 1])
        sd = np.maximum(sd0 + ui * tau, 0.0)
        s = np.where(t >= self.duration, self.s_end, s)
        sd = np.where(t >= self.duration, self.sd_grid[-1], sd)
        return ScalingSample(s, sd, ui.astype(float))


@dataclass(frozen=True)
class TimeOptimalResult:
    """The outcome of :func:`solve_time_optimal`.

    Attributes:
        scaling: The time scaling (a :class:`TimeScaling`).
        grid: ``(N + 1,)`` final (adapted) grid in s.
        x: ``(N + 1,)`` ``ṡ²`` at the grid points.
        u: ``(N,)`` s̈ on each interval.
        active: ``(N,)`` name of the binding constraint on each interval, e.g.
            ``"joint_velocity[2]"`` (joints 1-based), ``"tool_speed"``; ``"none"`` where no limit
            is within 0.1 % of binding (the boundary speeds decide), ``"path_speed_cap"`` where
            nothing bounds ṡ (a zero-length part of the path).
        max_ratio: Largest quantity-over-limit ratio found by the solver's final dense check.
        iterations: Solves performed (dense check and refinement loop).
        check_points: Number of points of the final dense check.
    """

    scaling: TimeOptimalScaling
    grid: FloatArray
    x: FloatArray
    u: FloatArray
    active: tuple[str, ...]
    max_ratio: float
    iterations: int
    check_points: int

    @property
    def duration(self) -> float:
        """Total time, s."""
        return self.scaling.duration

    @property
    def sd(self) -> FloatArray:
        """``(N + 1,)`` path speed ṡ at the grid points."""
        return self.scaling.sd_grid

    @property
    def t_grid(self) -> FloatArray:
        """``(N + 1,)`` time at each grid point, s."""
        return self.scaling.t_grid


# ----------------------------------------------------------------------------- problem assembly
@dataclass
class _Problem:
    """One discretised problem: the rows at the grid points and what is needed to use them.

    The compiled passes form each stage's rows on the fly from ``lin_g``, ``ell_g``, ``corr``
    and ``kap`` (:func:`armtraj.timing._topp_kernels.reach_backward_grid`); :meth:`stage_rows`
    forms all of them at once, for the plain-Python reference and the tests.
    """

    grid: FloatArray
    delta: FloatArray
    lin_group: np.ndarray  # (2 R + 1,) global group index per stage row (-1: cap)
    ell_group: np.ndarray
    ps: PathSamples  # at all sample points (rows and check)
    idx: np.ndarray  # (N, c) point index of each sample of each interval
    tau: FloatArray  # (c,) their position in the interval
    lin_g: FloatArray  # (N + 1, R, 4) point rows at the grid points
    ell_g: FloatArray  # (N + 1, E, 4)
    corr: FloatArray  # (N, R) speed-bound pre-tightening
    kap: FloatArray  # (N,) limit factor per stage, margin included (updated in place)
    x_cap: float

    def stage_rows(self) -> tuple[FloatArray, FloatArray]:
        """``lin (N, 2 R + 1, 3)`` and ``ell (N, 2 E, 4)``: the rows of every stage.

        Formed now from the current factors (:func:`armtraj.timing._topp_kernels.stage_rows`).
        """
        return K.stage_rows(self.lin_g, self.ell_g, self.corr, self.delta, self.kap, self.x_cap)


def _point_layout(grid: FloatArray, c: int) -> tuple[FloatArray, np.ndarray, FloatArray]:
    """Sample points: the grid, then ``c - 2`` interior points per interval.

    Interval ``i`` holds ``c`` equally spaced samples at ``τ_k = k / (c - 1)`` (both ends
    included), point ``s_i + τ_k (s_{i+1} - s_i)``. Returns ``(points, idx (N, c), tau (c,))``
    (compiled: :func:`armtraj.timing._topp_kernels.point_layout`).
    """
    tau = np.linspace(0.0, 1.0, c)
    pts, idx = K.point_layout(np.ascontiguousarray(grid, dtype=float), tau)
    idx.setflags(write=False)
    tau.setflags(write=False)
    return pts, idx, tau


class _Setup:
    """Everything fixed for one solve request: path, robot, constraints, boundary speeds."""

    def __init__(self, robot: Robot | None, path: JointPath, limits: Limits,
                 sd_start: float, sd_end: float, m: int,
                 cset: ConstraintSet | None = None) -> None:
        self.robot = robot
        self.path = path
        self.limits = limits
        self.sd_start = sd_start
        self.sd_end = sd_end
        self.m = m
        if cset is None:
            cset = ConstraintSet.build(robot, limits)
        else:
            cset.require(robot)
        self.cset = st = cset
        self.constraints: list[StageConstraint] = list(st.constraints)
        self.names: list[str] = list(st.names)
        self.offsets = st.offsets
        self.x_cap = (TOPP_SPEED_CAP * max(path.s_end, 1e-300)) ** 2
        self.has_viscous = False
        self._cache: PathSamples | None = None
        self._first: PathSamples | None = None
        self.needs: tuple[str, ...] = st.needs
        self.check = st.check

    def samples(self, pts: FloatArray) -> PathSamples:
        """Path samples at ``pts``, reusing those of earlier solves (refinement keeps most).

        The first request is evaluated in its own order (no copies). With torque limits, later
        ones look the points up in a sorted cache of everything evaluated so far and evaluate
        only the new (inverse dynamics per point is worth it); without, every request is
        evaluated afresh: the compiled path and tool kernels are cheaper than the lookups and
        copies (at N = 500 on the paper's line, ~0.2 ms against ~0.6 ms per round).
        """
        if self._first is None or "torque" not in self.needs:
            ps = PathSamples(self.path, pts, self.robot)
            for name in self.needs:
                getattr(ps, name)
            if "torque" in self.needs:
                self._first = ps
            return ps
        cache = self._cache
        if cache is None:
            cache = PathSamples.subset(self._first, np.argsort(self._first.s, kind="stable"))
        j = np.clip(np.searchsorted(cache.s, pts), 0, cache.s.size - 1)
        missing = np.unique(pts[cache.s[j] != pts])
        if missing.size:
            new = PathSamples(self.path, missing, self.robot)
            for name in self.needs:
                getattr(new, name)
            cache = PathSamples.merge(cache, new)
        self._cache = cache
        return PathSamples.subset(cache, np.searchsorted(cache.s, pts))

    def group_owner(self, g: int) -> tuple[StageConstraint, int]:
        return self.cset.owner(g)

    def assemble(self, grid: FloatArray, kappa: FloatArray, x_lin_of: Any,
                 ps: PathSamples | None = None, drop_group: int = -1,
                 viscous: bool = True) -> _Problem:
        """Rows of every stage; ``x_lin_of(s)`` gives the viscous linearisation point.

        Rows are formed at the grid points (each stage uses both of its ends). Speed-bound
        rows (``velocity_type``) are also formed at the interior samples: as ``x`` is linear in
        ``s`` over an interval, it can exceed a convex speed bound ``x̄(s)`` between the ends by
        at most ``M Δ² / 8`` (``M`` the largest ``x̄''``), estimated from the largest positive
        second difference of ``x̄`` over the interval's ``c`` samples times ``(c - 1)²``; those
        rows are tightened by that much in advance (capped at a quarter of the smallest ``x̄``
        of the interval, where the bound is far from binding; the dense check covers the rest).
        """
        pts, idx, tau = _point_layout(grid, self.m)
        if ps is None:
            ps = self.samples(pts)
        n = grid.size - 1
        ng = n + 1
        psg = PathSamples.head(ps, ng)
        at_rest = np.zeros(ng, dtype=bool)
        if self.sd_start == 0.0:
            at_rest[0] = True
        if self.sd_end == 0.0:
            at_rest[n] = True
        lins, lgs, ells, egs, corrs = [], [], [], [], []
        x_bound = np.full(ng, np.inf)
        ctx = RowContext(np.empty(0), x_bound, at_rest)
        scale = 0.125 * (self.m - 1) ** 2
        for c, off in zip(self.constraints, self.offsets[:-1], strict=False):
            if c.uses_speed_bound:
                xb = np.where(np.isfinite(x_bound), x_bound * (1.0 - TOPP_LIMIT_MARGIN), np.inf)
                ctx = RowContext(np.asarray(x_lin_of(grid), dtype=float), xb, at_rest, viscous)
                self.has_viscous = c.has_viscous(ps, ng)
            if c.velocity_type:
                lin_gc, xb_g, cr = c.speed_rows(ps, idx, scale, ng)
                x_bound = np.minimum(x_bound, xb_g)
                corrs.append(cr)
                r = StageRows(lin_gc, np.arange(lin_gc.shape[1], dtype=np.int64),
                              np.zeros((ng, 0, 4)), np.zeros(0, np.int64))
            else:
                r = c.rows(psg, ctx)
                corrs.append(np.zeros((n, r.lin.shape[1])))
            lins.append(r.lin)
            lgs.append(r.lin_group + off)
            ells.append(r.ell)
            egs.append(r.ell_group + off)
            del r
        lin_g = np.concatenate(lins, axis=1) if lins else np.zeros((ng, 0, 4))
        ell_g = np.concatenate(ells, axis=1) if ells else np.zeros((ng, 0, 4))
        corr = np.concatenate(corrs, axis=1) if corrs else np.zeros((n, 0))
        lins, ells, corrs = [], [], []  # free the pieces before the stage rows form
        lg = np.concatenate(lgs) if lgs else np.zeros(0, np.int64)
        eg = np.concatenate(egs) if egs else np.zeros(0, np.int64)
        if drop_group >= 0:
            lin_g = lin_g.copy()
            ell_g = ell_g.copy()
            lin_g[:, lg == drop_group] = (0.0, 0.0, 0.0, 1.0)
            ell_g[:, eg == drop_group] = (0.0, 0.0, 0.0, 1.0)
            corr = np.where((lg == drop_group)[None, :], 0.0, corr)
        delta = np.diff(grid)
        kap = np.ascontiguousarray(kappa * (1.0 - TOPP_LIMIT_MARGIN))
        lin_g = np.ascontiguousarray(lin_g)
        ell_g = np.ascontiguousarray(ell_g)
        corr = np.ascontiguousarray(corr)
        lin_group = np.concatenate([lg, lg, [-1]])
        ell_group = np.concatenate([eg, eg])
        return _Problem(grid, delta, lin_group, ell_group, ps, idx, tau, lin_g, ell_g, corr, kap,
                        self.x_cap)


def _passes(pb: _Problem, x0: float, xn: float, backend: Backend,
            lo_hi: tuple[FloatArray, FloatArray] | None = None,
            changed: np.ndarray | None = None,
            ) -> tuple[int, int, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Backward and forward passes.

    With ``lo_hi`` (the previous sets) and ``changed`` (stages whose rows changed; compiled
    backend only) only the sets the changed stages can affect are recomputed.
    """
    if backend is Backend.NUMBA:
        rows = (pb.lin_g, pb.ell_g, pb.corr, pb.kap, pb.x_cap, pb.delta)
        if lo_hi is not None and changed is not None and changed.size:
            lo, hi, st, stage = K.reach_backward_update_grid(
                *rows, lo_hi[0], lo_hi[1], int(changed.min()), int(changed.max()))
        else:
            lo, hi, st, stage = K.reach_backward_grid(*rows, xn)
        if st != K.STATUS_OK:
            return st, stage, lo, hi, np.zeros(0), np.zeros(0)
        x, u, st = K.reach_forward_grid(*rows, lo, hi, x0, xn)
    else:
        lin, ell = pb.stage_rows()
        lo, hi, st, stage = K.reach_backward_reference(lin, ell, pb.delta, xn)
        if st != K.STATUS_OK:
            return st, stage, lo, hi, np.zeros(0), np.zeros(0)
        x, u, st = K.reach_forward_reference(lin, ell, pb.delta, lo, hi, x0, xn)
    return st, (0 if st != K.STATUS_OK else -1), lo, hi, x, u


def _ratios(setup: _Setup, ps: PathSamples, x: FloatArray, u: FloatArray) -> FloatArray:
    """``(K, G)`` quantity-over-limit of every checked quantity at the points of ``ps``."""
    cols = [c.ratio(ps, x, u) for c in setup.constraints]
    return np.concatenate(cols, axis=1) if cols else np.zeros((x.size, 0))


def _ratios_layout(setup: _Setup, pb: _Problem, x: FloatArray, u: FloatArray) -> FloatArray:
    """:func:`_ratios` at every sample of every interval, ``(N c, G)`` in interval order.

    Works on the sample layout of :func:`_point_layout` directly: each point is evaluated with
    the state of the interval it belongs to (grid point ``j`` as the start of interval ``j``,
    the last one as the end of the last interval), and the inner grid points once more as the
    end of the interval before them.
    """
    n = pb.delta.size
    c = pb.tau.size
    ps = pb.ps
    own = np.concatenate([np.arange(n), [n - 1], np.repeat(np.arange(n), c - 2)])
    tau_pt = np.concatenate([np.zeros(n), [1.0], np.tile(pb.tau[1:-1], n)])
    x_pt = np.maximum(x[own] + 2.0 * u[own] * tau_pt * pb.delta[own], 0.0)
    x_pt[: n + 1] = np.maximum(x, 0.0)
    r1 = _ratios(setup, ps, x_pt, u[own])
    r2 = _ratios(setup, PathSamples.window(ps, 1, n), np.maximum(x[1:n], 0.0), u[: n - 1])
    g = r1.shape[1]
    out = np.empty((n, c, g))
    out[:, 0] = r1[:n]
    out[:, 1:-1] = r1[n + 1:].reshape(n, c - 2, g)
    out[:-1, -1] = r2
    out[-1, -1] = r1[n]
    return out.reshape(n * c, g)


def _dense_check(setup: _Setup, pb: _Problem, x: FloatArray, u: FloatArray,
                 only: np.ndarray | None = None
                 ) -> tuple[FloatArray, np.ndarray, int, FloatArray, FloatArray]:
    """The solver's dense check of its own result, and the binding constraint per interval.

    Every quantity is evaluated at the ``m = sub_samples`` samples of each interval (those of
    :func:`_point_layout`) from the interval's own ``(u_i, x(s))``. A bound on what
    lies between samples is added: with ``h`` the sample spacing, a function whose second
    derivative is at most ``M`` exceeds its samples by at most ``M h² / 8`` between them, and
    ``M h²`` is estimated by the (concave part of the) second differences of the samples.

    Without torque limits the ratios and the bound are computed in one compiled pass
    (:func:`armtraj.timing._topp_kernels.dense_check_simple`, tested equal to the NumPy path
    below it, which torque limits use).

    Args:
        setup: The request.
        pb: The problem.
        x: ``(N + 1,)`` states.
        u: ``(N,)`` controls.
        only: Check only these intervals (the outputs then refer to them, in this order).

    Returns:
        ``(worst (n,), active (n,), points, ends (n,), where (n,))``: the largest bound per
        interval, the quantity closest to its limit per interval (index into ``setup.names``,
        or ``_NONE`` / ``_CAPPED``), the
        number of points checked, the smaller of the largest ratios at the interval's two ends,
        and where in each interval (0 ... 1) the largest bound lies.
    """
    rows = np.arange(pb.delta.size) if only is None else np.asarray(only, dtype=np.int64)
    n = rows.size
    if not setup.constraints:
        return np.zeros(n), np.full(n, _CAPPED), 0, np.zeros(n), np.zeros(n)
    c = pb.tau.size
    if setup.check is not None:
        # joint and tool limits only: the compiled twin of the steps below
        worst, r_max, where, ends = _dense_check_compiled(setup.check, pb, x, u, rows,
                                                          only is None)
        return worst, _active(setup, r_max, x, rows), rows.size * c, ends, where
    xi, ui, di = x[:-1][rows], u[rows], pb.delta[rows]
    xs = np.maximum(xi[:, None] + 2.0 * ui[:, None] * pb.tau[None, :] * di[:, None], 0.0)
    u = ui
    flat = pb.idx[rows].ravel()
    uf = np.repeat(u, c)
    xf = xs.ravel()
    if only is None:
        r = _ratios_layout(setup, pb, x, u)  # (N c, G), no copies of the path samples
    else:
        r = _ratios(setup, PathSamples.subset(pb.ps, flat), xf, uf)
    rest = np.flatnonzero(xf <= 0.0)
    if rest.size:
        rr = r[rest]
        sub_r = PathSamples.subset(pb.ps, flat[rest])
        col = 0
        for cons in setup.constraints:
            w = len(cons.names)
            at_rest = cons.ratio_at_rest(sub_r, uf[rest])
            if at_rest is not None:
                rr[:, col:col + w] = np.maximum(rr[:, col:col + w], at_rest)
            col += w
        r_max_rest = np.full((n, r.shape[1]), -np.inf)
        np.maximum.at(r_max_rest, rest // c, rr)
    r3 = np.ascontiguousarray(r.reshape(n, c, -1))
    worst, r_max, where = K.between_bound(r3)
    ends = np.minimum(r3[:, 0].max(axis=1), r3[:, -1].max(axis=1))
    if rest.size:
        worst = np.maximum(worst, r_max_rest.max(axis=1))
    return worst, _active(setup, r_max, x, rows), int(flat.size), ends, where


def _active(setup: _Setup, r_max: FloatArray, x: FloatArray, rows: np.ndarray) -> np.ndarray:
    """The binding quantity per checked interval from the largest ratios ``r_max (n, G)``."""
    best = r_max.argmax(axis=1)
    top = r_max[np.arange(rows.size), best]
    capped = np.maximum(x[:-1], x[1:])[rows] >= setup.x_cap * (1.0 - 1e-6)
    return np.where(top >= 1.0 - 1e-3, best, np.where(capped, _CAPPED, _NONE))


def _dense_check_compiled(chk: CompiledCheck, pb: _Problem, x: FloatArray, u: FloatArray,
                          rows: np.ndarray, grid_ends: bool
                          ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """``(worst, r_max, where, ends)`` of the checked ``rows`` by the compiled kernel."""
    ps = pb.ps
    if chk.tool_kind.size:
        p1, p2, w1, w2 = (np.ascontiguousarray(a) for a in ps.tool)
    else:
        p1 = p2 = w1 = w2 = np.zeros((0, 3))
    return K.dense_check_simple(
        np.ascontiguousarray(rows, dtype=np.int64), pb.idx, pb.tau, pb.delta,
        np.ascontiguousarray(x, dtype=float), np.ascontiguousarray(u, dtype=float), grid_ends,
        np.ascontiguousarray(ps.dq), np.ascontiguousarray(ps.ddq),
        chk.jv, chk.jv_hi, chk.jv_lo, chk.ja, chk.ja_hi, chk.ja_lo,
        p1, p2, w1, w2, chk.tool_kind, chk.tool_lim, chk.offsets, chk.G,
    )


# ----------------------------------------------------------------------------- public
def solve_time_optimal(
    robot: Robot | None,
    path: JointPath,
    limits: Limits,
    *,
    sd_start: float = 0.0,
    sd_end: float = 0.0,
    grid_points: int | None = None,
    sub_samples: int = 5,
    max_iterations: int = 40,
    backend: Backend = Backend.NUMBA,
    constraints: ConstraintSet | None = None,
) -> TimeOptimalResult:
    """The shortest time scaling of ``path`` under every set limit (reachability analysis).

    Args:
        robot: The robot model; needed for tool and torque limits (``None`` for joint limits
            only).
        path: The geometric joint path ``q(s)``, s in ``[0, path.s_end]``.
        limits: The limits (``inf`` = unset); asymmetric joint bounds allowed.
        sd_start: Path speed ṡ at the start, (unit of s)/s, >= 0.
        sd_end: Path speed ṡ at the end, >= 0.
        grid_points: Initial number of grid points (>= 2; default 1000). The grid is refined
            where the dense check asks for it.
        sub_samples: Equally spaced points per interval (both ends included, >= 3) at which the
            result is checked; the constraints are imposed at both ends of every interval.
        max_iterations: Largest number of solve/check rounds.
        backend: The compiled kernel or the plain-Python reference.
        constraints: The constraint set of ``limits``
            (:meth:`~armtraj.timing.constraint_set.ConstraintSet.build` of this very object),
            held by a caller that plans many paths under the same limits; default: built here.

    Returns:
        A :class:`TimeOptimalResult`.

    Raises:
        InfeasibleError: No time scaling satisfies the limits (see the module docstring).
        ArmtrajError: An argument is invalid.
    """
    sd_start = _speed("sd_start", sd_start)
    sd_end = _speed("sd_end", sd_end)
    if not isinstance(limits, Limits):
        raise ArmtrajError(f"time-optimal: limits must be an armtraj.Limits, got {type(limits)}",
                           field="limits")
    if limits.dof != path.dof:
        raise ArmtrajError(
            f"time-optimal: limits have dof {limits.dof} but the path has {path.dof} joints",
            field="limits.dof", value=limits.dof,
        )
    n0 = DEFAULT_GRID_POINTS if grid_points is None else grid_points
    if isinstance(n0, bool) or not isinstance(n0, int | np.integer) or n0 < 2:
        raise ArmtrajError(
            f"time-optimal: grid_points must be an integer >= 2, got {grid_points!r}",
            field="grid_points", value=grid_points,
        )
    if (isinstance(sub_samples, bool) or not isinstance(sub_samples, int)
            or not 3 <= sub_samples <= 64):
        raise ArmtrajError(f"time-optimal: sub_samples must be an integer in [3, 64], got "
                           f"{sub_samples!r}", field="sub_samples", value=sub_samples)
    if not isinstance(backend, Backend):
        raise ArmtrajError(f"time-optimal: backend must be a Backend, got {backend!r}",
                           field="backend", value=backend)
    if not (path.s_end > 0 and math.isfinite(path.s_end)):
        raise ArmtrajError(f"time-optimal: path.s_end must be finite and > 0, got {path.s_end}",
                           field="path.s_end", value=path.s_end)
    if constraints is not None and constraints.limits is not limits:
        raise ArmtrajError("time-optimal: constraints were built from another Limits object "
                           "than limits", field="constraints")
    setup = _Setup(robot, path, limits, sd_start, sd_end, sub_samples, constraints)
    x0, xn = sd_start**2, sd_end**2
    grid = _initial_grid_cached(path.s_end, int(n0), sd_start == 0.0, sd_end == 0.0,
                                getattr(path, "s_knots", None))
    if robot is not None and setup.cset.friction_reversals:
        grid = _with_reversals(setup, grid)
    kappa = np.ones(grid.size - 1)
    tight_count = np.zeros(grid.size - 1, dtype=np.int64)
    lin_grid, lin_x = grid, None  # viscous linearisation: previous solution, else the speed bound

    def x_lin_of(s: FloatArray) -> FloatArray:
        if lin_x is None:
            return np.full(s.shape, np.nan)
        return np.interp(s, lin_grid, lin_x)

    if robot is not None and "torque" in setup.needs \
            and any(d.damping != 0.0 for d in robot.drives):
        # a first linearisation point of the viscous term: the solution without it
        pb0 = setup.assemble(grid, kappa, x_lin_of, viscous=False)
        st0, _, _, _, x_0, _ = _passes(pb0, x0, xn, backend)
        if st0 == K.STATUS_OK:
            lin_grid, lin_x = grid, np.maximum(x_0, 0.0)
    prev_duration = math.inf
    n_relin = 0 if lin_x is None else 1
    n_opt = 0
    pb: _Problem | None = None
    changed: np.ndarray | None = None  # stages whose limits alone were tightened
    lo = hi = prev_x = prev_u = worst = ends = where = np.zeros(0)
    active = np.zeros(0, dtype=np.int64)
    for it in range(1, max_iterations + 1):
        if pb is not None and changed is not None:
            # only some limits tightened: new factors on those stages, update the sets above
            pb.kap[changed] = kappa[changed] * (1.0 - TOPP_LIMIT_MARGIN)
            st, stage, lo, hi, x, u = _passes(pb, x0, xn, backend, lo_hi=(lo, hi),
                                              changed=changed)
        else:
            pb = setup.assemble(grid, kappa, x_lin_of)
            st, stage, lo, hi, x, u = _passes(pb, x0, xn, backend)
        if st != K.STATUS_OK:
            _raise_infeasible(setup, pb, st, stage, lo, hi, kappa, backend)
        scaling = TimeOptimalScaling(grid, x, u)
        if changed is not None:
            diff = np.flatnonzero((scaling.x[:-1] != prev_x[:-1]) | (scaling.x[1:] != prev_x[1:])
                                  | (u != prev_u))
            w2, a2, n2, e2, wh2 = _dense_check(setup, pb, scaling.x, u, only=diff)
            worst, ends, active, where = worst.copy(), ends.copy(), active.copy(), where.copy()
            worst[diff], ends[diff], active[diff], where[diff] = w2, e2, a2, wh2
        else:
            worst, active, n_check, ends, where = _dense_check(setup, pb, scaling.x, u)
        prev_x, prev_u = scaling.x, u
        changed = None
        bad = worst > 1.0 + TOPP_ACCEPT_RTOL
        relin = (
            setup.has_viscous
            and n_relin < _MAX_RELINEARISATIONS
            and (lin_x is None or abs(prev_duration - scaling.duration) > 1e-7 * scaling.duration)
        )
        n_relin += int(relin)
        split = np.zeros(grid.size - 1, dtype=bool)
        splittable = pb.delta > _MIN_DELTA * path.s_end  # pb is the problem of this grid
        if bad.any():
            excess = worst - 1.0
            split = bad & (excess > TOPP_SPLIT_RTOL) & splittable
            tighten = bad & ~split
            # the neighbours too: tightening one interval moves the profile next to it
            # (an interval tightened again gets twice the factor: a violation that responds
            # weakly to its own limits still ends in a few rounds)
            ex = np.where(tighten, excess * 2.0 ** np.minimum(tight_count, 20), 0.0)
            tight_count = tight_count + tighten
            ex0 = ex.copy()
            ex[1:] = np.maximum(ex[1:], ex0[:-1])
            ex[:-1] = np.maximum(ex[:-1], ex0[1:])
            kappa = np.where(ex > 0, kappa * np.maximum(1.0 - 3.0 * ex - 1e-9, 0.5), kappa)
            if not split.any() and not relin:
                changed = np.flatnonzero(ex > 0)
        elif not relin and n_opt < _LOSS_ROUNDS:
            split = _loss_split(scaling, worst, ends) & splittable
            n_opt += 1
        if not bad.any() and not relin and not split.any():
            _refuse_unlimited(setup, scaling)
            if log.isEnabledFor(logging.DEBUG):
                log.debug("time-optimal: done after %d rounds: %d intervals, duration %.6g s, "
                          "largest check ratio %.9g", it, grid.size - 1, scaling.duration,
                          float(worst.max()) if worst.size else 0.0)
            return TimeOptimalResult(
                scaling, scaling.grid, scaling.x, scaling.u, _names(setup, active),
                float(worst.max()) if worst.size else 0.0, it, n_check,
            )
        if log.isEnabledFor(logging.DEBUG):
            log.debug("time-optimal round %d: %d intervals, duration %.9g s, %d over a limit "
                      "(largest ratio %.9g): %d split, %d tightened%s", it, grid.size - 1,
                      scaling.duration, int(bad.sum()), float(worst.max()) if worst.size else 0.0,
                      int(split.sum()), int(np.count_nonzero(kappa < 1.0)),
                      ", viscous term re-linearised" if relin else "")
        prev_duration = scaling.duration
        if setup.has_viscous:
            lin_grid, lin_x = grid, scaling.x.copy()
            changed = None
        if split.any():
            # the excess between samples falls with the square of the interval: split into
            # enough parts to bring it under TOPP_SPLIT_RTOL at once (2 ... 16 parts)
            parts = np.ones(grid.size - 1, dtype=np.int64)
            parts[split] = 2
            if bad.any():
                need = np.ceil(np.sqrt(np.maximum(worst - 1.0, 0.0) / TOPP_SPLIT_RTOL))
                parts = np.where(split & bad, np.clip(need, 2, 16).astype(np.int64), parts)
            new_grid = _subdivide(grid, parts)
            kappa = np.repeat(kappa, parts)
            tight_count = np.repeat(tight_count, parts)
            if bad.any():
                # and a grid point where the check found the largest excess, so that the
                # constraint is imposed right there (a peak next to a binding grid point
                # does not move when the interval is only halved)
                at = where
                peak = split & bad & (at > 0.02) & (at < 0.98)
                pts = grid[:-1][peak] + at[peak] * np.diff(grid)[peak]
                if pts.size:
                    j = np.searchsorted(new_grid, pts) - 1
                    kappa = np.insert(kappa, j + 1, kappa[j])
                    tight_count = np.insert(tight_count, j + 1, tight_count[j])
                    new_grid = np.insert(new_grid, j + 1, pts)
                    keep = np.concatenate([[True], np.diff(new_grid) > 0])
                    new_grid, kappa = new_grid[keep], kappa[keep[1:]]
                    tight_count = tight_count[keep[1:]]
            grid = new_grid
    raise ArmtrajError(
        f"time-optimal: the dense check still finds a limit exceeded after {max_iterations} "
        f"refinements (largest ratio {float(worst.max()):.9g}); raise max_iterations",
        field="max_iterations", value=max_iterations,
    )


_NONE = -1
_CAPPED = -2


def _refuse_unlimited(setup: _Setup, scaling: TimeOptimalScaling) -> None:
    """Raise where no finite limit bounds the path speed over an interval of the grid.

    An interval whose two ends both sit at the path speed cap (:data:`TOPP_SPEED_CAP`) is
    bounded by no limit: its time (``~1 / TOPP_SPEED_CAP``) would be meaningless. A single grid
    point at the cap is accepted (a point where every limited joint stands still for an
    instant under velocity limits alone; the intervals on either side are timed by the limits).

    Raises:
        UnlimitedMotionError: Naming the joints that move there without limits and the s range.
        ArmtrajError: The path does not move at all there ("nothing to move").
    """
    cap = scaling.x >= setup.x_cap * (1.0 - 1e-6)
    both = cap[:-1] & cap[1:]
    if not both.any():
        return
    grid = scaling.grid
    touch = cap[:-1] | cap[1:]
    # stretches of consecutive intervals that touch the cap and hold a fully capped interval
    edges = np.flatnonzero(np.diff(np.concatenate([[0], touch.astype(np.int8), [0]])))
    s_end = setup.path.s_end
    found: list[tuple[float, float, tuple[int, ...]]] = []
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        if not both[a:b].any():
            continue
        s0, s1 = float(grid[a]), float(grid[b])
        dq = setup.path.evaluate(np.linspace(s0, s1, 65)).dq
        moved = np.max(np.abs(dq), axis=0) * (s1 - s0)
        moving = tuple(int(j) + 1 for j in np.flatnonzero(moved > ZERO_MOTION_TOL))
        if moving:
            found.append((s0, s1, moving))
        elif s0 <= 0.0 and s1 >= s_end:
            raise ArmtrajError("time-optimal: the path does not move (its start and end "
                               "configurations coincide): nothing to move", field="path",
                               reason="nothing to move")
        elif log.isEnabledFor(logging.DEBUG):
            # no joint moves more than ZERO_MOTION_TOL here: no limit could give it a time
            log.debug("time-optimal: the path stands still over s = [%.9g, %.9g]", s0, s1)
    if not found:
        return
    s0, s1, moving = found[0]
    whole = s0 <= 0.0 and s1 >= s_end
    where = ("over the whole path" if whole else
             f"over s = [{s0:.6g}, {s1:.6g}] of [0, {s_end:.6g}]")
    if len(found) > 1:
        where += f" (and {len(found) - 1} more stretch{'es' if len(found) > 2 else ''})"
    free = set(setup.limits.unlimited_joints())
    joints = tuple(j for j in moving if j in free) or moving
    raise UnlimitedMotionError(
        unlimited_message("time-optimal", joints, where, "a velocity or acceleration limit"),
        joints=joints, s=(s0, s1), constraint="path_speed_cap",
    )


def _names(setup: _Setup, active: np.ndarray) -> tuple[str, ...]:
    """Names of the active quantities (``"none"``, ``"path_speed_cap"`` for the codes)."""
    table = np.asarray([*setup.names, "path_speed_cap", "none"], dtype=object)
    return tuple(table[active].tolist())  # codes -1, -2 index the last two entries


def _subdivide(grid: FloatArray, parts: np.ndarray) -> FloatArray:
    """Each interval ``i`` of ``grid`` cut into ``parts[i]`` equal pieces."""
    idx = np.repeat(np.arange(parts.size), parts)
    start = np.repeat(np.cumsum(parts) - parts, parts)
    frac = (np.arange(idx.size) - start) / parts[idx]
    out = grid[idx] + frac * (grid[idx + 1] - grid[idx])
    return np.concatenate([out, grid[-1:]])


def _loss_split(scaling: TimeOptimalScaling, worst: FloatArray, ends: FloatArray) -> np.ndarray:
    """Intervals to halve for optimality, ``(N,)`` bool.

    With s̈ constant over an interval, the limit that binds at one end leaves slack at the other
    where the continuous optimum would not; the time lost is about ``dt_i (1 - r_end)`` with
    ``r_end`` the smaller of the two ends' largest ratios. When the estimated total exceeds
    ``_LOSS_RTOL`` of the duration, the intervals carrying ``_LOSS_SHARE`` of it are halved
    (the loss of an interval halves with its length).
    """
    dt = np.diff(scaling.t_grid)
    limited = worst >= 1.0 - 1e-3
    e = np.where(limited, dt * np.clip(1.0 - ends, 0.0, 1.0), 0.0)
    total = float(e.sum())
    out = np.zeros(e.size, dtype=bool)
    if total <= _LOSS_RTOL * scaling.duration:
        return out
    order = np.argsort(-e)
    k = int(np.searchsorted(np.cumsum(e[order]), _LOSS_SHARE * total)) + 1
    out[order[:k]] = True
    return out


def _non_monotone(pb: _Problem, x: FloatArray, u: FloatArray) -> np.ndarray:
    """Stages where the greedy step is not provably optimal, ``(N,)`` bool.

    The greedy forward pass yields the time-optimal profile when the largest reachable
    ``x_{i+1} = x_i + 2 Δ_i U_i(x_i)`` does not decrease as ``x_i`` grows (Pham & Pham 2018,
    the monotone case). With the binding row ``α u + β x <= γ`` its slope is
    ``1 - 2 Δ β / α``, negative where a joint's q' is near a sign change and its acceleration
    bound binds; there the greedy profile can lose a little time against the discrete optimum
    (the loss vanishes with Δ). Used by the tests to locate such stages.
    """
    lin, _ = pb.stage_rows()
    a, b, g = lin[..., 0], lin[..., 1], lin[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        U = np.where(a > 0, (g - b * x[:-1, None]) / a, np.inf)
    k = np.argmin(U, axis=1)
    rows = np.arange(u.size)
    binding = np.abs(U[rows, k] - u) <= 1e-9 * (1.0 + np.abs(u))
    slope = 1.0 - 2.0 * pb.delta * b[rows, k] / a[rows, k]
    return binding & (slope < 0.0)


def _with_reversals(setup: _Setup, grid: FloatArray) -> FloatArray:
    """The grid plus the points where a joint with Coulomb friction reverses (q' = 0).

    The friction torque jumps there; with a grid point at each reversal every interval sees a
    smooth torque, and the point itself carries both friction branches. The reversal is located
    by bisection on q' (to 2^-50 of its grid cell), within every cell where q' changes sign.
    """
    robot = setup.robot
    if robot is None:
        return grid
    coul = np.array([d.coulomb for d in robot.drives])
    joints = np.flatnonzero((coul[:, 0] != 0.0) | (coul[:, 1] != 0.0))
    if joints.size == 0:
        return grid
    dq = setup.path.evaluate(grid).dq[:, joints]
    cell, jj = np.nonzero(dq[:-1] * dq[1:] < 0.0)
    if cell.size == 0:
        return grid
    a, b = grid[cell].copy(), grid[cell + 1].copy()
    fa = dq[cell, jj]
    col = joints[jj]
    for _ in range(50):
        m = 0.5 * (a + b)
        fm = setup.path.evaluate(m).dq[np.arange(m.size), col]
        left = np.sign(fm) == np.sign(fa)
        a = np.where(left, m, a)
        fa = np.where(left, fm, fa)
        b = np.where(left, b, m)
    s_star = 0.5 * (a + b)
    return np.unique(np.concatenate([grid, s_star]))


def _initial_grid(s_end: float, n: int, grade_start: bool, grade_end: bool,
                  knots: Any = None) -> FloatArray:
    """Uniform grid of ``n`` points, plus the path's knots, graded at ends at rest.

    A path's knots (``path.s_knots`` when it has them) are where its higher derivatives jump;
    on the grid, every interval sees a smooth path. From rest the optimal ṡ can rise steeply
    within the first interval (on a clamped spline
    ``q'(0) = 0`` and ``ṡ`` jumps at once to a finite value); a constant s̈ over a whole interval
    would lose time there, so the end intervals are split at ``Δ 2^-k``, ``k = 1 ... 12``.
    """
    g = np.linspace(0.0, s_end, n)
    kn: FloatArray = (np.zeros(0) if knots is None
                      else np.ascontiguousarray(knots, dtype=np.float64).ravel())
    # a knot closer than 1e-3 of a cell to a grid point moves that grid point instead (compiled)
    return K.merge_grid(g, kn, _GRADE_FRACTIONS, grade_start, grade_end)


def _initial_grid_cached(s_end: float, n: int, grade_start: bool, grade_end: bool,
                         knots: Any = None) -> FloatArray:
    """:func:`_initial_grid`, read-only."""
    g = _initial_grid(s_end, n, grade_start, grade_end, knots)
    g.setflags(write=False)
    return g


def _speed(name: str, v: float) -> float:
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise ArmtrajError(f"time-optimal: {name} must be a number >= 0, got {v!r}",
                           field=name, value=v) from None
    if not math.isfinite(f) or f < 0:
        raise ArmtrajError(f"time-optimal: {name} must be finite and >= 0, got {v!r}",
                           field=name, value=v)
    return f


# ----------------------------------------------------------------------------- infeasibility
def _feasible(setup: _Setup, grid: FloatArray, kappa: FloatArray, backend: Backend) -> bool:
    x0, xn = setup.sd_start**2, setup.sd_end**2

    def nan(s: FloatArray) -> FloatArray:
        return np.full(s.shape, np.nan)

    pb0 = setup.assemble(grid, kappa, nan, viscous=False)
    st0, _, _, _, xv, _ = _passes(pb0, x0, xn, backend)
    if not setup.has_viscous:
        return st0 == K.STATUS_OK

    def lin(s: FloatArray) -> FloatArray:
        return np.interp(s, grid, np.maximum(xv, 0.0))

    pb = setup.assemble(grid, kappa, lin if st0 == K.STATUS_OK else nan)
    st, *_ = _passes(pb, x0, xn, backend)
    return st == K.STATUS_OK


def _raise_infeasible(setup: _Setup, pb: _Problem, status: int, stage: int, lo: FloatArray,
                      hi: FloatArray, kappa: FloatArray, backend: Backend) -> None:
    grid = pb.grid
    ok_kappa = np.ones_like(kappa)
    # the culprit: a group whose removal makes the problem feasible
    culprit = -1
    for g in range(len(setup.names)):
        pbg = setup.assemble(grid, ok_kappa, lambda s: np.full(s.shape, np.nan), ps=pb.ps,
                             drop_group=g)
        st, *_ = _passes(pbg, setup.sd_start**2, setup.sd_end**2, backend)
        if st == K.STATUS_OK:
            culprit = g
            break
    if status == K.STATUS_START:
        s_at, where = 0.0, (
            f"the start speed sd_start = {setup.sd_start:.6g} exceeds the largest controllable "
            f"speed {math.sqrt(max(hi[0], 0.0)):.6g}"
        )
        stage = 0
    else:
        s_at = float(grid[stage])
        where = f"no admissible path acceleration on s = [{grid[stage]:.6g}, {grid[stage + 1]:.6g}]"
        if stage == grid.size - 2 and setup.sd_end > 0:
            where += f" that reaches the end speed sd_end = {setup.sd_end:.6g}"
    if culprit < 0:
        # no single quantity: name the one most over its limit at rest at that stage
        sub = PathSamples.subset(pb.ps, pb.idx[stage])
        r = _ratios(setup, sub, np.zeros(sub.s.size), np.zeros(sub.s.size))
        culprit = int(r.max(axis=0).argmax()) if r.size else 0
    name = setup.names[culprit] if setup.names else "none"
    cons, k = setup.group_owner(culprit) if setup.names else (None, 0)
    joint = cons.joint_of(k) if cons is not None else None
    kind = name.split("[")[0]
    q = setup.path.evaluate(np.array([s_at])).q[0]
    pose = setup.robot.fk(q) if setup.robot is not None else None
    # smallest factor on every limit that makes the problem feasible
    scale = _limit_scale(setup, grid, backend)
    payload_scale = None
    if kind == "joint_torque" and setup.robot is not None and setup.robot.payload is not None:
        payload_scale = _payload_scale(setup, grid, backend)
    qs = ", ".join(f"{v:.4f}" for v in q)
    msg = f"time-optimal: infeasible: {where}; binding {name}"
    if joint is not None:
        msg += f" (joint {joint})"
    msg += f" at s = {s_at:.6g}, q = [{qs}]"
    if pose is not None:
        p = pose[:3, 3]
        msg += f", tool at [{p[0]:.4f}, {p[1]:.4f}, {p[2]:.4f}] m"
    if scale is None:
        msg += f"; no scaling of the limits up to x{_SCALE_MAX:g} makes it feasible"
    else:
        msg += f"; feasible with every limit scaled by x{scale:.6g}"
    if payload_scale is not None:
        msg += f", or with the payload mass scaled by x{payload_scale:.6g}"
    raise InfeasibleError(
        msg, constraint=name, joint=joint, s=s_at, q=q, pose=pose, scale=scale,
        payload_scale=payload_scale,
    )


_SCALE_MAX = 1e6


def _limit_scale(setup: _Setup, grid: FloatArray, backend: Backend) -> float | None:
    def ok(k: float) -> bool:
        try:
            s2 = _Setup(setup.robot, setup.path, setup.limits.scaled_all(k),
                        setup.sd_start, setup.sd_end, setup.m)
        except ArmtrajError:
            return False
        return _feasible(s2, grid, np.ones(grid.size - 1), backend)

    hi = 2.0
    while not ok(hi):
        hi *= 4.0
        if hi > _SCALE_MAX:
            return None
    lo = 1.0
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        if ok(mid):
            hi = mid
        else:
            lo = mid
        if hi / lo < 1.0 + 1e-6:
            break
    return hi


def _payload_scale(setup: _Setup, grid: FloatArray, backend: Backend) -> float:
    from armtraj.robot.model import Payload

    robot = setup.robot
    if robot is None or robot.payload is None:
        return 1.0
    pl = robot.payload

    def ok(lam: float) -> bool:
        r2 = robot.with_payload(Payload(mass=pl.mass * lam, com=pl.com, inertia=pl.inertia * lam))
        s2 = _Setup(r2, setup.path, setup.limits, setup.sd_start, setup.sd_end, setup.m,
                    setup.cset)
        return _feasible(s2, grid, np.ones(grid.size - 1), backend)

    if not ok(0.0):
        return 0.0
    lo, hi = 0.0, 1.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if ok(mid):
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-6:
            break
    return lo

