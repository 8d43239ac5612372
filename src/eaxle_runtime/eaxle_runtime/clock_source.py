"""Parameters of the clock source under ROS 2 (the node whose host publishes ``/clock``).

Pure: the loop that uses them lives in :mod:`eaxle_runtime.ros_host`. Defaults in
``config/clock_source.yaml``.
"""

from __future__ import annotations

from eaxle_params.schema import ParameterError, schema, spec
from eaxle_runtime.interface import topic

#: Parameter prefix of these values on the clock-source node.
PREFIX = "clock"


@schema
class ClockSourceParams:
    """How the clock source advances simulated time in a multi-process ROS 2 run."""

    rate: float = spec("1", "simulated seconds per wall second; 0 runs as fast as the handshake allows", 0.0, 1000.0)
    lockstep: bool = spec("", "advance only when every lockstep topic answered the last step")
    lockstep_topics: tuple[str, ...] = spec(
        "", "'topic' (or 'topic=pkg/msg/Type') whose stamp answers every step; 'topic@period' the steps at multiples"
    )
    lockstep_timeout: float = spec("s", "wall time to wait for an answer before stepping anyway", 1e-3, 60.0)
    wait_for_subscribers: int = spec(
        "1", "/clock subscribers to wait for before the first step (and, if > 0, one per publisher)", 0, 100
    )
    subscribers: tuple[str, ...] = spec(
        "", "'topic=N': wait before the first step until the topic has N subscribers (the recorder included)"
    )
    start_timeout: float = spec("s", "wall time to wait for subscribers and answerers at start", 0.0, 600.0)
    start_delay: float = spec(
        "s", "wall time to wait once they are there (other processes' publishers still matching them)", 0.0, 60.0
    )


def lockstep_entry(item: str) -> tuple[str, str, float]:
    """(topic, ROS type, period s; 0: every step) of a ``lockstep_topics`` entry ``topic[=pkg/msg/Type][@period]``.

    The type of a topic of the graph comes from its declaration (:mod:`eaxle_runtime.interface`).
    """
    head, at, period_text = item.partition("@")
    name, eq, typename = head.partition("=")
    try:
        period = float(period_text) if at else 0.0
        if not name or (eq and typename.count("/") != 2) or period < 0.0 or (at and period == 0.0):
            raise ValueError(item)
        return name, typename if eq else topic(name).typename, period
    except (ValueError, KeyError) as exc:
        raise ParameterError(
            f"clock.lockstep_topics entry {item!r}: write 'topic', 'topic=pkg/msg/Type' or either with '@period_s' "
            f"({exc})"
        ) from None


def subscriber_entry(item: str) -> tuple[str, int]:
    """(topic, subscriber count) of a ``subscribers`` entry ``topic=N``."""
    name, eq, count = item.partition("=")
    try:
        n = int(count)
        if not name.startswith("/") or not eq or n < 0:
            raise ValueError(item)
    except ValueError:
        raise ParameterError(f"clock.subscribers entry {item!r}: write '/topic=N' with N ≥ 0 subscribers") from None
    return name, n
