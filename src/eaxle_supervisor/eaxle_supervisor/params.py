"""Thresholds, times and limits of the mode logic (values in ``config/supervisor.yaml``)."""

from __future__ import annotations

from eaxle_model.axle import AxleParams
from eaxle_params.schema import ParameterError, schema, spec


def _ordered(group: str, low_name: str, low: float, high_name: str, high: float) -> None:
    """A hysteresis pair must not cross: ``low`` ≤ ``high``."""
    if low > high:
        raise ParameterError(f"{group}.{low_name} = {low} must not exceed {group}.{high_name} = {high}")


@schema
class SequencingParams:
    """Dwell, release and engagement conditions shared by every transition."""

    dwell_min: float = spec("s", "minimum time in 2A or 2B before a performance exit (not a safety exit)", 0.0, 10.0)
    release_time: float = spec("s", "both clutches open at least this long before any clutch engages", 0.0, 5.0)
    lock_slip_max: float = spec("rad/s", "a clutch locks only below this |Δω_c| ...", 0.0, 500.0)
    lock_speed_max: float = spec("m/s", "... or below this |v_x|", 0.0, 20.0)
    standstill_speed: float = spec("m/s", "Mode 3 (dual lock) engages only below this |v_x|", 0.0, 1.0)
    standstill_exit_speed: float = spec("m/s", "and is left above this |v_x|: the dual-lock speed bound", 0.0, 2.0)

    def __post_init__(self) -> None:
        _ordered(
            "sequencing", "standstill_speed", self.standstill_speed, "standstill_exit_speed", self.standstill_exit_speed
        )


@schema
class SplitMuParams:
    """Split-μ detection and the Mode 2B limits (paper §3.4, §5.1)."""

    slip_spin: float = spec("1", "slip ratio above which a rear wheel spins", 0.0, 10.0)
    slip_difference: float = spec("1", "the spinning wheel's slip exceeds the other's by at least this", 0.0, 10.0)
    min_request: float = spec("N·m", "split-μ counts only while the driver asks for at least this T_Σ", 0.0, 2000.0)
    detect_time: float = spec("s", "the split must hold this long", 0.0, 5.0)
    speed_max: float = spec("m/s", "2B speed limit on |v_x|, forward or reversing: left above it", 0.0, 50.0)
    speed_hysteresis: float = spec("m/s", "2B engages only with |v_x| below speed_max minus this", 0.0, 20.0)
    end_mu: float = spec("1", "split-μ has ended when the overdriven wheel uses more than this |F_x|/F_z", 0.0, 3.0)
    end_time: float = spec("s", "the end must hold this long", 0.0, 5.0)
    envelope_enter: float = spec("1", "2B engages only while T_lim(lock-forced motor speed) ≥ this × T_max", 0.0, 1.0)
    envelope_exit: float = spec("1", "2B is left when T_lim(lock-forced motor speed) < this × T_max", 0.0, 1.0)

    def __post_init__(self) -> None:
        _ordered("split_mu", "speed_hysteresis", self.speed_hysteresis, "speed_max", self.speed_max)
        _ordered("split_mu", "envelope_exit", self.envelope_exit, "envelope_enter", self.envelope_enter)


@schema
class TvSaturationParams:
    """TV-saturation detection and the Mode 2A limits (paper §3.3, §5.2)."""

    margin_on: float = spec("N·m", "|ΔT_w*| must exceed the Mode 1 boundary (eq. 23) by this", 0.0, 1000.0)
    margin_off: float = spec("N·m", "2A is left when |ΔT_w*| is this far inside the Mode 1 boundary", 0.0, 1000.0)
    detect_time: float = spec("s", "the excess must hold this long", 0.0, 5.0)
    speed_min: float = spec("m/s", "2A engages only above this |v_x|", 0.0, 50.0)
    speed_hysteresis: float = spec("m/s", "2A is left with |v_x| below speed_min minus this", 0.0, 20.0)
    slip_enter: float = spec("rad/s", "2A engages only with |Δω_c| above this (far from stick)", 0.0, 500.0)
    slip_exit: float = spec("rad/s", "2A is left when |Δω_c| falls below this (near stick)", 0.0, 500.0)

    def __post_init__(self) -> None:
        _ordered("tv", "slip_exit", self.slip_exit, "slip_enter", self.slip_enter)
        _ordered("tv", "speed_hysteresis", self.speed_hysteresis, "speed_min", self.speed_min)


@schema
class ThermalParams:
    """Over-temperature protection of the clutch packs (AxleState.clutch_temperature_c1/c2)."""

    temperature_limit: float = spec("°C", "the packs' temperature limit", 20.0, 400.0)
    leave_margin: float = spec("K", "2A is left and refused from this far below the limit", 0.0, 200.0)
    resume_margin: float = spec("K", "... until the pack has cooled this far below the limit", 0.0, 300.0)

    def __post_init__(self) -> None:
        _ordered("thermal", "leave_margin", self.leave_margin, "resume_margin", self.resume_margin)


@schema
class FaultParams:
    """Fault detection and recovery."""

    input_timeout: float = spec(
        "s", "an input older than this (or of NaN or negative age) is a command timeout", 1.0e-3, 10.0
    )
    startup_grace: float = spec("s", "an input never seen by this time after start is a command timeout", 0.0, 60.0)
    clear_time: float = spec("s", "a fault must stay absent this long before recovery", 0.0, 60.0)
    neutral_torque: float = spec("N·m", "recovery needs the driver's T_Σ request at or below this", 0.0, 1000.0)
    speed_max: float = spec("m/s", "a larger |v_x| is implausible", 1.0, 200.0)
    motor_speed_factor: float = spec(
        "1", "a motor speed beyond this × the envelope's speed_max is implausible", 1.0, 10.0
    )
    torque_request_max: float = spec("N·m", "a T_Σ request outside [0, this] is implausible", 1.0, 1.0e5)
    delta_tw_max: float = spec("N·m", "a |ΔT_w*| above this is implausible", 1.0, 1.0e5)
    timeout_keywords: tuple[str, ...] = spec("", "/diagnostics ERROR/STALE words (lower case) that mean a CAN timeout")
    motor_keywords: tuple[str, ...] = spec("", "... that mean an inverter or motor fault")
    actuator_keywords: tuple[str, ...] = spec("", "... that mean a clutch-actuator fault")
    can_keywords: tuple[str, ...] = spec("", "... that mean any other CAN fault (bus off, error passive)")


@schema
class SupervisorParams:
    """Everything the mode logic needs: the axle design and its own thresholds."""

    axle: AxleParams
    sequencing: SequencingParams
    split_mu: SplitMuParams
    tv: TvSaturationParams
    thermal: ThermalParams
    faults: FaultParams
