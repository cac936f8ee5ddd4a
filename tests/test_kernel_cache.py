"""Cached kernels that call another file's kernels are renewed when that file changes."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

#: Starts fresh armtraj processes: run after the in-process tests (tests/conftest.py).
pytestmark = pytest.mark.spawns

ROOT = Path(__file__).resolve().parents[1]

DEP = "import numba\n\n@numba.njit(cache=True)\ndef value():\n    return {v}\n"
MAIN = textwrap.dedent(
    """\
    import numba
    import dep
    from armtraj._kernel_cache import depends_on

    @numba.njit(cache=True)
    def kernel():
        return dep.value() * 10
    {hook}
    print(kernel())
    """
)


def _run(folder: Path) -> int:
    r = subprocess.run(
        [sys.executable, "main.py"], cwd=folder, capture_output=True, text=True, timeout=120,
        env={"PYTHONPATH": f"{folder}:{ROOT / 'src'}", "PATH": "/usr/bin:/bin"},
    )
    assert r.returncode == 0, r.stderr
    return int(r.stdout.strip())


@pytest.mark.slow
@pytest.mark.parametrize("hooked", [False, True])
def test_a_changed_dependency_renews_the_cached_kernel(tmp_path, hooked):
    hook = "depends_on(kernel, dep)" if hooked else ""
    (tmp_path / "main.py").write_text(MAIN.format(hook=hook))
    (tmp_path / "dep.py").write_text(DEP.format(v=1))
    assert _run(tmp_path) == 10
    assert _run(tmp_path) == 10  # from the cache
    (tmp_path / "dep.py").write_text(DEP.format(v=2) + "# changed\n")
    # Numba alone keeps the stale machine code of `kernel` (the reason for depends_on).
    assert _run(tmp_path) == (20 if hooked else 10)
    if hooked:
        assert _run(tmp_path) == 20  # and caches the new one
