"""A run's recorded topics as typed arrays, and the derived wheel-torque quantities of paper §5.

One dataclass per topic (as :mod:`eaxle_runtime.interface` declares them) whose attributes are
the message fields analysis reads, plus ``t`` (s). The wheel-torque convention for the metrics:
``wheel_torque_left/right``, the static mapping of the realized motor and clutch torques (eq. 15),
which is how the paper's model relates (T_mL, T_mR, T_c) to the wheel torques at each step
(§4.4); the dynamic half-shaft torques ``shaft_torque_left/right`` (eq. 43) are kept beside them.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any, ClassVar, TypeVar

import numpy as np
from numpy.typing import NDArray

from eaxle_analysis.bagread import Table
from eaxle_model.statics import sum_difference
from eaxle_runtime.interface import AXLE_STATE, DRIVER_INPUT, MODE, TV_STATUS, VEHICLE_STATE

Array = NDArray[Any]
F = NDArray[np.float64]
S = TypeVar("S", bound="TopicSignals")


class MissingData(Exception):
    """A topic or some of its fields are not in the bag."""

    def __init__(self, topic: str, fields: tuple[str, ...] = ()) -> None:
        self.topic = topic
        self.fields = fields
        what = f"fields {', '.join(fields)} of {topic}" if fields else f"topic {topic}"
        super().__init__(f"the bag has no {what}")


@dataclasses.dataclass(frozen=True)
class TopicSignals:
    TOPIC: ClassVar[str]
    t: F

    @classmethod
    def fields(cls) -> tuple[str, ...]:
        """The message fields read (every attribute but ``t``)."""
        return tuple(f.name for f in dataclasses.fields(cls) if f.name != "t")

    @classmethod
    def from_tables(cls: type[S], tables: Mapping[str, Table]) -> S:
        """The signals of ``cls.TOPIC``; raises :class:`MissingData` naming what is absent."""
        table = tables.get(cls.TOPIC)
        if table is None or not len(table):
            raise MissingData(cls.TOPIC)
        lacking = tuple(f for f in cls.fields() if f not in table)
        if lacking:
            raise MissingData(cls.TOPIC, lacking)
        return cls(t=table.t, **{f: table[f] for f in cls.fields()})

    def __len__(self) -> int:
        return int(self.t.size)


@dataclasses.dataclass(frozen=True)
class AxleSignals(TopicSignals):
    """``/eaxle/axle_state`` (AxleState): motors, wheel-end torques, clutches."""

    TOPIC: ClassVar[str] = AXLE_STATE.name
    mode: Array
    motor_speed_left: F
    motor_speed_right: F
    motor_torque_left: F
    motor_torque_right: F
    motor_torque_limit_left: F
    motor_torque_limit_right: F
    wheel_torque_left: F
    wheel_torque_right: F
    shaft_torque_left: F
    shaft_torque_right: F
    clutch_torque_c1: F
    clutch_torque_c2: F
    clutch_locked_c1: Array
    clutch_locked_c2: Array
    clutch_slip_power_c1: F
    clutch_slip_power_c2: F
    clutch_energy_c1: F
    clutch_energy_c2: F

    def sum_difference(self) -> tuple[F, F]:
        """(T_Σ, ΔT_w), T_Σ = T_wL + T_wR, ΔT_w = T_wL − T_wR (eq. 54) of the static mapping (eq. 15)."""
        return sum_difference(self.wheel_torque_left, self.wheel_torque_right)

    def sum_difference_shaft(self) -> tuple[F, F]:
        """(T_Σ, ΔT_w) of the half-shaft torques (eq. 43)."""
        return sum_difference(self.shaft_torque_left, self.shaft_torque_right)

    def t_sum_max(self, i_w: float) -> F:
        """T_Σ,max = i_w·(T_lim(ω_mL) + T_lim(ω_mR)): the motor envelope at the current speeds, N·m."""
        return i_w * (self.motor_torque_limit_left + self.motor_torque_limit_right)

    def alpha(self, i_w: float) -> F:
        """α = T_Σ/T_Σ,max (eq. 56); NaN where the envelope is zero."""
        t_sum, _ = self.sum_difference()
        t_max = self.t_sum_max(i_w)
        out = np.full_like(t_sum, np.nan)
        np.divide(t_sum, t_max, out=out, where=t_max > 0.0)
        return out


@dataclasses.dataclass(frozen=True)
class VehicleSignals(TopicSignals):
    """``/eaxle/vehicle_state`` (VehicleState): speed, yaw rate, rear tire forces and μ."""

    TOPIC: ClassVar[str] = VEHICLE_STATE.name
    vx: F
    yaw_rate: F
    ay: F
    steer_angle: F
    fx_rl: F
    fx_rr: F
    mu_rl: F
    mu_rr: F


@dataclasses.dataclass(frozen=True)
class TvSignals(TopicSignals):
    """``/eaxle/tv_status`` (TvStatus): yaw-rate reference and error, ΔT_w request."""

    TOPIC: ClassVar[str] = TV_STATUS.name
    yaw_rate_ref: F
    yaw_rate_error: F
    delta_tw_request: F
    delta_tw_max_mode1: F
    delta_tw_max_mode2a: F
    t_sum: F
    saturated: Array


@dataclasses.dataclass(frozen=True)
class DriverSignals(TopicSignals):
    """``/eaxle/driver_input`` (DriverInput): steering and the T_Σ request."""

    TOPIC: ClassVar[str] = DRIVER_INPUT.name
    steer_angle: F
    torque_request: F
    target_speed: F


@dataclasses.dataclass(frozen=True)
class ModeSignals(TopicSignals):
    """``/eaxle/mode`` (ModeState): the supervisor's decisions and their reasons."""

    TOPIC: ClassVar[str] = MODE.name
    mode: Array
    active_clutch: Array
    clutch_state: Array
    fault: Array
    forced: Array
    reason: Array


@dataclasses.dataclass(frozen=True)
class ClutchTemperatureSignals(TopicSignals):
    """``/eaxle/axle_state`` (AxleState): the clutch packs' temperatures, °C. Apart from :class:`AxleSignals` because
    bags recorded before the plant published them lack these fields and nothing else."""

    TOPIC: ClassVar[str] = AXLE_STATE.name
    clutch_temperature_c1: F
    clutch_temperature_c2: F


SIGNALS: tuple[type[TopicSignals], ...] = (
    AxleSignals, ClutchTemperatureSignals, VehicleSignals, TvSignals, DriverSignals, ModeSignals,
)  # fmt: skip


def wanted_fields() -> dict[str, tuple[str, ...]]:
    """Topic → fields to read from a bag for every signal set."""
    out: dict[str, tuple[str, ...]] = {}
    for cls in SIGNALS:
        out[cls.TOPIC] = out.get(cls.TOPIC, ()) + cls.fields()
    return out
