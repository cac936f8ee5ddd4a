"""Stress tiers (``make stress``): seeded random problems, each re-checked densely.

**Time-optimal tier.**
Each problem draws a robot (PUMA 560 or UR5), a path (joint line, joint spline, Cartesian line
or arc through IK), random limits (asymmetric joint bounds, some unset, tool and torque limits)
and sometimes a payload and non-zero boundary speeds, solves it, and re-checks the result on a
dense time grid (1 ms, plus the grid times) with the robot's own kinematics and inverse
dynamics. Counted: solved, infeasible (``InfeasibleError``), other typed errors (e.g. a random
Cartesian path out of reach, from the path layer), crashes (any other exception), and solved
results whose dense excess is above LIMIT_RTOL. The run fails (exit 1) on any crash or excess.

**Jerk tier.** The same robots, paths and limits (without torque limits, which the classic
laws do not shape) plus random joint jerk limits (some joints unset, asymmetric bounds), timed
by the jerk-limited laws of the move pipeline (the ``scurve`` double S, and the ``quintic``
lengthened to the jerk limits), rest to rest, and re-checked by :func:`armtraj.check` at 1 ms
or finer: every limit of the registry, the joint jerk included
(where a step of the acceleration counts as its size over the check step). Counted the same way.

**Third-order tier.** The problems of the time-optimal tier (torque limits, payloads and
non-zero boundary speeds included) plus random joint jerk limits, timed by the third-order
solver (:func:`armtraj.timing.topp3.solve_time_optimal_jerk`) and re-checked like the jerk tier
(the end speeds as given, the path acceleration 0 at both ends).

**Zones tier.** Seeded random motion programs of 2 to 8 moves joined by approximation zones
(PUMA 560, KR 6 R700, UR5, IRB 2600; LIN, CIRC with a bounded bulge, PTP to poses and joints,
tiny moves that turn the tool fast, reversals, pure reorientations; zones from 0.5 mm to
200 mm, orientation and joint zones; profiles optimal, trapezoid, quintic and s-curve, joint jerk
limits and per-move speeds on some): each is planned (:func:`armtraj.program.plan_program`),
every move densely checked under its own limits, and every zone's executed tool held within
its radius plus g_p of its corner point. Typed refusals of the geometry (unreachable targets,
joint limits, singularities) count as path errors; a zone that makes planning fail, a limit
excess or a crash fails the tier.

Run: ``.venv/bin/python benchmarks/stress.py [--tier all|topp|jerk|jerk3|zones] [--count 10000]
[--jerk-count 3000] [--jerk3-count 300] [--jobs 2] [--ray ADDRESS] [--seed 0]``. The problems
run through the study backends (:mod:`armtraj.study.backend`): the local pool, or Ray (whose
workers must import ``tests/test_topp_util.py``: ``PYTHONPATH=tests``).
"""

from __future__ import annotations

import argparse
import sys
import time
import traceback
from collections import Counter
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import armtraj  # noqa: E402
from armtraj.errors import ArmtrajError, InfeasibleError  # noqa: E402
from armtraj.limits import Limits  # noqa: E402
from armtraj.robot.model import Payload  # noqa: E402
from armtraj.study import Outcome, PoolBackend, RayBackend, run_tasks  # noqa: E402
from armtraj.timing.topp import solve_time_optimal  # noqa: E402
from armtraj.tolerances import LIMIT_RTOL  # noqa: E402

HOME = {
    "puma560": np.deg2rad([0, 45, -180, 0, 45, 0]),
    "ur5": np.array([0.0, -1.2, 1.4, -1.7, -1.5, 0.3]),
}
TORQUE = {"puma560": np.array([120.0, 200.0, 100.0, 20.0, 20.0, 20.0]),
          "ur5": np.array([150.0, 150.0, 150.0, 28.0, 28.0, 28.0])}


def _limits(rng: np.random.Generator, dof: int, name: str, tool: bool) -> Limits:
    vel = rng.uniform(0.3, 3.0, dof)
    acc = rng.uniform(0.5, 8.0, dof)
    kw: dict = dict(joint_velocity=vel, joint_velocity_min=-vel * rng.uniform(0.3, 2.0, dof),
                    joint_acceleration=acc,
                    joint_acceleration_min=-acc * rng.uniform(0.3, 2.0, dof))
    off = rng.random(dof) < 0.15
    for k in ("joint_velocity", "joint_acceleration"):
        kw[k] = np.where(off, np.inf, kw[k])
        kw[k + "_min"] = np.where(off, -np.inf, kw[k + "_min"])
    if tool and rng.random() < 0.7:
        kw["tool_speed"] = rng.uniform(0.1, 1.5)
        kw["tool_acceleration"] = rng.uniform(0.2, 5.0)
    if tool and rng.random() < 0.4:
        kw["tool_angular_speed"] = rng.uniform(0.3, 3.0)
        kw["tool_angular_acceleration"] = rng.uniform(0.5, 6.0)
    if rng.random() < 0.5:
        tl = TORQUE[name] * rng.uniform(0.3, 1.2, dof)
        kw["joint_torque"] = tl
        kw["joint_torque_min"] = -tl * rng.uniform(0.5, 1.5, dof)
    return Limits(dof=dof, **kw)


def _problem(seed: int):
    rng = np.random.default_rng(seed)
    name = "puma560" if rng.random() < 0.5 else "ur5"
    robot = armtraj.load_robot(name)
    if rng.random() < 0.3:
        robot = robot.with_payload(Payload(mass=rng.uniform(0.5, 8.0),
                                           com=rng.uniform(-0.05, 0.05, 3)))
    q0 = HOME[name] + rng.uniform(-0.3, 0.3, 6)
    kind = rng.choice(["line", "spline", "lin", "arc"], p=[0.25, 0.35, 0.25, 0.15])
    from test_topp_util import random_path

    n = int(rng.integers(2, 8)) if kind == "spline" else 0
    path = random_path(rng, robot, q0, str(kind), waypoints=n, repeat_p=0.1, zero_p=0.03)
    lim = _limits(rng, 6, name, tool=True)
    sd0 = 0.0 if rng.random() < 0.8 else rng.uniform(0.0, 0.2) * path.s_end
    sd1 = 0.0 if rng.random() < 0.8 else rng.uniform(0.0, 0.2) * path.s_end
    grid = int(rng.integers(50, 400))
    return robot, path, lim, sd0, sd1, grid, str(kind)


def _draw(seed: int) -> tuple:
    """The problem of ``seed``, or the status of a path layer that refused or crashed."""
    try:
        return _problem(seed)
    except ArmtrajError as e:
        return "path_error", "?", 0.0, type(e).__name__
    except Exception:  # noqa: BLE001 - counted as a crash of the path layer
        return "crash", "?", 0.0, traceback.format_exc(limit=3)


def _solved(kind: str, solve) -> tuple[object, tuple[str, str, float, str] | None]:
    """``(solve(), None)``, or ``(None, the tier's row)`` for a typed refusal or a crash."""
    try:
        return solve(), None
    except InfeasibleError:
        return None, ("infeasible", kind, 0.0, "")
    except ArmtrajError as e:
        return None, ("typed_error", kind, 0.0, str(e)[:200])
    except Exception:  # noqa: BLE001 - counted as a crash of the solver
        return None, ("crash", kind, 0.0, traceback.format_exc(limit=4))


def run_one(seed: int) -> tuple[str, str, float, str]:
    from test_topp_util import dense_ratios, worst_ratio

    drawn = _draw(seed)
    if isinstance(drawn[0], str):
        return drawn
    robot, path, lim, sd0, sd1, grid, kind = drawn
    res, row = _solved(kind, lambda: solve_time_optimal(robot, path, lim, sd_start=sd0,
                                                        sd_end=sd1, grid_points=grid))
    if row is not None:
        return row
    try:
        dt = min(1e-3, max(res.duration / 4000, 1e-7))
        w = worst_ratio(dense_ratios(robot, path, lim, res.scaling, dt=dt))
        e = res.scaling.evaluate([0.0, res.duration])
        ends_ok = (abs(e.sd[0] - sd0) <= 1e-6 * max(1, sd0)
                   and abs(e.sd[1] - sd1) <= 1e-6 * max(1, sd1) + 1e-6)
    except Exception:  # noqa: BLE001
        return "crash", kind, 0.0, traceback.format_exc(limit=4)
    if w > 1 + LIMIT_RTOL or not ends_ok:
        return "excess", kind, w - 1, f"seed {seed}"
    return "solved", kind, w - 1, ""


def _jerk_limits(rng: np.random.Generator, lim: Limits) -> Limits:
    """``lim`` plus random joint jerk limits (some joints unset, asymmetric bounds)."""
    acc = np.where(np.isfinite(lim.joint_acceleration), lim.joint_acceleration, 4.0)
    jerk = acc * rng.uniform(2.0, 30.0, 6)
    jerk = np.where(rng.random(6) < 0.15, np.inf, jerk)
    return lim.replace(joint_jerk=jerk, joint_jerk_min=-jerk * rng.uniform(0.5, 2.0, 6))


def _checked(robot, path, lim, scaling, kind: str, seed: int, sd0: float = 0.0,
             sd1: float = 0.0) -> tuple[str, str, float, str]:
    """Re-check a jerk-limited result with :func:`armtraj.check` (every registry limit)."""
    from armtraj.limit_registry import LIMITS

    try:
        traj = armtraj.Trajectory(robot, path, scaling)
        dt = min(1e-3, max(traj.duration / 4000, 1e-7))
        report = armtraj.check(traj, lim, dt=dt)
        limited = {spec.name for spec in LIMITS}
        w = max(e.ratio for e in report.entries if e.quantity in limited)
        e = scaling.evaluate([0.0, scaling.duration])
        ends_ok = bool(abs(e.sd[0] - sd0) <= 1e-6 * max(1.0, sd0)
                       and abs(e.sd[1] - sd1) <= 1e-6 * max(1.0, sd1)
                       and np.all(np.abs(e.sdd) <= 1e-6))
    except Exception:  # noqa: BLE001
        return "crash", kind, 0.0, traceback.format_exc(limit=4)
    if w > 1 + LIMIT_RTOL or not ends_ok:
        return "excess", kind, w - 1, f"seed {seed}"
    return "solved", kind, w - 1, ""


def run_jerk(seed: int) -> tuple[str, str, float, str]:
    """One problem of the jerk tier (see the module docstring)."""
    from armtraj.motion.kinds import Profile, time_law

    drawn = _draw(seed)
    if isinstance(drawn[0], str):
        return drawn
    robot, path, lim, _sd0, _sd1, _grid, kind = drawn
    rng = np.random.default_rng(10**6 + seed)
    # the classic laws shape no torque (a program with torque limits plans them with the
    # time-optimal profile): the tier draws everything else
    lim = _jerk_limits(rng, lim).replace(joint_torque=np.full(6, np.inf),
                                         joint_torque_min=np.full(6, -np.inf))
    profile = Profile.SCURVE if rng.random() < 0.7 else Profile.QUINTIC
    kind = f"{kind}/{profile.value}"
    law, row = _solved(kind, lambda: time_law(robot, path, lim, profile))
    if row is not None:
        return row
    return _checked(robot, path, lim, law[0], kind, seed)


def run_jerk3(seed: int) -> tuple[str, str, float, str]:
    """One problem of the third-order tier: every limit, torque included, plus joint jerk."""
    from armtraj.timing.topp3 import solve_time_optimal_jerk

    drawn = _draw(seed)
    if isinstance(drawn[0], str):
        return drawn
    robot, path, lim, sd0, sd1, _grid, kind = drawn
    lim = _jerk_limits(np.random.default_rng(2 * 10**6 + seed), lim)
    if kind == "spline":
        # a clamped spline has q' = 0 at its ends: a non-zero path speed there arrives with
        # q̇ = 0 but q̈ = q'' ṡ² != 0, which the check rightly reads as a stop with a step of
        # the acceleration; end speeds are for paths that move at their ends
        sd0 = sd1 = 0.0
    res, row = _solved(kind, lambda: solve_time_optimal_jerk(robot, path, lim, sd_start=sd0,
                                                             sd_end=sd1))
    if row is not None:
        return row
    return _checked(robot, path, lim, res.scaling, kind, seed, sd0, sd1)


#: The zones tier's robots: start configuration (deg), its tool point (m), half-size of the box
#: the targets are drawn in (m).
ZONE_ROBOTS = {
    "puma560": ([0, 45, -180, 0, 45, 0], [0.5963, -0.1501, -0.0144], 0.09),
    "kr6_r700_sixx": ([0, -90, 90, 0, 45, 0], [0.4466, 0.0, 0.6934], 0.12),
    "ur5": ([0, -90, 90, -90, -90, 0], [-0.4869, -0.1091, 0.4319], 0.15),
    "irb2600": ([0, 0, 0, 0, 45, 0], [1.0051, 0.0, 1.1999], 0.25),
}


def circ_line(p: np.ndarray, q: np.ndarray, rng: np.random.Generator, bulge: tuple[float, float]
              ) -> str:
    """A program's CIRC from ``p`` to ``q`` through a via point off the chord's middle by a
    random share ``bulge`` of the chord, in a random plane: an arc that stays near its ends."""
    c = q - p
    n = np.cross(c, rng.normal(size=3))
    n /= np.linalg.norm(n)
    via = 0.5 * (p + q) + n * rng.uniform(*bulge) * np.linalg.norm(c)
    return (f"  - circ: {{via: {{xyz: {via.round(4).tolist()}}}, "
            f"to: {{xyz: {q.round(4).tolist()}}}}}")


def zone_program(seed: int) -> tuple[str, str]:
    """``(robot name, program text)`` of the zones tier's problem ``seed``."""
    rng = np.random.default_rng(3 * 10**6 + seed)
    name = list(ZONE_ROBOTS)[seed % len(ZONE_ROBOTS)]
    start, p0, box = ZONE_ROBOTS[name]
    jerk = rng.random() < 0.25
    profile = str(rng.choice(["optimal", "optimal", "trapezoid", "quintic"] if not jerk
                             else ["optimal", "scurve", "quintic"]))
    lim = ("joint_velocity: 1.5, joint_acceleration: 4.0, tool_speed: 0.8, "
           "tool_acceleration: 4.0" + (", joint_jerk: 60.0" if jerk else ""))
    lines = [f"robot: {name}", f"limits: {{{lim}}}", f"start: {{joints_deg: {start}}}",
             f"profile: {profile}", "moves:"]
    zones = ["z1", "z5", "z10", "z50", "z100", "z200", "0.0005", "0.07"]
    p = np.asarray(p0, dtype=float)
    n = int(rng.integers(2, 9))
    for k in range(n):
        q = np.asarray(p0) + rng.uniform(-box, box, 3)
        r = rng.random()
        if r < 0.08:  # a tiny move that turns the tool by tens of degrees
            q = p + rng.normal(0.0, 5e-5, 3)
            lines.append(f"  - lin: {{xyz: {q.round(6).tolist()}, rpy_deg: "
                         f"{rng.uniform(-40, 40, 3).round(2).tolist()}}}")
        elif r < 0.16 and k > 0:  # back the way it came
            q = p - (q - p) * 0.5
            lines.append(f"  - lin: {{xyz: {q.round(4).tolist()}}}")
        elif r < 0.36:
            lines.append(f"  - ptp: {{xyz: {q.round(4).tolist()}}}")
        elif r < 0.44:
            qj = np.asarray(start) + rng.uniform(-12, 12, 6)
            lines.append(f"  - ptp: {{joints_deg: {qj.round(2).tolist()}}}")
            q = None
        elif r < 0.66:
            lines.append(circ_line(p, q, rng, (0.1, 0.4)))
        else:
            lines.append(f"  - lin: {{xyz: {q.round(4).tolist()}}}")
        if rng.random() < 0.2:
            lines.append(f"    speed: {rng.uniform(0.1, 0.5):.2f}")
        if k < n - 1:
            lines.append(f"    blend: {zones[rng.integers(len(zones))]}")
            if rng.random() < 0.2:
                lines.append(f"    blend_angle_deg: {rng.uniform(1, 30):.1f}")
            if rng.random() < 0.2:
                lines.append(f"    blend_joint_deg: {rng.uniform(1, 20):.1f}")
        if q is not None:
            p = q
    return name, "\n".join(lines) + "\n"


def run_zones(seed: int) -> tuple[str, str, float, str]:
    """One problem of the zones tier (see the module docstring)."""
    from armtraj.errors import JointLimitError, SingularityError, UnreachableError
    from armtraj.program import parse_program, plan_program

    name, text = zone_program(seed)
    try:
        plan = plan_program(parse_program(text, source=f"zones-{seed}"))
    except (UnreachableError, JointLimitError, SingularityError) as e:
        return "path_error", name, 0.0, type(e).__name__
    except ArmtrajError as e:
        return "typed_error", name, 0.0, str(e)[:200]
    except Exception:  # noqa: BLE001 - counted as a crash
        return "crash", name, 0.0, traceback.format_exc(limit=4)
    try:
        reps = plan.check()
        w = max(e.ratio for rep in reps for e in rep.entries if e.limited
                and not e.quantity.startswith("path_"))
        ok = all(rep.ok for rep in reps) and all(
            z.kind == "stop" or z.max_distance <= z.radius + plan.program.g_p
            for z in plan.zones)
    except Exception:  # noqa: BLE001
        return "crash", name, 0.0, traceback.format_exc(limit=4)
    if not ok:
        return "excess", name, w - 1, f"seed {seed}"
    return "solved", name, w - 1, ""


def _tier(title: str, fn, seeds: range, backend, kinds: tuple[str, ...]) -> bool:
    """Run one tier and print its counts; ``True`` when it had no crash and no excess.

    The problems run through the study machinery (:func:`armtraj.study.run_tasks`): a problem
    that kills its worker is retried, then counted as a crash (``lost``), and the tier goes on.
    """
    t0 = time.perf_counter()
    counts: Counter[str] = Counter()
    by_kind: Counter[tuple[str, str]] = Counter()
    worst = -np.inf
    notes: list[tuple[int, str]] = []

    def emit(out: Outcome) -> None:
        nonlocal worst
        seed = out.index
        if out.value is not None:
            status, kind, w, note = out.value
        else:
            why = "its worker died on every try" if out.lost else ": ".join(out.raised or ())
            status, kind, w, note = "crash", "?", 0.0, why
        counts[status] += 1
        by_kind[(kind, status)] += 1
        if status == "solved":
            worst = max(worst, w)
        if status in ("crash", "excess", "typed_error"):
            notes.append((seed, f"seed {seed} {status}: {note}"))

    run_tasks(fn, ((seed, seed) for seed in seeds), backend, emit)
    notes = sorted(notes)[:10]  # the outcomes arrive in any order: the same notes every run
    el = time.perf_counter() - t0
    print(f"{title}: {len(seeds)} problems (seeds {seeds.start}..), {el:.0f} s")
    for k in ("solved", "infeasible", "typed_error", "path_error", "excess", "crash"):
        print(f"  {k:12s} {counts[k]}")
    print(f"  largest dense excess among solved: {worst:+.2e} (limit {LIMIT_RTOL:g})")
    for kind in kinds:
        row = ", ".join(f"{s} {by_kind[(kind, s)]}" for s in
                        ("solved", "infeasible", "typed_error", "path_error", "excess", "crash")
                        if by_kind[(kind, s)])
        print(f"  {kind:6s}: {row}")
    for _, n in notes:
        print(n)
    return not (counts["crash"] or counts["excess"])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--tier", choices=("all", "topp", "jerk", "jerk3", "zones"), default="all")
    ap.add_argument("--count", type=int, default=10000, help="problems of the time-optimal tier")
    ap.add_argument("--jerk-count", type=int, default=3000, help="problems of the jerk tier")
    ap.add_argument("--jerk3-count", type=int, default=300,
                    help="problems of the third-order tier")
    ap.add_argument("--zones-count", type=int, default=200,
                    help="programs of the zones tier")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--ray", default=None, metavar="ADDRESS",
                    help="run on Ray ('auto' or a cluster address) instead of the local pool")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    backend = PoolBackend(args.jobs) if args.ray is None else RayBackend(args.ray)
    ok = True
    if args.tier in ("all", "topp"):
        ok &= _tier("time-optimal stress", run_one, range(args.seed, args.seed + args.count),
                    backend, ("line", "spline", "lin", "arc"))
    if args.tier in ("all", "jerk"):
        kinds = tuple(f"{k}/{p}" for k in ("line", "spline", "lin", "arc")
                      for p in ("scurve", "quintic"))
        ok &= _tier("jerk-limited stress", run_jerk,
                    range(args.seed, args.seed + args.jerk_count), backend, kinds)
    if args.tier in ("all", "jerk3"):
        ok &= _tier("third-order stress", run_jerk3,
                    range(args.seed, args.seed + args.jerk3_count), backend,
                    ("line", "spline", "lin", "arc"))
    if args.tier in ("all", "zones"):
        ok &= _tier("zones stress", run_zones,
                    range(args.seed, args.seed + args.zones_count), backend,
                    tuple(ZONE_ROBOTS))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
