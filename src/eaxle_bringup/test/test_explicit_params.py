"""An option left unset never wins over an explicit parameter; an option and a parameter that disagree are an error.

``--mode``, ``--clutch`` and ``--duration`` stand for ``supervisor.forced_mode``,
``supervisor.forced_clutch`` and ``sim.scenario.duration``: the run uses, and its bag's run
information records, what was given, whichever way it was given.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from eaxle_analysis.bagread import read_bag
from eaxle_bringup.cli import main
from eaxle_model.modes import Mode
from eaxle_runtime.interface import MODE

SCENARIO = ["run", "scenario1_split_mu", "--duration", "0.2"]


def _run(bag: Path, *options: str) -> tuple[dict[str, str], set[int]]:
    """Run, and return the bag's custom_data and the modes its ModeStates held."""
    assert main([*SCENARIO, "--record", str(bag), *options]) == 0
    custom = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]["custom_data"]
    modes = read_bag(bag, {MODE.name: ["mode"]}).tables[MODE.name]["mode"]
    return custom, {int(m) for m in modes}


@pytest.mark.parametrize(
    "given",
    [
        ("--set", "supervisor.forced_mode=2B", "--set", "supervisor.forced_clutch=C2"),
        ("--params", "{forced}"),
        ("--mode", "2B", "--set", "supervisor.forced_mode=2B", "--clutch", "C2"),  # the same thing twice: no conflict
    ],
    ids=["set", "params", "both-agree"],
)
def test_a_forced_mode_given_as_a_parameter_is_what_runs(tmp_path: Path, given: tuple[str, ...]) -> None:
    forced = tmp_path / "forced.yaml"
    forced.write_text("supervisor:\n  ros__parameters:\n    forced_mode: 2B\n    forced_clutch: C2\n")
    custom, modes = _run(tmp_path / "bag", *(g.format(forced=forced) for g in given))
    assert (custom["eaxle.mode"], custom["eaxle.clutch"]) == ("2B", "C2")
    assert modes == {int(Mode.MODE_2B)}
    assert "forced_mode: 2B" in custom["eaxle.parameters"]


def test_unset_options_leave_the_defaults(tmp_path: Path) -> None:
    custom, _ = _run(tmp_path / "bag")
    assert (custom["eaxle.mode"], custom["eaxle.clutch"]) == ("auto", "")


@pytest.mark.parametrize(
    ("options", "says"),
    [
        (("--mode", "2A", "--set", "supervisor.forced_mode=2B"), "--mode 2A and --set: supervisor.forced_mode = '2B'"),
        (("--mode", "2B", "--clutch", "C1", "--set", "supervisor.forced_clutch=C2"), "--clutch C1 and --set"),
        (("--set", "sim.scenario.duration=1.0"), "--duration 0.2 and --set: sim.scenario.duration = 1.0"),
    ],
)
def test_an_option_and_a_parameter_that_disagree_are_an_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], options: tuple[str, ...], says: str
) -> None:
    bag = tmp_path / "bag"
    assert main([*SCENARIO, "--record", str(bag), *options]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert says in line and "disagree" in line
    assert not bag.exists()  # nothing was started, nothing left behind


def test_a_failed_start_leaves_a_pre_made_empty_folder_empty_and_a_good_run_uses_it(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    bag.mkdir()
    assert main([*SCENARIO, "--record", str(bag), "--set", "bridge.interface=nosuch"]) == 2
    assert bag.is_dir() and not any(bag.iterdir())
    assert main([*SCENARIO, "--record", str(bag)]) == 0
    assert (bag / "metadata.yaml").exists() and (bag / "bag.mcap").exists()
