"""Running a study into an output folder: resumable, in chunks, on a pool or on Ray.

While a study runs, its rows are written in chunks (each a Parquet file renamed into place) in
a work folder beside the output, ``.<DIR name>.armtraj-study/``; an interrupted run loses at
most the rows of one chunk (a clean stop, Ctrl-C included, loses none). Once every case has a
row the output folder is written the project's way (:class:`~armtraj.report.output_dir.OutputDir`:
a temporary folder renamed into place; an earlier armtraj output replaced whole, a user's files
never): ``results.parquet``, ``results.csv`` (small studies), ``summary.html``, ``study.json``;
then the work folder is removed. Rerun with the same output folder and only the cases without a
row run: those of the work folder's chunks and of an earlier complete output of the same study
(same fingerprint) are kept.

The study layer reuses the report layer's output folder and HTML machinery; the report layer
does not import the study layer.
"""

from __future__ import annotations

import json
import logging
import math
import os
import shutil
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from armtraj.errors import OutputError
from armtraj.study.backend import Backend, Outcome, PoolBackend, RayBackend, require_ray, run_tasks
from armtraj.study.case import Status, evaluate_case
from armtraj.study.spec import MAX_CASES, Case, Study, StudyError, check_study_values, read_study
from armtraj.study.table import (
    META_KEY,
    done_ids,
    merge,
    param_column,
    part_files,
    read_parts,
    write_part,
    write_results,
)

__all__ = ["StudyResult", "run_study", "work_folder"]

log = logging.getLogger(__name__)

#: Work folder marker: the fingerprint of the study whose chunks it holds.
WORK_MARKER = "study.json"
#: A chunk is written at least this often while rows arrive, s.
CHUNK_SECONDS = 30.0


@dataclass(frozen=True)
class StudyResult:
    """What :func:`run_study` did.

    Args:
        output: The output folder.
        table: The merged table (Arrow), one row per case, sorted by ``case_id``.
        counts: Rows per status over the whole table.
        ran: Cases run by this call.
        reused: Cases whose rows an earlier run had written.
        elapsed: Wall time of this call, s.
        backend: The backend that ran them.
    """

    output: Path
    table: Any
    counts: dict[str, int]
    ran: int
    reused: int
    elapsed: float
    backend: str

    @property
    def throughput(self) -> float:
        """Cases run per second of wall time by this call."""
        return self.ran / self.elapsed if self.elapsed > 0 else math.nan


def work_folder(output: str | Path) -> Path:
    """The work folder of an output folder (where the chunks of an unfinished run live)."""
    dest = Path(output).expanduser().resolve()
    return dest.parent / f".{dest.name}.armtraj-study"


def _default_chunk(n: int, workers: int) -> int:
    return max(1, min(1000, n // (20 * workers) or 1))


def _progress_enabled(progress: bool | None) -> bool:
    if progress is not None:
        return progress
    return sys.stderr.isatty() and not os.environ.get("CI")


class _Recorder:
    """Collects rows, writes a chunk every ``chunk`` rows (or :data:`CHUNK_SECONDS`)."""

    def __init__(self, study: Study, folder: Path, chunk: int, bar: Any) -> None:
        self.study = study
        self.folder = folder
        self.chunk = chunk
        self.bar = bar
        self.rows: list[dict[str, Any]] = []
        self.seq = len(part_files(folder))
        self.failed = 0
        self.ran = 0
        self.last = time.monotonic()

    def __call__(self, out: Outcome, case: Case) -> None:
        row: dict[str, Any] = dict(out.value) if isinstance(out.value, dict) else {}
        if out.lost:
            row = {"status": Status.LOST, "error_type": "WorkerLost",
                   "error_message": f"the worker died on each of {out.attempts} tries"}
        elif out.raised is not None:
            row = {"status": Status.CRASH, "error_type": out.raised[0],
                   "error_message": out.raised[1]}
        row.update(case_id=case.index, program=case.program_label, seed=case.seed,
                   attempts=out.attempts)
        row.setdefault("robot", case.params.get("robot") if isinstance(
            case.params.get("robot"), str) else None)
        if case.simulate is not None:
            row.setdefault("controller", case.simulate.get("controller"))
        for path, v in case.params.items():
            row[param_column(path)] = v
        self.rows.append(row)
        self.ran += 1
        if row["status"] != Status.OK:
            self.failed += 1
        if self.bar is not None:
            self.bar.set_postfix_str(f"failed {self.failed}", refresh=False)
            self.bar.update(1)
        if len(self.rows) >= self.chunk or time.monotonic() - self.last > CHUNK_SECONDS:
            self.flush()

    def flush(self) -> None:
        if self.rows:
            write_part(self.folder, self.study, self.rows, self.seq)
            self.seq += 1
            self.rows = []
        self.last = time.monotonic()


def _earlier_rows(study: Study, dest: Path, work: Path, restart: bool) -> list[Path]:
    """The chunk files (and earlier results) of this study already in the folders."""
    fp = study.fingerprint()
    found: list[Path] = []
    res = dest / "results.parquet"
    if res.is_file() and not restart:
        import pyarrow.parquet as pq

        try:
            meta = pq.read_schema(res).metadata or {}
            same = json.loads(meta.get(META_KEY, b"{}")).get("fingerprint") == fp
        except (OSError, ValueError):
            same = False
        if same:
            found.append(res)
    if work.exists():
        try:
            marker = json.loads((work / WORK_MARKER).read_text("utf-8"))
        except (OSError, ValueError):
            marker = None
        if not isinstance(marker, dict) or "fingerprint" not in marker:
            raise OutputError(f"output: {work} exists and is not a study's work folder; move it "
                              "away", path=str(work))
        if marker["fingerprint"] != fp:
            if not restart:
                raise StudyError(
                    f"{study.source}: {work} holds the unfinished rows of another study "
                    f"({marker.get('name', '?')}, fingerprint {marker['fingerprint']}, this one "
                    f"{fp}); rerun that study to finish it, or pass --restart to discard them",
                    field="output", value=str(work))
            shutil.rmtree(work)
        elif restart:
            shutil.rmtree(work)
        else:
            found.extend(part_files(work))
    return found


def run_study(
    study: Study | str | Path,
    output: str | Path,
    *,
    backend: Backend | None = None,
    yes: bool = False,
    force: bool = False,
    restart: bool = False,
    progress: bool | None = None,
    chunk_size: int | None = None,
    evaluate: Callable[[Case], dict[str, Any]] | None = None,
    report: bool = True,
    command: str = "sweep",
) -> StudyResult:
    """Run every case of a study that has no row yet; write the output folder.

    Args:
        study: A :class:`Study` or a study file.
        output: The output folder (see the module docstring).
        backend: :class:`PoolBackend` (default, the machine's cores) or :class:`RayBackend`.
        yes: Accept a study of more than :data:`~armtraj.study.spec.MAX_CASES` cases.
        force: Write into a non-empty folder that is not an armtraj output (as ``--force``).
        restart: Discard the rows of earlier runs (of this or another study) and run all.
        progress: Show a progress bar (default: when stderr is a terminal and ``CI`` is unset).
        chunk_size: Rows per chunk file (default: the study's ``chunk_size``, else about a
            twentieth of a worker's share, 1 to 1000).
        evaluate: The function run for each case (module level, picklable; default
            :func:`~armtraj.study.case.evaluate_case`), for custom metrics and for tests.
        report: Write ``summary.html`` (the figures take about a second).
        command: What writes the folder (kept in its marker).

    Returns:
        The :class:`StudyResult`.

    Raises:
        StudyError: The study is invalid, or has more than ``MAX_CASES`` cases and ``yes`` is
            not given (checked before anything is written).
        OutputError: The output folder is refused.
        KeyboardInterrupt: Ctrl-C: the rows received are kept in the work folder for a rerun.
    """
    from armtraj.report.output_dir import OutputDir

    t0 = time.perf_counter()
    if not isinstance(study, Study):
        # the values are checked once the size is known to be acceptable (that check is cheap)
        study = read_study(study, check_values=False)
        unchecked = True
    else:
        unchecked = False
    n = study.n_cases
    if n > MAX_CASES and not yes:
        raise StudyError(
            f"{study.source}: the study has {n:,} cases, more than the {MAX_CASES:,} a run takes "
            "without --yes (yes=True); shrink the grid or the draws, or pass --yes",
            field="n_cases", value=n, expected=f"<= {MAX_CASES}")
    if unchecked:
        check_study_values(study)
    backend = PoolBackend() if backend is None else backend
    if isinstance(backend, RayBackend):
        require_ray()  # before anything is written
    protect = [study.source, *(p for _, p in study.programs)]
    out = OutputDir.prepare(output, protect=[p for p in protect if Path(p).exists()],
                            force=force, command=command)
    work = work_folder(out.dest)
    earlier = _earlier_rows(study, out.dest, work, restart)
    have = done_ids(read_parts(earlier, study)) if earlier else set()
    n_todo = n - len(have)
    work.mkdir(parents=True, exist_ok=True)
    (work / WORK_MARKER).write_text(json.dumps({"name": study.name,
                                                "fingerprint": study.fingerprint()}), "utf-8")
    workers = backend.workers if isinstance(backend, PoolBackend) else 4
    chunk = chunk_size or study.chunk_size or _default_chunk(n_todo, workers)
    log.info("study %s: %d cases, %d to run on %s, chunks of %d", study.name, n, n_todo,
             backend.describe(), chunk)
    bar = None
    if _progress_enabled(progress) and n_todo:
        from tqdm import tqdm

        bar = tqdm(total=n_todo, unit="case", dynamic_ncols=True, leave=False,
                   file=sys.stderr, mininterval=0.5, desc=study.name[:30])
    rec = _Recorder(study, work, chunk, bar)
    cases: dict[int, Case] = {}

    def tasks() -> Iterator[tuple[int, Case]]:
        for i in range(n):
            if i in have:
                continue
            c = study.case(i)
            cases[i] = c
            yield i, c

    def emit(o: Outcome) -> None:
        rec(o, cases.pop(o.index))

    try:
        run_tasks(evaluate or evaluate_case, tasks(), backend, emit,
                  max_retries=study.max_retries)
    finally:
        rec.flush()  # a clean stop keeps every row received
        if bar is not None:
            bar.close()
    table = merge(read_parts([*earlier, *part_files(work)], study))
    elapsed = time.perf_counter() - t0
    statuses = table.column("status").to_pylist()
    counts = {s: statuses.count(s) for s in Status.ALL}
    with out.writing() as tmp:
        write_results(tmp, table)
        info = {**study.metadata(), "counts": counts, "ran": rec.ran, "reused": len(have),
                "elapsed_s": elapsed, "backend": backend.describe()}
        if report:
            from armtraj.study.summary import write_summary

            write_summary(tmp / "summary.html", study, table, info)
        (tmp / "study.json").write_text(json.dumps(info, indent=2, default=str) + "\n", "utf-8")
    shutil.rmtree(work, ignore_errors=True)
    return StudyResult(output=out.dest, table=table, counts=counts, ran=rec.ran,
                       reused=len(have), elapsed=elapsed, backend=backend.describe())
