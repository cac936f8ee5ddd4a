"""Hostile inputs through the command line, each in its own process under a memory cap.

Every case must end with exit code 0 or 2 (never 1, never a kill), print at most one line on
stderr and no traceback, leave no temporary folder behind, never delete or change a file it did
not write, and stay within the address-space cap (``resource.setrlimit``): work too large for
the budget is refused up front with its estimate, not discovered by running out of memory.
"""

from __future__ import annotations

import hashlib
import os
import resource
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from armtraj import load_robot

#: Starts fresh armtraj processes: run after the in-process tests (tests/conftest.py).
pytestmark = pytest.mark.spawns

ROOT = Path(__file__).resolve().parents[1]
#: Address-space cap of every case, bytes (the compiled kernels and MuJoCo fit well under it).
MEMORY_CAP = 3 * 1024**3

LIMITS = """\
limits:
  joint_velocity: [1.0, 1.0, 1.0, 2.0, 2.0, 2.0]
  joint_acceleration: [2.0, 2.0, 2.0, 4.0, 4.0, 4.0]
"""
START = "start: {joints_deg: [0, 45, -180, 0, 45, 0]}\n"
P0 = load_robot("puma560").fk(np.radians([0.0, 45.0, -180.0, 0.0, 45.0, 0.0]))[:3, 3]
GOOD = f"name: good\nrobot: puma560\n{LIMITS}period: 0.01\n{START}moves:\n" \
       "  - ptp: {joints_deg: [10, 40, -170, 0, 50, 0]}\n"


def _cap() -> None:  # runs in the child before exec
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_CAP, MEMORY_CAP))


def _snapshot(folder: Path) -> dict[str, str]:
    """Every file below ``folder`` with a hash of its content (the user's files)."""
    out = {}
    for p in folder.rglob("*"):
        if p.is_file():
            out[str(p.relative_to(folder))] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def run_cli(args: list[str], cwd: Path, timeout: float = 240) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env.pop("COLUMNS", None)
    return subprocess.run(
        [sys.executable, "-m", "armtraj", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
        preexec_fn=_cap,
        env=env,
    )


@dataclass
class Case:
    """One hostile run: the files it starts from, its arguments, what it must answer."""

    name: str
    args: list[str]
    files: dict[str, str | bytes] = field(default_factory=dict)
    code: int = 2
    says: tuple[str, ...] = ()  # phrases the error line must contain (case-insensitive)
    out: str | None = None  # the output folder it should create (exit 0)


BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n"
    for p, c in zip("abcdefgh", "bcdefghi", strict=True)
)

CASES = [
    Case("no limits at all", ["plan", "p.yaml", "-o", "o"],
         {"p.yaml": f"robot: puma560\n{START}moves:\n"
                    "  - ptp: {joints_deg: [90, 45, -180, 0, 45, 0]}\n"},
         says=("limit", "joint 1")),
    Case("retimed nothing: ptp to the start", ["plan", "p.yaml", "-o", "o"],
         {"p.yaml": GOOD.replace("[10, 40, -170, 0, 50, 0]", "[0, 45, -180, 0, 45, 0]")},
         says=("nothing to move",)),
    Case("lin to the current pose", ["check", "p.yaml"],
         {"p.yaml": f"robot: puma560\n{LIMITS}{START}moves:\n"
                    f"  - lin: {{xyz: [{float(P0[0])!r}, {float(P0[1])!r}, {float(P0[2])!r}]}}\n"},
         says=("nothing to move",)),
    Case("period far too small", ["plan", "p.yaml", "-o", "o"],
         {"p.yaml": GOOD.replace("period: 0.01", "period: 1.0e-5").replace(
             "joint_velocity: [1.0, 1.0, 1.0, 2.0, 2.0, 2.0]",
             "joint_velocity: [1.0e-3, 1.0e-3, 1.0e-3, 1.0e-3, 1.0e-3, 1.0e-3]")},
         says=("period", "budget")),
    Case("speed of 1e-12", ["plan", "p.yaml", "-o", "o"],
         {"p.yaml": f"robot: puma560\n{LIMITS}{START}moves:\n"
                    "  - lin: {xyz: [0.5, -0.1, 0.0]}\n    speed: 1.0e-12\n"},
         says=("budget",)),
    Case("YAML bomb", ["check", "p.yaml"], {"p.yaml": BOMB}),
    Case("unsafe tag", ["check", "p.yaml"],
         {"p.yaml": "!!python/object/apply:os.system ['touch pwned']\n"}),
    Case("NaN limit", ["check", "p.yaml"],
         {"p.yaml": GOOD.replace("joint_velocity: [1.0,", "joint_velocity: [.nan,")},
         says=("joint 1",)),
    Case("binary program", ["check", "p.yaml"], {"p.yaml": b"\x89PNG\r\n\x1a\n\x00\xff\xfe"},
         says=("utf-8",)),
    Case("empty program", ["check", "p.yaml"], {"p.yaml": ""}),
    Case("program is a folder", ["check", "d"], {"d/x.txt": "x"}),
    Case("no such program", ["check", "missing.yaml"]),
    Case("huge joint value", ["check", "p.yaml"],
         {"p.yaml": GOOD.replace("[10, 40, -170, 0, 50, 0]", "[1e308, 40, -170, 0, 50, 0]")}),
    Case("deep nesting", ["check", "p.yaml"], {"p.yaml": "[" * 5000 + "]" * 5000 + "\n"}),
    Case("output is a file", ["plan", "p.yaml", "-o", "f.txt"],
         {"p.yaml": GOOD, "f.txt": "mine"}, says=("not a folder",)),
    Case("output is the program's folder", ["plan", "p.yaml", "-o", "."],
         {"p.yaml": GOOD, "notes.txt": "mine"}, says=("holds p.yaml",)),
    Case("output holds a user's files", ["plan", "p.yaml", "-o", "data"],
         {"p.yaml": GOOD, "data/measurements.csv": "1,2,3\n"}, says=("--force",)),
    Case("--force adds beside a user's files",
         ["plan", "p.yaml", "-o", "data", "--force", "--no-plots"],
         {"p.yaml": GOOD, "data/measurements.csv": "1,2,3\n"}, code=0, out="data"),
    Case("--force never overwrites a user's file",
         ["plan", "p.yaml", "-o", "data", "--force", "--no-plots"],
         {"p.yaml": GOOD, "data/summary.json": "{}"}, says=("not written by armtraj",)),
    Case("unknown output kind", ["plan", "p.yaml", "-o", "o", "--outputs", "csv,pdf"],
         {"p.yaml": GOOD}, says=("pdf",)),
    Case("bad budget", ["check", "p.yaml", "--memory-budget", "-1"], {"p.yaml": GOOD}),
    Case("a good plan", ["plan", "p.yaml", "-o", "o", "--no-plots"], {"p.yaml": GOOD},
         code=0, out="o"),
    Case("unknown controller", ["simulate", "p.yaml", "--controller", "magic", "-o", "o"],
         {"p.yaml": GOOD}, says=("magic",)),
]


@pytest.mark.slow
@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_hostile_input(case: Case, tmp_path: Path) -> None:
    for rel, content in case.files.items():
        p = tmp_path / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)
    before = _snapshot(tmp_path)
    r = run_cli(case.args, tmp_path)
    assert r.returncode == case.code, (case.name, r.returncode, r.stderr)
    assert "Traceback" not in r.stderr and "internal error" not in r.stderr, r.stderr
    lines = r.stderr.splitlines()
    if case.code == 2:
        assert len(lines) == 1 and lines[0].startswith("error: "), r.stderr
        assert "out of memory" not in r.stderr  # refused by estimate, not by running out
        for phrase in case.says:
            assert phrase.lower() in lines[0].lower(), (phrase, lines[0])
    else:
        assert lines == [], r.stderr
    after = _snapshot(tmp_path)
    for rel, digest in before.items():  # nothing of the user's is gone or changed
        assert after.get(rel) == digest, f"{rel} was removed or changed"
    new = {Path(rel).parts[0] for rel in set(after) - set(before)}
    allowed = {case.out} if case.out else set()
    if case.out and Path(case.out).parts[0] in {Path(r).parts[0] for r in before}:
        allowed = {Path(case.out).parts[0]}
    assert new <= allowed, f"left behind: {sorted(new - allowed)}"
    leftovers = [p for p in tmp_path.rglob("*") if "armtraj-tmp" in p.name
                 or "armtraj-old" in p.name]
    assert leftovers == []
    assert not (tmp_path / "pwned").exists() and not (tmp_path / "MUJOCO_LOG.TXT").exists()


@pytest.mark.slow
def test_a_second_run_replaces_its_own_output_and_keeps_a_user_file_it_finds(tmp_path: Path):
    (tmp_path / "p.yaml").write_text(GOOD)
    assert run_cli(["plan", "p.yaml", "-o", "o", "--no-plots"], tmp_path).returncode == 0
    first = (tmp_path / "o" / "summary.json").read_text()
    r = run_cli(["plan", "p.yaml", "-o", "o", "--no-plots", "--no-report"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert not (tmp_path / "o" / "report.html").exists()  # an output of ours, no longer made
    assert (tmp_path / "o" / "summary.json").read_text() != "" and first
    (tmp_path / "o" / "my_notes.txt").write_text("mine")
    r = run_cli(["plan", "p.yaml", "-o", "o", "--no-plots"], tmp_path)
    assert r.returncode == 2 and "my_notes.txt" in r.stderr
    r = run_cli(["plan", "p.yaml", "-o", "o", "--force", "--no-plots"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "o" / "my_notes.txt").read_text() == "mine"
    assert (tmp_path / "o" / "report.html").exists()
