"""Study throughput: a 2,000-case study of the paper's program (random tool speed and
acceleration limits and payloads, planned and densely checked), in one process, on the local
pool, and on a local Ray instance of 2 CPUs.

Targets (issue 14): the pool at >= 1.8x the single-process throughput on 2 cores, Ray at >= 1.6x
with the same rows as the pool. All three run the same case function
(:func:`armtraj.study.evaluate_case`) through the same backend API
(:func:`armtraj.study.run_tasks`); the single process runs it in a loop, warm (its kernels
loaded); the pool's workers fork from that warm process; Ray's workers are warmed by a 40-case
run first (Ray's start-up and that warm-up are reported apart). Overhead per case: the backend's
wall time times its CPUs, over the cases, less the single process's time per case.

The machine is shared and the kernel shares the CPUs between sessions (autogroup): while
another session is busy, this one's processes get a fraction of the cores together, so a pool of
two workers cannot run faster than one process (and Ray, whose workers run in sessions of their
own, escapes that). The cases are therefore run in rounds (single, pool, Ray on the same slice
of cases, in a rotating order) and the speed-ups are reported per round (median, best) as well
as over the whole run, with the load average of each round.

Run: ``.venv/bin/python benchmarks/bench_study.py [--cases 2000] [--rounds 5] [--jobs 2]
[--no-ray]``; writes ``benchmarks/results/study.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
PAPER = HERE.parent / "examples" / "paper_table1.yaml"


def _study_text(cases: int) -> str:
    return (
        f"name: bench_study\nprograms: [{PAPER}]\nseed: 14\ndraws: {cases}\nvary:\n"
        "  limits.tool_speed: {uniform: [0.1, 0.3]}\n"
        "  limits.tool_acceleration: {uniform: [0.15, 0.5]}\n"
        "  payload.mass: {uniform: [0.0, 5.0]}\n"
        "  payload.com: {uniform: [[-0.02, -0.02, 0.0], [0.02, 0.02, 0.1]]}\n"
    )


def _strip(row: dict) -> dict:
    return {k: v for k, v in row.items() if k != "compute_time_s"}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--no-ray", action="store_true")
    args = ap.parse_args(argv)

    from armtraj.study import PoolBackend, RayBackend, evaluate_case, parse_study, run_tasks

    study = parse_study(_study_text(args.cases), source="bench_study")
    evaluate_case(study.case(0))  # load the kernels here (the pool's workers fork from here)
    res: dict[str, object] = {"cases": args.cases, "rounds": args.rounds, "jobs": args.jobs}
    ray = None
    if not args.no_ray:
        import ray

        t0 = time.perf_counter()
        ray.init(num_cpus=args.jobs, include_dashboard=False, log_to_driver=False,
                 configure_logging=False)
        res["ray_start_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        warm = parse_study(_study_text(40), source="bench_study_warmup")
        run_tasks(evaluate_case, ((i, warm.case(i)) for i in range(40)), RayBackend(),
                  lambda o: None)
        res["ray_warmup_s"] = time.perf_counter() - t0

    def single(idx: range) -> dict[int, dict]:
        return {i: evaluate_case(study.case(i)) for i in idx}

    def on(backend):
        def run(idx: range) -> dict[int, dict]:
            rows: dict[int, dict] = {}
            run_tasks(evaluate_case, ((i, study.case(i)) for i in idx), backend,
                      lambda o: rows.__setitem__(o.index, o.value))
            return rows
        return run

    runners = {"single": single, "pool": on(PoolBackend(args.jobs))}
    if ray is not None:
        runners["ray"] = on(RayBackend())
    names = list(runners)
    times = {n: 0.0 for n in names}
    rows: dict[str, dict[int, dict]] = {n: {} for n in names}
    per_round: list[dict[str, float]] = []
    bounds = [args.cases * k // args.rounds for k in range(args.rounds + 1)]
    for k in range(args.rounds):
        idx = range(bounds[k], bounds[k + 1])
        r: dict[str, float] = {"load": os.getloadavg()[0]}
        for name in names[k % len(names):] + names[: k % len(names)]:
            t0 = time.perf_counter()
            rows[name].update(runners[name](idx))
            r[name] = time.perf_counter() - t0
            times[name] += r[name]
        per_round.append(r)
        print(f"round {k + 1}: {len(idx)} cases, load {r['load']:.2f}: "
              + ", ".join(f"{n} {r[n]:.2f} s" for n in names), flush=True)
    n = args.cases
    per_case = times["single"] / n
    ok = sum(row["status"] == "ok" for row in rows["single"].values())
    print(f"study: {n} cases of the paper's program (planned + dense check), {ok} ok, "
          f"{args.rounds} rounds on {os.cpu_count()} cores")
    print(f"single process      {times['single']:7.2f} s  {n / times['single']:7.1f} cases/s  "
          f"({1e3 * per_case:.2f} ms per case)")
    res.update(ok=ok, single_s=times["single"], single_cases_per_s=n / times["single"],
               per_round=per_round)
    passed = True
    for name, target in (("pool", 1.8), ("ray", 1.6)):
        if name not in times:
            continue
        speed = times["single"] / times[name]
        rounds = [r["single"] / r[name] for r in per_round]
        med, best = statistics.median(rounds), max(rounds)
        over = times[name] * args.jobs / n - per_case
        same = {i: _strip(v) for i, v in rows[name].items()} == {
            i: _strip(v) for i, v in rows["single"].items()}
        what = f"{args.jobs} workers" if name == "pool" else f"{args.jobs} CPUs"
        print(f"{name}, {what:10s}  {times[name]:7.2f} s  {n / times[name]:7.1f} cases/s  "
              f"{speed:.2f}x single over the run, {med:.2f}x median round, {best:.2f}x best "
              f"(target >= {target}x); overhead {1e3 * over:+.2f} ms per case; rows equal to "
              f"the single process's: {same}")
        res.update({f"{name}_s": times[name], f"{name}_speedup": speed,
                    f"{name}_speedup_median_round": med, f"{name}_speedup_best_round": best,
                    f"{name}_overhead_ms_per_case": 1e3 * over, f"{name}_same_rows": same})
        passed = passed and same and med >= target
    if ray is not None:
        ray.shutdown()
        print(f"ray start-up {res['ray_start_s']:.1f} s, warm-up (40 cases) "
              f"{res['ray_warmup_s']:.1f} s (not in the figures above)")
    rate = n / times["single"]
    print(f"per core: {rate:.1f} cases/s; 1,000,000 cases = 1e6 / ({rate:.1f} x N) s "
          f"= {1e6 / rate / 3600:.1f} h / N cores (e.g. {1e6 / rate / 3600 / 64:.2f} h on 64)")
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "study.json").write_text(json.dumps(res, indent=2) + "\n")
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
