"""The life of an eaxle ROS 2 executable: signals from the first line, one-line errors, the flush at the end.

``ros2 run eaxle_plant sim`` (and every other node, and ``ros2 run eaxle_bringup controller``)
runs :func:`run_node` or :func:`run_container` from a small entry module of its package. This
module imports neither rclpy nor the node's module until SIGINT and SIGTERM are handled, because
importing a node takes seconds (the plant compiles with numba) and Ctrl-C or a launch's shutdown
may come at any moment:

* **Start-up** (imports, parameters, ``rclpy.init``, the node's construction, waiting for
  subscribers): a signal ends the process at once, cleanly — what was created is destroyed and
  the exit status is 0.
* **Running**: a signal asks the loop to stop after the current callback (the plant after its
  current step, as the embedded graph does); the node is then closed, every publisher waits until
  its reliable readers (``ros2 bag record``) acknowledged what it published (at most
  ``ACK_TIMEOUT``), the per-topic publish counts are logged, the node destroyed and the context
  shut down: status 0, no traceback. A second signal abandons the wait.
* rclpy's own signal handlers are not installed (``SignalHandlerOptions.NO``): they shut the
  context down at the signal, after which no publisher can wait for its acknowledgements
  (``RCLError: … publisher's context is invalid``).
* Bad input (an unreadable or malformed parameter file, a value out of range, a parameter the
  node does not have, ROS arguments rcl refuses) is one line naming the file and key, status 2.

The executables themselves (``<pkg>/scripts/<exe>``) handle both signals from their first lines,
before they import this module (exit 0); only a signal within Python's own start-up, before
those lines run, ends the process the default way.
"""

from __future__ import annotations

import importlib
import signal
from collections.abc import Mapping, Sequence
from types import FrameType
from typing import Any

EXIT_BAD_INPUT = 2


class Stop(BaseException):
    """A signal arrived while the process was starting: unwind and exit 0."""


class Signals:
    """SIGINT/SIGTERM: raise :class:`Stop` while starting, count once running (the loops check :attr:`stop`)."""

    def __init__(self) -> None:
        self.count = 0
        self.name: str | None = None
        self.raising = True

    def install(self) -> None:
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, self._handler)

    def _handler(self, signum: int, frame: FrameType | None) -> None:
        self.count += 1
        self.name = self.name or signal.Signals(signum).name
        if self.raising:
            raise Stop

    def running(self) -> None:
        """From now on a signal only sets :attr:`stop`: the loop ends where it is safe to."""
        self.raising = False

    @property
    def stop(self) -> bool:
        return self.count > 0

    @property
    def abandon(self) -> bool:
        """A second signal: stop waiting for acknowledgements."""
        return self.count > 1


def load(target: str) -> Any:
    """The object ``module:attribute`` names."""
    module, _, attr = target.partition(":")
    return getattr(importlib.import_module(module), attr)


def run_node(target: str, clock_source: bool = False, argv: Sequence[str] | None = None) -> int:
    """``ros2 run``: the node class ``target`` (``module:Class``) as one ROS 2 node in this process."""
    signals = Signals()
    signals.install()
    try:
        from eaxle_runtime.ros_host import NodeProcess, run

        node_cls = load(target)
        return run(lambda ctx, args: NodeProcess(ctx, node_cls, args, clock_source), argv, signals, node_cls.NAME)
    except BaseException:
        if signals.stop:  # the signal ended the start: its Stop, or the ImportError rclpy's C extension made of it
            return 0
        raise


def run_container(
    targets: Mapping[str, str], default: Sequence[str], prog: str, argv: Sequence[str] | None = None
) -> int:
    """``ros2 run``: the node classes ``targets`` names (``name: module:Class``; ``--nodes``, default
    ``default``) in one process (:mod:`eaxle_runtime.ros_host.container`)."""
    signals = Signals()
    signals.install()
    try:
        from eaxle_runtime.ros_host import run
        from eaxle_runtime.ros_host.container import ContainerProcess

        return run(lambda ctx, args: ContainerProcess(ctx, targets, default, prog, args), argv, signals, prog)
    except BaseException:
        if signals.stop:  # the signal ended the start: its Stop, or the ImportError rclpy's C extension made of it
            return 0
        raise
