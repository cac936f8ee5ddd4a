"""The ``armtraj`` command line: a thin adapter over the library.

It parses options, calls the library, writes the results through :mod:`armtraj.report` into a
temporary folder that is renamed into place, and maps errors to exit codes:

* 0: success;
* 2: a user error (a bad program or option, an unreachable target, an infeasible motion, a file
  that cannot be read or written): one line ``error: ...`` on stderr, no traceback;
* 1: an internal fault (a bug): one line ``internal error: ...`` (``--debug`` shows the
  traceback).

Logging is configured here and nowhere else; the library only has a ``NullHandler``.
"""

from __future__ import annotations

import argparse
import logging
import math
import os
import sys
import time
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn, TextIO

from armtraj.errors import ArmtrajError, InfeasibleError

__all__ = ["main"]

log = logging.getLogger("armtraj.cli")


class UsageError(Exception):
    """A bad command line (exit code 2)."""


class _Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` that raises :class:`UsageError` instead of printing usage."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{self.prog}: {message}")


# ---------------------------------------------------------------------------- progress
class ProgressBar:
    """A one-line progress bar on a terminal, shown once the work has taken about a second.

    Args:
        stream: Where to draw (stderr).
        enabled: Draw at all (only when ``stream`` is a terminal).
        delay: Seconds of work before the bar appears.
    """

    def __init__(self, stream: TextIO, *, enabled: bool, delay: float = 1.0) -> None:
        self.stream = stream
        self.enabled = enabled
        self.delay = delay
        self.t0 = time.monotonic()
        self.shown = False

    def __call__(self, fraction: float, label: str = "") -> None:
        if not self.enabled or time.monotonic() - self.t0 < self.delay:
            return
        f = min(max(float(fraction), 0.0), 1.0) if math.isfinite(fraction) else 0.0
        width = 28
        filled = int(round(f * width))
        text = f"\r[{'#' * filled}{'.' * (width - filled)}] {100 * f:5.1f}% {label[:60]:<60}"
        self.stream.write(text)
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        """Erase the bar."""
        if self.shown:
            self.stream.write("\r" + " " * 100 + "\r")
            self.stream.flush()
            self.shown = False


def _bar() -> ProgressBar:
    return ProgressBar(sys.stderr, enabled=sys.stderr.isatty())


# ---------------------------------------------------------------------------- commands
def _plan(program_path: str, bar: ProgressBar) -> tuple[Any, list[Any]]:
    """Read, plan and densely check a program; raise InfeasibleError on a violated limit."""
    from armtraj.program import plan_program, read_program

    program = read_program(program_path)
    plan = plan_program(program, progress=lambda f, m: bar(0.8 * f, m))
    bar(0.85, "dense check")
    checks = plan.check()
    for pm, rep in zip(plan.moves, checks, strict=True):
        if not rep.ok:
            worst = max(rep.violations, key=lambda e: e.ratio)
            where = "" if worst.joint is None else f" of joint {worst.joint}"
            raise InfeasibleError(
                f"{pm.move.label}: the dense check finds {worst.quantity}{where} at "
                f"{worst.ratio:.4g} times its limit ({worst.value:.6g} vs {worst.limit:.6g} "
                f"{worst.unit}, t = {worst.t:.4g} s); lower the move's speed or change its profile",
                constraint=worst.quantity,
                joint=worst.joint,
                move=pm.move.index,
            )
    return plan, checks


def cmd_plan(args: argparse.Namespace) -> int:
    """``armtraj plan PROGRAM -o DIR``."""
    from armtraj.report.output_dir import atomic_output_dir
    from armtraj.report.plan_report import write_plan_outputs

    bar = _bar()
    try:
        plan, checks = _plan(args.program, bar)
        bar(0.9, "writing outputs")
        with atomic_output_dir(args.output) as tmp:
            write_plan_outputs(plan, checks, tmp)
    finally:
        bar.close()
    print(
        f"planned {len(plan.moves)} moves of {plan.program.name}: {plan.duration:.6g} s "
        f"(computed in {plan.compute_time:.3g} s) -> {args.output}"
    )
    return 0


def cmd_check(args: argparse.Namespace) -> int:
    """``armtraj check PROGRAM``: validate, plan and check; write nothing."""
    bar = _bar()
    try:
        plan, checks = _plan(args.program, bar)
    finally:
        bar.close()
    print(f"{plan.program.source}: OK, {len(plan.moves)} moves, {plan.duration:.6g} s")
    for pm, rep in zip(plan.moves, checks, strict=True):
        worst = rep.worst
        peak = (
            f"peak {worst.name} at {worst.ratio:.3f} of its limit"
            if worst is not None
            else "no limits"
        )
        print(f"  {pm.move.label}: {pm.move.profile.value}, {pm.duration:.6g} s, {peak}")
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    """``armtraj simulate PROGRAM --controller NAME -o DIR``."""
    from armtraj.program.simulate import SimulationOptions, simulate_plan, validate_options
    from armtraj.report.output_dir import atomic_output_dir
    from armtraj.report.plan_report import write_plan_outputs
    from armtraj.report.tracking_report import tracking_outputs

    options = SimulationOptions(
        controller=args.controller,
        payload_mass=args.payload_mass,
        load_change_time=args.load_change_time,
        friction=args.friction,
        tool_force=args.tool_force,
        noise=args.noise,
        seed=args.seed,
        rate=args.rate,
        interpolation=args.interpolation,
        bandwidth_hz=args.bandwidth,
    )
    validate_options(options)
    bar = _bar()
    try:
        plan, checks = _plan(args.program, bar)
        result = simulate_plan(plan, options, progress=lambda f, m: bar(0.3 + 0.6 * f, m))
        bar(0.95, "writing outputs")
        g_p, g_v = plan.program.g_p, plan.program.g_v
        with atomic_output_dir(args.output) as tmp:
            sections, metrics = tracking_outputs(
                {args.controller: result}, tmp, g_p=g_p, g_v=g_v, options=options.as_dict()
            )
            write_plan_outputs(
                plan,
                checks,
                tmp,
                extra_sections=sections,
                extra_summary={"tracking": metrics[args.controller]},
                title=f"armtraj simulate: {plan.program.name} ({args.controller})",
            )
    finally:
        bar.close()
    m = metrics[args.controller]
    print(
        f"simulated {plan.program.name} with {args.controller}: largest position error "
        f"{m['max_position_error_mm']:.4g} mm (g_p {1e3 * g_p:g} mm), velocity error "
        f"{m['max_velocity_error_m_s']:.4g} m/s (g_v {g_v:g}) -> {args.output}"
    )
    return 0


def cmd_reproduce(args: argparse.Namespace) -> int:
    """``armtraj reproduce -o DIR``: the paper's experiment end to end."""
    from armtraj.report.output_dir import atomic_output_dir
    from armtraj.report.paper_report import run_paper, write_paper_outputs

    bar = _bar()
    try:
        results = run_paper(progress=bar)
        bar(0.97, "writing outputs")
        with atomic_output_dir(args.output) as tmp:
            summary = write_paper_outputs(results, tmp)
    finally:
        bar.close()
    opt, trap = summary["optimal"]["duration_s"], summary["trapezoid"]["duration_s"]
    print(
        f"paper Table 1: time-optimal {opt:.4f} s, trapezoid {trap:.4f} s, ratio "
        f"{summary['ratio']:.4f} -> {args.output}"
    )
    return 0


def cmd_robots(args: argparse.Namespace) -> int:
    """``armtraj robots``: the built-in robots and where their parameters come from."""
    from armtraj.robot import list_robots, load_robot

    for name in list_robots():
        r = load_robot(name)
        print(f"{name}: {r.description} ({r.dof} joints)")
        for key, src in r.sources.items():
            print(f"  {key}: {src}")
    return 0


def _demo_kinematics() -> None:
    """Print the PUMA 560's FK at the paper's nominal pose and all its IK branches."""
    import numpy as np

    from armtraj.robot import load_robot

    robot = load_robot("puma560")
    qn_deg = np.array([0.0, 45.0, -180.0, 0.0, 45.0, 0.0])
    T = robot.fk(np.radians(qn_deg))
    with np.printoptions(precision=4, suppress=True):
        print(f"PUMA 560 at qn = {qn_deg} deg: tool at {T[:3, 3]} m, rotation")
        print(T[:3, :3] + 0.0)  # + 0.0: no "-0." in the print-out
        sols = robot.ik_all(T)
        for q, label, ok in zip(sols.q, sols.labels, sols.within_limits, strict=True):
            err = float(np.max(np.abs(robot.fk(q) - T)))
            print(
                f"  IK {label:<20} q = {np.degrees(q) + 0.0} deg  within limits: {bool(ok)}  "
                f"|FK - T| = {err:.1e}"
            )


def cmd_demo(args: argparse.Namespace) -> int:
    """``armtraj demo [-o DIR]``: the paper pose's kinematics, then ``reproduce -o DIR/paper``."""
    _demo_kinematics()
    ns = argparse.Namespace(output=str(Path(args.output) / "paper"))
    return cmd_reproduce(ns)


# ---------------------------------------------------------------------------- parsing
def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(v) or v <= 0:
        raise argparse.ArgumentTypeError(f"expected a finite number > 0, got {text!r}")
    return v


def _nonneg_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(v) or v < 0:
        raise argparse.ArgumentTypeError(f"expected a finite number >= 0, got {text!r}")
    return v


def _vector3(text: str) -> tuple[float, float, float]:
    parts = text.replace(" ", "").split(",")
    try:
        vals = tuple(float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected FX,FY,FZ in N, got {text!r}") from None
    if len(vals) != 3 or not all(math.isfinite(v) for v in vals):
        raise argparse.ArgumentTypeError(f"expected 3 finite numbers FX,FY,FZ in N, got {text!r}")
    return vals  # type: ignore[return-value]


def _parser() -> _Parser:
    from armtraj import __version__

    p = _Parser(
        prog="armtraj",
        description="Time-optimal, limit-true motions for 6-axis arms: plan, check, simulate.",
    )
    p.add_argument("--version", action="version", version=f"armtraj {__version__}")
    p.add_argument("-v", "--verbose", action="count", default=0, help="log more (-vv: debug)")
    p.add_argument("--debug", action="store_true", help="show the traceback of internal errors")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    sp = sub.add_parser("plan", help="plan a motion program and write its outputs")
    sp.add_argument("program", help="motion program (.yaml)")
    sp.add_argument("-o", "--output", required=True, help="output folder")
    sp.set_defaults(func=cmd_plan)

    sc = sub.add_parser(
        "check", help="validate a program and check its feasibility (writes nothing)"
    )
    sc.add_argument("program", help="motion program (.yaml)")
    sc.set_defaults(func=cmd_check)

    ss = sub.add_parser("simulate", help="plan, then track the motion on the MuJoCo plant")
    ss.add_argument("program", help="motion program (.yaml)")
    ss.add_argument(
        "--controller",
        required=True,
        help="controller: pid, pd_gravity, computed_torque, sliding_mode or adaptive",
    )
    ss.add_argument("-o", "--output", required=True, help="output folder")
    ss.add_argument(
        "--payload-mass",
        type=_nonneg_float,
        default=None,
        metavar="KG",
        help="a load on the plant the controller is not told about, kg",
    )
    ss.add_argument(
        "--load-change-time",
        type=_nonneg_float,
        default=None,
        metavar="S",
        help="when that load is attached, s (default: from the start)",
    )
    ss.add_argument(
        "--friction",
        type=_nonneg_float,
        default=0.0,
        metavar="FACTOR",
        help="unmodelled extra joint friction, a multiple of the model's own",
    )
    ss.add_argument(
        "--tool-force",
        type=_vector3,
        default=None,
        metavar="FX,FY,FZ",
        help="constant force on the tool in the base frame, N",
    )
    ss.add_argument(
        "--noise",
        type=_nonneg_float,
        default=0.0,
        metavar="NM",
        help="standard deviation of white joint torque noise, N*m",
    )
    ss.add_argument("--seed", type=int, default=0, help="seed of the noise")
    ss.add_argument(
        "--rate",
        type=_positive_float,
        default=1000.0,
        metavar="HZ",
        help="servo (controller) rate, Hz",
    )
    ss.add_argument(
        "--interpolation",
        default="cubic",
        metavar="KIND",
        help="servo reference from the setpoints: exact, cubic or quintic",
    )
    ss.add_argument(
        "--bandwidth",
        type=_positive_float,
        default=None,
        metavar="HZ",
        help="closed-loop bandwidth the controller is tuned to, Hz",
    )
    ss.set_defaults(func=cmd_simulate)

    sr = sub.add_parser("reproduce", help="the paper's experiment end to end")
    sr.add_argument("-o", "--output", required=True, help="output folder")
    sr.set_defaults(func=cmd_reproduce)

    sb = sub.add_parser("robots", help="list the built-in robots with their sources")
    sb.set_defaults(func=cmd_robots)

    sd = sub.add_parser("demo", help="PUMA 560 kinematics, then reproduce into DIR/paper")
    sd.add_argument("-o", "--output", default="out", help="output folder (default: out)")
    sd.set_defaults(func=cmd_demo)
    return p


def _configure_logging(verbosity: int) -> None:
    level = logging.ERROR if verbosity <= 0 else logging.INFO if verbosity == 1 else logging.DEBUG
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(levelname)s %(name)s: %(message)s"))
    root = logging.getLogger("armtraj")
    root.handlers[:] = [h for h in root.handlers if isinstance(h, logging.NullHandler)]
    root.addHandler(handler)
    root.setLevel(level)
    logging.captureWarnings(True)
    pw = logging.getLogger("py.warnings")
    pw.handlers[:] = [handler]
    pw.setLevel(logging.WARNING if verbosity > 0 else logging.CRITICAL)
    pw.propagate = False


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line.

    Args:
        argv: Arguments without the program name (default ``sys.argv[1:]``).

    Returns:
        The exit code: 0 success, 2 user error, 1 internal fault.
    """
    parser = _parser()
    try:
        args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    except UsageError as exc:
        print(f"error: {_one_line(str(exc))} (see armtraj --help)", file=sys.stderr)
        return 2
    except SystemExit as exc:  # --help and --version
        return int(exc.code or 0) if not isinstance(exc.code, str) else 2
    _configure_logging(args.verbose)
    func: Callable[[argparse.Namespace], int] = args.func
    try:
        return func(args)
    except ArmtrajError as exc:
        print(f"error: {_one_line(exc.message)}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # The reader of stdout went away (e.g. `armtraj robots | head`): not an error of ours.
        # Point stdout at devnull so the interpreter's final flush does not complain again.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:
        name = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
        print(f"error: {_one_line(name + (exc.strerror or str(exc)))}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - the last line of defence of the command line
        if args.debug:
            traceback.print_exc()
        print(
            f"internal error: {type(exc).__name__}: {_one_line(str(exc))} (run with --debug "
            "for the traceback; please report it)",
            file=sys.stderr,
        )
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
