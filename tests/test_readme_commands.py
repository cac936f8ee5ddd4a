"""The README's command-line examples run as printed and give the README's numbers.

The commands are read from the README's command block (every line starting with ``armtraj``),
run through :func:`armtraj.cli.main` with their output folders moved under a temporary folder,
and the figures the README prints next to them (the paper's durations, the tracking table's
adaptive row that the ``simulate`` command reproduces) are read from the README's own tables, so
text and results cannot drift apart.
"""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest

from armtraj.cli import main

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _commands() -> list[list[str]]:
    block = re.search(r"Command line[^\n]*\n\n```\n(.*?)```", README, re.S)
    assert block, "README has no command block"
    text = block.group(1).replace("\\\n", " ")
    cmds = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line.startswith("armtraj "):
            cmds.append(shlex.split(line)[1:])
    return cmds


def _row(first_cell: str) -> list[float]:
    """The numbers of the README table row whose first cell starts with ``first_cell``."""
    for line in README.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0].startswith(first_cell):
            return [float(m) for c in cells[1:] for m in re.findall(r"\d+\.\d+", c)]
    raise AssertionError(f"no README row {first_cell!r}")


def _run(argv: list[str], tmp_path: Path) -> Path | None:
    argv = list(argv)
    out = None
    if "-o" in argv:
        i = argv.index("-o") + 1
        out = tmp_path / argv[i]
        argv[i] = str(out)
    argv = [str(ROOT / a) if a.startswith("examples/") else a for a in argv]
    assert main(argv) == 0, argv
    return out


COMMANDS = _commands()


def test_the_readme_has_the_commands_it_documents():
    assert {c[0] for c in COMMANDS} >= {"plan", "check", "simulate", "reproduce", "robots"}


#: The reproduce command reads the session's one run of it (tests/conftest.py), on its worker.
_SHARED = pytest.mark.xdist_group("paper_reproduced")


@pytest.mark.slow
@pytest.mark.parametrize("argv", [pytest.param(c, id=c[0], marks=[_SHARED] * (c[0] == "reproduce"))
                                  for c in COMMANDS])
def test_readme_command_gives_the_readme_numbers(argv, tmp_path, capsys, request):
    if argv[0] == "reproduce":
        # The session's run of `armtraj reproduce -o DIR` through the same main() is this
        # command (only its output folder is elsewhere, as for every command here).
        assert len(argv) == 3 and argv[1] == "-o", argv
        shared = request.getfixturevalue("paper_reproduced")
        out, printed = shared.out, shared.printed
        assert printed.startswith("paper Table 1: time-optimal ")
    else:
        out = _run(argv, tmp_path)
        printed = capsys.readouterr().out
    if argv[0] == "simulate":
        assert "--controller" in argv
        controller = argv[argv.index("--controller") + 1]
        assert controller == "adaptive"
        pos_mm, vel = _row("adaptive")[:2]
        m = json.loads((out / "tracking.json").read_text())["controllers"][controller]
        assert round(m["max_position_error_mm"], 3) == pytest.approx(pos_mm, abs=1e-3)
        assert round(m["max_velocity_error_m_s"], 4) == pytest.approx(vel, abs=1e-4)
        assert m["passed"] and printed.startswith("PASS")
    elif argv[0] == "reproduce":
        opt, trap = _row("duration")[:2]
        s = json.loads((out / "summary.json").read_text())
        assert round(s["optimal"]["duration_s"], 3) == opt
        assert round(s["trapezoid"]["duration_s"], 3) == trap
        shown = {row.split("|")[1].strip().split(" (")[0].split(" ")[0].lower()
                 for row in README.split("| controller |", 1)[1].split("\n\n", 1)[0]
                 .splitlines()[2:]}
        tracking = json.loads((out / "tracking.json").read_text())["controllers"]
        assert len(tracking) == len(shown) == 5
    elif argv[0] == "check":
        assert "OK" in printed
    elif argv[0] == "plan":
        assert (out / "summary.json").exists() and (out / "report.html").exists()
