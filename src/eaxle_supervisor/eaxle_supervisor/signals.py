"""What the mode logic reads each step and what it decides (the ModeState fields)."""

from __future__ import annotations

from typing import NamedTuple

from eaxle_model.modes import Clutch, ClutchState, Fault, Mode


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
