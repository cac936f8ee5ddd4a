"""MuJoCo's warnings, routed to this library's logger and counted, never to a file or the console.

MuJoCo reports an unstable simulation (``Nan, Inf or huge value in QACC ...``, a full constraint
buffer, a bad inertia) through its warning handler. Without a handler of ours, MuJoCo prints the
message and appends it to ``MUJOCO_LOG.TXT`` in the *current working folder*: a stray file in
the user's folder, and a fault nobody sees. :func:`captured_mujoco_warnings` installs a handler
for the duration of a ``with`` block that logs each message through
``logging.getLogger("armtraj.sim.messages")`` at DEBUG level and counts them; the servo loop
reads the count and stops with a :class:`~armtraj.errors.SimulationError` (see
:mod:`armtraj.sim.simulate`). On MuJoCo versions with a log configuration
(``mujoco.MjLogConfig``, 4.x) writing the log file is switched off for the block as well.
MuJoCo's own errors are already exceptions in its Python bindings (``mujoco.FatalError``).

The handler is process-wide state of MuJoCo: the previous handler and log settings are restored
when the block ends; two simulations in threads of one process share the handler (each counts
the other's warnings too, which can only make a run fail, never pass).
"""

from __future__ import annotations

import logging
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

__all__ = ["MujocoWarnings", "captured_mujoco_warnings"]

_log = logging.getLogger(__name__)

#: Messages kept verbatim per block (the count goes on beyond).
_KEEP = 20


@dataclass
class MujocoWarnings:
    """The warnings MuJoCo issued inside one :func:`captured_mujoco_warnings` block.

    Attributes:
        count: How many warnings were issued.
        messages: The first messages (at most 20), in order.
    """

    count: int = 0
    messages: list[str] = field(default_factory=list)

    def __call__(self, message: str) -> None:
        """MuJoCo's warning callback: count, keep and log ``message``."""
        self.count += 1
        text = " ".join(str(message).split())
        if len(self.messages) < _KEEP:
            self.messages.append(text)
        _log.debug("MuJoCo warning %d: %s", self.count, text)

    @property
    def first(self) -> str:
        """The first message (``""`` when there was none)."""
        return self.messages[0] if self.messages else ""


@contextmanager
def captured_mujoco_warnings() -> Iterator[MujocoWarnings]:
    """Route MuJoCo's warnings to the logger and count them while the block runs.

    Yields:
        The :class:`MujocoWarnings` collecting this block's warnings.
    """
    import mujoco

    sink = MujocoWarnings()
    previous = mujoco.get_mju_user_warning()
    log_config = getattr(mujoco, "MjLogConfig", None)
    saved = None
    if log_config is not None:
        saved = log_config.get()
        quiet = log_config.get()
        quiet.logto_file = False
        quiet.logto_console = False
        quiet.set()
    mujoco.set_mju_user_warning(sink)
    try:
        yield sink
    finally:
        mujoco.set_mju_user_warning(previous)
        if saved is not None:
            saved.set()
        if sink.count:
            _log.info("MuJoCo issued %d warning(s); the first: %s", sink.count, sink.first)
