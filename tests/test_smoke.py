import numpy as np

import armtraj


def test_paper_start_point():
    # Paper section 4 / Table 1: FK of qn = (0, 45, -180, 0, 45, 0) deg.
    r = armtraj.load_robot("puma560")
    T = r.fk(np.radians([0, 45, -180, 0, 45, 0]))
    np.testing.assert_allclose(T[:3, 3], [0.5963, -0.1501, -0.0144], atol=5e-5)
    np.testing.assert_allclose(T[:3, :3], [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-12)


def test_import_is_light_and_public_names_load_on_first_use():
    import subprocess
    import sys

    code = (
        "import sys, armtraj\n"
        "heavy = [m for m in ('numpy', 'numba', 'scipy', 'matplotlib', 'mujoco')\n"
        "         if m in sys.modules]\n"
        "assert heavy == [], heavy\n"
        "import armtraj.retiming, armtraj.report.output_dir\n"
        "assert callable(armtraj.retime) and armtraj.retime.__module__ == 'armtraj.retiming'\n"
        "assert 'matplotlib' not in sys.modules\n"
        "assert armtraj.load_robot('puma560').dof == 6 and 'Limits' in dir(armtraj)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr


def test_every_public_name_is_flat_lazy_and_not_shadowed_by_a_submodule():
    """Each name of ``armtraj.__all__`` is ``armtraj.X``, also after every submodule loaded."""
    import subprocess
    import sys

    code = (
        "import sys, armtraj\n"
        "lazy = [n for n in armtraj.__all__ if n not in vars(armtraj)]\n"
        "assert 'numpy' not in sys.modules\n"
        "import importlib, pkgutil\n"
        "for m in pkgutil.walk_packages(armtraj.__path__, 'armtraj.'):\n"
        "    if not m.name.startswith(('armtraj.cli', 'armtraj.__main__', 'armtraj.sim',\n"
        "                              'armtraj.report',\n"
        "                              'armtraj.paper', 'armtraj.program.simulate')):\n"
        "        importlib.import_module(m.name)\n"
        "import types\n"
        "for n in armtraj.__all__:\n"
        "    v = getattr(armtraj, n)\n"
        "    assert not isinstance(v, types.ModuleType), n\n"
        "assert set(armtraj.__all__) <= set(dir(armtraj))\n"
        "assert {'Robot', 'Limits', 'Trajectory', 'ptp', 'lin', 'circ', 'spline', 'retime',\n"
        "        'check', 'solve_time_optimal', 'read_program', 'plan_program', 'JointLine',\n"
        "        'CartesianArc', 'QuinticScaling'} <= set(lazy)\n"
        "assert armtraj.Profile is armtraj.program.Profile\n"
        "assert armtraj.check is armtraj.trajectory.check  # the function, not the module\n"
        "assert issubclass(armtraj.MoveTrajectory, armtraj.Trajectory)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
