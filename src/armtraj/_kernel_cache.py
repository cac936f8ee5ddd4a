"""On-disk caching of compiled kernels that call kernels of other files.

Numba's cache (``cache=True``) is keyed on the source file that defines a kernel: a kernel that
calls a kernel of *another* file keeps its cached machine code when only that other file
changes, and would run stale code. :func:`depends_on` closes the gap: it keeps, next to the
kernel's cache, a digest of the source of every module the kernel calls into, and empties the
kernel's cache index when the digest changes, so the kernel is compiled afresh once and cached
again. Installed packages never change, so this matters while developing; it is what lets every
kernel be cached on disk (and the command line and the tests start without compiling).
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from types import ModuleType
from typing import Any

__all__ = ["depends_on"]


def _digest(modules: tuple[ModuleType, ...]) -> str:
    import numba

    h = hashlib.sha256(numba.__version__.encode())
    for m in modules:
        path = getattr(m, "__file__", None)
        if path is None:
            raise TypeError(f"module {m.__name__} has no source file")
        h.update(m.__name__.encode())
        h.update(Path(path).read_bytes())
    return h.hexdigest()


def depends_on(kernel: Any, *modules: ModuleType) -> Any:
    """Invalidate ``kernel``'s on-disk cache whenever the source of ``modules`` changes.

    Call it once, at import, right after the kernel's definition (``cache=True``).

    Args:
        kernel: A Numba dispatcher compiled with ``cache=True``.
        modules: The modules whose kernels ``kernel`` calls.

    Returns:
        ``kernel`` itself.
    """
    cache = getattr(kernel, "_cache", None)
    cache_path = getattr(cache, "cache_path", None)
    if cache is None or cache_path is None:  # not cached (e.g. NUMBA_DISABLE_JIT)
        return kernel
    digest = _digest(modules)
    stamp = Path(cache_path) / f"{kernel.py_func.__module__}.{kernel.__name__}.deps"
    try:
        old = stamp.read_text("ascii")
    except OSError:
        old = None
    if old != digest:
        cache.flush()  # an empty index: the next call compiles and saves afresh
        try:
            stamp.parent.mkdir(parents=True, exist_ok=True)
            stamp.write_text(digest, "ascii")
        except OSError:  # a read-only install: its cache is what was shipped
            pass
    return kernel
