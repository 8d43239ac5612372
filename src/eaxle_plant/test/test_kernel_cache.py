"""numba's on-disk cache of the kernel: reused while nothing changed, never reused after a compiled-in change.

Runs a copy of eaxle_model and eaxle_plant in fresh processes (numba's default in-tree cache beside
the copy): the second process loads the kernel from the cache; after an edit to eaxle_model's motor
envelope (compiled into the kernel from its own file) or to the state layout (frozen into the
kernel as constants), the next process compiles anew and computes with the edited code. numba's
own key, the kernel file's modification time and size, is the same in all four processes.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from eaxle_plant import kernel, layout
from eaxle_plant.jitcache import stamp

SRC = Path(__file__).resolve().parents[2]
PROBE = """
import json
from eaxle_plant import kernel, simparams
from eaxle_plant.plant import Plant

plant = Plant(*simparams.load([], {"scenario.initial_speed": 20.0}))
plant.step(10.0, 10.0, 0.0, 0.0, False, False, 0.0)
stats = kernel.step.stats
print(json.dumps({
    "kernel": kernel.__file__, "cache": stats.cache_path,
    "hits": sum(stats.cache_hits.values()), "misses": sum(stats.cache_misses.values()),
    "limit": plant.read("motor_torque_limit_left"), "vx": plant.vx,
}))
"""


def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert text.count(old) == 1, (path, old)
    path.write_text(text.replace(old, new))


def test_stamp_covers_the_compiled_in_sources_and_the_layouts() -> None:
    frozen = [*(lay.describe() for lay in layout.LAYOUTS), repr(kernel.MODE_OF_STATES)]
    assert stamp(kernel.COMPILED_IN, frozen) == kernel.CACHE_STAMP
    assert stamp(kernel.COMPILED_IN, frozen[:-1]) != kernel.CACHE_STAMP  # the mode table is frozen in too
    assert stamp(kernel.COMPILED_IN, ["another layout"]) != kernel.CACHE_STAMP
    # every function compiled in from another module is covered by the stamp
    modules = {v.py_func.__module__ for v in vars(kernel).values() if hasattr(v, "py_func")}
    assert modules - {kernel.__name__} <= {m.__name__ for m in kernel.COMPILED_IN}


@pytest.mark.timeout(600)
def test_cache_is_reused_only_while_the_compiled_in_code_is_unchanged(tmp_path: Path) -> None:
    for package in ("eaxle_model", "eaxle_plant"):
        shutil.copytree(SRC / package / package, tmp_path / package, ignore=shutil.ignore_patterns("__pycache__"))
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"} | {"PYTHONPATH": str(tmp_path)}

    def probe() -> dict[str, Any]:
        done = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, check=True)
        result: dict[str, Any] = json.loads(done.stdout.splitlines()[-1])
        assert Path(result["kernel"]).is_relative_to(tmp_path) and Path(result["cache"]).is_relative_to(tmp_path)
        return result

    first = probe()
    assert first["misses"] == 1 and first["hits"] == 0  # compiled
    again = probe()
    assert again["hits"] == 1 and again["misses"] == 0  # loaded from the cache
    assert (again["limit"], again["vx"]) == (first["limit"], first["vx"])

    # the motor envelope, compiled into the kernel from eaxle_model's file: half the torque
    edit(tmp_path / "eaxle_model" / "envelope.py", "    return t\n", "    return 0.5 * t\n")
    halved = probe()
    assert halved["misses"] == 1 and halved["hits"] == 0
    assert halved["limit"] == 0.5 * again["limit"] > 0.0

    # the state layout, frozen into the kernel: vx and vy change places, the physics does not
    edit(tmp_path / "eaxle_plant" / "layout.py", '"pos_y", "yaw", "vx", "vy"', '"pos_y", "yaw", "vy", "vx"')
    moved = probe()
    assert moved["misses"] == 1 and moved["hits"] == 0
    assert (moved["limit"], moved["vx"]) == (halved["limit"], halved["vx"])
