"""One case of a study: read the program with its overrides, plan, check, simulate; one row.

:func:`evaluate_case` never raises for a case that fails: a typed error (a bad value, an
unreachable target, an infeasible motion, a diverged simulation) is the row's ``error`` status
with the error's type and message, any other exception the ``crash`` status. It runs in the
worker processes (the pool's or Ray's), so it takes and returns plain picklable values.
"""

from __future__ import annotations

import copy
import functools
import time
import traceback
from pathlib import Path
from typing import Any

from armtraj.errors import ArmtrajError, InfeasibleError
from armtraj.study.spec import Case, apply_override, load_program_mapping, sim_options

__all__ = ["BINDING_RATIO", "Status", "evaluate_case"]

#: A limit is binding in a case when the dense check finds it used to at least this fraction.
BINDING_RATIO = 0.98


class Status:
    """The values of a row's ``status`` column."""

    OK = "ok"  # planned (checked, simulated) without error
    ERROR = "error"  # a typed error of armtraj: error_type and error_message say which
    CRASH = "crash"  # any other exception (a bug): error_message holds the traceback's end
    LOST = "lost"  # its worker died on every try

    ALL = (OK, ERROR, CRASH, LOST)


@functools.lru_cache(maxsize=64)
def _mapping(path: str, label: str) -> dict[str, Any]:
    return load_program_mapping(path, label)


def _program(case: Case) -> Any:
    from armtraj.program.reader import parse_program_mapping

    doc = copy.deepcopy(_mapping(case.program, case.program_label))
    for path, value in case.overrides:
        apply_override(doc, path, value)
    # The changed mapping goes through the program reader like any program: its errors are the
    # reader's own ProgramError, with the lines of the file where the file's values are used.
    shown = ", ".join(f"{k} = {v!r}" for k, v in case.overrides)
    source = f"{case.program_label} (case {case.index}: {shown})" if shown else case.program_label
    return parse_program_mapping(doc, source=source, base_dir=Path(case.program).parent)


def _check(plan: Any, row: dict[str, Any]) -> None:
    reports = plan.check()
    worst = None
    binding: dict[str, float] = {}
    for rep in reports:
        for e in rep.entries:
            if not e.limited:
                continue
            if worst is None or e.ratio > worst.ratio:
                worst = e
            if e.ratio >= BINDING_RATIO:
                name = e.name
                binding[name] = max(binding.get(name, 0.0), float(e.ratio))
    if worst is not None:
        row["worst_limit"] = worst.name
        row["worst_ratio"] = float(worst.ratio)
    row["binding_limits"] = sorted(binding, key=lambda k: -binding[k])
    bad = [rep for rep in reports if not rep.ok]
    if bad:
        w = max(bad[0].violations, key=lambda e: e.ratio)
        raise InfeasibleError(
            f"the dense check finds {w.name} at {w.ratio:.4g} times its limit "
            f"({w.value:.6g} vs {w.limit:.6g} {w.unit}, t = {w.t:.4g} s)",
            constraint=w.quantity, joint=w.joint,
        )


_TRACKING = (
    ("max_position_error_m", "max_position_error_m"),
    ("max_velocity_error_m_s", "max_velocity_error_m_s"),
    ("max_orientation_error_rad", "max_orientation_error_rad"),
    ("rms_position_error_m", "rms_position_error_m"),
    ("peak_torque_nm", "peak_torque_nm"),
)


def evaluate_case(case: Case) -> dict[str, Any]:
    """Plan (check, simulate) one case and return its row (see :mod:`armtraj.study.table`).

    Args:
        case: The case.

    Returns:
        The row: ``{column: value}`` of the study table's fixed columns, without the parameter
        columns (the runner adds them from the case).
    """
    from armtraj.program import plan_program

    t0 = time.perf_counter()
    row: dict[str, Any] = {"status": Status.OK, "error_type": "", "error_message": ""}
    if case.simulate is not None:
        row["controller"] = str(case.simulate.get("controller", ""))
    try:
        program = _program(case)
        row["robot"] = program.robot.name
        plan = plan_program(program)
        row["cycle_time_s"] = plan.duration
        row["moves"] = len(plan.moves)
        if case.check:
            _check(plan, row)
        if case.simulate is not None:
            from armtraj.program.simulate import simulate_plan

            result = simulate_plan(plan, sim_options(case.simulate, case.seed))
            m = result.metrics()
            for col, key in _TRACKING:
                row[col] = float(m[key])
            row["tracking_passed"] = bool(m["passed"])
    except ArmtrajError as exc:
        row.update(status=Status.ERROR, error_type=type(exc).__name__,
                   error_message=" ".join(exc.message.split()))
    except Exception as exc:  # noqa: BLE001 - a bug in a case is a row, not the end of the study
        tb = traceback.format_exception(type(exc), exc, exc.__traceback__, limit=-3)
        row.update(status=Status.CRASH, error_type=type(exc).__name__,
                   error_message=" | ".join(" ".join(t.split()) for t in tb)[-2000:])
    row["compute_time_s"] = time.perf_counter() - t0
    return row
