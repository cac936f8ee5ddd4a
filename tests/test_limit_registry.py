"""The limit registry: one declaration per limited quantity, honoured by every layer."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

from armtraj.errors import ArmtrajError
from armtraj.limit_registry import LIMITS, SOLVER_ORDER, LimitKind, limit_spec, program_keys
from armtraj.limits import Limits
from armtraj.timing.constraints import StageConstraint

DOC = Path(__file__).resolve().parents[1] / "docs" / "developer-notes.md"


def test_the_limits_fields_are_the_registrys() -> None:
    fields = [f.name for f in dataclasses.fields(Limits) if f.name != "dof"]
    assert fields == [f for spec in LIMITS for f in spec.fields]


def test_every_entry_resolves_in_every_layer() -> None:
    import armtraj

    puma = armtraj.load_robot("puma560")
    for spec in LIMITS:
        cls = spec.constraint_class()
        # the joint jerk is checked only: the second-order solver has no constraint for it
        assert (cls is None) == (spec.name == "joint_jerk"), spec.name
        assert cls is None or issubclass(cls, StageConstraint), spec.name
        if spec.robot_attr is not None:
            assert getattr(puma, spec.robot_attr).shape == (6,)
        assert Limits.unit(spec.name) == spec.unit
        if spec.kind is LimitKind.JOINT:
            assert Limits.unit(spec.name + "_min") == spec.unit
    assert [s.name for s in SOLVER_ORDER] == [
        "joint_velocity", "tool_speed", "tool_angular_speed", "joint_acceleration",
        "tool_acceleration", "tool_angular_acceleration", "joint_jerk", "joint_torque"]
    assert program_keys() == (
        "joint_velocity", "joint_velocity_deg_s", "joint_acceleration",
        "joint_acceleration_deg_s2", "joint_torque", "tool_speed", "tool_acceleration",
        "tool_angular_speed", "tool_angular_speed_deg_s", "tool_angular_acceleration",
        "tool_angular_acceleration_deg_s2", "joint_jerk", "joint_jerk_deg_s3")
    with pytest.raises(ArmtrajError, match="no limit named"):
        limit_spec("joint_snap")


def test_scaled_follows_the_derivative_order() -> None:
    lim = Limits(dof=2, joint_velocity=[1.0, 2.0], joint_acceleration_min=[-3.0, -4.0],
                 joint_acceleration=[5.0, 6.0], joint_torque=[7.0, 8.0], tool_speed=0.5,
                 tool_angular_acceleration=2.0)
    out = lim.scaled(0.5)
    np.testing.assert_array_equal(out.joint_velocity, [0.5, 1.0])
    np.testing.assert_array_equal(out.joint_velocity_min, [-0.5, -1.0])
    np.testing.assert_array_equal(out.joint_acceleration, [1.25, 1.5])
    np.testing.assert_array_equal(out.joint_acceleration_min, [-0.75, -1.0])
    np.testing.assert_array_equal(out.joint_torque, [7.0, 8.0])  # order 0: unchanged
    assert out.tool_speed == 0.25 and out.tool_angular_acceleration == 0.5
    assert out.tool_acceleration == np.inf
    every = lim.scaled_all(2.0)
    np.testing.assert_array_equal(every.joint_torque_min, [-14.0, -16.0])
    assert every.tool_speed == 1.0
    with pytest.raises(ArmtrajError, match="scale factor"):
        lim.scaled(0.0)


def test_the_worked_example_of_the_developer_notes_runs_and_holds() -> None:
    """The page's code blocks, run in order; then the new limit checked in time."""
    text = DOC.read_text(encoding="utf-8")
    section = text.split("## Adding a limit", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) == 3
    ns: dict[str, object] = {}
    exec(compile("\n".join(blocks), str(DOC), "exec"), ns)  # noqa: S102 - our own docs
    result = ns["result"]
    path = ns["path"]
    limits = ns["limits"]
    # independently of the solver's ratios: sample in time, q̇ = q' ṡ
    t = np.linspace(0.0, result.duration, 4001)
    smp = result.scaling.evaluate(t)
    dq = path.evaluate(smp.s).dq
    speed_sum = np.abs(dq * smp.sd[:, None]).sum(axis=1)
    assert speed_sum.max() <= 0.5 * (1.0 + 1e-6)
    assert speed_sum.max() >= 0.5 * (1.0 - 1e-3)  # it binds
    qdd = dq * smp.sdd[:, None] + path.evaluate(smp.s).ddq * (smp.sd**2)[:, None]
    assert np.abs(qdd).max() <= 2.0 * (1.0 + 1e-6)
    # the library's own registry does not know it: the default set drops nothing else
    from armtraj.timing.constraint_set import ConstraintSet

    assert "joint_speed_sum" not in ConstraintSet.build(None, limits).names
