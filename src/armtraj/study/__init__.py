"""Studies: many programs and parameter variations, run on a local pool or Ray, as a table.

``run_study(read_study("study.yaml"), "out")`` expands a study into cases (:mod:`.spec`), runs
each (:func:`~armtraj.study.case.evaluate_case`: plan, check, optionally simulate) on a backend
(:mod:`.backend`: a process pool, or Ray with ``pip install armtraj[ray]``), and writes one row
per case (:mod:`.table`) into a resumable output folder (:mod:`.run`). The format is
``docs/studies.md``.
"""

from armtraj.study.backend import Backend, Outcome, PoolBackend, RayBackend, run_tasks
from armtraj.study.case import Status, evaluate_case
from armtraj.study.run import StudyResult, run_study
from armtraj.study.spec import (
    MAX_CASES,
    Case,
    Parameter,
    Study,
    StudyError,
    parse_study,
    read_study,
)
from armtraj.study.table import read_table

__all__ = [
    "MAX_CASES",
    "Backend",
    "Case",
    "Outcome",
    "Parameter",
    "PoolBackend",
    "RayBackend",
    "Status",
    "Study",
    "StudyError",
    "StudyResult",
    "evaluate_case",
    "parse_study",
    "read_study",
    "read_table",
    "run_study",
    "run_tasks",
]
