"""Approximation zones (issue 12): cycle times with zones against stops, and planning cost.

1. The two example cycles (``examples/puma_pick_place.yaml``, ``examples/ur5_palletising.yaml``)
   planned with their zones and with every zone ``fine`` (a stop at every point), under the same
   limits: the cycle times and their ratio (target: zones at least 25 % shorter), the dense
   check's largest ratio (target: no excess), and the bounds checked by forward kinematics of
   the sampled joints, apart from the planner: inside each zone the tool within the used radius
   (+ g_p, the IK tolerance) of the programmed corner, outside within g_p of the programmed
   segments.
2. Planning and timing random blended programs of 50, 100, 200 and 400 moves (LIN 60 %, CIRC
   25 %, PTP 15 %, zones z10 ... z50; PUMA 560, seeded), against the same programs with every
   zone fine in the same run (the peer: this project's stop-to-stop pipeline); per-move cost
   and its growth (target: 200 moves in 1 s, linear in the number of moves).

Times are the process's CPU time (``time.process_time``; the planner runs on one thread), which
a shared machine's other load does not stretch as it stretches the wall clock; the wall time is
printed beside it.

Run: ``.venv/bin/python benchmarks/bench_zones.py``. Writes ``results/zones.json``.
"""

from __future__ import annotations

import dataclasses
import json
import time
from pathlib import Path

import numpy as np
from stress import circ_line  # the stress tier's arcs (this folder is on the path)

from armtraj.program import parse_program, plan_program, read_program
from armtraj.program.plan import move_type

HERE = Path(__file__).resolve().parent
EXAMPLES = HERE.parent / "examples"
HEAD = """robot: puma560
limits: {joint_velocity: 1.5, joint_acceleration: 4.0, tool_speed: 0.6, tool_acceleration: 3.0}
start: {joints_deg: [0, 45, -180, 0, 45, 0]}
"""


def fine(program):
    return dataclasses.replace(program, moves=tuple(dataclasses.replace(m, zone=None)
                                                    for m in program.moves))


def bounds(plan) -> tuple[float, float]:
    """Largest (distance to the corner - used radius) in zones and distance to the programmed
    segments outside them, both over g_p (<= 1 holds), by FK of the sampled joints."""
    from armtraj.robot.ik import ik

    robot = plan.robot
    q = np.asarray(plan.program.q_start, dtype=float)
    T = robot.fk(q)
    segs = []
    for m in plan.program.moves:  # the programmed geometry, move after move
        mt = move_type(m, T)
        if hasattr(mt, "cartesian_path"):
            path = mt.cartesian_path(T)
            segs.append(path)
            T = path.T_end
            q = np.asarray(ik(robot, T, q), dtype=float)
        else:  # a joint move: no Cartesian segment to stay on
            jp = mt.joint_path(robot, q)
            segs.append(None)
            q = np.asarray(jp.evaluate(jp.s_end).q[0], dtype=float)
            T = robot.fk(q)
    t = np.linspace(0.0, plan.duration, 20001)
    smp = plan.trajectory.sample(t)
    p = robot.fk(smp.q)[:, :3, 3]
    g_p = plan.program.g_p
    inside = np.zeros(t.size, dtype=bool)
    zone_excess = 0.0
    for z in plan.zones:
        if z.kind == "stop":
            continue
        m = (t >= z.t_in) & (t <= z.t_out)
        inside |= m
        d = np.linalg.norm(p[m] - np.asarray(z.point), axis=1).max()
        zone_excess = max(zone_excess, (d - z.radius) / g_p)
    cart = [s for s in segs if s is not None]
    out = ~inside & np.isin(smp.move, [i for i, s in enumerate(segs) if s is not None])
    dev = np.min([s.position_deviation(p[out]) for s in cart], axis=0).max() / g_p \
        if out.any() else 0.0
    return float(zone_excess), float(dev)


def examples() -> list[dict]:
    rows = []
    for name in ("puma_pick_place", "ur5_palletising"):
        prog = read_program(EXAMPLES / f"{name}.yaml")
        plan_program(prog)  # warm-up
        zp, tz, _ = timed(lambda: plan_program(prog))  # noqa: B023
        fp, tf, _ = timed(lambda: plan_program(fine(prog)))  # noqa: B023
        worst = max(r.worst.ratio for r in zp.check())
        zex, dev = bounds(zp)
        rows.append({"program": name, "moves": len(prog.moves), "cycle_zones_s": zp.duration,
                     "cycle_fine_s": fp.duration, "shorter": 1.0 - zp.duration / fp.duration,
                     "dense_check_max_ratio": worst, "zone_bound_excess_over_g_p": zex,
                     "segment_deviation_over_g_p": dev, "plan_zones_s": tz, "plan_fine_s": tf,
                     "zones": len(zp.zones),
                     "reduced": sum(z.reduced for z in zp.zones),
                     "stops": sum(z.kind == "stop" for z in zp.zones)})
    return rows


def random_program(n: int, seed: int = 2) -> str:
    rng = np.random.default_rng(seed)
    zones = ["z10", "z20", "z50", 0.03, 0.015]
    lines = ["moves:"]
    centre = np.array([0.55, 0.0, -0.02])
    p = np.array([0.5963, -0.1501, -0.0144])  # the start's tool point
    for k in range(n):
        q = centre + rng.uniform([-0.08, -0.15, -0.08], [0.05, 0.15, 0.08])
        r = rng.random()
        if r < 0.15:
            lines.append(f"  - ptp: {{xyz: {q.round(4).tolist()}}}")
        elif r < 0.4:  # an arc whose bulge is 15-40 % of its chord: it stays in the box
            lines.append(circ_line(p, q, rng, (0.15, 0.4)))
        else:
            lines.append(f"  - lin: {{xyz: {q.round(4).tolist()}}}")
        p = q
        if k < n - 1:
            lines.append(f"    blend: {zones[rng.integers(len(zones))]}")
    return HEAD + "\n".join(lines) + "\n"


def timed(fn):
    """``(result, CPU seconds, wall seconds)`` of ``fn()``."""
    c0, w0 = time.process_time(), time.perf_counter()
    out = fn()
    return out, time.process_time() - c0, time.perf_counter() - w0


def scaling() -> list[dict]:
    rows = []
    plan_program(parse_program(random_program(10)))  # warm-up
    for n in (50, 100, 200, 400):
        prog = parse_program(random_program(n))
        zp, tz, wz = timed(lambda: plan_program(prog))  # noqa: B023
        fp, tf, wf = timed(lambda: plan_program(fine(prog)))  # noqa: B023
        rows.append({"moves": n, "plan_zones_s": tz, "plan_fine_s": tf, "wall_zones_s": wz,
                     "wall_fine_s": wf,
                     "per_move_zones_ms": 1e3 * tz / n, "per_move_fine_ms": 1e3 * tf / n,
                     "cycle_zones_s": zp.duration, "cycle_fine_s": fp.duration,
                     "stops": sum(z.kind == "stop" for z in zp.zones)})
    return rows


def main() -> None:
    ex = examples()
    print("example cycles (same limits; zones vs every zone fine)")
    print(f"{'program':<18} {'zones [s]':>10} {'fine [s]':>9} {'shorter':>8} {'check max':>10} "
          f"{'zone/g_p':>9} {'dev/g_p':>8} {'reduced':>8}")
    for r in ex:
        print(f"{r['program']:<18} {r['cycle_zones_s']:>10.4f} {r['cycle_fine_s']:>9.4f} "
              f"{100 * r['shorter']:>7.1f}% {r['dense_check_max_ratio']:>10.6f} "
              f"{r['zone_bound_excess_over_g_p']:>9.3f} {r['segment_deviation_over_g_p']:>8.3f} "
              f"{r['reduced']:>4}/{r['zones']}")
    sc = scaling()
    print("\nrandom blended programs (PUMA 560): planning + timing, zones vs fine in the same run "
          "(CPU s; wall s in brackets)")
    print(f"{'moves':>6} {'zones [s]':>17} {'fine [s]':>16} {'zones/fine':>10} "
          f"{'ms/move zones':>14} {'ms/move fine':>13} {'stops':>6}")
    for r in sc:
        print(f"{r['moves']:>6} {r['plan_zones_s']:>8.3f} ({r['wall_zones_s']:>6.2f}) "
              f"{r['plan_fine_s']:>7.3f} ({r['wall_fine_s']:>6.2f}) "
              f"{r['plan_zones_s'] / r['plan_fine_s']:>10.2f} {r['per_move_zones_ms']:>14.2f} "
              f"{r['per_move_fine_ms']:>13.2f} {r['stops']:>6}")
    grow = sc[-1]["per_move_zones_ms"] / sc[0]["per_move_zones_ms"]
    print(f"per-move cost at 400 moves over that at 50: {grow:.2f} (1 = linear)")
    out = HERE / "results"
    out.mkdir(exist_ok=True)
    (out / "zones.json").write_text(json.dumps({"examples": ex, "scaling": sc}, indent=1))


if __name__ == "__main__":
    main()
