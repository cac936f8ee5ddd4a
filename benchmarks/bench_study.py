"""Study throughput: a 2,000-case study of the paper's program (random tool speed and
acceleration limits and payloads, planned and densely checked), in one process, on the local
pool, and on a local Ray instance of 2 CPUs.

Targets (issue 14): the pool at >= 1.8x the single-process throughput on 2 cores, Ray at >= 1.6x
with the same rows as the pool. The single process runs the same case function
(:func:`armtraj.study.evaluate_case`) in a loop, warm (its kernels loaded); the pool's workers
fork from that warm process; Ray's workers are warmed by a 40-case run first (Ray's start-up
and the warm-up are reported apart). Overhead per case: the backend's wall time times its CPUs,
over the cases, less the single process's time per case.

Run: ``.venv/bin/python benchmarks/bench_study.py [--cases 2000] [--jobs 2] [--no-ray]``;
writes ``benchmarks/results/study.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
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


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=2000)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--no-ray", action="store_true")
    args = ap.parse_args(argv)

    from armtraj.study import PoolBackend, RayBackend, evaluate_case, parse_study, run_study
    from armtraj.study.table import TIMING_COLUMNS

    study = parse_study(_study_text(args.cases), source="bench_study")
    evaluate_case(study.case(0))  # load the kernels here (the pool's workers fork from here)

    t0 = time.perf_counter()
    single_rows = [evaluate_case(c) for c in study.cases()]
    single = time.perf_counter() - t0
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    per_case = single / args.cases
    ok = sum(r["status"] == "ok" for r in single_rows)
    res: dict[str, object] = {"cases": args.cases, "ok": ok, "single_s": single, "load": load,
                              "single_cases_per_s": args.cases / single}
    print(f"study: {args.cases} cases of the paper's program (planned + dense check), {ok} ok; "
          f"load average {load:.2f} on {os.cpu_count()} cores")
    print(f"single process      {single:7.2f} s  {args.cases / single:7.1f} cases/s  "
          f"({1e3 * per_case:.2f} ms per case)")

    def busy(t) -> float:
        """Mean wall time of a case inside its worker, ms (above the single process's: the
        workers were slowed by each other or by other load, not by the dispatch)."""
        v = t.column("compute_time_s").to_pylist()
        return 1e3 * sum(v) / len(v)

    def drop(t):
        return t.drop_columns(list(TIMING_COLUMNS)).to_pylist()

    with tempfile.TemporaryDirectory() as tmp:
        pool = run_study(study, Path(tmp) / "pool", backend=PoolBackend(args.jobs),
                         progress=False, report=False)
        pool_over = pool.elapsed * args.jobs / args.cases - per_case
        res.update(pool_s=pool.elapsed, pool_jobs=args.jobs, pool_speedup=single / pool.elapsed,
                   pool_overhead_ms_per_case=1e3 * pool_over)
        print(f"pool, {args.jobs} workers     {pool.elapsed:7.2f} s  {pool.throughput:7.1f} "
              f"cases/s  {single / pool.elapsed:.2f}x single (target >= 1.8x), overhead "
              f"{1e3 * pool_over:+.2f} ms per case; a case took {busy(pool.table):.2f} ms in "
              "its worker")
        ok_all = single / pool.elapsed >= 1.8
        if not args.no_ray:
            import ray

            t0 = time.perf_counter()
            ray.init(num_cpus=args.jobs, include_dashboard=False, log_to_driver=False,
                     configure_logging=False)
            start = time.perf_counter() - t0
            warm = parse_study(_study_text(40), source="bench_study_warmup")
            t0 = time.perf_counter()
            run_study(warm, Path(tmp) / "warm", backend=RayBackend(), progress=False,
                      report=False)
            warm_s = time.perf_counter() - t0
            on_ray = run_study(study, Path(tmp) / "ray", backend=RayBackend(), progress=False,
                               report=False)
            ray.shutdown()
            same = drop(on_ray.table) == drop(pool.table)
            ray_over = on_ray.elapsed * args.jobs / args.cases - per_case
            res.update(ray_start_s=start, ray_warmup_s=warm_s, ray_s=on_ray.elapsed,
                       ray_speedup=single / on_ray.elapsed, ray_same_rows=same,
                       ray_overhead_ms_per_case=1e3 * ray_over)
            print(f"ray, {args.jobs} CPUs          {on_ray.elapsed:7.2f} s  "
                  f"{on_ray.throughput:7.1f} cases/s  {single / on_ray.elapsed:.2f}x single "
                  f"(target >= 1.6x), overhead {1e3 * ray_over:+.2f} ms per case; same rows as "
                  f"the pool: {same}; start-up {start:.1f} s, warm-up (40 cases) {warm_s:.1f} s; "
                  f"a case took {busy(on_ray.table):.2f} ms in its worker")
            ok_all = ok_all and same and single / on_ray.elapsed >= 1.6
    rate = args.cases / single
    print(f"per core: {rate:.1f} cases/s; 1,000,000 cases = 1e6 / ({rate:.1f} x N) s "
          f"= {1e6 / rate / 3600:.1f} h / N cores (e.g. {1e6 / rate / 3600 / 64:.2f} h on 64)")
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "study.json").write_text(json.dumps(res, indent=2) + "\n")
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
