"""Validation helpers of the motion-program reader: typed reads with located messages.

:class:`Validator` reads one value of a parsed YAML document (a mapping, a number, a vector, a
string, the keys of a mapping) and raises a :class:`~armtraj.errors.ProgramError` whose message
starts with the file and YAML line, names the move and the field by its dotted path, and gives
the value and what was expected. :func:`suggest` finds the name a typo most likely meant.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable
from typing import Any

import numpy as np

from armtraj._typing import FloatArray
from armtraj.errors import ProgramError
from armtraj.program.yamlmarks import MarkedDict, line_of

__all__ = ["SUGGEST_CUTOFF", "SUGGEST_MAX_LENGTH_DIFF", "Validator", "show", "suggest"]


class Validator:
    """Typed reads from a parsed program, each failing with a located :class:`ProgramError`.

    Args:
        source: The file name (or ``"<string>"``) the messages start with.
    """

    def __init__(self, source: str) -> None:
        self.source = source

    # ------------------------------------------------------------------ errors
    def fail(
        self,
        container: Any,
        key: Any,
        path: str,
        message: str,
        *,
        value: Any = None,
        expected: str = "",
        move: int | None = None,
    ) -> ProgramError:
        """The located error (to raise) for ``container[key]`` at the dotted ``path``.

        Args:
            container: The mapping or list holding the value (its YAML line is looked up).
            key: The key or index of the value.
            path: Dotted path of the field (``"moves[2].lin.xyz"``).
            message: What is wrong.
            value: The offending value.
            expected: What was expected.
            move: 0-based index of the move, if any.
        """
        line = line_of(container, key)
        where = f" line {line}" if line else ""
        shown = path
        prefix = f"moves[{move}]"
        if move is not None and path.startswith(prefix):
            rel = path[len(prefix):].lstrip(".")
            shown = f"move {move + 1}" + (f": {rel}" if rel else "")
        return ProgramError(
            f"{self.source}{where}: {shown}: {message}",
            field=shown,
            value=value,
            expected=expected,
            line=line,
            move=move,
            move_number=None if move is None else move + 1,
        )

    def wrong(
        self,
        container: Any,
        key: Any,
        path: str,
        expected: str,
        value: Any,
        move: int | None = None,
    ) -> ProgramError:
        """The error "expected ..., got ..." for ``container[key]`` (see :meth:`fail`)."""
        return self.fail(
            container,
            key,
            path,
            f"expected {expected}, got {show(value)}",
            value=value,
            expected=expected,
            move=move,
        )

    # ------------------------------------------------------------------ shapes
    def mapping(self, parent: Any, key: Any, path: str, move: int | None = None) -> MarkedDict:
        """``parent[key]`` as a mapping, else a located error."""
        value = parent[key]
        if not isinstance(value, dict):
            raise self.wrong(parent, key, path, "a mapping (key: value lines)", value, move)
        return value if isinstance(value, MarkedDict) else MarkedDict(value)

    def keys(
        self, d: MarkedDict, allowed: Iterable[str], path: str, move: int | None = None
    ) -> None:
        """Reject a key of ``d`` not in ``allowed`` (suggesting the nearest when it is close)."""
        allowed = tuple(allowed)
        for key in d:
            if key in allowed:
                continue
            near = suggest(str(key), allowed)
            hint = (
                f"; did you mean '{near}'?"
                if near
                else f"; expected one of {', '.join(allowed)}"
            )
            raise self.fail(
                d,
                key,
                f"{path}.{key}" if path else str(key),
                f"unknown key '{key}'{hint}",
                value=key,
                expected=", ".join(allowed),
                move=move,
            )

    def number(
        self,
        parent: Any,
        key: Any,
        path: str,
        unit: str,
        *,
        positive: bool = False,
        low: float | None = None,
        high: float | None = None,
        move: int | None = None,
    ) -> float:
        """``parent[key]`` as a finite number in a range, else a located error.

        Args:
            parent: The mapping or list holding it.
            key: Its key or index.
            path: Dotted path for the message.
            unit: Its unit, for the message (``""`` for none).
            positive: Require ``> 0``.
            low: Smallest allowed value (inclusive), if any.
            high: Largest allowed value (inclusive), if any.
            move: 0-based move index, if any.
        """
        value = parent[key]
        rng = _range(positive, low, high)
        expected = f"a finite number{rng} ({unit})" if unit else f"a finite number{rng}"
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.wrong(parent, key, path, expected, value, move)
        v = float(value) if abs(value) < 1e308 or isinstance(value, float) else math.inf
        if not math.isfinite(v):
            raise self.wrong(parent, key, path, expected, value, move)
        if (
            (positive and v <= 0)
            or (low is not None and v < low)
            or (high is not None and v > high)
        ):
            raise self.wrong(parent, key, path, expected, value, move)
        return v

    def vector(
        self,
        parent: Any,
        key: Any,
        path: str,
        n: int,
        unit: str,
        *,
        move: int | None = None,
        allow_null: bool = False,
        positive: bool = False,
        label: str = "value",
    ) -> FloatArray:
        """``parent[key]`` as ``n`` finite numbers, ``(n,)``, else a located error.

        Args:
            parent: The mapping or list holding it.
            key: Its key or index.
            path: Dotted path for the message.
            n: The number of values.
            unit: Their unit, for the message.
            move: 0-based move index, if any.
            allow_null: Accept ``null`` entries (returned as NaN: "the robot's own").
            positive: Require every value ``> 0``.
            label: What one entry is, for the message (``"joint"``).
        """
        value = parent[key]
        what = "positive finite numbers" if positive else "finite numbers"
        nulls = " (null = the robot's own)" if allow_null else ""
        expected = f"a list of {n} {what} ({unit}){nulls}"
        if not isinstance(value, list) or len(value) != n:
            raise self.wrong(parent, key, path, expected, value, move)
        out = np.empty(n)
        for i, item in enumerate(value):
            if item is None and allow_null:
                out[i] = math.nan
                continue
            ok = not isinstance(item, bool) and isinstance(item, int | float)
            x = float(item) if ok and abs(item) < 1e308 else math.inf
            if not ok or not math.isfinite(x) or (positive and x <= 0):
                sub = f"{path} ({label} {i + 1})"
                raise self.fail(
                    value,
                    i,
                    sub,
                    f"expected {'a positive finite' if positive else 'a finite'} number ({unit}), "
                    f"got {show(item)}",
                    value=item,
                    expected=expected,
                    move=move,
                )
            out[i] = x
        return out

    def text(self, parent: Any, key: Any, path: str, move: int | None = None) -> str:
        """``parent[key]`` as a non-empty string, else a located error."""
        value = parent[key]
        if not isinstance(value, str) or not value.strip():
            raise self.wrong(parent, key, path, "a non-empty string", value, move)
        return value


#: Similarity (difflib ratio) a suggested name needs, and the largest difference in length:
#: ``'sped'`` gets ``'speed'``, ``'zone'`` gets no ``'name'``.
SUGGEST_CUTOFF = 0.8
SUGGEST_MAX_LENGTH_DIFF = 2


def suggest(word: str, names: Iterable[str]) -> str | None:
    """The valid name a mistyped ``word`` most likely meant, or ``None`` when none is close.

    Close means: the same letters in another order (``'lni'`` for ``'lin'``), or a difflib
    similarity of at least :data:`SUGGEST_CUTOFF` with a length within
    :data:`SUGGEST_MAX_LENGTH_DIFF`.
    """
    w = word.lower()
    close = [n for n in names if abs(len(n) - len(w)) <= SUGGEST_MAX_LENGTH_DIFF]
    for n in close:
        if len(w) >= 3 and sorted(n) == sorted(w):
            return n
    near = difflib.get_close_matches(w, close, n=1, cutoff=SUGGEST_CUTOFF)
    return near[0] if near else None


def _range(positive: bool, low: float | None, high: float | None) -> str:
    if positive and high is not None:
        return f" in (0, {high:g}]"
    if positive:
        return " > 0"
    if low is not None and high is not None:
        return f" in [{low:g}, {high:g}]"
    if low is not None:
        return f" >= {low:g}"
    if high is not None:
        return f" <= {high:g}"
    return ""


def show(value: Any) -> str:
    """A short, one-line rendering of a YAML value for messages."""
    if isinstance(value, str):
        text = repr(value)
        kind = " (a string)"
    elif value is None:
        return "nothing (null)"
    elif isinstance(value, bool):
        return f"{value} (a boolean)"
    elif isinstance(value, dict):
        text = (
            "{"
            + ", ".join(str(k) for k in list(value)[:6])
            + (", ..." if len(value) > 6 else "")
            + "}"
        )
        kind = " (a mapping)"
    elif isinstance(value, list):
        text = repr(list(value)) if len(repr(list(value))) < 80 else f"a list of {len(value)} items"
        kind = ""
    else:
        text, kind = repr(value), ""
    text = " ".join(text.split())
    return (text if len(text) <= 80 else text[:77] + "...") + kind
