"""numba's on-disk cache, keyed also by a stamp of everything the compiled code freezes.

numba (``cache=True``) keeps one index per function next to its source file and trusts an entry
while that file's modification time and size are unchanged and the function's own bytecode hashes
the same. It does not see what the machine code took from elsewhere: functions compiled in from
other modules (their code is linked into every caller's cached object code) and global values
(frozen as constants at compile time). :func:`stamped_njit` adds a stamp to each entry's key — a
SHA-256 over the source files of those other modules and a description of the frozen values — so
a change to any of them makes every entry of the old stamp unreachable and the function compiles
anew; the new entry is written beside the old ones (numba drops a whole index when its own source
file changes).

The mechanism is numba's own index (``FunctionCache._index_key``, which already hashes the
bytecode and closure variables), so it works wherever numba puts the cache (``__pycache__`` beside
the source, the user-wide cache dir, ``NUMBA_CACHE_DIR``), with numba's atomic writes.
"""

from __future__ import annotations

import hashlib
import inspect
from collections.abc import Callable, Iterable, Mapping
from types import ModuleType
from typing import Any, TypeVar

import numba
import numpy as np
from numba.core.caching import FunctionCache
from numba.extending import register_jitable
from numpy.typing import NDArray

F = TypeVar("F", bound=Callable[..., Any])
R = TypeVar("R")


def stamp(modules: Iterable[ModuleType], frozen: Iterable[str]) -> str:
    """SHA-256 (hex) over the source files of ``modules`` and the ``frozen`` value descriptions."""
    h = hashlib.sha256()
    for module in sorted(modules, key=lambda m: m.__name__):
        h.update(module.__name__.encode())
        h.update(inspect.getsource(module).encode())
    for text in frozen:
        h.update(text.encode())
    return h.hexdigest()


class StampedCache(FunctionCache):
    """numba's function cache with ``stamp`` appended to every index key."""

    def __init__(self, py_func: Callable[..., Any], stamp: str) -> None:
        super().__init__(py_func)  # type: ignore[no-untyped-call]
        self.stamp = stamp

    def _index_key(self, sig: Any, codegen: Any) -> tuple[Any, ...]:
        return (*super()._index_key(sig, codegen), self.stamp)  # type: ignore[no-untyped-call]


def vector(values: Mapping[int, float], size: int) -> NDArray[np.float64]:
    """The float64 vector of ``size`` with ``values[i]`` at each index ``i``: a compiled function's parameters."""
    out = np.empty(size, dtype=np.float64)
    for index, value in values.items():
        out[index] = value
    return out


def jitable(fn: F) -> F:
    """Let compiled code call the plain function ``fn`` (compiled inline where it is called)."""
    register_jitable(fn)
    return fn


def stamped_njit(key: str) -> Callable[[F], F]:
    """``numba.njit`` with the on-disk cache keyed by ``key`` as well (strict IEEE: no fastmath)."""

    def compiled(fn: F) -> F:
        dispatcher = numba.njit(fn)
        # what Dispatcher.enable_caching() (njit(cache=True)) does, with the stamped key
        dispatcher._cache = StampedCache(dispatcher.py_func, key)
        return dispatcher  # type: ignore[no-any-return]

    return compiled


def machine_code(dispatcher: Callable[..., R], example: tuple[Any, ...]) -> Callable[..., R]:
    """``dispatcher``'s compiled code for the argument types of ``example`` (compiled or loaded now).

    Called directly it skips numba's per-call type dispatch; it converts each argument to its type
    in the signature as the dispatcher's own entry does, so the caller must pass the types
    ``example`` has (float64 vectors for the arrays: an array of another dtype is not checked).
    """
    dispatcher(*example)
    jit: Any = dispatcher
    return jit.get_overload(tuple(jit.typeof_pyval(value) for value in example))  # type: ignore[no-any-return]
