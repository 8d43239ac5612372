"""Clutch actuator commands from the allocated clutch torques (paper eqs. 44–46).

Mode 2A: F_N* = |T_c*|/(K_c μ_eq(Δω_c)) saturated at F_N,max, the inverse of eq. 46
(:func:`eaxle_model.friction.normal_force`), optionally through a lead (1 + τ_a s)/(1 + τ_f s)
that cancels the ball-ramp lag τ_a of eq. 44: the realized force then follows F_N* with the short
lag τ_f (plus the dead time T_d, which nothing cancels). The lead is the exact discrete inverse of
the lag over one step: x_k is F_N* through the lag τ_f, and u_k = x_k + (x_{k+1} − x_k)/(1 − e^{−Δt/τ_a})
drives a first-order actuator that starts at x_k to exactly x_{k+1} (while nothing saturates).
Mode 2B: the active clutch locks at F_N,max; Mode 3: both do. A clutch told to lock while its
sides still slip faster than ``lock_sync_slip`` engages first: its force is the one that transmits
``lock_engagement_torque`` at that slip (eq. 46 inverted), so the kinetic energy of a spun-up wheel
goes into the plates at a bounded torque instead of onto the other wheel at the full 300 N·m; once
synchronous it gets F_N,max. Mode 1 and SAFE: both open.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from eaxle_model import friction
from eaxle_model.friction import ClutchParams
from eaxle_model.modes import Clutch, Mode
from eaxle_params.schema import schema, spec
from eaxle_plant.jitcache import jitable, stamp, stamped_njit, vector
from eaxle_tv import clip as clip_module

#: The modules whose functions are compiled in here.
COMPILED_IN = (friction, clip_module)
_compiled = stamped_njit(stamp(COMPILED_IN, ()))
jitable(friction.mu_eq)
clip = _compiled(clip_module.clip)
normal_force = _compiled(friction.normal_force)

#: Mode and clutch codes, frozen into the machine code.
_SLIP, _LOCK, _PARK, _C1, _C2 = int(Mode.MODE_2A), int(Mode.MODE_2B), int(Mode.MODE_3), int(Clutch.C1), int(Clutch.C2)

#: Indices of the parameter vector (:func:`parameters`).
K_C, MU_S, MU_K, OMEGA_S, DELTA, F_N_MAX, TAU_A, LEAD, TAU_F, T_ENGAGE, SYNC_SLIP = range(11)
N_PARAMS = 11


@schema
class ClutchCommandParams:
    """Normal-force command shaping."""

    lag_compensation: bool = spec("1", "pre-compensate the ball-ramp lag τ_a (eq. 44) with a lead")
    lead_filter_time: float = spec("s", "τ_f, the lag the compensated actuator keeps", 1.0e-4, 1.0)
    lock_engagement_torque: float = spec(
        "N·m", "clutch torque while a clutch to lock still slips (engagement onto a spinning wheel)", 0.0, 1.0e4
    )
    lock_sync_slip: float = spec("rad/s", "|Δω_c| below which a clutch to lock gets F_N,max", 0.0, 1000.0)


class ClutchCommand(NamedTuple):
    """The AxleCommand clutch fields."""

    normal_force_c1: float  # N
    normal_force_c2: float  # N
    lock_c1: bool
    lock_c2: bool


class LeadState(NamedTuple):
    """F_N* of each clutch through the lag τ_f: where the compensated actuator should be, N."""

    filtered_c1: float = 0.0
    filtered_c2: float = 0.0


def parameters(clutch: ClutchParams, p: ClutchCommandParams) -> NDArray[np.float64]:
    """The commander as the compiled step reads it."""
    values = {
        K_C: clutch.torque_coefficient, MU_S: clutch.mu_static, MU_K: clutch.mu_kinetic,
        OMEGA_S: clutch.stribeck_speed, DELTA: clutch.stribeck_exponent, F_N_MAX: clutch.normal_force_max,
        TAU_A: clutch.actuator_time_constant, LEAD: float(p.lag_compensation), TAU_F: p.lead_filter_time,
        T_ENGAGE: p.lock_engagement_torque, SYNC_SLIP: p.lock_sync_slip,
    }  # fmt: skip
    return vector(values, N_PARAMS)


@_compiled
def force_for(p: NDArray[np.float64], t_c: float, slip: float) -> float:
    """F_N* that transmits ``t_c`` at Δω_c = ``slip`` (eq. 46 inverted), ≤ F_N,max."""
    return normal_force(t_c, slip, p[K_C], p[MU_S], p[MU_K], p[OMEGA_S], p[DELTA], p[F_N_MAX])


@_compiled
def lock(p: NDArray[np.float64], slip: float) -> tuple[float, bool]:
    """(F_N*, lock request) of a clutch to lock: engage at a bounded torque, then lock at F_N,max."""
    if abs(slip) <= p[SYNC_SLIP]:
        return p[F_N_MAX], True
    return force_for(p, p[T_ENGAGE], slip), False


Step = tuple[float, float, float, float, bool, bool]


@_compiled
def step(
    p: NDArray[np.float64],
    filtered_c1: float,
    filtered_c2: float,
    mode: int,
    clutch: int,
    t_c1: float,
    t_c2: float,
    slip_c1: float,
    slip_c2: float,
    dt: float,
) -> Step:
    """The :class:`LeadState` fields after the step, then the :class:`ClutchCommand` fields
    (:meth:`ClutchCommander.step` states the arguments; the mode and clutch as their codes)."""
    f_max = p[F_N_MAX]
    to_lock_c1 = mode == _PARK or (mode == _LOCK and clutch == _C1)
    to_lock_c2 = mode == _PARK or (mode == _LOCK and clutch == _C2)
    if to_lock_c1:
        f1, lock_c1 = lock(p, slip_c1)
    else:
        f1, lock_c1 = (force_for(p, t_c1, slip_c1) if mode == _SLIP and clutch == _C1 else 0.0), False
    if to_lock_c2:
        f2, lock_c2 = lock(p, slip_c2)
    else:
        f2, lock_c2 = (force_for(p, t_c2, slip_c2) if mode == _SLIP and clutch == _C2 else 0.0), False
    if p[LEAD] == 0.0 or dt <= 0.0:
        return filtered_c1, filtered_c2, f1, f2, lock_c1, lock_c2
    alpha = 1.0 - math.exp(-dt / p[TAU_F])
    gain = 1.0 / (1.0 - math.exp(-dt / p[TAU_A]))
    x1 = filtered_c1 + alpha * (f1 - filtered_c1)
    x2 = filtered_c2 + alpha * (f2 - filtered_c2)
    u1 = clip(filtered_c1 + gain * (x1 - filtered_c1), 0.0, f_max)
    u2 = clip(filtered_c2 + gain * (x2 - filtered_c2), 0.0, f_max)
    return x1, x2, u1, u2, lock_c1, lock_c2


class ClutchCommander:
    """``step(state, mode, clutch, t_c1, t_c2, slip_c1, slip_c2, dt) → (state, command)``."""

    def __init__(self, clutch: ClutchParams, params: ClutchCommandParams) -> None:
        self.clutch = clutch
        self.params = params
        self.p = parameters(clutch, params)

    def step(
        self,
        state: LeadState,
        mode: Mode,
        clutch: Clutch,
        t_c1: float,
        t_c2: float,
        slip_c1: float,
        slip_c2: float,
        dt: float,
    ) -> tuple[LeadState, ClutchCommand]:
        """Commands for the mode; ``t_c*`` are the allocated clutch torques, ``slip_c*`` the Δω_c (eq. 47)."""
        out = step(self.p, *state, int(mode), int(clutch), t_c1, t_c2, slip_c1, slip_c2, dt)
        return LeadState._make(out[:2]), ClutchCommand._make(out[2:])
