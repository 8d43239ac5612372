"""Node classes for the rclpy-host tests (host interface only; run with ``python3 ros_nodes.py NAME``)."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import ClassVar

from eaxle_params.schema import schema, spec
from eaxle_runtime.host import Host
from eaxle_runtime.messages import Header

HERE = Path(__file__).parent


@schema
class TickParams:
    period: float = spec("s", "step period", 1e-4, 1.0)
    frame: str = spec("", "frame_id written into every tick")
    steps: int = spec("1", "steps before the node asks to stop", 1, 10**9)


class Tick:
    """Publishes a Header stamped with the simulated time every ``period``; stops after ``steps``."""

    NAME: ClassVar[str] = "tick"
    DEFAULTS: ClassVar[tuple[Path, ...]] = (HERE / "tick.yaml",)

    def __init__(self, host: Host) -> None:
        self.host = host
        self.p = host.parameters(TickParams)
        self.pub = host.create_publisher(Header, "/tick")
        self.steps = 0
        host.create_timer(self.p.period, self.step)

    def step(self) -> None:
        self.steps += 1
        self.pub.publish(self.pub.msg_type(stamp=self.host.types.time(self.host.now_ns()), frame_id=self.p.frame))
        if self.steps >= self.p.steps:
            self.host.request_stop(f"{self.steps} steps")

    def close(self) -> None:
        pass


class Answer:
    """Answers every /tick with its stamp on /answer, slowly (2 ms of wall time each)."""

    NAME: ClassVar[str] = "answer"
    DEFAULTS: ClassVar[tuple[Path, ...]] = ()

    def __init__(self, host: Host) -> None:
        self.host = host
        self.pub = host.create_publisher(Header, "/answer")
        host.create_subscription(Header, "/tick", self.on_tick)

    def on_tick(self, msg: Header) -> None:
        time.sleep(0.002)
        self.pub.publish(msg)

    def close(self) -> None:
        pass


if __name__ == "__main__":
    from eaxle_runtime.rosmain import run_node

    sys.exit(run_node("__main__:Tick", clock_source=True) if sys.argv[1] == "tick" else run_node("__main__:Answer"))
