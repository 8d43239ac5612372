"""The layouts of the kernel's flat float64 arrays: one ordered list of named fields per array.

The compiled kernel (:mod:`eaxle_plant.kernel`) addresses its arrays only through the index
tuples generated here, ``x[X.vx]``, ``p[P.k_d]``, ``y[Y.motor_torque_left + i]``; numba freezes
these module-level tuples into the machine code as constants (globals are compile-time constants
to numba), so the lookups cost nothing at run time.

- :data:`STATE_LAYOUT` (``x``): time, body pose and velocities, front wheel speeds, tire deflections, the
  driveline block (:data:`DRIVELINE_STATE`), motor lag states, realized normal forces, clutch stick
  flags, the previous tire-force sums (for the quasi-static load transfer), energy accumulators,
  the clutch packs' temperatures and rejected heat, then the actuator delay line (2·n_delay slots,
  the open-ended tail).
- :data:`PARAM_LAYOUT` (``p``): scalars, the per-wheel road μ, then the driveline transition matrices Φ, Γ
  of the four clutch configurations, then the μ patches (the tail: start[n], end[n], mu_left[n],
  mu_right[n] for n = ``p[P.n_patch]`` patches).
- :data:`OUTPUT_LAYOUT` (``y``): every AxleState field after the header in message order, then every
  VehicleState field after the header in message order, then the clutch states. Each field names
  the message it fills; a block's elements fill ``<name>_<part>`` (``wheel_speed_fl`` …). The
  kernel fills every slot; :class:`eaxle_plant.plant.Plant` turns ``mode`` into SAFE while the
  inputs are held safe, and the ``clutch_locked_*`` flags into the message's bools.
- :data:`DRIVELINE_STATE`, :data:`DRIVELINE_INPUT`: the driveline's state and input vectors
  (:mod:`eaxle_plant.driveline`), a block inside ``x``.

A field is one slot, or a block of ``width`` slots (its ``parts`` name the elements where they have
names). Nothing else numbers a slot; ``test_layout.py`` checks the invariants (no overlap, sizes,
every message field exactly once).
"""

from __future__ import annotations

import collections
import dataclasses
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from eaxle_runtime.messages import AxleState, VehicleState

#: Wheel order of every per-wheel block: front-left, front-right, rear-left, rear-right.
WHEELS = ("fl", "fr", "rl", "rr")
#: The two messages the outputs fill (ROS 2 type names).
AXLE_STATE = AxleState.__msgtype__
VEHICLE_STATE = VehicleState.__msgtype__


@dataclasses.dataclass(frozen=True)
class Field:
    """One named slot or block of an array.

    ``parts`` name a block's elements (its width is then their number); ``message`` is the message
    type whose field(s) the slot fills.
    """

    name: str
    doc: str = ""
    width: int = 1
    parts: tuple[str, ...] = ()
    message: str | None = None

    def __post_init__(self) -> None:
        if self.parts and self.width not in (1, len(self.parts)):
            raise ValueError(f"field {self.name}: width {self.width} but {len(self.parts)} parts")
        if self.parts:
            object.__setattr__(self, "width", len(self.parts))
        if self.width < 1:
            raise ValueError(f"field {self.name}: width {self.width} < 1")

    @property
    def elements(self) -> tuple[str, ...]:
        """The names of the slots: the field's own name, or ``<name>_<part>`` per part."""
        if self.parts:
            return tuple(f"{self.name}_{part}" for part in self.parts)
        return (self.name,) if self.width == 1 else ()


class Layout:
    """Offsets of an ordered list of fields, optionally followed by an open-ended tail."""

    def __init__(self, array: str, fields: Sequence[Field], tail: Field | None = None) -> None:
        self.array = array
        self.fields = tuple(fields)
        self.tail = tail
        offsets: dict[str, int] = {}
        offset = 0
        for f in self.fields:
            if f.name in offsets:
                raise ValueError(f"layout {array}: field {f.name} declared twice")
            offsets[f.name] = offset
            offset += f.width
        #: Number of fixed slots; the tail (if any) starts here.
        self.size = offset
        if tail is not None:
            if tail.name in offsets:
                raise ValueError(f"layout {array}: field {tail.name} declared twice")
            offsets[tail.name] = offset
        self.offsets = offsets
        #: The index tuple the kernel uses: ``index.<field>`` is the field's first slot.
        self.index: Any = collections.namedtuple(f"{array}_index", tuple(offsets))(**offsets)

    def __iter__(self) -> Iterator[Field]:
        return iter(self.fields)

    def span(self, name: str) -> slice:
        """The slots of one fixed field."""
        start = self.offsets[name]
        width = next(f.width for f in self.fields if f.name == name)
        return slice(start, start + width)

    def elements(self) -> dict[str, int]:
        """Slot index of every named element (single slots and the parts of named blocks)."""
        return {e: self.offsets[f.name] + i for f in self.fields for i, e in enumerate(f.elements)}

    def message_fields(self, message: str) -> tuple[str, ...]:
        """The fields of ``message`` the layout fills, in slot order."""
        return tuple(e for f in self.fields if f.message == message for e in f.elements)

    def message_span(self, message: str) -> slice:
        """The contiguous slots that hold ``message``'s fields, in message order."""
        slots = [self.offsets[f.name] + i for f in self.fields if f.message == message for i in range(f.width)]
        if slots != list(range(slots[0], slots[0] + len(slots))):
            raise ValueError(f"layout {self.array}: the fields of {message} are not contiguous")
        return slice(slots[0], slots[-1] + 1)

    def pack(self, values: Mapping[str, ArrayLike], tail: ArrayLike = ()) -> NDArray[np.float64]:
        """The array with every fixed field from ``values`` (each exactly once, of its width), then ``tail``."""
        names = [f.name for f in self.fields]
        if set(values) != set(names):
            missing, unknown = sorted(set(names) - set(values)), sorted(set(values) - set(names))
            raise ValueError(f"layout {self.array}: missing fields {missing}, unknown fields {unknown}")
        rest = np.asarray(tail, dtype=np.float64).ravel()
        if rest.size and self.tail is None:
            raise ValueError(f"layout {self.array} has no tail")
        out = np.empty(self.size + rest.size)
        for f in self.fields:
            value = np.asarray(values[f.name], dtype=np.float64).ravel()
            if value.size != f.width:
                raise ValueError(f"layout {self.array}: field {f.name} has width {f.width}, got {value.size} values")
            out[self.span(f.name)] = value
        out[self.size :] = rest
        return out

    def describe(self) -> str:
        """Every field with its offset: what compiled code that uses this layout depends on."""
        rows = [f"{self.offsets[f.name]} {f!r}" for f in self.fields]
        return "\n".join([f"layout {self.array} size {self.size} tail {self.tail!r}", *rows])


def _scalars(*names: str) -> list[Field]:
    return [Field(n) for n in names]


DRIVELINE_STATE = Layout(
    "driveline_state",
    [
        Field("omega_ml", "left motor speed ω_mL (rad/s)"),
        Field("omega_mr", "right motor speed ω_mR (rad/s)"),
        Field("omega_wl", "rear-left wheel speed ω_wL (rad/s)"),
        Field("omega_wr", "rear-right wheel speed ω_wR (rad/s)"),
        Field("phi_l", "left half-shaft twist φ_L (eq. 42, rad)"),
        Field("phi_r", "right half-shaft twist φ_R (rad)"),
        Field("psi_1", "C1 lock-coupling angle ψ_1 = θ_dL − θ_oR (eq. 49, rad)"),
        Field("psi_2", "C2 lock-coupling angle ψ_2 = θ_dR − θ_oL (rad)"),
    ],
)
DRIVELINE_INPUT = Layout(
    "driveline_input",
    [
        Field("t_ml", "left motor torque T_mL (N·m)"),
        Field("t_mr", "right motor torque T_mR (N·m)"),
        Field("t_rl", "rear-left tire and rolling-resistance torque T_rL (N·m)"),
        Field("t_rr", "rear-right tire and rolling-resistance torque T_rR (N·m)"),
        Field("t_f1", "C1 sliding torque T_f1, sign of Δω_1 (eq. 46, N·m)"),
        Field("t_f2", "C2 sliding torque T_f2 (N·m)"),
    ],
)
#: Sizes of the driveline state and input vectors, and the clutch configurations (bit 0: C1 sticks,
#: bit 1: C2 sticks) that each get their transition matrices.
N_STATE = DRIVELINE_STATE.size
N_INPUT = DRIVELINE_INPUT.size
N_CONFIG = 4
#: Size of the driveline's state and held input together, z = [x_d; u] (the step integrals' argument).
N_AUG = N_STATE + N_INPUT

STATE_LAYOUT = Layout(
    "x",
    [
        Field("time", "simulated time (s)"),
        *_scalars("pos_x", "pos_y", "yaw", "vx", "vy", "yaw_rate", "distance"),
        Field("omega_fl", "front-left wheel speed (rad/s)"),
        Field("omega_fr", "front-right wheel speed (rad/s)"),
        Field("defl_long", "longitudinal tire deflections u (m)", parts=WHEELS),
        Field("defl_lat", "lateral tire deflections v (m)", parts=WHEELS),
        Field("driveline", "the driveline state (DRIVELINE_STATE)", parts=tuple(DRIVELINE_STATE.offsets)),
        Field("motor_torque_l", "inverter lag state, left (N·m)"),
        Field("motor_torque_r", "inverter lag state, right (N·m)"),
        Field("normal_force_1", "realized ball-ramp force of C1 (N)"),
        Field("normal_force_2", "realized ball-ramp force of C2 (N)"),
        Field("stuck_1", "1.0 while C1 sticks"),
        Field("stuck_2", "1.0 while C2 sticks"),
        Field("force_x_sum", "ΣF_x of the tires in body axes, last substep (N)"),
        Field("force_y_sum", "ΣF_y of the tires in body axes, last substep (N)"),
        Field("e_motor", "∫ΣT_m ω_m dt (J)"),
        Field("e_wheel", "∫ΣT_r ω_w dt of the rear wheels' resisting torque (J)"),
        Field("e_clutch_1", "slip energy of C1 (J)"),
        Field("e_clutch_2", "slip energy of C2 (J)"),
        Field("e_shaft_damping", "∫c_s Σφ̇² dt (J)"),
        Field("temperature_1", "C1 pack temperature (°C)"),
        Field("temperature_2", "C2 pack temperature (°C)"),
        Field("heat_rejected_1", "heat C1's pack gave to the oil (J)"),
        Field("heat_rejected_2", "heat C2's pack gave to the oil (J)"),
        Field("ring_pos", "next slot of the delay line"),
    ],
    tail=Field("ring", "ball-ramp delay line: n_delay commands of C1, then n_delay of C2 (N)"),
)

PARAM_LAYOUT = Layout(
    "p",
    [
        Field("h_sub", "substep (s)"),
        Field("n_sub", "substeps per plant step"),
        Field("n_delay", "ball-ramp dead time in plant steps"),
        *_scalars("k_d", "k_o", "k_g", "i_w", "k_1", "k_2", "t_max", "p_max", "speed_max", "taper"),
        Field("inv_decay", "e^{−h_sub/τ_inv}"),
        Field("inv_mean", "(τ_inv/h_sub)(1 − e^{−h_sub/τ_inv}): the lag's mean over a substep"),
        Field("regen", "braking share of the envelope"),
        Field("k_c", "K_c (m)"),
        *_scalars("mu_s", "mu_k", "omega_s", "stribeck_exp", "cap_slip", "cap_lock", "fn_max"),
        Field("act_decay", "e^{−h_sub/τ_a}"),
        Field("act_mean", "(τ_a/h_sub)(1 − e^{−h_sub/τ_a})"),
        Field("fn_open", "normal force below which a clutch neither sticks nor slips (N)"),
        *_scalars("j_m", "k_s", "c_s", "k_lock", "c_lock", "mass", "i_z"),
        Field("a", "CG to front axle (m)"),
        Field("b", "CG to rear axle (m)"),
        *_scalars("h_cg", "track_f", "track_r", "r_w", "j_w"),
        Field("drag", "½ρC_dA (kg/m)"),
        Field("lift", "½ρC_lA (kg/m)"),
        *_scalars("aero_front", "f_r", "v_rr", "roll_front", "ackermann"),
        Field("gravity_x", "m g sin θ (N)"),
        Field("gravity_z", "m g cos θ (N)"),
        Field("c_kx", "K_x/F_z"),
        *_scalars("ky1", "ky2", "fz0", "c_x", "c_y", "e_x", "e_y"),
        Field("mu_load", "p_D: friction μ (1 + p_D (F_z − F_z0)/F_z0) at the tire's load"),
        Field("peak_x", "B x at the pure-slip peak, longitudinal"),
        Field("peak_y", "B x at the pure-slip peak, lateral"),
        *_scalars("sigma_x", "sigma_y", "k_vlow", "v_low", "slip_limit"),
        Field("mu", "road μ under each wheel outside the patches", parts=WHEELS),
        Field("heat_capacity", "C of one clutch pack (J/K)"),
        Field("heat_transfer", "hA from a pack to the oil (W/K)"),
        Field("oil_temperature", "T_oil (°C)"),
        Field("n_patch", "number of μ patches"),
        Field("phi", "Φ_c = e^{A_c h} per configuration, row-major", width=N_CONFIG * N_STATE * N_STATE),
        Field("gamma", "Γ_c = ∫₀ʰ e^{A_c s} ds B per configuration, row-major", width=N_CONFIG * N_STATE * N_INPUT),
        Field("integral", "S_c with ∫₀ʰ x_d ds = S_c [x_d; u], per configuration", width=N_CONFIG * N_STATE * N_AUG),
        Field(
            "dissipation",
            "W_ck: energy damper k (shafts, C1's, C2's coupling) dissipates over h = zᵀ W_ck z, z = [x_d; u]",
            width=N_CONFIG * 3 * N_AUG * N_AUG,
        ),
    ],
    tail=Field("patch", "μ patches: start[n], end[n], mu_left[n], mu_right[n] (m, m, 1, 1)"),
)


def _axle(name: str, doc: str = "") -> Field:
    return Field(name, doc, message=AXLE_STATE)


def _vehicle(name: str, parts: tuple[str, ...] = ()) -> Field:
    return Field(name, parts=parts, message=VEHICLE_STATE)


OUTPUT_LAYOUT = Layout(
    "y",
    [
        _axle("mode", "the mode the clutch states realize (Table 2; Plant: SAFE while held safe)"),
        *(_axle(f"motor_{q}_{s}") for q in ("speed", "torque", "torque_limit") for s in ("left", "right")),
        *(_axle(f"{q}_speed_{s}") for q in ("split_ring", "output", "wheel") for s in ("left", "right")),
        _axle("wheel_torque_left", "static mapping of the realized torques (eq. 15)"),
        _axle("wheel_torque_right", "static mapping of the realized torques (eq. 15)"),
        _axle("shaft_torque_left"),
        _axle("shaft_torque_right"),
        *(_axle(f"clutch_{q}_{c}") for q in ("torque", "slip_speed", "normal_force") for c in ("c1", "c2")),
        _axle("clutch_locked_c1", "1.0 while C1 sticks (a bool in the message)"),
        _axle("clutch_locked_c2", "1.0 while C2 sticks (a bool in the message)"),
        *(_axle(f"clutch_{q}{c}") for q in ("slip_power", "energy") for c in ("", "_c1", "_c2")),
        _axle("clutch_temperature_c1", "C1's pack temperature (thermal.py)"),
        _axle("clutch_temperature_c2", "C2's pack temperature (thermal.py)"),
        *(_vehicle(n) for n in ("x", "y", "yaw", "vx", "vy", "yaw_rate", "ax", "ay", "steer_angle", "distance")),
        *(_vehicle(q, WHEELS) for q in ("wheel_speed", "normal_load", "slip_ratio", "slip_angle", "fx", "fy", "mu")),
        Field("clutch_state_c1", "0 open, 1 slip, 2 lock (ModeState STATE_* codes)"),
        Field("clutch_state_c2", "0 open, 1 slip, 2 lock (ModeState STATE_* codes)"),
    ],
)

#: The index tuples the kernel uses.
X = STATE_LAYOUT.index
P = PARAM_LAYOUT.index
Y = OUTPUT_LAYOUT.index
D = DRIVELINE_STATE.index
U = DRIVELINE_INPUT.index
#: Every layout the compiled code freezes (the kernel's cache stamp covers them).
LAYOUTS = (STATE_LAYOUT, PARAM_LAYOUT, OUTPUT_LAYOUT, DRIVELINE_STATE, DRIVELINE_INPUT)
