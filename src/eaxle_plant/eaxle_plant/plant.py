"""The plant as a Python object: packs the parameters for the kernel, holds its state, reads its outputs.

:class:`Plant` is what the ``sim`` node, the tests and the benchmark drive::

    plant = Plant(axle, sim)                      # parameters from simparams.load()
    plant.step(t_m_left, t_m_right, f_n_c1, f_n_c2, lock_c1, lock_c2, steer)   # one 1/rate_hz step
    plant.read("wheel_speed_rl"), plant.vx
    axle, vehicle = plant.message_values(safe=False)   # in AXLE_STATE_FIELDS, VEHICLE_STATE_FIELDS order
    AxleState(header=header, **dict(zip(AXLE_STATE_FIELDS, axle)))   # or positionally: (header, *axle)

The wheel torques of AxleState are eaxle_model's static mapping of the realized motor and clutch
torques (eqs. 15, 20), as in the paper's co-simulation interface (§4.4); the shaft torques beside
them are the dynamic half-shaft torques of eq. 43.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
from numpy.typing import NDArray

from eaxle_model.axle import AxleParams
from eaxle_model.gears import Ratios
from eaxle_model.modes import Mode
from eaxle_plant import kernel as k
from eaxle_plant.driveline import step_integrals, transition_matrices
from eaxle_plant.jitcache import machine_code
from eaxle_plant.layout import AXLE_STATE, OUTPUT_LAYOUT, PARAM_LAYOUT, STATE_LAYOUT, VEHICLE_STATE, D, X, Y
from eaxle_plant.simparams import SimParams
from eaxle_plant.tire import peak_input
from eaxle_plant.vehicle import GRAVITY

#: The AxleState and VehicleState fields after the header, in message order, as ``message_values`` returns them.
AXLE_STATE_FIELDS = OUTPUT_LAYOUT.message_fields(AXLE_STATE)
VEHICLE_STATE_FIELDS = OUTPUT_LAYOUT.message_fields(VEHICLE_STATE)
#: Every output slot by name, in ``y`` order (``y[OUTPUTS.index(name)]``).
OUTPUTS = tuple(OUTPUT_LAYOUT.elements())
_AXLE_SPAN = OUTPUT_LAYOUT.message_span(AXLE_STATE)
_VEHICLE_SPAN = OUTPUT_LAYOUT.message_span(VEHICLE_STATE)
#: Every output slot by name.
_INDEX = OUTPUT_LAYOUT.elements()


_SAFE = int(Mode.SAFE)


def delay_steps(axle: AxleParams, sim: SimParams) -> int:
    """Ball-ramp dead time T_d in plant steps (eq. 45; quantized to the step, 10 ms = 10 steps at 1 kHz)."""
    return round(axle.clutch.actuator_delay * sim.rate_hz)


def lag_mean(tau: float, h: float) -> float:
    """(τ/h)(1 − e^{−h/τ}): a first-order lag's mean over a step of length h, as a share of its initial offset."""
    return float(-np.expm1(-h / tau) * tau / h)


def pack(axle: AxleParams, sim: SimParams) -> NDArray[np.float64]:
    """The kernel's parameter vector (``layout.PARAM_LAYOUT``)."""
    r, mo, c = axle.ratios, axle.motor, axle.clutch
    d, v, t, s, th = sim.driveline, sim.vehicle, sim.tire, sim.scenario, sim.clutch_thermal
    h = 1.0 / (sim.rate_hz * sim.substeps)
    phi, gam = transition_matrices(r, d, v.wheel_inertia, h)
    integral, dissipation = step_integrals(r, d, v.wheel_inertia, h)
    values = {
        "h_sub": h, "n_sub": sim.substeps, "n_delay": delay_steps(axle, sim),
        "k_d": r.k_d, "k_o": r.k_o, "k_g": r.k_g, "i_w": r.i_w, "k_1": r.k1, "k_2": r.k2,
        "t_max": mo.t_max, "p_max": mo.p_max, "speed_max": mo.speed_max, "taper": mo.taper,
        "inv_decay": np.exp(-h / d.inverter_time_constant), "inv_mean": lag_mean(d.inverter_time_constant, h),
        "regen": d.regen_fraction,
        "k_c": c.torque_coefficient, "mu_s": c.mu_static, "mu_k": c.mu_kinetic,
        "omega_s": c.stribeck_speed, "stribeck_exp": c.stribeck_exponent,
        "cap_slip": c.capacity_slip, "cap_lock": c.capacity_lock, "fn_max": c.normal_force_max,
        "act_decay": np.exp(-h / c.actuator_time_constant), "act_mean": lag_mean(c.actuator_time_constant, h),
        "fn_open": d.clutch_open_force,
        "j_m": d.motor_side_inertia, "k_s": d.shaft_stiffness, "c_s": d.shaft_damping,
        "k_lock": d.lock_stiffness, "c_lock": d.lock_damping,
        "mass": v.mass, "i_z": v.yaw_inertia, "a": v.a, "b": v.b, "h_cg": v.cg_height,
        "track_f": v.track_front, "track_r": v.track_rear, "r_w": v.wheel_radius, "j_w": v.wheel_inertia,
        "drag": 0.5 * v.air_density * v.drag_area, "lift": 0.5 * v.air_density * v.lift_area,
        "aero_front": v.aero_front_fraction, "f_r": v.rolling_resistance, "v_rr": v.rolling_speed,
        "roll_front": v.roll_stiffness_front, "ackermann": v.ackermann,
        "gravity_x": v.mass * GRAVITY * np.sin(s.grade), "gravity_z": v.mass * GRAVITY * np.cos(s.grade),
        "c_kx": t.long_stiffness, "ky1": t.cornering_coefficient, "ky2": t.cornering_load_ratio,
        "fz0": t.nominal_load, "c_x": t.shape_long, "c_y": t.shape_lat,
        "e_x": t.curvature_long, "e_y": t.curvature_lat, "mu_load": t.friction_load_sensitivity,
        "peak_x": peak_input(t.shape_long, t.curvature_long), "peak_y": peak_input(t.shape_lat, t.curvature_lat),
        "sigma_x": t.relaxation_long, "sigma_y": t.relaxation_lat,
        "k_vlow": t.low_speed_damping, "v_low": t.low_speed, "slip_limit": t.slip_limit,
        "heat_capacity": th.heat_capacity, "heat_transfer": th.heat_transfer, "oil_temperature": th.oil_temperature,
        "mu": s.mu, "n_patch": len(s.patch_start), "phi": phi, "gamma": gam,
        "integral": integral, "dissipation": dissipation,
    }  # fmt: skip
    patches = (s.patch_start, s.patch_end, s.patch_mu_left, s.patch_mu_right)
    return PARAM_LAYOUT.pack(values, np.concatenate([np.asarray(a, dtype=np.float64) for a in patches]))


def initial_state(axle: AxleParams, sim: SimParams) -> NDArray[np.float64]:
    """Straight running at the scenario's initial speed: wheels and motors rolling, no slip, no twist."""
    r = axle.ratios
    x = np.zeros(STATE_LAYOUT.size + 2 * delay_steps(axle, sim))
    v0 = sim.scenario.initial_speed
    omega_w = v0 / sim.vehicle.wheel_radius
    x[X.vx] = v0
    x[X.omega_fl] = x[X.omega_fr] = omega_w
    x[X.driveline + D.omega_wl] = x[X.driveline + D.omega_wr] = omega_w
    x[X.driveline + D.omega_ml] = x[X.driveline + D.omega_mr] = omega_w * r.i_w
    x[X.temperature_1] = x[X.temperature_2] = sim.clutch_thermal.initial_temperature
    return x


@dataclasses.dataclass(frozen=True)
class Energy:
    """Energy account of the driveline since the start, J (motor side in, everything else out)."""

    motor: float  # ∫ΣT_m ω_m dt
    wheel: float  # ∫ΣT_r ω_w dt, delivered to the rear tires (rolling resistance included)
    clutch: float  # slip energy of both clutches (eq. 48), lock-coupling damping included
    shaft_damping: float  # ∫c_s Σφ̇² dt
    stored: float  # kinetic energy of motors and rear wheels plus spring energy of shafts and couplings

    def residual(self, start: Energy) -> float:
        """motor − wheel − clutch − damping − Δstored: zero for a closed balance."""
        return (
            (self.motor - start.motor)
            - (self.wheel - start.wheel)
            - (self.clutch - start.clutch)
            - (self.shaft_damping - start.shaft_damping)
            - (self.stored - start.stored)
        )


@dataclasses.dataclass(frozen=True)
class PackHeat:
    """Heat account of one clutch pack since the start, J."""

    heat_in: float  # the clutch's slip energy (eq. 48)
    stored: float  # C (T − T_initial)
    rejected: float  # ∫ hA (T − T_oil) dt, to the oil

    def residual(self) -> float:
        """heat in − stored − rejected: zero for a closed balance."""
        return self.heat_in - self.stored - self.rejected


class Plant:
    """The compiled plant with its parameters, state and outputs (module docstring)."""

    def __init__(self, axle: AxleParams, sim: SimParams) -> None:
        self.axle = axle
        self.sim = sim
        self.ratios: Ratios = axle.ratios
        self.dt = 1.0 / sim.rate_hz
        self.p = pack(axle, sim)
        self.x = initial_state(axle, sim)
        self.y = np.zeros(OUTPUT_LAYOUT.size)
        # the kernel's machine code for these argument types (compiled or loaded from numba's cache now)
        self._step = machine_code(k.step, (self.x.copy(), self.p, self.y.copy(), 0.0, 0.0, 0.0, 0.0, False, False, 0.0))

    @property
    def time(self) -> float:
        """Simulated time, s."""
        return float(self.x[X.time])

    @property
    def vx(self) -> float:
        """Longitudinal speed, m/s."""
        return float(self.x[X.vx])

    def step(
        self,
        t_m_left: float,
        t_m_right: float,
        f_n_c1: float,
        f_n_c2: float,
        lock_c1: bool,
        lock_c2: bool,
        steer: float,
    ) -> None:
        """Advance by one plant step 1/rate_hz under held commands (kernel.step; numbers and truth values)."""
        self._step(self.x, self.p, self.y, t_m_left, t_m_right, f_n_c1, f_n_c2, lock_c1, lock_c2, steer)

    def read(self, name: str) -> float:
        """One kernel output by its field name (``OUTPUTS``; ``mode`` as a float, never SAFE)."""
        return float(self.y[_INDEX[name]])

    def message_values(self, safe: bool) -> tuple[list[Any], list[Any]]:
        """The AxleState and VehicleState values after the header (``AXLE_STATE_FIELDS``, ``VEHICLE_STATE_FIELDS``).

        The kernel's outputs with the message's types: ``mode`` the ModeState code the clutches
        realize (SAFE while ``safe``), the ``clutch_locked_*`` bools.
        """
        v = self.y.tolist()
        v[Y.mode] = _SAFE if safe else int(v[Y.mode])
        v[Y.clutch_locked_c1] = v[Y.clutch_locked_c1] > 0.5
        v[Y.clutch_locked_c2] = v[Y.clutch_locked_c2] > 0.5
        return v[_AXLE_SPAN], v[_VEHICLE_SPAN]

    def pack_heat(self, clutch: int) -> PackHeat:
        """The heat account of clutch 1 or 2 (thermal.py)."""
        th = self.sim.clutch_thermal
        energy, temperature, rejected = (
            (X.e_clutch_1, X.temperature_1, X.heat_rejected_1) if clutch == 1
            else (X.e_clutch_2, X.temperature_2, X.heat_rejected_2)
        )  # fmt: skip
        return PackHeat(
            heat_in=float(self.x[energy]),
            stored=float(th.heat_capacity * (self.x[temperature] - th.initial_temperature)),
            rejected=float(self.x[rejected]),
        )

    def energy(self) -> Energy:
        """The driveline's energy account now."""
        x, d = self.x, self.sim.driveline
        dl = x[STATE_LAYOUT.span("driveline")]
        jm, jw = d.motor_side_inertia, self.sim.vehicle.wheel_inertia
        stored = 0.5 * (
            jm * (dl[D.omega_ml] ** 2 + dl[D.omega_mr] ** 2)
            + jw * (dl[D.omega_wl] ** 2 + dl[D.omega_wr] ** 2)
            + d.shaft_stiffness * (dl[D.phi_l] ** 2 + dl[D.phi_r] ** 2)
            + d.lock_stiffness * (dl[D.psi_1] ** 2 + dl[D.psi_2] ** 2)
        )
        return Energy(
            motor=float(x[X.e_motor]),
            wheel=float(x[X.e_wheel]),
            clutch=float(x[X.e_clutch_1] + x[X.e_clutch_2]),
            shaft_damping=float(x[X.e_shaft_damping]),
            stored=float(stored),
        )
