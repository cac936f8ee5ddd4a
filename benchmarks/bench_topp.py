"""Time-optimal solver vs toppra 0.6.10 (seidel), side by side on the same paths, same run.

Problems:
  * ``paper_line``: the paper's Table 1 line on the PUMA 560 (a Cartesian LIN through IK,
    ``armtraj.path.joint_path_from_cartesian``), joint limits on joints 1-3 and the tool
    speed/acceleration limits 0.25 m/s, 0.25 m/s². toppra gets the same joint path (wrapped,
    so both evaluate the identical q(s), q'(s), q''(s)) and the joint limits; it has no
    Euclidean-norm tool constraints, which do not bind on this line (see the active set
    printed), so the optimum is the same problem's.
  * ``puma_spline``: a clamped cubic spline through 6 random PUMA configurations (seeded), joint
    velocity and acceleration limits; toppra's own ``SplineInterpolator`` of the same knots.

Reported: solve time at N = 1000 (ours includes evaluating the path on the grid, the dense check
and its refinements; toppra's includes its constraint evaluation and ``compute_trajectory``),
the median of repeated calls after three untimed warm-up calls (steady state, as ``timeit``;
also with our calls alternated with toppra's, where each starts with caches the other has
filled), our minor page faults per solve,
duration at N = 1000 against the converged optimum (ours on 20,000 points), the largest
limit excess of each output on a dense check at 1 ms and 0.1 ms, and our solve times for
N = 100 ... 100,000 (linear growth).

Also a phase breakdown of our solve at N = 1000 (path and tool evaluation, row assembly,
passes, dense check, the rest), measured with timers after the comparison.

Run: ``.venv/bin/python benchmarks/bench_topp.py`` (``--quick`` for fewer repetitions).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint
from toppra.interpolator import AbstractGeometricPath

import armtraj
from armtraj.limits import Limits
from armtraj.path import CartesianLine, JointSpline, joint_path_from_cartesian
from armtraj.timing.constraint_set import ConstraintSet
from armtraj.timing.topp import solve_time_optimal

BIG = 1e6  # toppra needs finite bounds: "unset" joints get this


class _Wrapped(AbstractGeometricPath):
    """Our joint path as a toppra geometric path (identical q(s) and derivatives)."""

    def __init__(self, path):
        self.p = path

    def __call__(self, s, order=0):
        scalar = np.ndim(s) == 0
        ev = self.p.evaluate(np.atleast_1d(np.asarray(s, float)))
        out = (ev.q, ev.dq, ev.ddq)[order]
        return out[0] if scalar else out

    @property
    def dof(self):
        return self.p.dof

    @property
    def path_interval(self):
        return np.array([0.0, self.p.s_end])

    @property
    def waypoints(self):
        return None


def paper_line():
    robot = armtraj.load_robot("puma560")
    qn = np.deg2rad([0, 45, -180, 0, 45, 0])
    T0 = robot.fk(qn)
    T1 = T0.copy()
    T1[:3, 3] = [0.3963, 0.3500, -0.0144]
    path = joint_path_from_cartesian(robot, CartesianLine(T0, T1), qn)
    inf = np.inf
    lim = Limits(dof=6, joint_velocity=[0.4, 0.1, 0.25, inf, inf, inf],
                 joint_acceleration=[0.3, 0.1, 0.2, inf, inf, inf],
                 tool_speed=0.25, tool_acceleration=0.25)
    return robot, path, _Wrapped(path), lim


def puma_spline():
    robot = armtraj.load_robot("puma560")
    rng = np.random.default_rng(0)
    qn = np.deg2rad([0, 45, -180, 0, 45, 0])
    wp = qn + rng.uniform(-0.8, 0.8, (6, 6))
    ss = np.linspace(0, 1, 6)
    path = JointSpline(ss, wp)
    lim = Limits(dof=6, joint_velocity=np.full(6, 1.0), joint_acceleration=np.full(6, 2.0))
    return robot, path, ta.SplineInterpolator(ss, wp, bc_type="clamped"), lim


def _finite(v):
    return np.where(np.isfinite(v), v, np.sign(v) * BIG)


def toppra_constraints(lim):
    """toppra's constraint objects for the joint limits (made once per problem, like ours)."""
    vel = np.vstack([_finite(lim.joint_velocity_min), _finite(lim.joint_velocity)]).T
    acc = np.vstack([_finite(lim.joint_acceleration_min), _finite(lim.joint_acceleration)]).T
    return [constraint.JointVelocityConstraint(vel), constraint.JointAccelerationConstraint(acc)]


def toppra_solve(tpath, cs, n):
    s_end = tpath.path_interval[1]
    inst = algo.TOPPRA(cs, tpath, gridpoints=np.linspace(0, s_end, n), solver_wrapper="seidel",
                       parametrizer="ParametrizeConstAccel")
    return inst.compute_trajectory(0, 0)


def excess_ours(robot, path, lim, res, dt):
    """Largest (quantity / limit - 1) over joint velocity/acceleration and the tool limits."""
    t = np.append(np.arange(0.0, res.duration, dt), res.duration)
    sc = res.scaling.evaluate(t)
    q, dq, ddq = path.evaluate(np.clip(sc.s, 0, path.s_end))
    qd = dq * sc.sd[:, None]
    qdd = dq * sc.sdd[:, None] + ddq * (sc.sd**2)[:, None]
    return _excess(robot, lim, q, qd, qdd)


def excess_toppra(robot, lim, jnt, dt):
    t = np.append(np.arange(0.0, jnt.duration, dt), jnt.duration)
    return _excess(robot, lim, jnt(t), jnt(t, 1), jnt(t, 2))


def _excess(robot, lim, q, qd, qdd):
    from armtraj.robot.kinematics import tool_velocity_acceleration

    with np.errstate(divide="ignore", invalid="ignore"):
        r = [np.nan_to_num(np.maximum(qd / lim.joint_velocity, qd / lim.joint_velocity_min)),
             np.nan_to_num(np.maximum(qdd / lim.joint_acceleration,
                                      qdd / lim.joint_acceleration_min))]
    worst = max(float(x.max()) for x in r)
    if np.isfinite(lim.tool_speed) or np.isfinite(lim.tool_acceleration):
        tw, ac = tool_velocity_acceleration(robot, q, qd, qdd)
        worst = max(worst, float((np.linalg.norm(tw[:, :3], axis=1) / lim.tool_speed).max()),
                    float((np.linalg.norm(ac[:, :3], axis=1) / lim.tool_acceleration).max()))
    return worst - 1.0


def timed(fn, reps, warm=3):
    """Median wall time of ``reps`` calls after ``warm`` untimed ones (compilation, caches and
    the allocator's first growth excluded: the steady state of a process that plans often)."""
    out = None
    for _ in range(warm):
        out = fn()
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def timed_pair(fa, fb, reps, warm=3):
    """:func:`timed` of two functions in alternation (same machine load for both)."""
    for _ in range(warm):
        fa()
        fb()
    ta, tb = [], []
    oa = ob = None
    for _ in range(reps):
        t0 = time.perf_counter()
        oa = fa()
        t1 = time.perf_counter()
        ob = fb()
        t2 = time.perf_counter()
        ta.append(t1 - t0)
        tb.append(t2 - t1)
    return statistics.median(ta), oa, statistics.median(tb), ob


def minor_faults_per_call(fn, reps=20):
    """Minor page faults per call of ``fn`` (fresh memory the allocator had to map)."""
    import resource

    fn()
    f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(reps):
        fn()
    return (resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0) / reps


def phase_breakdown(robot, path, lim, n, reps):
    """Mean time per solve in each phase of ours (wrapped timers; run after the timings).

    Phases: the path and tool evaluation on the sample points (``PathSamples`` and its tool
    terms), the rest of the row assembly, the backward/forward passes, the solver's dense
    check, and everything else.
    """
    import armtraj.timing.topp as topp_mod

    acc = {"path + tool evaluation": 0.0, "row assembly (rest)": 0.0, "passes": 0.0,
           "dense check": 0.0}
    saved = []

    def wrap(owner, attr, key):
        f = getattr(owner, attr)
        saved.append((owner, attr, f))

        def g(*a, **k):
            t0 = time.perf_counter()
            out = f(*a, **k)
            acc[key] += time.perf_counter() - t0
            return out

        setattr(owner, attr, g)

    def samples(self, pts, _f=topp_mod.SolveRequest.samples):
        t0 = time.perf_counter()
        out = _f(self, pts)
        dt = time.perf_counter() - t0
        acc["path + tool evaluation"] += dt
        acc["row assembly (rest)"] -= dt  # counted inside assemble too
        return out

    wrap(topp_mod.SolveRequest, "assemble", "row assembly (rest)")
    saved.append((topp_mod.SolveRequest, "samples", topp_mod.SolveRequest.samples))
    topp_mod.SolveRequest.samples = samples
    wrap(topp_mod, "run_passes", "passes")
    wrap(topp_mod, "dense_check", "dense check")
    cset = ConstraintSet.build(robot, lim)  # held by the caller, as a planner would
    try:
        solve_time_optimal(robot, path, lim, grid_points=n, constraints=cset)
        for k in acc:
            acc[k] = 0.0
        t0 = time.perf_counter()
        for _ in range(reps):
            solve_time_optimal(robot, path, lim, grid_points=n, constraints=cset)
        total = (time.perf_counter() - t0) / reps
    finally:
        for owner, attr, f in reversed(saved):
            setattr(owner, attr, f)
    rows = [(k, v / reps) for k, v in acc.items()]
    rows.append(("other (setup, grid, scaling, refinement logic)", total - sum(v for _, v in rows)))
    lines = [f"| phase of ours at N = {n} (mean, timers on) | time | share |",
             "| --- | --- | --- |"]
    lines += [f"| {k} | {v * 1e3:.3f} ms | {v / total * 100:.0f} % |" for k, v in rows]
    lines.append(f"| total | {total * 1e3:.3f} ms | |")
    return lines


def bench_problem(name, robot, path, tpath, lim, reps):
    """The table of one problem, as markdown lines."""
    lines = []
    n = 1000
    # What the limits alone fix is built once and held, as a caller planning many paths under
    # the same limits does (toppra's constraint objects, likewise, are made once and reused).
    cset = ConstraintSet.build(robot, lim)
    cs = toppra_constraints(lim)

    def ours():
        return solve_time_optimal(robot, path, lim, grid_points=n, constraints=cset)

    def theirs():
        return toppra_solve(tpath, cs, n)

    t_ours, res = timed(ours, reps)
    t_tp, jnt = timed(theirs, reps)
    t_ours_alt, _, t_tp_alt, _ = timed_pair(ours, theirs, reps)
    faults = minor_faults_per_call(ours)
    conv = solve_time_optimal(robot, path, lim, grid_points=20000).duration
    conv_tp = toppra_solve(tpath, cs, 20000).duration
    active = sorted(set(res.active))
    lines.append(f"### {name}  (active constraints: {', '.join(active)})")
    lines.append("")
    lines.append("| N = 1000 | ours | toppra 0.6.10 seidel |")
    lines.append("| --- | --- | --- |")
    lines.append(f"| solve time (median of {reps}) | {t_ours * 1e3:.2f} ms | "
                 f"{t_tp * 1e3:.2f} ms |")
    lines.append(f"| speed ratio toppra / ours | {t_tp / t_ours:.2f}x | |")
    lines.append(f"| solve time, calls alternated with toppra's (cold caches) | "
                 f"{t_ours_alt * 1e3:.2f} ms ({t_tp_alt / t_ours_alt:.2f}x) | "
                 f"{t_tp_alt * 1e3:.2f} ms |")
    lines.append(f"| duration | {res.duration:.6f} s | {jnt.duration:.6f} s |")
    lines.append(f"| vs converged (ours, 20,000 points: {conv:.6f} s) | "
                 f"{(res.duration / conv - 1) * 100:+.4f} % | "
                 f"{(jnt.duration / conv - 1) * 100:+.4f} % |")
    lines.append(f"| toppra converged (20,000 points) | | {conv_tp:.6f} s |")
    for dt in (1e-3, 1e-4):
        e_o = excess_ours(robot, path, lim, res, dt)
        e_t = excess_toppra(robot, lim, jnt, dt)
        lines.append(f"| largest limit excess, dense check at {dt * 1e3:g} ms | "
                     f"{e_o:+.2e} | {e_t:+.2e} |")
    lines.append(f"| grid after refinement | {res.grid.size} points, "
                 f"{res.iterations} solves | {n} points |")
    lines.append(f"| minor page faults per solve | {faults:.0f} | |")
    lines.append("")
    lines += phase_breakdown(robot, path, lim, n, max(reps, 20))
    lines.append("")
    lines.append("| N | ours | per point | toppra | toppra / ours |")
    lines.append("| --- | --- | --- | --- | --- |")
    for nn in (100, 1000, 10000, 100000):
        r_ = max(1, reps // (1 + nn // 10000))
        t_o, _ = timed(lambda nn=nn: solve_time_optimal(robot, path, lim, grid_points=nn,
                                                        constraints=cset), r_, warm=1)
        if nn <= 10000:
            t_t, _ = timed(lambda nn=nn: toppra_solve(tpath, cs, nn), r_, warm=1)
            tt, ratio = f"{t_t * 1e3:.1f} ms", f"{t_t / t_o:.2f}x"
        else:
            tt, ratio = "-", "-"
        lines.append(f"| {nn} | {t_o * 1e3:.1f} ms | {t_o / nn * 1e6:.2f} µs | {tt} | {ratio} |")
    lines.append("")
    return lines


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    reps = 3 if args.quick else 9
    for name, make in (("paper_line", paper_line), ("puma_spline", puma_spline)):
        robot, path, tpath, lim = make()
        print("\n".join(bench_problem(name, robot, path, tpath, lim, reps)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
