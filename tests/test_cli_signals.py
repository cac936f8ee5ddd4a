"""SIGTERM, SIGINT and SIGHUP during ``plan`` and ``simulate`` leave nothing behind.

Each run is signalled at a moment it is known to be in: ``plan`` while its temporary output
folder exists (the outputs are being written), ``simulate`` while it simulates (after planning,
before any output folder exists). The process must end with ``128 + signal``, one line on stderr
and no traceback, and leave neither the output folder nor a temporary one.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

#: Starts fresh armtraj processes: run after the in-process tests (tests/conftest.py).
pytestmark = pytest.mark.spawns

ROOT = Path(__file__).resolve().parents[1]

#: A program whose outputs take a few seconds to write: many short moves at a 1 ms period.
LONG = """\
name: long outputs
robot: puma560
limits:
  joint_velocity: [1.0, 1.0, 1.0, 2.0, 2.0, 2.0]
  joint_acceleration: [2.0, 2.0, 2.0, 4.0, 4.0, 4.0]
profile: quintic
period: 0.001
start: {joints_deg: [0, 45, -180, 0, 45, 0]}
moves:
"""
LONG += "".join(
    f"  - ptp: {{joints_deg: [{10 * (k % 2 + 1)}, 40, -170, 0, 50, 0]}}\n" for k in range(40)
)


def _start(args: list[str], cwd: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "armtraj", *args],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for(cond, proc: subprocess.Popen, timeout: float) -> bool:
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end:
        if cond():
            return True
        if proc.poll() is not None:
            return False
        time.sleep(0.01)
    return False


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name not in ("p.yaml",))


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT, signal.SIGHUP])
def test_signal_while_plan_writes_outputs(sig, tmp_path: Path):
    (tmp_path / "p.yaml").write_text(LONG)
    proc = _start(["plan", "p.yaml", "-o", "out"], tmp_path)

    def writing() -> bool:
        return any("armtraj-tmp" in p.name for p in tmp_path.iterdir())

    assert _wait_for(writing, proc, 120), proc.communicate()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + sig, (proc.returncode, err)
    assert "Traceback" not in err and len(err.splitlines()) == 1, err
    assert _leftovers(tmp_path) == []


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal_while_simulating(sig, tmp_path: Path):
    (tmp_path / "p.yaml").write_text((ROOT / "examples" / "paper_table1.yaml").read_text())
    proc = _start(["-vv", "simulate", "p.yaml", "--controller", "pid", "-o", "out"], tmp_path)
    assert proc.stderr is not None
    # -vv logs the stages: wait until the simulation has started.
    seen = []

    def simulating() -> bool:
        line = proc.stderr.readline()
        seen.append(line)
        return "simulat" in line.lower() and "armtraj.sim" in line

    assert _wait_for(simulating, proc, 120), "".join(seen)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + sig, (proc.returncode, err)
    assert "Traceback" not in err
    assert _leftovers(tmp_path) == []
