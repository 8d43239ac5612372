"""Shared test fixtures: the shipped parameters and input samples of a car in a given state."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from eaxle_model import paramfile
from eaxle_model.axle import default_file
from eaxle_model.kinematics import unit_speeds
from eaxle_model.modes import Fault
from eaxle_model.params import build
from eaxle_runtime.host import package_file
from eaxle_supervisor.fsm import Supervisor
from eaxle_supervisor.params import SupervisorParams
from eaxle_supervisor.signals import Inputs, Outputs
from eaxle_supervisor.state import State

FILES = (default_file(), package_file("eaxle_supervisor", "config/supervisor.yaml"))
PARAMS = build(SupervisorParams, paramfile.for_node("supervisor", FILES).values, allow_unknown=True)
RATIOS = PARAMS.axle.ratios
WHEEL_RADIUS = 0.22  # m, only to turn a speed into plausible motor speeds
DT = 0.01  # s, the shipped 100 Hz


def motor_speed(v_x: float) -> float:
    """ω_m of a wheel rolling at v_x (eq. 36)."""
    return v_x * RATIOS.i_w / WHEEL_RADIUS


def sample(
    v_x: float = 10.0,
    *,
    slip_rl: float = 0.0,
    slip_rr: float = 0.0,
    turn: float = 1.0,
    torque_request: float = 100.0,
    park_request: bool = False,
    delta_tw_request: float = 0.0,
    mode1: float = 100.0,
    mode2a: float = 300.0,
    fx_rr: float = 0.0,
    temperature: float = 80.0,
    age: float = 0.001,
    diagnostic: Fault = Fault.NONE,
    **more: object,
) -> Inputs:
    """Inputs of a healthy car at v_x; ``turn`` = ω_wR/ω_wL, and the clutch slips follow eq. 47."""
    w_left = motor_speed(v_x) * (1.0 + slip_rl)
    w_right = motor_speed(v_x) * (1.0 + slip_rr) * turn
    d_left, o_left = unit_speeds(RATIOS, w_left)
    d_right, o_right = unit_speeds(RATIOS, w_right)
    inp = Inputs(
        v_x=v_x,
        slip_rl=slip_rl,
        slip_rr=slip_rr,
        fx_rl=0.0,
        fx_rr=fx_rr,
        fz_rl=700.0,
        fz_rr=700.0,
        omega_m_left=w_left,
        omega_m_right=w_right,
        slip_c1=d_left - o_right,
        slip_c2=d_right - o_left,
        temperature_c1=temperature,
        temperature_c2=temperature,
        torque_request=torque_request,
        park_request=park_request,
        delta_tw_request=delta_tw_request,
        delta_tw_max_mode1=mode1,
        delta_tw_max_mode2a=mode2a,
        input_age=age,
        diagnostic_fault=diagnostic,
        forced=None,
    )
    return inp._replace(**more)  # type: ignore[arg-type]


def replaced(inp: Inputs, **values: Any) -> Inputs:
    """``inp`` with fields replaced by name."""
    return inp._replace(**values)


def run(
    samples: Iterable[Inputs], state: State | None = None, sup: Supervisor | None = None
) -> tuple[State, list[Outputs]]:
    """Step the supervisor through ``samples`` at DT; the final state and every output."""
    sup = sup or Supervisor(PARAMS)
    state = state or sup.initial()
    outs = []
    for inp in samples:
        state, out = sup.step(state, inp, DT)
        outs.append(out)
    return state, outs


def hold(inp: Inputs, seconds: float) -> list[Inputs]:
    """The same sample for ``seconds`` of steps."""
    return [inp] * round(seconds / DT)
