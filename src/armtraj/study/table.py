"""The study's result table: typed columns, chunk files, the merged Parquet and its CSV copy.

One row per case. Fixed columns (SI units in the names):

============================  =========  ======================================================
column                        type       meaning
============================  =========  ======================================================
``case_id``                   int64      the case number (0-based; the table is sorted by it)
``program``                   string     the program, as the study names it
``robot``                     string     the robot's name (after a ``robot`` override)
``seed``                      int64      the case's seed (from the study's seed and case_id)
``status``                    string     ``ok``, ``error`` (typed error), ``crash``, ``lost``
``error_type``                string     the error's class (``InfeasibleError``, ...) or ""
``error_message``             string     its message (one line) or ""
``cycle_time_s``              float64    the plan's duration, s
``moves``                     int64      planned moves
``worst_limit``               string     the limit the dense check finds most used
``worst_ratio``               float64    its largest use (value / limit)
``binding_limits``            list<str>  limits used to at least 0.98 of their value
``controller``                string     the controller, when simulated
``max_position_error_m``      float64    largest tool position error, m
``max_velocity_error_m_s``    float64    largest tool velocity error, m/s
``max_orientation_error_rad`` float64    largest tool orientation error, rad
``rms_position_error_m``      float64    RMS tool position error, m
``peak_torque_nm``            float64    largest joint torque, N·m
``tracking_passed``           bool       within g_p and g_v
``attempts``                  int64      tries (more than 1 after a worker died)
``compute_time_s``            float64    wall time of the case in its worker, s
============================  =========  ======================================================

then one ``param.<path>`` column per varied parameter, typed from its values (int64, float64,
bool, string, or a list of float64; other values as JSON text). A value a case does not have is
null. The study's metadata (``metadata()`` of :class:`~armtraj.study.spec.Study`, JSON) is in the
Parquet schema's metadata under ``armtraj.study``.
"""

from __future__ import annotations

import json
import os
import uuid
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from armtraj.study.spec import Mode, Parameter, Study

__all__ = ["CSV_MAX_ROWS", "FIXED_COLUMNS", "TIMING_COLUMNS", "param_column", "read_table"]

#: The CSV copy is written for studies of at most this many rows.
CSV_MAX_ROWS = 100_000
#: Columns that depend on the machine and the run, not on the case (left out when comparing).
TIMING_COLUMNS = ("attempts", "compute_time_s")
#: Key of the study's metadata in the Parquet schema.
META_KEY = b"armtraj.study"

_FIXED = (
    ("case_id", "int64"), ("program", "string"), ("robot", "string"), ("seed", "int64"),
    ("status", "string"), ("error_type", "string"), ("error_message", "string"),
    ("cycle_time_s", "float64"), ("moves", "int64"), ("worst_limit", "string"),
    ("worst_ratio", "float64"), ("binding_limits", "list<string>"), ("controller", "string"),
    ("max_position_error_m", "float64"), ("max_velocity_error_m_s", "float64"),
    ("max_orientation_error_rad", "float64"), ("rms_position_error_m", "float64"),
    ("peak_torque_nm", "float64"), ("tracking_passed", "bool"), ("attempts", "int64"),
    ("compute_time_s", "float64"),
)
#: The fixed columns' names, in order.
FIXED_COLUMNS = tuple(name for name, _ in _FIXED)


def _pa() -> Any:
    try:
        import pyarrow as pa
    except ImportError:  # pragma: no cover - a dependency of armtraj
        from armtraj.errors import ArmtrajError

        raise ArmtrajError("studies need pyarrow (pip install pyarrow)") from None
    return pa


def _arrow_type(kind: str) -> Any:
    pa = _pa()
    return {"int64": pa.int64(), "float64": pa.float64(), "string": pa.string(),
            "bool": pa.bool_(), "list<string>": pa.list_(pa.string()),
            "list<float64>": pa.list_(pa.float64())}[kind]


def param_column(path: str) -> str:
    """The table column of a varied parameter."""
    return f"param.{path}"


def _is_num(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _kind_of(values: Sequence[Any]) -> str:
    vals = [v for v in values if v is not None]
    if not vals:
        return "string"
    if all(isinstance(v, bool) for v in vals):
        return "bool"
    if all(isinstance(v, int) and not isinstance(v, bool) for v in vals):
        return "int64"
    if all(_is_num(v) for v in vals):
        return "float64"
    if all(isinstance(v, str) for v in vals):
        return "string"
    if all(isinstance(v, list) and all(_is_num(x) for x in v) for v in vals):
        return "list<float64>"
    return "json"


def param_kind(p: Parameter) -> str:
    """The column kind of a parameter (``json``: stored as JSON text)."""
    if p.mode is not Mode.RANDOM or p.distribution == "choice":
        return _kind_of(p.values)
    shape = np.shape(np.asarray(p.args[0], dtype=float))
    scalar = "int64" if p.distribution == "integers" else "float64"
    return scalar if shape == () else "list<float64>"


def schema(study: Study) -> Any:
    """The table's Arrow schema, with the study's metadata."""
    pa = _pa()
    cols = [pa.field(n, _arrow_type(k)) for n, k in _FIXED]
    for p in study.parameters:
        k = param_kind(p)
        cols.append(pa.field(param_column(p.path), _arrow_type("string" if k == "json" else k)))
    meta = {META_KEY: json.dumps(study.metadata(), default=str).encode("utf-8")}
    return pa.schema(cols, metadata=meta)


def _cell(kind: str, v: Any) -> Any:
    if v is None:
        return None
    if kind == "json":
        return json.dumps(v)
    if kind == "float64":
        return float(v)
    if kind == "list<float64>":
        return [float(x) for x in v]
    return v


def to_table(study: Study, rows: Sequence[dict[str, Any]]) -> Any:
    """Rows (``{column: value}``, parameters under ``param.<path>``) as an Arrow table."""
    pa = _pa()
    sch = schema(study)
    kinds = {param_column(p.path): param_kind(p) for p in study.parameters}
    data: dict[str, list[Any]] = {f.name: [] for f in sch}
    for row in rows:
        for name in data:
            v = row.get(name)
            if name in kinds:
                v = _cell(kinds[name], v)
            elif name == "binding_limits" and v is None:
                v = []
            data[name].append(v)
    return pa.Table.from_pydict(data, schema=sch)


def write_part(folder: Path, study: Study, rows: Sequence[dict[str, Any]], seq: int) -> Path:
    """Write one chunk of rows atomically (a temporary file renamed into place)."""
    import pyarrow.parquet as pq

    name = f"part-{seq:06d}-{uuid.uuid4().hex[:8]}.parquet"
    tmp = folder / f".{name}.tmp"
    pq.write_table(to_table(study, rows), tmp)
    os.replace(tmp, folder / name)
    return folder / name


def part_files(folder: Path) -> list[Path]:
    """The complete chunk files of a folder, in the order they were written."""
    if not folder.is_dir():
        return []
    return sorted(folder.glob("part-*.parquet"))


def read_parts(paths: Sequence[Path], study: Study) -> Any:
    """The rows of chunk files (and earlier results) as one table with the study's schema."""
    import pyarrow.parquet as pq

    pa = _pa()
    sch = schema(study)
    tables = [pq.read_table(p).cast(sch) for p in paths]
    return pa.concat_tables(tables) if tables else sch.empty_table()


def merge(table: Any) -> Any:
    """One row per case, sorted by ``case_id``.

    A later row replaces an earlier one, and any row replaces a ``lost`` one.
    """
    if table.num_rows == 0:
        return table
    ids = table.column("case_id").to_numpy()
    found = np.asarray(table.column("status").to_pylist(), dtype=object) != "lost"
    order = np.arange(len(ids))
    idx = np.lexsort((order, found, ids))
    last = np.append(ids[idx][1:] != ids[idx][:-1], True)
    return table.take(idx[last])


def done_ids(table: Any) -> set[int]:
    """The cases with a row that is not ``lost``."""
    if table.num_rows == 0:
        return set()
    ids = table.column("case_id").to_pylist()
    st = table.column("status").to_pylist()
    return {i for i, s in zip(ids, st, strict=True) if s != "lost"}


def write_results(folder: Path, table: Any) -> list[str]:
    """``results.parquet`` and (for at most :data:`CSV_MAX_ROWS` rows) ``results.csv``."""
    import pyarrow.csv as pcsv
    import pyarrow.parquet as pq

    pq.write_table(table, folder / "results.parquet")
    out = ["results.parquet"]
    if table.num_rows <= CSV_MAX_ROWS:
        pa = _pa()
        flat = table
        for i, f in enumerate(table.schema):
            if pa.types.is_list(f.type):  # CSV has no lists: JSON text
                vals = [None if v is None else json.dumps(v) for v in table.column(i).to_pylist()]
                flat = flat.set_column(i, f.name, pa.array(vals, pa.string()))
        pcsv.write_csv(flat.replace_schema_metadata(None), folder / "results.csv")
        out.append("results.csv")
    return out


def read_table(path: str | Path) -> Any:
    """A study's table (``results.parquet`` or the output folder that holds it), as Arrow.

    ``read_table(DIR).to_pandas()`` gives a pandas frame when pandas is installed; the study's
    metadata is ``json.loads(table.schema.metadata[b"armtraj.study"])``.
    """
    import pyarrow.parquet as pq

    p = Path(path)
    return pq.read_table(p / "results.parquet" if p.is_dir() else p)
