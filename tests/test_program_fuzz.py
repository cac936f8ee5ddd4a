"""Seeded fuzzing of the program reader through the command line.

Every generated program is broken in one way (mistyped key, wrong type, NaN/inf, negative
limit, empty moves, unreachable pose, collinear or coincident arc points, huge number, not
YAML at all). Every one must end in exit code 2 with exactly one line ``error: ...`` on stderr,
no traceback, and no output folder (nor a temporary one) left behind.
"""

import copy
import math

import numpy as np
import pytest
import yaml

from armtraj import load_robot
from armtraj.cli import main
from armtraj.program.reader import MOVE_KEYS, PROGRAM_KEYS

Q_START_DEG = [0.0, 45.0, -180.0, 0.0, 45.0, 0.0]
P0 = np.asarray(load_robot("puma560").fk(np.radians(Q_START_DEG)))[:3, 3]

BASE = {
    "name": "fuzz",
    "robot": "puma560",
    "limits": {
        "joint_velocity": [1.0, 1.0, 1.0, 2.0, 2.0, 2.0],
        "joint_acceleration": [2.0, 2.0, 2.0, 4.0, 4.0, 4.0],
        "tool_speed": 0.3,
        "tool_acceleration": 1.0,
    },
    "profile": "trapezoid",
    "period": 0.01,
    "tolerances": {"g_p": 0.0025, "g_v": 0.01},
    "start": {"joints_deg": Q_START_DEG},
    "moves": [
        {"ptp": {"joints_deg": [10.0, 40.0, -175.0, 0.0, 50.0, 0.0]}, "profile": "quintic"},
        {"lin": {"xyz": [0.55, -0.05, 0.0], "rpy_deg": [0.0, 90.0, 0.0]}, "speed": 0.2},
        {"circ": {"via": {"xyz": [0.5, 0.0, 0.05]}, "to": {"xyz": [0.45, 0.05, 0.0]}}},
        {"spline": {"joints_deg": [[0.0, 40.0, -170.0, 0.0, 40.0, 0.0], Q_START_DEG]}},
    ],
}
LIMIT_KEYS = ("joint_velocity", "joint_acceleration", "tool_speed", "tool_acceleration")
ALL_KEYS = set(PROGRAM_KEYS) | set(MOVE_KEYS) | {
    "xyz", "rpy", "rpy_deg", "quaternion", "joints", "joints_deg", "via", "to", "centre",
    "normal", "angle", "angle_deg", "poses", "g_p", "g_v", "mass", "com", "inertia",
    "joint_velocity_deg_s", "joint_acceleration_deg_s2", "joint_torque", "tool_angular_speed",
    "tool_angular_acceleration", "tool_angular_speed_deg_s", "tool_angular_acceleration_deg_s2",
    *LIMIT_KEYS,
}  # fmt: skip


def _nodes(tree, path=()):
    """Every (path, container, key) below ``tree``."""
    items = tree.items() if isinstance(tree, dict) else enumerate(tree)
    for k, v in items:
        yield path + (k,), tree, k
        if isinstance(v, dict | list):
            yield from _nodes(v, path + (k,))


def _numbers(tree):
    return [
        (p, c, k)
        for p, c, k in _nodes(tree)
        if isinstance(c[k], int | float) and not isinstance(c[k], bool)
    ]


def _typo(rng, key):
    letters = "abcdefghijklmnopqrstuvwxyz_"
    for _ in range(100):
        chars = list(key)
        op = rng.integers(3)
        i = int(rng.integers(len(chars)))
        if op == 0 and len(chars) > 1:
            del chars[i]
        elif op == 1:
            chars.insert(i, letters[rng.integers(len(letters))])
        else:
            chars[i] = letters[rng.integers(len(letters))]
        new = "".join(chars)
        if new not in ALL_KEYS and new != key:
            return new
    raise AssertionError(f"no typo found for {key}")


def mistyped_key(rng):
    prog = copy.deepcopy(BASE)
    cands = [(p, c, k) for p, c, k in _nodes(prog) if isinstance(c, dict)]
    _, c, k = cands[rng.integers(len(cands))]
    c[_typo(rng, k)] = c.pop(k)
    return prog


def wrong_type(rng):
    prog = copy.deepcopy(BASE)
    p, c, k = list(_nodes(prog))[rng.integers(len(list(_nodes(prog))))]
    v = c[k]
    if isinstance(v, bool) or v is None:
        c[k] = "text"
    elif isinstance(v, int | float):
        c[k] = ["a string", True, [1, 2], {"x": 1}][rng.integers(4)]
    elif isinstance(v, str):
        c[k] = [{"a": 1}, [1, 2], 3.5][rng.integers(3)] if k != "name" else [1]
    elif isinstance(v, list):
        c[k] = ["text", {"a": 1}, True][rng.integers(3)]
    else:
        c[k] = [[1, 2], "text", 7][rng.integers(3)]
    return prog


def non_finite(rng):
    prog = copy.deepcopy(BASE)
    nums = _numbers(prog)
    _, c, k = nums[rng.integers(len(nums))]
    c[k] = [math.nan, math.inf, -math.inf][rng.integers(3)]
    return prog


def negative_limit(rng):
    prog = copy.deepcopy(BASE)
    if rng.random() < 0.25:
        prog["moves"][1][["speed", "acceleration"][rng.integers(2)]] = -float(rng.random())
        return prog
    key = LIMIT_KEYS[rng.integers(len(LIMIT_KEYS))]
    v = prog["limits"][key]
    bad = [-1.0, 0.0, -1e-9][rng.integers(3)]
    if isinstance(v, list):
        v[rng.integers(len(v))] = bad
    else:
        prog["limits"][key] = bad
    return prog


def empty_moves(rng):
    prog = copy.deepcopy(BASE)
    prog["moves"] = [[], None, {}, "", [None]][rng.integers(5)]
    return prog


def unreachable(rng):
    prog = copy.deepcopy(BASE)
    d = rng.normal(size=3)
    far = (d / np.linalg.norm(d) * rng.uniform(1.2, 1000.0)).tolist()
    kind = rng.integers(3)
    if kind == 0:
        prog["moves"][1] = {"lin": {"xyz": far}}
    elif kind == 1:
        prog["moves"][1] = {"ptp": {"xyz": far, "rpy_deg": [0, 90, 0]}}
    else:
        prog["moves"] = [{"circ": {"via": {"xyz": far}, "to": {"xyz": [0.45, 0.05, 0.0]}}}]
    return prog


def collinear_arc(rng):
    prog = copy.deepcopy(BASE)
    end = P0 + rng.uniform(-0.1, 0.1, size=3)
    a = [rng.uniform(0.2, 0.8), 0.0, 1.0, rng.uniform(1.1, 1.5)][rng.integers(4)]
    via = P0 + a * (end - P0)
    prog["moves"] = [{"circ": {"via": {"xyz": via.tolist()}, "to": {"xyz": end.tolist()}}}]
    return prog


def huge_number(rng):
    prog = copy.deepcopy(BASE)
    huge = [1e300, -1e300, 1e20, 10**400, -(10**30)][rng.integers(5)]
    where = rng.integers(5)
    if where == 0:
        prog["moves"][1]["lin"]["xyz"][rng.integers(3)] = huge
    elif where == 1:
        prog["moves"][0]["ptp"]["joints_deg"][rng.integers(6)] = huge
    elif where == 2:
        prog["period"] = abs(huge)
    elif where == 3:
        prog["start"]["joints_deg"][rng.integers(6)] = huge
    else:
        prog["tolerances"]["g_p"] = abs(huge)
    return prog


NOT_YAML = [
    b"\x00\x01\x02binary\xff\xfe",
    b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR",
    b"robot: [puma560\nmoves: {",
    b"robot: puma560\n\tstart: 1\n",
    b"key: value\n- item\n",
    b"",
    b"just a sentence, not a mapping",
    b"[1, 2, 3]",
    b"---\na: 1\n---\nb: 2\n",
    "robot: puma560\n".encode("utf-16"),
    b"%YAML 9.9\n---\na: 1\n",
    b"a: &x [*x]\n",
    b"!!python/object:os.system {}\n",
]

GENERATORS = {
    "mistyped_key": mistyped_key,
    "wrong_type": wrong_type,
    "non_finite": non_finite,
    "negative_limit": negative_limit,
    "empty_moves": empty_moves,
    "unreachable": unreachable,
    "collinear_arc": collinear_arc,
    "huge_number": huge_number,
}


def _assert_user_error(rc, err, text, out_dir=None):
    lines = err.splitlines()
    assert rc == 2, f"exit {rc}, stderr {err!r}\n--- program ---\n{text}"
    assert len(lines) == 1 and lines[0].startswith("error: "), f"{err!r}\n{text}"
    assert "Traceback" not in err
    if out_dir is not None:
        assert not out_dir.exists(), f"partial output left\n{text}"
        left = [p.name for p in out_dir.parent.iterdir() if p.name.startswith(f".{out_dir.name}.")]
        assert not left, f"temporary folders left: {left}"


def test_base_program_is_valid(tmp_path, capsys):
    path = tmp_path / "base.yaml"
    path.write_text(yaml.safe_dump(BASE))
    assert main(["check", str(path)]) == 0, capsys.readouterr().err


@pytest.mark.parametrize("kind", sorted(GENERATORS))
def test_fuzzed_programs_exit_2_with_one_line(kind, tmp_path, capsys):
    rng = np.random.default_rng(sum(map(ord, kind)))  # one fixed seed per kind
    gen = GENERATORS[kind]
    for i in range(16):
        text = yaml.safe_dump(gen(rng), sort_keys=False)
        path = tmp_path / f"{kind}_{i}.yaml"
        path.write_text(text)
        rc = main(["check", str(path)])
        _assert_user_error(rc, capsys.readouterr().err, text)
        if i % 4 == 0:  # plan too: it must leave no output at all
            out = tmp_path / f"out_{i}"
            rc = main(["plan", str(path), "-o", str(out)])
            _assert_user_error(rc, capsys.readouterr().err, text, out)


def test_unreachable_message_names_move_and_distance(tmp_path, capsys):
    prog = copy.deepcopy(BASE)
    prog["moves"][1] = {"lin": {"xyz": [4.7556, 0.6, -2.5728]}}  # the paper's second target
    path = tmp_path / "far.yaml"
    path.write_text(yaml.safe_dump(prog, sort_keys=False))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "move 2 (lin" in err  # moves are counted from 1 in messages
    assert " m" in err and any(ch.isdigit() for ch in err)
    from armtraj.errors import UnreachableError
    from armtraj.program import plan_program, read_program

    with pytest.raises(UnreachableError) as info:
        plan_program(read_program(path))
    assert info.value.move == 1  # the 0-based index in the details
    assert info.value.move_number == 2  # the number the message shows
    # The target is about 5.3 m from the shoulder; the PUMA 560 reaches under 0.9 m.
    assert 4.0 < info.value.distance < 5.5


@pytest.mark.parametrize("blob", NOT_YAML, ids=range(len(NOT_YAML)))
def test_files_that_are_not_programs(blob, tmp_path, capsys):
    path = tmp_path / "p.yaml"
    path.write_bytes(blob)
    out = tmp_path / "out"
    rc = main(["plan", str(path), "-o", str(out)])
    _assert_user_error(rc, capsys.readouterr().err, repr(blob), out)
