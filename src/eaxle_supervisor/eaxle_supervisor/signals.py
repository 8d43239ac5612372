"""What the mode logic reads each step (sampled from the newest messages) and what it decides (ModeState)."""

from __future__ import annotations

from typing import NamedTuple

from eaxle_model.modes import Clutch, ClutchState, Fault, Mode
from eaxle_runtime.messages import AxleState, DriverInput, TvStatus, VehicleState


class Forced(NamedTuple):
    """A forced mode (parameter or SetMode): the paper's fixed-mode comparisons."""

    mode: Mode
    clutch: Clutch  # C1 or C2 for 2A and 2B, BOTH for Mode 3, NONE otherwise


class Inputs(NamedTuple):
    """The latest value of every input at one step (SI units, signs of the messages)."""

    v_x: float  # VehicleState.vx, m/s
    slip_rl: float  # rear-left slip ratio, 1
    slip_rr: float  # rear-right slip ratio, 1
    fx_rl: float  # rear-left longitudinal tire force, N
    fx_rr: float  # rear-right longitudinal tire force, N
    fz_rl: float  # rear-left normal load, N
    fz_rr: float  # rear-right normal load, N
    omega_m_left: float  # AxleState motor speeds, rad/s
    omega_m_right: float
    slip_c1: float  # Δω_c1 = ω_dL − ω_oR (eq. 47), rad/s
    slip_c2: float  # Δω_c2 = ω_dR − ω_oL, rad/s
    temperature_c1: float  # AxleState.clutch_temperature_c1, pack temperature of C1, °C
    temperature_c2: float  # AxleState.clutch_temperature_c2, °C
    torque_request: float  # DriverInput.torque_request, T_Σ*, N·m
    park_request: bool  # DriverInput.park_request
    delta_tw_request: float  # TvStatus.delta_tw_request, ΔT_w*, N·m
    delta_tw_max_mode1: float  # TvStatus: Mode 1 feasible |ΔT_w| at the current T_Σ (eq. 23), N·m
    delta_tw_max_mode2a: float  # TvStatus: Mode 2A feasible |ΔT_w| at the current T_Σ (eq. 30), N·m
    input_age: float  # age of the oldest input, s (inf while one has never arrived)
    diagnostic_fault: Fault  # the active fault /diagnostics reports (NONE when healthy)
    forced: Forced | None  # the forced mode, None in automatic operation


class Outputs(NamedTuple):
    """The decision of one step (the ModeState fields)."""

    mode: Mode
    active_clutch: Clutch
    clutch_state: ClutchState
    fault: Fault
    forced: bool
    time_in_mode: float  # s
    reason: str


def sample(
    axle: AxleState | None,
    vehicle: VehicleState | None,
    driver: DriverInput | None,
    tv: TvStatus | None,
    input_age: float,
    diagnostic_fault: Fault,
    forced: Forced | None,
) -> Inputs:
    """The newest messages as one :class:`Inputs` sample (zeros for a message that has not arrived)."""
    a, v, d, t = axle, vehicle, driver, tv
    return Inputs(
        v_x=v.vx if v else 0.0,
        slip_rl=v.slip_ratio_rl if v else 0.0,
        slip_rr=v.slip_ratio_rr if v else 0.0,
        fx_rl=v.fx_rl if v else 0.0,
        fx_rr=v.fx_rr if v else 0.0,
        fz_rl=v.normal_load_rl if v else 0.0,
        fz_rr=v.normal_load_rr if v else 0.0,
        omega_m_left=a.motor_speed_left if a else 0.0,
        omega_m_right=a.motor_speed_right if a else 0.0,
        slip_c1=a.clutch_slip_speed_c1 if a else 0.0,
        slip_c2=a.clutch_slip_speed_c2 if a else 0.0,
        temperature_c1=a.clutch_temperature_c1 if a else 0.0,
        temperature_c2=a.clutch_temperature_c2 if a else 0.0,
        torque_request=d.torque_request if d else 0.0,
        park_request=bool(d.park_request) if d else False,
        delta_tw_request=t.delta_tw_request if t else 0.0,
        delta_tw_max_mode1=t.delta_tw_max_mode1 if t else 0.0,
        delta_tw_max_mode2a=t.delta_tw_max_mode2a if t else 0.0,
        input_age=input_age,
        diagnostic_fault=diagnostic_fault,
        forced=forced,
    )
