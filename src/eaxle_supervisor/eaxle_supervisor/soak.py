"""Soak of the mode logic: many random input sequences, every safety property checked on every step.

A sequence is a list of segments; a segment holds one input regime for 1 to 120 steps of a car that
is consistent by the kinematics (motor and clutch speeds from v_x, the wheel slips and the turn,
eq. 47): forward or reversing speeds up to 35 m/s, split-μ slips, turns that reverse a clutch's
slip, TV requests beyond the Mode 1 boundary, park requests, /diagnostics faults, SetMode requests
(valid and refused codes, kept as the node keeps them), inputs that stop arriving, input ages that
are NaN, negative or infinite, clutch temperatures that rise through the limit and cool again, a NaN,
±inf or ±10⁹ in any number, and steps whose dt is NaN, infinite or negative. The same space is
drawn by hypothesis in ``test/test_safety.py`` (with shrinking) and here by :class:`random.Random`
(for volume); :class:`~eaxle_supervisor.safety.Monitor` checks it.

``python -m eaxle_supervisor.soak [--sequences 100000] [--seed 1] [--params FILE …]`` prints, per
property, how many steps it was checked on and how many violated it, and exits 1 on any violation
(each printed with its sequence number: ``--seed S --first K --sequences 1`` replays sequence K).
"""

from __future__ import annotations

import argparse
import collections
import math
import random
import sys
import time
from collections.abc import Sequence
from typing import Any, NamedTuple, Protocol, TypeVar

from eaxle_model.axle import default_file
from eaxle_model.gears import Ratios
from eaxle_model.kinematics import unit_speeds
from eaxle_model.modes import Fault
from eaxle_params import paramfile
from eaxle_params.schema import ParameterError, build
from eaxle_runtime.host import package_file
from eaxle_supervisor.forcing import MODE_AUTO, from_request
from eaxle_supervisor.fsm import Supervisor
from eaxle_supervisor.params import SupervisorParams
from eaxle_supervisor.safety import NUMBERS, PROPERTIES, Monitor, has_non_finite
from eaxle_supervisor.signals import Forced, Inputs, Outputs

T = TypeVar("T")
#: The supervisor's parameter files: the shared axle, then its own defaults.
DEFAULT_FILES = (default_file(), package_file("eaxle_supervisor", "config/supervisor.yaml"))
WHEEL_RADIUS = 0.22  # m, only to turn a speed into plausible motor speeds
DT = 0.01  # s, the shipped 100 Hz


class Chooser(Protocol):
    """Where the random choices come from: :class:`random.Random`, or hypothesis's draws in the test."""

    def choice(self, seq: Sequence[T]) -> T: ...
    def uniform(self, a: float, b: float) -> float: ...
    def randint(self, a: int, b: int) -> int: ...


def car_inputs(
    ratios: Ratios,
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
    forced: Forced | None = None,
) -> Inputs:
    """Inputs of a healthy car at v_x; ``turn`` = ω_wR/ω_wL, motor speeds by eq. 36, clutch slips by eq. 47."""
    w_left = v_x * ratios.i_w / WHEEL_RADIUS * (1.0 + slip_rl)
    w_right = v_x * ratios.i_w / WHEEL_RADIUS * (1.0 + slip_rr) * turn
    d_left, o_left = unit_speeds(ratios, w_left)
    d_right, o_right = unit_speeds(ratios, w_right)
    return Inputs(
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
        forced=forced,
    )


class Segment(NamedTuple):
    """One input regime held for ``steps`` steps."""

    inp: Inputs  # the clutch temperatures and the input age are replaced step by step
    steps: int
    silent: bool  # no message arrives: the input age grows by dt each step
    age: float | None  # an input age anomaly held for the segment (NaN, negative, inf), None for none
    temperature: float | None  # °C of both packs at the segment's start, None to go on from the last step
    heating: float  # K/s the packs' temperature changes by over the segment
    bad: tuple[str, float] | None  # a number of the inputs replaced by a NaN, ±inf or ±10⁹ for the segment
    request: tuple[int, int] | None  # a SetMode request (mode, clutch code) at the segment's start
    first_dt: float  # dt of the segment's first step (DT, or NaN, ±inf, negative)


def draw_segment(c: Chooser, ratios: Ratios) -> Segment:
    """One segment of the soak's input space."""
    lam = ratios.lam
    magnitude = c.choice([0.0, 0.02, 0.2, 1.0, 5.5, 7.5, 8.5, 20.0, 30.0, c.uniform(0.0, 35.0)])
    # motor speeds within their plausible range (large slips and sharp turns only at low speeds)
    slips = [0.0, 0.05, 0.5, 1.5, lam - 1.0] if magnitude < 10.0 else [0.0, 0.05, 0.2]
    turns = [1.0, 1.1, 2.0, 1.2 * lam] if magnitude < 25.0 else [1.0, 1.1]
    inp = car_inputs(
        ratios,
        c.choice([1.0, -1.0]) * magnitude,
        slip_rl=c.choice(slips),
        slip_rr=c.choice(slips),
        turn=c.choice(turns),
        torque_request=c.choice([0.0, 3.0, 100.0, 480.0]),
        park_request=c.choice([False, True]),
        delta_tw_request=c.choice([-300.0, -150.0, -50.0, 0.0, 50.0, 150.0, 300.0]),
        mode2a=c.choice([105.0, 350.0]),
        fx_rr=c.choice([0.0, 600.0]),
        diagnostic=c.choice([Fault.NONE] * 27 + [Fault.MOTOR, Fault.CAN_TIMEOUT, Fault.ACTUATOR]),
    )
    bad = None
    if c.randint(0, 19) == 0:
        bad = (c.choice(NUMBERS), c.choice([math.nan, math.inf, -math.inf, 1e9, -1e9]))
    request = None
    if c.randint(0, 2) == 0:
        request = (c.choice([0, 1, 2, 3, 4, MODE_AUTO, MODE_AUTO, 7]), c.choice([0, 1, 2, 3, 9]))
    return Segment(
        inp,
        c.choice([1, 2, 5, 10, 30, 60, 120]),
        silent=c.randint(0, 24) == 0,
        age=c.choice([None] * 46 + [math.nan, -0.001, -math.inf, math.inf]),
        temperature=c.choice([None, None, None, 80.0, 140.0, 165.0, 175.0, 250.0]),
        heating=c.choice([-400.0, -40.0, 0.0, 0.0, 40.0, 400.0]),
        bad=bad,
        request=request,
        first_dt=c.choice([DT] * 36 + [math.nan, math.inf, -math.inf, -DT]),
    )


def draw_sequence(c: Chooser, ratios: Ratios, max_segments: int = 10) -> list[Segment]:
    """A sequence of 1 to ``max_segments`` segments."""
    return [draw_segment(c, ratios) for _ in range(c.randint(1, max_segments))]


def run_sequence(
    sup: Supervisor, monitor: Monitor, sequence: list[Segment], tally: collections.Counter[str] | None = None
) -> list[tuple[int, str, Inputs]]:
    """Step ``sup`` from its initial state through ``sequence``; every (step, property, inputs) violated.

    ``tally`` counts the steps by the output's mode and by what was unusual in their inputs.
    """
    monitor.restart()
    state = sup.initial()
    forced: Forced | None = None
    temperature = 80.0
    leave = sup.params.thermal.temperature_limit - sup.params.thermal.leave_margin
    found = []
    k = 0
    for seg in sequence:
        if seg.request is not None:
            accepted, target, _ = from_request(*seg.request)
            forced = target if accepted else forced
            if tally is not None:
                tally["SetMode requests accepted" if accepted else "SetMode requests refused"] += 1
        age = 0.001
        temperature = temperature if seg.temperature is None else seg.temperature
        for i in range(seg.steps):
            dt = seg.first_dt if i == 0 else DT
            temperature += seg.heating * DT
            age = age + DT if seg.silent else 0.001
            inp = seg.inp._replace(
                input_age=age if seg.age is None else seg.age,
                temperature_c1=temperature,
                temperature_c2=temperature,
                forced=forced,
            )
            if seg.bad is not None:
                bad: dict[str, Any] = {seg.bad[0]: seg.bad[1]}
                inp = inp._replace(**bad)
            state, out = sup.step(state, inp, dt)
            found += [(k, prop.__name__, inp) for prop in monitor.observe(inp, dt, state, out)]
            k += 1
            if tally is not None:
                tally.update(_kinds(inp, dt, out, leave))
    return found


def _kinds(inp: Inputs, dt: float, out: Outputs, leave: float) -> list[str]:
    """What a step counts as in the tally (``leave``: the temperature 2A is left from)."""
    mode = out.mode.label
    kinds = [f"steps in mode {mode}"]
    if inp.v_x < 0.0:
        kinds.append(f"steps reversing in mode {mode}")
    if not 0.0 <= dt < math.inf:
        kinds.append("steps with a NaN, infinite or negative dt")
    if has_non_finite(inp, DT):
        kinds.append("steps with a NaN or infinite input")
    if not inp.input_age >= 0.0 or inp.input_age == math.inf:
        kinds.append("steps with a NaN, negative or infinite input age")
    if inp.forced is not None:
        kinds.append("steps forced")
    if not max(inp.temperature_c1, inp.temperature_c2) < leave:
        kinds.append("steps with a pack at or above the leave temperature (or not a number)")
    if out.reason == "clutch temperature limit":
        kinds.append(f"steps in mode {mode} after 2A was left for the clutch temperature limit")
    return kinds


def load_params(extra: Sequence[str]) -> SupervisorParams:
    """The shipped supervisor parameters, then ``extra`` parameter files (the supervisor's section)."""
    values = paramfile.for_node("supervisor", (*DEFAULT_FILES, *extra))
    return build(SupervisorParams, values.values, values.sources, allow_unknown=True)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m eaxle_supervisor.soak``: the soak; 0 without violations, 1 with, 2 on bad options."""
    parser = argparse.ArgumentParser(
        prog="python -m eaxle_supervisor.soak",
        description="Step the supervisor through random input sequences (forward and reversing speeds, "
        "non-finite numbers, bad input ages and dt, timeouts, /diagnostics faults, forced modes, SetMode "
        "requests, clutch temperatures through the limit) and check every safety property of "
        "eaxle_supervisor.safety on every step.",
    )
    parser.add_argument("--sequences", type=int, default=100_000, help="how many sequences (default 100000)")
    parser.add_argument("--seed", type=int, default=1, help="seed; sequence K uses the seed 'SEED:K' (default 1)")
    parser.add_argument("--first", type=int, default=0, help="number of the first sequence (to replay one)")
    parser.add_argument("--params", action="append", default=[], metavar="FILE", help="extra parameter file")
    parser.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    args = parser.parse_args(argv)
    if args.sequences < 1 or args.first < 0:
        parser.error(f"--sequences must be ≥ 1 and --first ≥ 0 (got {args.sequences}, {args.first})")
    try:
        p = load_params(args.params)
    except (ParameterError, OSError) as exc:
        print(f"soak: {exc}", file=sys.stderr)
        return 2
    sup = Supervisor(p)
    monitor = Monitor(p)
    tally: collections.Counter[str] = collections.Counter()
    steps = 0
    shown = 0
    start = time.monotonic()
    report_every = max(1, args.sequences // 20)
    for n in range(args.first, args.first + args.sequences):
        sequence = draw_sequence(random.Random(f"{args.seed}:{n}"), p.axle.ratios)
        for k, name, inp in run_sequence(sup, monitor, sequence, tally):
            if shown < 10:
                print(f"violation {name} in sequence {n} at step {k}: {inp}")
                shown += 1
        steps += sum(seg.steps for seg in sequence)
        done = n - args.first + 1
        if not args.quiet and done % report_every == 0:
            rate = steps / max(time.monotonic() - start, 1e-9)
            print(f"soak: {done}/{args.sequences} sequences, {steps} steps ({rate:.0f} steps/s)", file=sys.stderr)
    elapsed = time.monotonic() - start
    print(f"sequences {args.sequences} steps {steps} seed {args.seed} seconds {elapsed:.1f}")
    for kind, count in sorted(tally.items()):
        print(f"tally {count} {kind}")
    for prop in PROPERTIES:
        name = prop.__name__
        print(f"property {name} checks {monitor.checks[name]} violations {monitor.violations[name]}")
    total = sum(monitor.violations.values())
    print(f"violations {total}")
    return 1 if total else 0


if __name__ == "__main__":
    sys.exit(main())
