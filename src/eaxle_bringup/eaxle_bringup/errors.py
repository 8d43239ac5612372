"""Errors the ``eaxle`` CLI reports as one line, without a traceback.

:func:`user_errors` are the exceptions that stand for bad input or a bad environment, each raised
with a message that names the option, key or file, what was wrong and what is allowed: the
CLI prints ``eaxle COMMAND: error: MESSAGE`` and exits with status 2. An :class:`OSError` (a
read-only or full file system, a path under a regular file) names its path and the system's
reason (``No space left on device``).

This module imports nothing of eaxle at its top: the CLI imports it before it handles signals.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path

EXIT_USAGE = 2  # bad input: an option, a parameter, a file
EXIT_INTERRUPTED = 130  # 128 + SIGINT: Ctrl-C
EXIT_TERMINATED = 143  # 128 + SIGTERM: kill, timeout, systemd, docker stop
#: the exit status of a command a signal ended
SIGNAL_EXIT = {"SIGINT": EXIT_INTERRUPTED, "SIGTERM": EXIT_TERMINATED}


class UserError(Exception):
    """A problem with what the user asked for (a missing file, a bad option value)."""


class Terminated(BaseException):
    """SIGTERM arrived: raised where the program is, like KeyboardInterrupt for SIGINT.

    A BaseException, so that ``except Exception`` handlers let it through to the CLI, which exits
    with status 143 after the cleanup on the way (the graph closed, the bag finalized).
    """


def user_errors() -> tuple[type[Exception], ...]:
    """What the CLI reports as one line: bad options, parameters (a bus that cannot open), files; OSErrors."""
    from eaxle_model.gears import GearError
    from eaxle_params.schema import ParameterError
    from eaxle_runtime.bagrecover import RecoverError
    from eaxle_runtime.recorder import RecorderError

    return (UserError, ParameterError, GearError, RecorderError, RecoverError, OSError)


def message(exc: BaseException) -> str:
    """One line for ``exc``: an OSError as ``PATH: reason``, anything else its message."""
    if isinstance(exc, OSError) and exc.strerror:
        paths = [str(p) for p in (exc.filename, exc.filename2) if p is not None]
        text = f"{' -> '.join(paths)}: {exc.strerror}" if paths else exc.strerror
    else:
        text = str(exc) or type(exc).__name__
    return " ".join(line.strip() for line in text.splitlines())


@contextlib.contextmanager
def writing(path: Path) -> Iterator[None]:
    """Name ``path`` in an OSError of the block that names no file (a write to a full disk names none)."""
    try:
        yield
    except OSError as exc:
        if exc.filename is None and exc.errno is not None:
            raise OSError(exc.errno, exc.strerror, str(path)) from exc
        raise
