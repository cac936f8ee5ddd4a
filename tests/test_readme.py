"""The README's Python quick start runs as written (examples are tests)."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_quick_start_runs(capsys):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)
    assert blocks, "README has no python block"
    namespace: dict[str, object] = {}
    exec(compile(blocks[0], str(README), "exec"), namespace)  # noqa: S102 - our own README
    out = capsys.readouterr().out
    assert "4.275 s" in out and "dense check: OK" in out
    imports = re.findall(r"^(?:from \S+ )?import .*$", blocks[0], re.M)
    assert imports == ["import numpy as np", "import armtraj"], imports  # the flat API only
    traj, trap, res = namespace["traj"], namespace["trap"], namespace["res"]
    assert f"{trap.duration:.3f}" == "6.608"  # type: ignore[attr-defined]
    smooth = namespace["smooth"]
    assert f"{smooth.duration:.3f}" == "6.681"  # type: ignore[attr-defined]  # the README's
    assert isinstance(res, namespace["armtraj"].Trajectory)  # type: ignore[attr-defined]
    assert res.result.duration == res.duration  # type: ignore[attr-defined]
    assert traj.result.active  # type: ignore[attr-defined]
