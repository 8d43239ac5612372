"""The arrays' layouts: they tile their arrays, the outputs are the messages' fields, the kernel fills what they say."""

from __future__ import annotations

import numpy as np
import pytest

from eaxle_model.modes import Mode, realized_mode
from eaxle_model.statics import wheel_torques
from eaxle_plant import kernel, layout
from eaxle_plant.driveline import transition_matrices
from eaxle_plant.layout import (
    AXLE_STATE,
    LAYOUTS,
    OUTPUT_LAYOUT,
    PARAM_LAYOUT,
    STATE_LAYOUT,
    VEHICLE_STATE,
    Field,
    Layout,
    P,
    X,
    Y,
)
from eaxle_plant.plant import AXLE_STATE_FIELDS, OUTPUTS, VEHICLE_STATE_FIELDS, Plant, delay_steps
from eaxle_runtime.backend import EMBEDDED
from eaxle_runtime.messages import AxleState, Header, VehicleState
from eaxle_runtime.msgs import message_types

from .helpers import constant, params, run

TYPES = message_types()


@pytest.mark.parametrize("lay", LAYOUTS, ids=lambda lay: lay.array)
def test_fields_tile_the_array(lay: Layout) -> None:
    """Each field starts where the one before ends: no overlap, no gap, the size is the sum of the widths."""
    end = 0
    for f in lay:
        assert lay.offsets[f.name] == end, f.name
        assert getattr(lay.index, f.name) == end and lay.span(f.name) == slice(end, end + f.width)
        end += f.width
    assert lay.size == end == sum(f.width for f in lay)
    if lay.tail is not None:
        assert getattr(lay.index, lay.tail.name) == lay.size  # the open-ended tail starts after the fixed part
    names = [e for f in lay for e in f.elements]
    assert len(names) == len(set(names))
    assert sorted(lay.elements().values()) == sorted(set(lay.elements().values()))


def test_outputs_are_the_messages_fields_each_once() -> None:
    """y holds every AxleState and every VehicleState field after the header exactly once, in message order."""
    assert list(AXLE_STATE_FIELDS) == TYPES.fields(AXLE_STATE)[1:]
    assert list(VEHICLE_STATE_FIELDS) == TYPES.fields(VEHICLE_STATE)[1:]
    axle, vehicle = OUTPUT_LAYOUT.message_span(AXLE_STATE), OUTPUT_LAYOUT.message_span(VEHICLE_STATE)
    assert list(OUTPUTS[axle]) == list(AXLE_STATE_FIELDS) and list(OUTPUTS[vehicle]) == list(VEHICLE_STATE_FIELDS)
    assert len(OUTPUTS) == OUTPUT_LAYOUT.size == len(set(OUTPUTS))


def test_message_span_refuses_scattered_fields() -> None:
    lay = Layout("t", [Field("a", message="M"), Field("b"), Field("c", message="M")])
    with pytest.raises(ValueError, match="not contiguous"):
        lay.message_span("M")


def test_declaration_errors() -> None:
    with pytest.raises(ValueError, match="declared twice"):
        Layout("t", [Field("a"), Field("a", width=2)])
    with pytest.raises(ValueError, match="declared twice"):
        Layout("t", [Field("a")], tail=Field("a"))
    with pytest.raises(ValueError, match="parts"):
        Field("a", width=3, parts=("l", "r"))
    assert Field("w", parts=layout.WHEELS).width == 4 and Field("w", parts=layout.WHEELS).elements[2] == "w_rl"


def test_pack_takes_every_field_once_with_its_width() -> None:
    lay = Layout("t", [Field("a"), Field("b", parts=("l", "r"))], tail=Field("rest"))
    assert lay.pack({"a": 1.0, "b": [2.0, 3.0]}, [4.0, 5.0]).tolist() == [1.0, 2.0, 3.0, 4.0, 5.0]
    with pytest.raises(ValueError, match=r"missing fields \['b'\], unknown fields \['c'\]"):
        lay.pack({"a": 1.0, "c": 2.0})
    with pytest.raises(ValueError, match="field b has width 2, got 1 values"):
        lay.pack({"a": 1.0, "b": 2.0})
    with pytest.raises(ValueError, match="no tail"):
        Layout("u", [Field("a")]).pack({"a": 1.0}, [1.0])


def test_arrays_have_the_layout_sizes_and_values() -> None:
    axle, sim = params("scenario1_split_mu")
    p = Plant(axle, sim)
    s = sim.scenario
    n_patch = len(s.patch_start)
    assert p.x.size == STATE_LAYOUT.size + 2 * delay_steps(axle, sim) and p.y.size == OUTPUT_LAYOUT.size
    assert p.p.size == PARAM_LAYOUT.size + 4 * n_patch and p.p[P.n_patch] == n_patch
    assert p.p[P.mass] == sim.vehicle.mass and p.p[P.k_d] == axle.ratios.k_d and p.p[P.taper] == axle.motor.taper
    assert p.p[PARAM_LAYOUT.span("mu")].tolist() == list(s.mu)
    phi, gam = transition_matrices(axle.ratios, sim.driveline, sim.vehicle.wheel_inertia, p.dt / sim.substeps)
    assert np.array_equal(p.p[PARAM_LAYOUT.span("phi")], phi.ravel())
    assert np.array_equal(p.p[PARAM_LAYOUT.span("gamma")], gam.ravel())
    assert p.p[P.patch :].tolist() == [*s.patch_start, *s.patch_end, *s.patch_mu_left, *s.patch_mu_right]
    assert p.x[X.vx] == p.vx == s.initial_speed


def test_kernel_fills_every_output() -> None:
    """After a step every slot of the output layout is written."""
    p = Plant(*params(None, {"scenario.initial_speed": 5.0}))
    p.y[:] = np.nan
    p.step(20.0, 10.0, 900.0, 0.0, False, True, 0.02)
    for f in OUTPUT_LAYOUT:
        assert np.isfinite(p.y[OUTPUT_LAYOUT.span(f.name)]).all(), f.name
    assert p.read("vx") == p.y[Y.vx] and p.read("fx_rr") == p.y[Y.fx + 3] and p.read("mu_fl") == p.y[Y.mu]


def test_kernel_mode_is_the_realized_mode() -> None:
    """The mode the kernel reports is Table 2's for the clutch states it reports, in every mode."""
    seen = set()
    for f_n1, f_n2, lock1, lock2 in ((0.0, 0.0, False, False), (900.0, 0.0, False, False),
                                     (0.0, 0.0, True, False), (900.0, 900.0, False, False)):  # fmt: skip
        p = Plant(*params(None, {"scenario.initial_speed": 5.0}))
        for _ in range(300):
            p.step(15.0, 5.0, f_n1, f_n2, lock1, lock2, 0.0)
            s1, s2 = int(p.read("clutch_state_c1")), int(p.read("clutch_state_c2"))
            mode = p.message_values(safe=False)[0][AXLE_STATE_FIELDS.index("mode")]
            assert mode == realized_mode(s1, s2, False)
            seen.add(mode)
    assert seen >= {Mode.MODE_1, Mode.MODE_2A, Mode.MODE_2B, Mode.MODE_3}


def test_driveline_step_is_phi_x_plus_gamma_u() -> None:
    """The kernel's exact driveline step reads its block and the transition matrices where the layout puts them."""
    p = Plant(*params())
    rng = np.random.default_rng(5)
    d = STATE_LAYOUT.span("driveline")
    phi = p.p[PARAM_LAYOUT.span("phi")].reshape(layout.N_CONFIG, layout.N_STATE, layout.N_STATE)
    gam = p.p[PARAM_LAYOUT.span("gamma")].reshape(layout.N_CONFIG, layout.N_STATE, layout.N_INPUT)
    for config in range(layout.N_CONFIG):
        x0 = rng.normal(size=layout.N_STATE)
        u = tuple(rng.normal(size=layout.N_INPUT) * 100.0)
        p.x[d] = x0
        kernel._advance_driveline(p.x, p.p, config, u)
        assert p.x[d] == pytest.approx(phi[config] @ x0 + gam[config] @ np.array(u), rel=1e-12, abs=1e-12)


def test_message_values_build_both_messages() -> None:
    p = Plant(*params(None, {"scenario.initial_speed": 5.0}))
    for _ in range(300):
        p.step(15.0, 5.0, 0.0, 0.0, True, False, 0.01)
    axle, vehicle = p.message_values(safe=False)
    header = Header()
    a = AxleState(header=header, **dict(zip(AXLE_STATE_FIELDS, axle, strict=True)))
    v = VehicleState(header=header, **dict(zip(VEHICLE_STATE_FIELDS, vehicle, strict=True)))
    assert a == EMBEDDED.stamped(AxleState, AXLE_STATE_FIELDS)(header, axle)
    assert a.motor_torque_left == p.read("motor_torque_left") and a.clutch_energy_c1 == p.read("clutch_energy_c1")
    assert a.mode == Mode.MODE_2B and a.clutch_locked_c1 is True and a.clutch_locked_c2 is False
    t_w = wheel_torques(p.ratios, a.motor_torque_left, a.motor_torque_right, a.clutch_torque_c1, a.clutch_torque_c2)
    assert (a.wheel_torque_left, a.wheel_torque_right) == t_w
    assert v.vx == p.vx and v.steer_angle == 0.01 and v.fy_fl == p.read("fy_fl") and v.mu_rr == p.read("mu_rr")
    assert p.message_values(safe=True)[0][AXLE_STATE_FIELDS.index("mode")] == Mode.SAFE


def test_compiled_envelope_is_eaxle_models() -> None:
    """The kernel compiles eaxle_model.envelope.torque_limit in (its cache stamp covers that source)."""
    env = params()[0].motor
    # constant torque, constant power (above 32.7 m/s), the taper (above 39.1 m/s), beyond the maximum (41.1 m/s)
    for speed in (0.0, 10.0, 30.0, 36.0, 40.0, 42.0):
        p = Plant(*params(None, {"scenario.initial_speed": speed}))
        rec = run(p, 0.01, constant((0.0, 0.0, 0.0, 0.0, False, False, 0.0)),
                  ("motor_speed_left", "motor_torque_limit_left"))  # fmt: skip
        # the limit that bound each step: the envelope at the speed the step started from
        limits = np.array([env.limit(w) for w in rec["motor_speed_left"][:-1]])
        assert rec["motor_torque_limit_left"][1:] == pytest.approx(limits, rel=1e-15)
        assert (limits.min() > 0.0) == (speed < 41.0)
