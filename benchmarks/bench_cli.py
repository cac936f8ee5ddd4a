"""The command line at the user's scale: wall time and peak memory of whole runs.

Each run is a fresh process (``python -m armtraj ...``), as a user starts it, timed from start
to exit; its peak resident memory comes from ``os.wait4``. Compiled kernels are in the on-disk
cache (one untimed warm-up run first). Measured:

* ``armtraj --help`` (target <= 0.5 s);
* ``armtraj check examples/paper_table1.yaml`` (target <= 2 s);
* ``armtraj plan examples/paper_table1.yaml -o DIR`` with every output (target <= 4 s);
* a generated program of 1,000 and 10,000 moves (PTP and LIN on the PUMA 560, time-optimal,
  10 ms period) planned with every output (targets <= 60 s and <= 5 min; memory growing at most
  linearly), and 100 moves for the trend.

The peer measured in the same run is the bare interpreter start with NumPy imported
(``python -c "import numpy"``): every figure is also given as a multiple of it.

Run: ``.venv/bin/python benchmarks/bench_cli.py [--quick]`` (``--quick``: up to 1,000 moves).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "paper_table1.yaml"

HEADER = """\
name: long program {n}
robot: puma560
limits:
  joint_velocity: [1.0, 1.0, 1.0, 2.0, 2.0, 2.0]
  joint_acceleration: [2.0, 2.0, 2.0, 4.0, 4.0, 4.0]
  tool_speed: 0.5
profile: optimal
period: 0.01
start: {{joints_deg: [0, 45, -180, 0, 45, 0]}}
moves:
"""
CYCLE = (
    "  - ptp: {joints_deg: [10, 40, -170, 0, 50, 0]}\n",
    "  - lin: {xyz: [0.5, -0.05, 0.0]}\n",
    "  - lin: {xyz: [0.55, -0.1, 0.05]}\n",
    "  - ptp: {joints_deg: [0, 45, -180, 0, 45, 0]}\n",
)


def long_program(n: int) -> str:
    """A program of ``n`` moves cycling through two PTP and two LIN moves."""
    return HEADER.format(n=n) + "".join(CYCLE[k % len(CYCLE)] for k in range(n))


def run(args: list[str], cwd: Path) -> tuple[float, float, int]:
    """Wall time (s), peak RSS (MiB) and exit code of one process."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(args, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode:
        err = proc.stderr.read().decode() if proc.stderr else ""
        raise SystemExit(f"{' '.join(args)} failed ({proc.returncode}): {err}")
    return wall, usage.ru_maxrss / 1024.0, proc.returncode


def median_run(args: list[str], cwd: Path, repeat: int) -> tuple[float, float]:
    runs = [run(args, cwd) for _ in range(repeat)]
    return statistics.median(r[0] for r in runs), max(r[1] for r in runs)


def main() -> int:
    quick = "--quick" in sys.argv
    py = sys.executable
    armtraj = [py, "-m", "armtraj"]
    rows: list[tuple[str, float, float, str]] = []
    with tempfile.TemporaryDirectory() as tmp_s:
        tmp = Path(tmp_s)
        run([*armtraj, "plan", str(EXAMPLE), "-o", str(tmp / "warm")], tmp)  # warm the caches
        peer, _ = median_run([py, "-c", "import numpy"], tmp, 5)
        for label, args, target in (
            ("armtraj --help", [*armtraj, "--help"], "<= 0.5 s"),
            ("check paper_table1", [*armtraj, "check", str(EXAMPLE)], "<= 2 s"),
            ("plan paper_table1, every output", [*armtraj, "plan", str(EXAMPLE), "-o",
                                                 str(tmp / "p")], "<= 4 s"),
        ):
            wall, rss = median_run(args, tmp, 3)
            rows.append((label, wall, rss, target))
        sizes = (100, 1000) if quick else (100, 1000, 10000)
        for n in sizes:
            prog = tmp / f"long{n}.yaml"
            prog.write_text(long_program(n))
            target = {1000: "<= 60 s", 10000: "<= 300 s"}.get(n, "")
            wall, rss = median_run([*armtraj, "plan", str(prog), "-o", str(tmp / f"o{n}")], tmp, 1)
            size = sum(f.stat().st_size for f in (tmp / f"o{n}").rglob("*") if f.is_file())
            rows.append((f"plan {n} moves, every output ({size / 2**20:.1f} MiB)", wall, rss,
                         target))
    print(f"peer: python -c 'import numpy' {peer:.3f} s\n")
    print("| run | wall (s) | / peer | peak RSS (MiB) | target |")
    print("| --- | --- | --- | --- | --- |")
    for label, wall, rss, target in rows:
        print(f"| {label} | {wall:.2f} | {wall / peer:.1f} | {rss:.0f} | {target} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
