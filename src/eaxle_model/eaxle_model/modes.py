"""Mode, clutch, clutch-state and fault codes (paper Table 2).

The values are those of the constants in ``eaxle_msgs/msg/ModeState.msg``, the single definition
of the codes on the wire; a test holds the two equal.
"""

from __future__ import annotations

import enum


class Mode(enum.IntEnum):
    """Operating mode (paper §2.3) plus the fault-reaction state."""

    SAFE = 0
    MODE_1 = 1
    MODE_2A = 2
    MODE_2B = 3
    MODE_3 = 4

    @property
    def label(self) -> str:
        """The paper's name: ``"1"``, ``"2A"``, ``"2B"``, ``"3"`` (``"SAFE"``)."""
        return _MODE_LABELS[self]

    @classmethod
    def from_label(cls, text: str) -> Mode:
        """Parse ``"1"``, ``"2A"``, ``"2b"``, ``"3"``, ``"safe"``."""
        for mode, label in _MODE_LABELS.items():
            if text.strip().upper() == label:
                return mode
        raise ValueError(f"unknown mode {text!r}; one of {', '.join(_MODE_LABELS.values())}")


_MODE_LABELS = {
    Mode.SAFE: "SAFE",
    Mode.MODE_1: "1",
    Mode.MODE_2A: "2A",
    Mode.MODE_2B: "2B",
    Mode.MODE_3: "3",
}


class Clutch(enum.IntEnum):
    """Which cross-axle clutch: C1 couples d_L with o_R, C2 couples d_R with o_L."""

    NONE = 0
    C1 = 1
    C2 = 2
    BOTH = 3

    @classmethod
    def from_label(cls, text: str) -> Clutch:
        """Parse ``"C1"``, ``"c2"``, ``"none"``, ``"both"``."""
        try:
            return cls[text.strip().upper()]
        except KeyError:
            raise ValueError(f"unknown clutch {text!r}; one of C1, C2, NONE, BOTH") from None


class ClutchState(enum.IntEnum):
    """State of the active clutch(es)."""

    OPEN = 0
    SLIP = 1
    LOCK = 2


def realized_mode(state_c1: int, state_c2: int, safe: bool) -> Mode:
    """The mode the clutch states realize (Table 2); SAFE while the inputs are held safe."""
    if safe:
        return Mode.SAFE
    engaged = [s for s in (state_c1, state_c2) if s != ClutchState.OPEN]
    if not engaged:
        return Mode.MODE_1
    if len(engaged) == 2:
        return Mode.MODE_3
    return Mode.MODE_2B if engaged[0] == ClutchState.LOCK else Mode.MODE_2A


class Fault(enum.IntEnum):
    """Fault codes the supervisor reports."""

    NONE = 0
    COMMAND_TIMEOUT = 1
    CAN_TIMEOUT = 2
    MOTOR = 3
    ACTUATOR = 4
    IMPLAUSIBLE_INPUT = 5
