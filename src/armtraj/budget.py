"""The cost budget of one run: work that would exceed it is refused before it starts.

Every stage that allocates in proportion to a user's input (setpoints at the interpolation
period, the dense check at its step, a simulation at its servo rate, output files) first states
what it is about to do with :meth:`Budget.require`: how many samples, how many bytes each and
about how long each takes. When the estimate exceeds the budget the stage raises
:class:`~armtraj.errors.BudgetError` naming the cause (``period``, ``duration``, ...), the
estimate and the budget, so that no input ends in ``MemoryError`` or an out-of-memory kill.

The default (:data:`DEFAULT_MEMORY_BYTES`, :data:`DEFAULT_SECONDS`) is well under this project's
2-core, 24 GiB machines. The command line sets it with ``--memory-budget`` and
``--time-budget``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from armtraj.errors import ArmtrajError, BudgetError

__all__ = ["Budget", "DEFAULT_MEMORY_BYTES", "DEFAULT_SECONDS", "format_bytes"]

#: Default memory budget of one run, bytes (4 GiB: a sixth of a 24 GiB machine).
DEFAULT_MEMORY_BYTES: int = 4 * 1024**3
#: Default time budget of one run's largest stage, s.
DEFAULT_SECONDS: float = 1800.0


def format_bytes(n: float) -> str:
    """``n`` bytes as a short human figure (``'1.5 GiB'``)."""
    for unit, size in (("TiB", 1024**4), ("GiB", 1024**3), ("MiB", 1024**2), ("KiB", 1024)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def _format_seconds(s: float) -> str:
    if s >= 86400:
        return f"{s / 86400:.3g} days"
    if s >= 3600:
        return f"{s / 3600:.3g} h"
    if s >= 60:
        return f"{s / 60:.3g} min"
    return f"{s:.3g} s"


@dataclass(frozen=True)
class Budget:
    """The largest memory and time one stage of a run may use.

    Args:
        memory_bytes: Largest memory one stage may allocate, bytes, > 0.
        seconds: Largest estimated time of one stage, s, > 0.
    """

    memory_bytes: float = DEFAULT_MEMORY_BYTES
    seconds: float = DEFAULT_SECONDS

    def __post_init__(self) -> None:
        for name in ("memory_bytes", "seconds"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not (v > 0):
                raise ArmtrajError(f"budget.{name} must be a number > 0, got {v!r}",
                                   field=name, value=v)

    def require(
        self,
        what: str,
        samples: float,
        *,
        bytes_per_sample: float,
        seconds_per_sample: float = 0.0,
        cause: str,
        hint: str = "",
    ) -> None:
        """Refuse a stage whose estimate exceeds the budget.

        Args:
            what: The stage, for the message (``"setpoints at the 1e-05 s period"``).
            samples: How many samples the stage makes (may be ``inf`` or ``nan``: refused).
            bytes_per_sample: Memory per sample, bytes.
            seconds_per_sample: Estimated time per sample, s.
            cause: The input that drives the count (``period``, ``duration``, ``rate``, ...).
            hint: What the user can change, appended to the message.

        Raises:
            BudgetError: The stage would exceed the memory or the time budget.
        """
        n = float(samples)
        mem = n * bytes_per_sample if math.isfinite(n) else math.inf
        sec = n * seconds_per_sample if math.isfinite(n) else math.inf
        over_mem = not mem <= self.memory_bytes
        over_time = seconds_per_sample > 0 and not sec <= self.seconds
        if not (over_mem or over_time):
            return
        count = f"{n:.3g} samples" if math.isfinite(n) else "an unbounded number of samples"
        if over_mem:
            est = (f"about {format_bytes(mem)} of memory" if math.isfinite(mem)
                   else "unbounded memory")
            limit = f"the memory budget of {format_bytes(self.memory_bytes)}"
        else:
            est = f"about {_format_seconds(sec)}" if math.isfinite(sec) else "unbounded time"
            limit = f"the time budget of {_format_seconds(self.seconds)}"
        tail = f"; {hint}" if hint else ""
        raise BudgetError(
            f"{what}: {count} would need {est}, over {limit} (cause: {cause}){tail}",
            cause=cause,
            samples=n,
            estimate_bytes=mem,
            estimate_seconds=sec,
            budget_bytes=float(self.memory_bytes),
            budget_seconds=float(self.seconds),
        )
