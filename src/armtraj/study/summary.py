"""The study's ``summary.html``, built with :mod:`armtraj.report.html`.

Counts by status, the cycle-time histogram, the worst cases, and one parameter-vs-metric plot
per varied parameter.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from armtraj.study.spec import Study
from armtraj.study.table import param_column, param_kind

__all__ = ["write_summary"]

#: Rows of the worst-cases table.
WORST_ROWS = 10
#: Points of a parameter plot at most (larger studies are thinned evenly).
MAX_POINTS = 20_000


def _figure(w: float, h: float) -> Any:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(w, h), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _metric(table: Any, simulated: bool) -> tuple[str, str]:
    """The column plotted against the parameters, and its label."""
    if simulated:
        return "max_position_error_m", "largest tool position error (m)"
    return "cycle_time_s", "cycle time (s)"


def _floats(table: Any, name: str) -> np.ndarray:
    vals = table.column(name).to_pylist()
    return np.array([math.nan if v is None else float(v) for v in vals])


def write_summary(path: Path, study: Study, table: Any, info: dict[str, Any]) -> None:
    """Write the study's HTML summary.

    Args:
        path: The ``summary.html`` to write.
        study: The study.
        table: Its merged table (Arrow).
        info: Counts, timings and the backend (as in ``study.json``).
    """
    from armtraj.report.html import Image, Section, Table, figure_png, write_html

    ok = np.array([s == "ok" for s in table.column("status").to_pylist()], dtype=bool)
    cycle = _floats(table, "cycle_time_s")
    counts = info["counts"]
    overview = Table(
        header=["cases", "ok", "error", "crash", "lost", "run now", "reused", "wall time (s)",
                "backend"],
        rows=[[table.num_rows, counts["ok"], counts["error"], counts["crash"], counts["lost"],
               info["ran"], info["reused"], float(info["elapsed_s"]), info["backend"]]],
        caption="cases by status",
    )
    varied = ", ".join(f"{p.path} ({p.mode.value})" for p in study.parameters) or "nothing"
    sections = [Section("Study", [
        f"{study.description} Programs: {', '.join(lab for lab, _ in study.programs)}. "
        f"Varied: {varied}. Seed {study.seed}; fingerprint {study.fingerprint()}.",
        overview,
    ])]
    finite = np.isfinite(cycle)
    if finite.any():
        fig = _figure(7.0, 3.0)
        ax = fig.add_subplot()
        ax.hist(cycle[finite], bins=min(40, max(5, int(np.sqrt(finite.sum())))),
                color="#1f77b4")
        ax.set_xlabel("cycle time (s)")
        ax.set_ylabel("cases")
        sections.append(Section("Cycle time", [Image(figure_png(fig),
                                                     "cycle time of every planned case")]))
    simulated = study.simulated
    metric, label = _metric(table, simulated)
    values = _floats(table, metric)
    # the worst: failed cases first, then the largest metric
    score = np.where(np.isfinite(values), values, -np.inf)
    order = np.lexsort((-score, ok))[:WORST_ROWS].tolist()  # failed first, then the largest
    cols = ["case_id", "program", "status", "cycle_time_s", "worst_limit", "worst_ratio"]
    if simulated:
        cols += ["controller", "max_position_error_m", "tracking_passed"]
    cols += [param_column(p.path) for p in study.parameters] + ["error_message"]
    worst = table.take(order)
    data = {c: worst.column(c).to_pylist() for c in cols}
    rows = [[_short(data[c][k]) for c in cols] for k in range(len(order))]
    status = ["ok" if ok[i] else "bad" for i in order]
    sections.append(Section("Worst cases", [
        Table(header=cols, rows=rows, status=status,
              caption=f"failed cases first, then by {label}, the largest first")]))
    blocks: list[Any] = []
    if table.num_rows > MAX_POINTS:  # every k-th case: the plots stay readable and quick
        keep = np.arange(0, table.num_rows, -(-table.num_rows // MAX_POINTS))
        table, values, ok = table.take(keep), values[keep], ok[keep]
    for p in study.parameters:
        fig = _param_plot(table, p, values, ok, label)
        if fig is not None:
            blocks.append(Image(figure_png(fig), f"{label} against {p.path}"))
    if blocks:
        sections.append(Section("Parameters", blocks))
    write_html(path, f"armtraj sweep: {study.name}", sections,
               subtitle=f"{table.num_rows} cases, {study.source}")


def _short(v: Any) -> Any:
    if isinstance(v, list):
        return json.dumps(v)
    if isinstance(v, str) and len(v) > 120:
        return v[:117] + "..."
    return v


def _param_plot(table: Any, p: Any, values: np.ndarray, ok: np.ndarray, label: str) -> Any:
    """A scatter of the metric against a numeric parameter, or a strip per category."""
    col = table.column(param_column(p.path)).to_pylist()
    kind = param_kind(p)
    fig = _figure(6.0, 2.8)
    ax = fig.add_subplot()
    good = ok & np.isfinite(values)
    if kind in ("int64", "float64"):
        x = np.array([math.nan if v is None else float(v) for v in col])
        ax.scatter(x[good], values[good], s=12, alpha=0.7, label="ok")
        if (~ok).any():
            bad_x = x[~ok]
            ax.scatter(bad_x, np.full(bad_x.shape, np.nanmin(values) if good.any() else 0.0),
                       marker="x", color="#d62728", s=16, label="failed")
            ax.legend(fontsize=8)
    else:
        labels = [json.dumps(v) if not isinstance(v, str) else v for v in col]
        cats = sorted(set(labels))
        if len(cats) > 30:
            return None
        pos = {c: i for i, c in enumerate(cats)}
        x = np.array([pos[c] for c in labels], dtype=float)
        jitter = (np.arange(len(x)) % 7 - 3) * 0.03
        ax.scatter(x[good] + jitter[good], values[good], s=12, alpha=0.7)
        ax.set_xticks(range(len(cats)), [c[:20] for c in cats], fontsize=8)
    ax.set_xlabel(p.path)
    ax.set_ylabel(label)
    return fig
