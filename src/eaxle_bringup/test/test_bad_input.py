"""Bad input to every ``eaxle`` command: one line on stderr naming what was wrong, a non-zero exit, no traceback.

Each row is a command line with placeholders for prepared files: ``{f[NAME]}`` a parameter file of
:data:`FILES`, ``{bag}`` a small recorded run, ``{cut}``/``{corrupt}``/``{random}`` damaged bags,
``{file}`` a regular file, ``{ro}`` a read-only folder (a read-only tmpfs where we may mount one),
``{full}`` a folder on a full file system (a tmpfs filled up), ``{tmp}`` the row's own empty folder.
The command runs in-process (``eaxle_bringup.cli.main``); the row passes when the exit status is
the one given, stderr is exactly one line, it holds every fragment given and no ``Traceback``.
A few rows run again as real processes of the ``eaxle`` console script, and Ctrl-C is sent to
``eaxle run`` at several points of its start-up.

What the file-system rows simulate: ``{ro}`` is a read-only tmpfs and ``{full}`` a 256 kB tmpfs
filled up before the run (real ``EROFS`` and ``ENOSPC`` from the kernel); mounting needs root, so
elsewhere ``{full}`` rows skip and ``{ro}`` is a mode-555 folder (which root could still write).
Stdout into ``/dev/full`` (``ENOSPC`` on every write, no mount needed) runs everywhere.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import shlex
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from eaxle_bringup.cli import main
from eaxle_runtime.graph import Graph
from eaxle_runtime.interface import MODE
from eaxle_runtime.messages import ModeState
from eaxle_runtime.recorder import Recorder

SIM = "sim:\n  ros__parameters:\n"
#: parameter files, each bad in one way (text, or bytes where the encoding is the point)
FILES: dict[str, str | bytes] = {
    "binary": bytes(range(256)) * 8,
    "nul": SIM + "    rate_hz: 1000.0\0\0\n",
    "latin1": (SIM + '    scenario:\n      description: "Straße"\n').encode("latin-1"),
    "utf16": (SIM + "    rate_hz: 1000.0\n").encode("utf-16"),
    "empty": "",
    "comments": "# nothing but a comment\n",
    "list": "- sim\n- supervisor\n",
    "scalar": "hello\n",
    "unclosed": "sim: [\n",
    "tabs": "sim:\n\tros__parameters: {}\n",
    "noros": "sim:\n  rate_hz: 1000.0\n",
    "rosnotmap": "sim:\n  ros__parameters: 3\n",
    "dupkey": SIM + "    rate_hz: 1000.0\n    rate_hz: 500.0\n",
    "dupnode": SIM + "    rate_hz: 1000.0\n" + SIM + "    rate_hz: 500.0\n",
    "dupnested": SIM + "    scenario:\n      duration: 1.0\n      duration: 2.0\n",
    "unknown_node": "nonode:\n  ros__parameters:\n    x: 1.0\n",
    "unknown_key": SIM + "    no_such: 1.0\n",
    "unknown_wild": "/**:\n  ros__parameters:\n    axle:\n      motr:\n        t_max: 21.0\n",
    "int_for_double": SIM + "    rate_hz: 1000\n",
    "nan": SIM + "    rate_hz: .nan\n",
    "namespaced": "/eaxle/sim:\n  ros__parameters:\n    rate_hz: 1000.0\n",
    "int_key": SIM + "    1: 2.0\n",
    "forced_2b": "supervisor:\n  ros__parameters:\n    forced_mode: 2B\n",
    "supervisor_only": "supervisor:\n  ros__parameters:\n    rate_hz: 100.0\n",
    "axle_unknown": "/**:\n  ros__parameters:\n    axle:\n      no_such: 1.0\n",
}

RUN = "run scenario1_split_mu --mode 2B --clutch C1 --duration 0.05"
SEARCH = "design search --lambda 1.7 --iw 11.5"
REPLAY = "can replay {bag} --interface virtual --channel bad-input"
GRAPH = "graph scenario1_split_mu"


@dataclasses.dataclass(frozen=True)
class Bad:
    """One bad command line: the exit status it must end with and what its one line must say."""

    argv: str
    says: tuple[str, ...] = ()
    status: int = 2

    def __str__(self) -> str:
        return self.argv


def bad(argv: str, *says: str, status: int = 2) -> Bad:
    return Bad(argv, says, status)


ROWS = [
    # ---- eaxle run: the scenario --------------------------------------------------------------
    bad("run no_such_scenario", "no_such_scenario", "scenario1_split_mu"),
    bad("run {tmp}/missing.yaml", "missing.yaml"),
    bad("run {f[empty]}", "empty.yaml", "no parameters"),
    bad("run {f[comments]}", "comments.yaml", "no parameters"),
    bad("run {f[binary]}", "binary.yaml", "UTF-8"),
    bad("run {f[nul]}", "nul.yaml"),
    bad("run {f[latin1]}", "latin1.yaml", "UTF-8"),
    bad("run {f[utf16]}", "utf16.yaml", "UTF-8"),
    bad("run {f[list]}", "list.yaml"),
    bad("run {f[scalar]}", "scalar.yaml"),
    bad("run {f[unclosed]}", "unclosed.yaml", "YAML"),
    bad("run {f[tabs]}", "tabs.yaml", "YAML"),
    bad("run {f[noros]}", "noros.yaml", "ros__parameters"),
    bad("run {f[rosnotmap]}", "rosnotmap.yaml", "ros__parameters"),
    bad("run {f[dupkey]}", "dupkey.yaml", "duplicate", "rate_hz"),
    bad("run {f[dupnode]}", "dupnode.yaml", "duplicate", "sim"),
    bad("run {f[dupnested]}", "dupnested.yaml", "duplicate", "duration"),
    bad("run {f[unknown_node]}", "unknown_node.yaml", "not a scenario"),
    bad("run {f[unknown_key]}", "unknown_key.yaml", "not a scenario"),
    bad("run {f[supervisor_only]}", "supervisor_only.yaml", "scenario"),
    bad("run {f[int_for_double]}", "int_for_double.yaml", "not a scenario"),
    bad("run {f[yamldir]}", "yamldir.yaml"),
    bad("run", "scenario"),
    # ---- eaxle run: --params ------------------------------------------------------------------
    bad(RUN + " --params {tmp}/missing.yaml", "missing.yaml"),
    bad(RUN + " --params {tmp}", "{tmp}", "Is a directory"),
    bad(RUN + " --params {f[yamldir]}", "yamldir.yaml"),
    bad(RUN + " --params {f[binary]}", "binary.yaml", "UTF-8"),
    bad(RUN + " --params {f[nul]}", "nul.yaml"),
    bad(RUN + " --params {f[latin1]}", "latin1.yaml", "UTF-8"),
    bad(RUN + " --params {f[utf16]}", "utf16.yaml"),
    bad(RUN + " --params {f[empty]}", "empty.yaml", "no parameters"),
    bad(RUN + " --params {f[list]}", "list.yaml"),
    bad(RUN + " --params {f[unclosed]}", "unclosed.yaml", "YAML"),
    bad(RUN + " --params {f[noros]}", "noros.yaml"),
    bad(RUN + " --params {f[dupkey]}", "dupkey.yaml", "duplicate"),
    bad(RUN + " --params {f[dupnode]}", "dupnode.yaml", "duplicate"),
    bad(RUN + " --params {f[dupnested]}", "dupnested.yaml", "duplicate"),
    bad(RUN + " --params {f[unknown_node]}", "unknown_node.yaml", "nonode"),
    bad(RUN + " --params {f[namespaced]}", "namespaced.yaml", "/eaxle/sim"),
    bad(RUN + " --params {f[unknown_key]}", "unknown_key.yaml", "no_such"),
    bad(RUN + " --params {f[unknown_wild]}", "unknown_wild.yaml", "axle.motr.t_max"),
    bad(RUN + " --params {f[axle_unknown]}", "axle_unknown.yaml", "axle.no_such"),
    bad(RUN + " --params {f[int_for_double]}", "int_for_double.yaml", "rate_hz", "1000.0"),
    bad(RUN + " --params {f[nan]}", "nan.yaml", "rate_hz", "finite"),
    bad(RUN + " --params {f[int_key]}", "int_key.yaml", "1"),
    # ---- eaxle run: --set ---------------------------------------------------------------------
    bad(RUN + " --set nonode.x=1.0", "--set", "nonode"),
    bad(RUN + " --set sim.no_such=1.0", "--set", "no_such"),
    bad(RUN + " --set sim.rate_hz=1000", "rate_hz", "1000.0"),
    bad(RUN + " --set sim.rate_hz=.nan", "rate_hz", "finite"),
    bad(RUN + " --set sim.rate_hz=.inf", "rate_hz", "finite"),
    bad(RUN + " --set sim.rate_hz=-.inf", "rate_hz", "finite"),
    bad(RUN + " --set sim.rate_hz=-1000.0", "rate_hz", "outside"),
    bad(RUN + " --set sim.rate_hz=0.0", "rate_hz", "outside"),
    bad(RUN + " --set sim.rate_hz=fast", "rate_hz", "number"),
    bad(RUN + " --set sim.rate_hz=[", "--set", "YAML"),
    bad(RUN + " --set sim.rate_hz", "--set", "node.param=value"),
    bad(RUN + " --set rate_hz=1.0", "--set", "node.param=value"),
    bad(RUN + " --set =1.0", "--set", "node.param=value"),
    bad(RUN + " --set .rate_hz=1.0", "--set", "node.param=value"),
    bad(RUN + " --set sim.=1.0", "--set", "node.param=value"),
    bad(RUN + " --set ecu.interface=virtual", "ecu", "--via-can"),
    bad(RUN + " --set allocator.yaw_control.kp=-1.0", "kp", "outside"),
    bad(RUN + " --set supervisor.rate_hz=.nan", "rate_hz", "finite"),
    bad(RUN + " --set supervisor.diagnostics_period=0.0", "diagnostics_period", "outside"),
    bad(RUN + " --set supervisor.forced_clutch=C3", "forced_clutch", "C3"),
    bad("run scenario1_split_mu --set sim.scenario.duration=-1.0", "duration", "outside"),
    bad(RUN + " --set sim.scenario.mu=.nan", "mu", "list"),
    bad(RUN + " --set sim.scenario.mu=[1.0,.nan,1.0,1.0]", "mu", "finite"),
    bad(RUN + " --set sim.scenario.name=[a]", "name", "string"),
    bad(RUN + " --set bridge.bitrate=0", "bitrate", "outside"),
    bad(RUN + " --set bridge.bitrate=1.0e6", "bitrate", "integer"),
    bad(RUN + " --set bridge.poll_period=-0.001", "poll_period", "outside"),
    bad(RUN + " --set bridge.channel=1", "channel", "string"),
    bad(RUN + " --set bridge.interface=nosuch", "bridge.interface", "nosuch", "virtual"),
    bad(RUN + " --via-can --set ecu.interface=nosuch", "ecu.interface", "nosuch"),
    bad(RUN + " --via-can --set bridge.interface=nosuch", "bridge.interface", "nosuch"),
    bad(RUN + " --via-can --set bridge.interface=none", "--via-can", "bridge.interface"),
    bad(RUN + " --set bridge.dbc={tmp}/missing.dbc", "missing.dbc"),
    bad(RUN + " --set bridge.dbc={f[binary]}", "binary.yaml"),
    # ---- eaxle run: options -------------------------------------------------------------------
    bad("run scenario1_split_mu --mode 4", "--mode", "2B"),
    bad("run scenario1_split_mu --mode", "--mode"),
    bad("run scenario1_split_mu --clutch C3", "--clutch", "C1"),
    bad("run scenario1_split_mu --clutch C1", "--clutch", "2A"),
    bad("run scenario1_split_mu --mode 1 --clutch C1", "--clutch", "2A"),
    bad("run scenario1_split_mu --mode auto --clutch C2", "--clutch"),
    bad("run scenario1_split_mu --mode 2A --set supervisor.forced_mode=2B", "--mode 2A", "forced_mode"),
    bad(RUN + " --set supervisor.forced_clutch=C2", "--clutch C1", "forced_clutch"),
    bad("run scenario1_split_mu --mode 2A --params {f[forced_2b]}", "--mode 2A", "forced_2b.yaml"),
    bad(RUN + " --set sim.scenario.duration=1.0", "--duration", "scenario.duration"),
    bad("run scenario1_split_mu --duration nan", "--duration", "nan"),
    bad("run scenario1_split_mu --duration inf", "--duration", "inf"),
    bad("run scenario1_split_mu --duration 0", "--duration", "positive"),
    bad("run scenario1_split_mu --duration -1", "--duration"),
    bad("run scenario1_split_mu --duration soon", "--duration", "soon"),
    bad("run scenario1_split_mu --foxglove -1", "--foxglove", "-1"),
    bad("run scenario1_split_mu --foxglove 70000", "--foxglove", "70000"),
    bad("run scenario1_split_mu --foxglove ws", "--foxglove", "ws"),
    bad("run scenario1_split_mu --no-such-option", "--no-such-option"),
    # ---- eaxle run: the output folder ---------------------------------------------------------
    bad(RUN + " --record {file}", "{file}", "not a folder"),
    bad(RUN + " --record {file} --overwrite", "{file}", "not"),
    bad(RUN + " --record {file}/bag", "{file}", "Not a directory"),
    bad(RUN + " --record {ro}/bag", "{ro}/bag", "Read-only file system"),
    bad(RUN + " --record {full}/bag", "{full}/bag", "No space left on device"),
    bad(RUN + " --record {bag}", "{bag}", "--overwrite"),
    bad(RUN + " --record {notbag} --overwrite", "{notbag}", "not a rosbag2 bag"),
    # ---- eaxle design -------------------------------------------------------------------------
    bad("design --teeth ''", "--teeth", "seven"),
    bad("design --teeth ' '", "--teeth", "seven"),
    bad("design --teeth 1,2,3", "--teeth", "seven"),
    bad("design --teeth a,b,c,d,e,f,g", "--teeth", "integers"),
    bad("design --teeth 30,111,87,39,18,34,62,1", "--teeth", "seven"),
    bad("design --teeth 30.5,111,87,39,18,34,62", "--teeth", "integers"),
    bad("design --teeth 0,111,87,39,18,34,62", "--teeth", "z_s"),
    bad("design --teeth=-30,111,87,39,18,34,62", "--teeth", "z_s"),
    bad("design --teeth nan,111,87,39,18,34,62", "--teeth", "integers"),
    bad("design --teeth 30,,87,39,18,34,62", "--teeth", "integers"),
    bad("design --teeth 30,111,87,39,50,34,62", "λ"),
    bad("design --set axle.motor.t_max=.nan", "t_max", "finite"),
    bad("design --set axle.motor.t_max=.inf", "t_max", "finite"),
    bad("design --set axle.motor.p_max=0.0", "p_max", "outside"),
    bad("design --set axle.motor.t_max=-21.0", "t_max", "outside"),
    bad("design --set axle.motor.t_max=21", "t_max", "21.0"),
    bad("design --set axle.no_such=1.0", "no_such"),
    bad("design --set sim.rate_hz=1.0", "--set", "axle."),
    bad("design --set axle.motor", "--set", "node.param=value"),
    bad("design --set axle.teeth.z_s=0", "z_s", "outside"),
    bad("design --params {tmp}/missing.yaml", "missing.yaml"),
    bad("design --params {f[binary]}", "binary.yaml", "UTF-8"),
    bad("design --params {f[latin1]}", "latin1.yaml", "UTF-8"),
    bad("design --params {f[dupkey]}", "dupkey.yaml", "duplicate"),
    bad("design --params {f[empty]}", "empty.yaml", "no parameters"),
    bad("design --params {f[axle_unknown]}", "axle_unknown.yaml", "no_such"),
    bad("design --params {f[unknown_node]}", "unknown_node.yaml", "nonode"),
    bad("design --plot {file}", "{file}"),
    bad("design --plot {file}/plots", "{file}", "Not a directory"),
    bad("design --plot {ro}/plots", "{ro}/plots", "Read-only file system"),
    bad("design --plot {full}/plots", "{full}/plots", "No space left on device"),
    # ---- eaxle design search ------------------------------------------------------------------
    bad("design search --lambda nan --iw 11.5", "--lambda", "nan"),
    bad("design search --lambda inf --iw 11.5", "--lambda", "inf"),
    bad("design search --lambda 0 --iw 11.5", "--lambda"),
    bad("design search --lambda -1.7 --iw 11.5", "--lambda"),
    bad("design search --lambda 1.0 --iw 11.5", "--lambda", "1"),
    bad("design search --lambda x --iw 11.5", "--lambda", "x"),
    bad("design search --lambda 1.7 --iw nan", "--iw", "nan"),
    bad("design search --lambda 1.7 --iw inf", "--iw", "inf"),
    bad("design search --lambda 1.7 --iw 0", "--iw", "positive"),
    bad("design search --lambda 1.7 --iw -11.5", "--iw", "positive"),
    bad(SEARCH + " --lambda-tol nan", "--lambda-tol", "nan"),
    bad(SEARCH + " --lambda-tol -0.01", "--lambda-tol", "positive"),
    bad(SEARCH + " --lambda-tol 0", "--lambda-tol", "positive"),
    bad(SEARCH + " --lambda-tol inf", "--lambda-tol", "inf"),
    bad(SEARCH + " --iw-tol nan", "--iw-tol", "nan"),
    bad(SEARCH + " --iw-tol -0.01", "--iw-tol", "positive"),
    bad(SEARCH + " --iw-tol 0", "--iw-tol", "positive"),
    bad(SEARCH + " --count -5", "--count", "-5"),
    bad(SEARCH + " --count 1.5", "--count", "1.5"),
    bad(SEARCH + " --count nan", "--count", "nan"),
    bad(SEARCH + " --z-min 0", "--z-min", "outside"),
    bad(SEARCH + " --z-min -1", "--z-min", "outside"),
    bad(SEARCH + " --z-min nan", "--z-min", "nan"),
    bad(SEARCH + " --z-sun-max 0", "--z-sun-max", "outside"),
    bad(SEARCH + " --z-planet-max -5", "--z-planet-max", "outside"),
    bad(SEARCH + " --z-ring-max 0", "--z-ring-max", "outside"),
    bad(SEARCH + " --z-final-max -1", "--z-final-max", "outside"),
    bad(SEARCH + " --ring-planet-min 0", "--ring-planet-min", "outside"),
    bad(SEARCH + " --mismatch-max nan", "--mismatch-max", "finite"),
    bad(SEARCH + " --mismatch-max -1", "--mismatch-max", "outside"),
    bad(SEARCH + " --z-min 40 --z-sun-max 30", "--z-min", "--z-sun-max"),
    bad("design search --iw 11.5", "--lambda"),
    # ---- eaxle modal --------------------------------------------------------------------------
    bad("modal --speed nan", "--speed", "nan"),
    bad("modal --speed inf", "--speed", "inf"),
    bad("modal --speed -5", "--speed"),
    bad("modal --slip nan", "--slip", "nan"),
    bad("modal --slip inf", "--slip", "inf"),
    bad("modal --normal-force nan", "--normal-force", "nan"),
    bad("modal --normal-force -1", "--normal-force"),
    bad("modal --normal-force inf", "--normal-force", "inf"),
    bad("modal --torque a,b", "--torque"),
    bad("modal --torque 1", "--torque"),
    bad("modal --torque nan,1", "--torque", "nan"),
    bad("modal --torque inf,1", "--torque", "inf"),
    bad("modal --at 0.1", "--at", "--run"),
    bad("modal --run {bag}", "--run", "--at"),
    bad("modal --run {bag} --at nan", "--at", "nan"),
    bad("modal --run {bag} --at 99", "--at 99"),
    bad("modal --run {tmp}/missing --at 0.01", "missing"),
    bad("modal --run {random} --at 0.01", "{random}"),
    bad("modal --run {empty_dir} --at 0.01", "{empty_dir}"),
    bad("modal --runs {bag}", "--runs", "--stickslip"),
    bad("modal --stickslip --runs {random}", "{random}"),
    bad("modal --config 4", "--config", "2A"),
    bad("modal --clutch C3", "--clutch", "C3"),
    bad("modal --teeth ''", "--teeth", "seven"),
    bad("modal --set nonode.x=1.0", "--set", "nonode"),
    bad("modal --set sim.no_such=1.0", "no_such"),
    bad("modal --scenario no_such_scenario", "no_such_scenario"),
    bad("modal --scenario {f[binary]}", "binary.yaml", "UTF-8"),
    bad("modal --scenario {f[empty]}", "empty.yaml", "no parameters"),
    bad("modal --params {f[dupkey]}", "dupkey.yaml", "duplicate"),
    bad("modal --config open --plot {file}", "{file}"),
    bad("modal --config open --plot {ro}/m", "{ro}/m", "Read-only file system"),
    # ---- eaxle analyze ------------------------------------------------------------------------
    bad("analyze {tmp}/missing --out {tmp}/a --quiet", "missing", status=1),
    bad("analyze {random} --out {tmp}/a --quiet", "{random}", status=1),
    bad("analyze {random_mcap} --out {tmp}/a --quiet", "{random_mcap}", status=1),
    bad("analyze {empty_dir} --out {tmp}/a --quiet", "{empty_dir}", status=1),
    bad("analyze {file} --out {tmp}/a --quiet", "{file}", status=1),
    bad("analyze {cut} --out {tmp}/a --quiet", "{cut}", status=1),
    bad("analyze {corrupt} --out {tmp}/a --quiet", "{corrupt}", status=1),
    bad("analyze {bad_meta} --out {tmp}/a --quiet", "metadata.yaml", status=1),
    bad("analyze {bag} --out {file} --quiet", "--out", "{file}"),
    bad("analyze {bag} --out {file}/a --quiet", "{file}", "Not a directory"),
    bad("analyze {bag} --out {ro}/a --quiet", "{ro}/a", "Read-only file system"),
    bad("analyze {bag} --out {full}/a --quiet", "{full}/a", "No space left on device"),
    bad("analyze {tmp}/missing --out {tmp}/a --quiet --baseline {tmp}/missing", "missing", status=1),
    bad("analyze {bag}", "--out"),
    bad("analyze --out {tmp}/a --quiet", "give a RUN", "--sweep DIR"),
    bad("analyze {bag} --sweep {tmp}/missing --out {tmp}/a --quiet", "--sweep {tmp}/missing", "no sweep results here"),
    bad("analyze --sweep {empty_dir} --out {tmp}/a --quiet", "--sweep {empty_dir}", "no sweep results here"),
    bad("analyze --sweep {file} --out {tmp}/a --quiet", "--sweep {file}", "Not a directory"),
    # ---- eaxle bag info|recover ---------------------------------------------------------------
    bad("bag info {tmp}/missing", "missing", "no such file"),
    bad("bag info {file}", "{file}", "not a bag"),
    bad("bag info {random_mcap}", "{random_mcap}", "not an MCAP file"),
    bad("bag info {empty_dir}", "{empty_dir}", "no .mcap file"),
    bad("bag info {two_mcap}", "{two_mcap}", "2 .mcap files"),
    bad("bag recover {random_mcap}", "{random_mcap}", "not an MCAP file"),
    bad("bag recover {empty_dir}", "{empty_dir}", "no .mcap file"),
    bad("bag recover {ro_cut}", "{ro_cut}", "Read-only file system"),
    bad("bag recover {tmp}/missing", "missing"),
    bad("bag", "info|recover"),
    bad("bag info", "RUN"),
    # ---- eaxle can export|replay --------------------------------------------------------------
    bad("can export {tmp}/missing {tmp}/x.log", "missing", status=1),
    bad("can export {random} {tmp}/x.log", "{random}", status=1),
    bad("can export {random_mcap} {tmp}/x.log", "{random_mcap}", status=1),
    bad("can export {cut} {tmp}/x.log", "{cut}", status=1),
    bad("can export {corrupt} {tmp}/x.log", "{corrupt}", status=1),
    bad("can export {empty_dir} {tmp}/x.log", "{empty_dir}", status=1),
    bad("can export {file} {tmp}/x.log", "{file}", status=1),
    bad("can export {no_can} {tmp}/x.log", "{no_can}", "/eaxle/can/tx", status=1),
    bad("can export {bag} {tmp}/x.log --topic /no/such", "/no/such", status=1),
    bad("can export {bag} {tmp}/x.xyz", "x.xyz", ".log"),
    bad("can export {bag} {tmp}/x", "suffix", ".log"),
    bad("can export {bag} {tmp}", "{tmp}", "directory"),
    bad("can export {bag} {file}/x.log", "{file}", "Not a directory"),
    bad("can export {bag} {ro}/x.log", "{ro}/x.log", "Read-only file system"),
    bad("can export {bag} {full}/x.log", "{full}/x.log", "No space left on device"),
    bad("can export {bag}", "out"),
    bad(REPLAY + " --interface nosuch", "--interface", "nosuch", "virtual"),
    bad(REPLAY + " --interface none", "--interface", "none"),
    bad(REPLAY + " --rate 0", "--rate", "positive"),
    bad(REPLAY + " --rate -1", "--rate"),
    bad(REPLAY + " --rate nan", "--rate", "nan"),
    bad(REPLAY + " --rate inf", "--rate", "inf"),
    bad(REPLAY + " --bitrate 0", "--bitrate", "positive"),
    bad(REPLAY + " --bitrate -1", "--bitrate"),
    bad(REPLAY + " --bitrate 1e6", "--bitrate", "1e6"),
    bad("can replay {bag} --interface socketcan --channel no_such_can0", "socketcan", "no_such_can0"),
    bad("can replay {random} --interface virtual", "{random}", status=1),
    bad("can replay {corrupt} --interface virtual", "{corrupt}", status=1),
    bad("can replay {tmp}/missing --interface virtual", "missing", status=1),
    bad("can replay {no_can} --interface virtual", "{no_can}", "/eaxle/can/tx", status=1),
    bad("can replay {empty_dir} --interface virtual", "{empty_dir}", status=1),
    bad("can", "replay|export"),
    # ---- eaxle graph --------------------------------------------------------------------------
    bad("graph no_such_scenario", "no_such_scenario"),
    bad("graph {f[empty]}", "empty.yaml", "no parameters"),
    bad("graph {f[binary]}", "binary.yaml", "UTF-8"),
    bad(GRAPH + " --set nonode.x=1.0", "--set", "nonode"),
    bad(GRAPH + " --set sim.no_such=1.0", "no_such"),
    bad(GRAPH + " --params {f[dupkey]}", "dupkey.yaml", "duplicate"),
    bad(GRAPH + " --params {f[unknown_node]}", "unknown_node.yaml", "nonode"),
    bad(GRAPH + " --mode 2A --set supervisor.forced_mode=2B", "--mode 2A", "forced_mode"),
    bad(GRAPH + " --clutch C1", "--clutch", "2A"),
    bad(GRAPH + " --via-can --set bridge.interface=nosuch", "bridge.interface", "nosuch"),
    bad(GRAPH + " --prepare {file}", "{file}"),
    bad(GRAPH + " --prepare {file}/p", "{file}", "Not a directory"),
    bad(GRAPH + " --prepare {ro}/p", "{ro}/p", "Read-only file system"),
    bad(GRAPH + " --prepare {full}/p", "{full}/p", "No space left on device"),
    bad(GRAPH + " --ros --timeout nan", "--timeout", "nan"),
    bad(GRAPH + " --ros --timeout 0", "--timeout", "positive"),
    bad(GRAPH + " --ros --timeout -1", "--timeout"),
    # ---- the command itself -------------------------------------------------------------------
    bad("", "COMMAND"),
    bad("no_such_command", "no_such_command"),
    bad("--no-such-option run", "--no-such-option"),
    bad("--no-such-option", "COMMAND"),
]


def _bag(path: Path) -> Path:
    """A short run of the closed loop (0.1 s of Scenario I in 2B), recorded."""
    status = main(["run", "scenario1_split_mu", "--mode", "2B", "--clutch", "C1", "--duration", "0.1",
                   "--record", str(path)])  # fmt: skip
    assert status == 0
    return path


def _without_can(path: Path) -> Path:
    """A sound bag with no CAN frames: one ModeState."""
    with Graph() as g:
        rec = Recorder(path, g.types)
        rec.attach(g)
        g.publish(MODE.name, ModeState())
    return path


def _copy(bag: Path, dest: Path) -> tuple[Path, Path]:
    shutil.copytree(bag, dest)
    (mcap,) = dest.glob("*.mcap")
    return dest, mcap


def _mount(stack: contextlib.ExitStack, *argv: str) -> bool:
    """``mount ARGV`` (root only), undone when ``stack`` closes; False where we may not mount."""
    if os.geteuid() != 0 or subprocess.run(["mount", *argv], capture_output=True, check=False).returncode != 0:
        return False
    stack.callback(subprocess.run, ["umount", argv[-1]], check=True)
    return True


def _fill(path: Path) -> None:
    """Write ``path`` until its file system is full."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT)
    try:
        while True:
            os.write(fd, b"\0" * 4096)
    except OSError:
        pass
    finally:
        os.close(fd)


@pytest.fixture(scope="module")
def places(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, Any]]:
    root = tmp_path_factory.mktemp("bad_input")
    files = root / "files"
    files.mkdir()
    f: dict[str, str] = {}
    for name, content in FILES.items():
        p = files / f"{name}.yaml"
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content, encoding="utf-8")
        f[name] = str(p)
    (files / "yamldir.yaml").mkdir()
    f["yamldir"] = str(files / "yamldir.yaml")

    bag = _bag(root / "bag")
    cut, cut_mcap = _copy(bag, root / "cut")
    data = cut_mcap.read_bytes()
    cut_mcap.write_bytes(data[: len(data) * 3 // 5])
    (cut / "metadata.yaml").unlink()  # as a run killed outright leaves it
    corrupt, corrupt_mcap = _copy(bag, root / "corrupt")
    raw = bytearray(corrupt_mcap.read_bytes())
    for i in range(len(raw) // 3, len(raw) // 3 + 64):
        raw[i] ^= 0x5A
    corrupt_mcap.write_bytes(bytes(raw))
    bad_meta, _ = _copy(bag, root / "bad_meta")
    (bad_meta / "metadata.yaml").write_bytes(bytes(range(256)))
    random = root / "random"
    random.mkdir()
    noise = os.urandom(200_000)
    (random / "random.mcap").write_bytes(noise)
    (random / "metadata.yaml").write_text("rosbag2_bagfile_information: {version: 9}\n")
    (root / "random.mcap").write_bytes(noise)
    two = root / "two_mcap"
    two.mkdir()
    for name in ("a.mcap", "b.mcap"):
        shutil.copy(next(bag.glob("*.mcap")), two / name)
    (root / "empty_dir").mkdir()
    notbag = root / "notbag"
    notbag.mkdir()
    (notbag / "notes.txt").write_text("not a bag\n")
    plain = root / "plain.txt"
    plain.write_text("a regular file\n")

    ro, full, ro_cut = root / "ro", root / "full", root / "ro_cut"
    for folder in (ro, full):
        folder.mkdir()
    _copy(cut, ro_cut)
    with contextlib.ExitStack() as stack:
        if not _mount(stack, "-t", "tmpfs", "-o", "ro,size=1m", "tmpfs", str(ro)):
            ro.chmod(0o555)  # without root: a folder we may not write (root could)
        ro_cut_ok = _mount(stack, "--bind", "-o", "ro", str(ro_cut), str(ro_cut))
        full_ok = _mount(stack, "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(full))
        if full_ok:
            _fill(full / "filler")
        yield {
            "f": f,
            "bag": bag,
            "cut": cut,
            "corrupt": corrupt,
            "bad_meta": bad_meta,
            "random": random,
            "random_mcap": root / "random.mcap",
            "two_mcap": two,
            "empty_dir": root / "empty_dir",
            "notbag": notbag,
            "no_can": _without_can(root / "no_can"),
            "file": plain,
            "ro": ro,
            "ro_cut": ro_cut if ro_cut_ok else None,
            "full": full if full_ok else None,
        }


def one_line(stderr: str) -> str:
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, f"stderr is not one line:\n{stderr}"
    return lines[0]


@pytest.mark.parametrize("row", ROWS, ids=str)
def test_bad_input_is_one_line(
    row: Bad, places: dict[str, Any], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    if "{full}" in row.argv and places["full"] is None:
        pytest.skip("no full file system: mounting a tmpfs needs root")
    if "{ro_cut}" in row.argv and places["ro_cut"] is None:
        pytest.skip("a read-only bag needs a read-only bind mount (root)")
    subst = {**places, "tmp": tmp_path}
    argv = [a.format(**subst) for a in shlex.split(row.argv)]
    status = main(argv)
    err = capsys.readouterr().err
    assert "Traceback" not in err, err
    line = one_line(err)
    assert status == row.status, line
    for fragment in row.says:
        assert fragment.format(**subst) in line, line


def test_enough_rows() -> None:
    assert len(ROWS) >= 100
    assert len({r.argv for r in ROWS}) == len(ROWS)
    assert len(PROCESS_ROWS) == 12  # each named row exists


#: the ``eaxle`` console script of this environment (or the same entry point through the interpreter)
_SCRIPT = Path(sys.executable).with_name("eaxle")
_VIA_PYTHON = [sys.executable, "-c", "import sys; from eaxle_bringup.cli import main; sys.exit(main())"]
ENTRY = [str(_SCRIPT)] if _SCRIPT.exists() else _VIA_PYTHON
#: rows run as real processes: one or two of each command and kind
PROCESS_ROWS = [
    row
    for row in ROWS
    if row.argv
    in {
        "run {f[binary]}",
        "run {f[dupkey]}",
        RUN + " --set nonode.x=1.0",
        "run scenario1_split_mu --mode 2A --set supervisor.forced_mode=2B",
        "design --teeth ''",
        SEARCH + " --count -5",
        "design search --lambda nan --iw 11.5",
        "analyze {random} --out {tmp}/a --quiet",
        "can export {cut} {tmp}/x.log",
        REPLAY + " --interface nosuch",
        "graph {f[empty]}",
        "no_such_command",
    }
]


@pytest.mark.parametrize("row", PROCESS_ROWS, ids=str)
def test_bad_input_as_a_process(row: Bad, places: dict[str, Any], tmp_path: Path) -> None:
    subst = {**places, "tmp": tmp_path}
    argv = [a.format(**subst) for a in shlex.split(row.argv)]
    done = subprocess.run([*ENTRY, *argv], capture_output=True, text=True, timeout=300, check=False)
    assert "Traceback" not in done.stderr, done.stderr
    line = one_line(done.stderr)
    assert done.returncode == row.status, line
    for fragment in row.says:
        assert fragment.format(**subst) in line, line


def test_a_full_disk_on_stdout_is_one_line() -> None:
    """``eaxle design --json > /dev/full``: every write fails with ENOSPC."""
    with open("/dev/full", "w") as full:
        done = subprocess.run([*ENTRY, "design", "--json"], stdout=full, stderr=subprocess.PIPE, text=True, timeout=300)
    assert done.returncode == 2
    assert one_line(done.stderr) == "eaxle design: error: No space left on device"


@pytest.mark.parametrize("delay", [1.0, 2.0, 3.5])
def test_ctrl_c_during_start_up(tmp_path: Path, delay: float) -> None:
    """SIGINT ``delay`` s after the start: exit 130, no traceback, the bag folder absent or a whole bag.

    The delays start well after the interpreter's own start-up (≈0.1 s idle, more on a busy machine:
    site, the standard library), where a Ctrl-C is Python's; from the first line of the CLI on it is handled.
    """
    bag = tmp_path / "bag"
    proc = subprocess.Popen(
        [*ENTRY, "run", "scenario2_80kmh_5deg", "--record", str(bag)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=300)
    assert "Traceback" not in err, err
    assert proc.returncode == 130, err
    last = err.replace("\r", "\n").strip().splitlines()[-1]
    # before the arguments are parsed the command has no name yet (its modules are still loading)
    assert last in ("eaxle: interrupted", "eaxle run: interrupted") or last.startswith("stopped by SIGINT"), err
    assert not bag.exists() or (bag / "metadata.yaml").exists()


def test_ctrl_c_while_the_graph_is_built_leaves_no_bag(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """A KeyboardInterrupt after the recorder and the nodes were made: one line, 130, the new folder gone."""
    from eaxle_bringup import paramcheck

    def interrupt(*_: Any) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(paramcheck, "check_wildcards", interrupt)
    bag = tmp_path / "bag"
    assert main(["run", "scenario1_split_mu", "--record", str(bag)]) == 130
    assert one_line(capsys.readouterr().err) == "eaxle run: interrupted"
    assert not bag.exists()


def test_ctrl_c_inside_a_compiled_modules_import_is_an_interrupt(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Ctrl-C while a C extension initializes surfaces as ``ImportError: initialization failed`` caused by it."""
    from eaxle_bringup import cli

    def loading() -> None:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise ImportError("initialization failed") from exc

    monkeypatch.setattr(cli, "parser", loading)
    assert main(["run", "scenario1_split_mu"]) == 130
    assert one_line(capsys.readouterr().err) == "eaxle: interrupted"


def test_other_import_errors_are_not_taken_for_an_interrupt(monkeypatch: pytest.MonkeyPatch) -> None:
    from eaxle_bringup import cli

    def broken() -> None:
        raise ImportError("a real bug")

    monkeypatch.setattr(cli, "parser", broken)
    with pytest.raises(ImportError, match="a real bug"):
        main(["run", "scenario1_split_mu"])
