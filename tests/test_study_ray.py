"""The study's Ray backend on a local Ray instance (2 CPUs): the same table as the pool's."""

from __future__ import annotations

from pathlib import Path

import pytest

from armtraj.study import PoolBackend, RayBackend, read_study, run_study
from armtraj.study.table import TIMING_COLUMNS

ray = pytest.importorskip("ray", reason="ray is not installed (pip install 'armtraj[ray]')")

PAPER = Path(__file__).resolve().parents[1] / "examples" / "paper_table1.yaml"


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    yield
    ray.shutdown()


def _rows(table):
    return table.drop_columns(list(TIMING_COLUMNS)).to_pylist()


@pytest.mark.slow
def test_ray_and_the_pool_give_the_same_table(tmp_path, local_ray):
    study = tmp_path / "in" / "s.yaml"
    study.parent.mkdir()
    study.write_text(
        f"programs: [{PAPER}]\nseed: 11\ndraws: 2\nvary:\n"
        "  limits.tool_speed: [0.15, 0.25]\n"
        "  moves[0].lin.xyz: {choice: [[0.3963, 0.35, -0.0144], [3.0, 0.0, 0.0]]}\n"
        "  payload.mass: {uniform: [0.0, 2.5]}\n"
    )
    s = read_study(study)
    pool = run_study(s, tmp_path / "pool", backend=PoolBackend(2), progress=False,
                     report=False)
    on_ray = run_study(s, tmp_path / "ray", backend=RayBackend(), progress=False, report=False)
    assert ray.is_initialized()  # the caller's instance is used, and left running
    assert on_ray.backend.startswith("ray") and on_ray.table.num_rows == 4
    assert _rows(on_ray.table) == _rows(pool.table)
    assert {r["status"] for r in _rows(pool.table)} <= {"ok", "error"}
