"""Jerk-limited S-curve PTP vs Ruckig, side by side in the same run.

Problems: seeded random rest-to-rest 6-joint moves (distances up to 3 rad, per-joint limits
v 0.5..5 rad/s, a 1..20 rad/s², j 10..500 rad/s³).

Reported (medians of repeated blocks after warm-up calls, so steady state as ``timeit``):

* one move from Python: ``SynchronizedScurvePTP(q0, q1, v, a, j).duration`` (validation,
  planning of all six joints, time synchronisation) against Ruckig's Python binding,
  ``Ruckig(6).calculate(inp, traj)`` plus ``traj.duration`` with the input set beforehand
  (only the calculation timed, the most favourable reading for Ruckig), both with
  ``Synchronization.Time``, and the same with phase synchronisation;
* batched: ``scurve_ptp_durations`` over M = 10,000 moves, per move.

Targets: one move <= 20 µs, batched <= 2 µs per move. The machine is shared: compare the ratio.

Run: ``.venv/bin/python benchmarks/bench_scurve.py``.
"""

from __future__ import annotations

import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import ruckig

from armtraj.timing.scurve import SynchronizedScurvePTP, scurve_ptp_durations

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from test_scurve import ruckig_input  # noqa: E402  (the tests' Ruckig input, one definition)

DOF = 6
N_MOVES = 200  # distinct moves cycled through in the per-call timing
M_BATCH = 10_000


def moves(rng: np.random.Generator, n: int) -> list[tuple[np.ndarray, ...]]:
    out = []
    for _ in range(n):
        q0 = rng.uniform(-2.0, 2.0, DOF)
        q1 = q0 + rng.uniform(-3.0, 3.0, DOF)
        v = rng.uniform(0.5, 5.0, DOF)
        a = rng.uniform(1.0, 20.0, DOF)
        j = rng.uniform(10.0, 500.0, DOF)
        out.append((q0, q1, v, a, j))
    return out


def per_call_us(fn: Callable[[int], object], n: int, blocks: int = 15) -> float:
    """Median over ``blocks`` of the mean time of ``n`` calls ``fn(i)``, µs."""
    for i in range(n):  # warm-up
        fn(i)
    times = []
    for _ in range(blocks):
        t0 = time.perf_counter()
        for i in range(n):
            fn(i)
        times.append((time.perf_counter() - t0) / n)
    return 1e6 * statistics.median(times)


def main() -> None:
    rng = np.random.default_rng(2026)
    cases = moves(rng, N_MOVES)

    otg = ruckig.Ruckig(DOF)
    traj = ruckig.Trajectory(DOF)
    inputs = {}
    for sync in (ruckig.Synchronization.Time, ruckig.Synchronization.Phase):
        inputs[sync] = [ruckig_input(*case, sync) for case in cases]

    def ours(i: int, phase: bool = False) -> float:
        return SynchronizedScurvePTP(*cases[i], phase_sync=phase).duration

    def theirs(i: int, sync: ruckig.Synchronization = ruckig.Synchronization.Time) -> float:
        otg.calculate(inputs[sync][i], traj)
        return traj.duration

    # the same durations (time synchronisation) before timing anything
    for i in range(N_MOVES):
        d = abs(ours(i) - theirs(i))
        if d > 1e-6:
            raise SystemExit(f"duration mismatch on move {i}: {d:.3g} s")

    rows = []
    for label, f_ours, f_theirs in (
        ("time sync, one move", lambda i: ours(i), lambda i: theirs(i)),
        ("phase sync, one move", lambda i: ours(i, True),
         lambda i: theirs(i, ruckig.Synchronization.Phase)),
    ):
        # alternate the two in blocks so that both see the same machine load
        t_o, t_r = [], []
        for _ in range(5):
            t_o.append(per_call_us(f_ours, N_MOVES, blocks=5))
            t_r.append(per_call_us(f_theirs, N_MOVES, blocks=5))
        to, tr = statistics.median(t_o), statistics.median(t_r)
        rows.append((label, to, tr))

    q0s = rng.uniform(-2.0, 2.0, (M_BATCH, DOF))
    q1s = q0s + rng.uniform(-3.0, 3.0, (M_BATCH, DOF))
    v = rng.uniform(0.5, 5.0, DOF)
    a = rng.uniform(1.0, 20.0, DOF)
    j = rng.uniform(10.0, 500.0, DOF)
    scurve_ptp_durations(q0s, q1s, v, a, j)
    batch = []
    for _ in range(15):
        t0 = time.perf_counter()
        scurve_ptp_durations(q0s, q1s, v, a, j)
        batch.append((time.perf_counter() - t0) / M_BATCH)
    batch_us = 1e6 * statistics.median(batch)
    # Ruckig has no batched call: its per-move loop from Python over the same moves
    loop_inp = ruckig.InputParameter(DOF)
    loop_inp.max_velocity, loop_inp.max_acceleration, loop_inp.max_jerk = list(v), list(a), list(j)
    n_loop = 2000
    t0 = time.perf_counter()
    for i in range(n_loop):
        loop_inp.current_position = list(q0s[i])
        loop_inp.target_position = list(q1s[i])
        otg.calculate(loop_inp, traj)
    loop_us = 1e6 * (time.perf_counter() - t0) / n_loop

    print(f"ruckig {getattr(ruckig, '__version__', '(version not exposed)')}, {DOF} joints, "
          f"{N_MOVES} random moves cycled\n")
    print("| | ours | Ruckig | ratio ours / Ruckig |")
    print("| --- | --- | --- | --- |")
    for label, to, tr in rows:
        print(f"| {label} (construct + duration) | {to:.2f} µs | {tr:.2f} µs | {to / tr:.2f}x |")
    print(f"| batched durations, M = {M_BATCH:,} (per move) | {batch_us:.3f} µs | "
          f"{loop_us:.2f} µs (Python loop: set input + calculate) | {batch_us / loop_us:.3f}x |")
    print()
    print(f"targets: one move <= 20 µs ({'met' if rows[0][1] <= 20 else 'MISSED'}), "
          f"batched <= 2 µs per move ({'met' if batch_us <= 2 else 'MISSED'})")


if __name__ == "__main__":
    main()
