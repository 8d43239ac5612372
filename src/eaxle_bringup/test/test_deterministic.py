"""Deterministic by default: two ``eaxle run`` with the same inputs write byte-identical bags.

No option is needed for it: the one wall-clock value of the messages (``TvStatus.solve_time``) is
opt-in (``--set allocator.report_solve_time=true``). The bags are compared whole, MCAP file and
``metadata.yaml``, byte for byte; each run records into a folder of the same name (the name is in
the bag) under its own parent.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from eaxle_analysis.bagread import read_bag
from eaxle_bringup.cli import main
from eaxle_runtime.interface import TV_STATUS


def _record(parent: Path, *options: str) -> Path:
    bag = parent / "bag"
    parent.mkdir()
    assert main(["run", "scenario1_split_mu", "--duration", "0.3", "--record", str(bag), *options]) == 0
    return bag


@pytest.mark.parametrize("options", [(), ("--via-can",), ("--mode", "2B", "--clutch", "C1")], ids=" ".join)
def test_two_default_runs_give_byte_identical_bags(tmp_path: Path, options: tuple[str, ...]) -> None:
    first, second = _record(tmp_path / "a", *options), _record(tmp_path / "b", *options)
    for name in ("bag.mcap", "metadata.yaml"):
        a, b = (first / name).read_bytes(), (second / name).read_bytes()
        assert len(a) > 1000 and a == b, name


def test_wall_clock_solve_time_is_opt_in(tmp_path: Path) -> None:
    default = read_bag(_record(tmp_path / "default"), {TV_STATUS.name: ["solve_time"]})
    timed = read_bag(
        _record(tmp_path / "timed", "--set", "allocator.report_solve_time=true"), {TV_STATUS.name: ["solve_time"]}
    )
    assert set(default.tables[TV_STATUS.name]["solve_time"]) == {0.0}
    assert (timed.tables[TV_STATUS.name]["solve_time"] > 0.0).any()
