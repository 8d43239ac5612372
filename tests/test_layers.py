"""The layers of ARCHITECTURE.md hold in the code: every import across src/ parsed, none forbidden.

The allowed imports are ARCHITECTURE.md's tables (``layers``, ``confined``); this test only reads
them. A package's library is everything under ``src/<package>/`` but its ``test/`` folder.
"""

from __future__ import annotations

import dataclasses
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterable
from pathlib import Path

import pytest

from .architecture import ROOT, SRC, Import, code_spans, imports, python_files, table


@dataclasses.dataclass(frozen=True)
class Layer:
    """One row of the layer table."""

    package: str
    level: int
    may_import: frozenset[str]
    tests_may_import: frozenset[str]


def layers(text: str | None = None) -> dict[str, Layer]:
    """The layer table by package."""
    out = {}
    for row in table("layers", text):
        package, level, _holds, may, tests = row
        (name,) = code_spans(package)
        out[name] = Layer(name, int(level), frozenset(code_spans(may)), frozenset(code_spans(tests)))
    return out


def confined(text: str | None = None) -> dict[str, tuple[str, ...]]:
    """Third-party module → the src/ paths (files or folders) allowed to import it."""
    out: dict[str, tuple[str, ...]] = {}
    for modules, where in table("confined", text):
        for module in code_spans(modules):
            out[module] = tuple(code_spans(where))
    return out


def packages() -> list[str]:
    """The Python packages under src/ (those with a setup.py)."""
    return sorted(p.parent.name for p in SRC.glob("*/setup.py"))


def is_test(path: Path, package: str) -> bool:
    return (SRC / package / "test") in path.parents


def eaxle_imports(package: str) -> list[tuple[Import, bool]]:
    """Every import of another eaxle package in ``package``'s sources, with whether it is test code."""
    return [
        (imp, is_test(path, package))
        for path in python_files(SRC / package)
        for imp in imports(path)
        if imp.top.startswith("eaxle_") and imp.top != package
    ]


def forbidden(found: Iterable[tuple[str, Import, bool]], table_: dict[str, Layer]) -> list[str]:
    """One line per import the table does not allow: file:line, what it imports, what is allowed."""
    out = []
    for package, imp, test in found:
        layer = table_[package]
        allowed = layer.may_import | (layer.tests_may_import if test else frozenset())
        if imp.top not in allowed:
            where = imp.path.relative_to(ROOT) if imp.path.is_relative_to(ROOT) else imp.path
            out.append(
                f"{where}:{imp.line}: {'tests of ' if test else ''}{package} imports {imp.top}; "
                f"allowed: {', '.join(sorted(allowed)) or 'no eaxle package'}"
            )
    return out


def test_every_package_has_a_layer() -> None:
    missing = set(packages()) - set(layers())
    assert not missing, f"packages without a row in ARCHITECTURE.md's layer table: {sorted(missing)}"


def test_allowed_imports_point_down() -> None:
    """A package may import only packages of a lower layer: the graph has no cycle."""
    table_ = layers()
    for layer in table_.values():
        for other in layer.may_import:
            assert other in table_, f"{layer.package} may import {other}, which has no row"
            assert table_[other].level < layer.level, f"{layer.package} (layer {layer.level}) may import {other}"


def test_no_import_crosses_the_layers() -> None:
    table_ = layers()
    found = [(p, imp, test) for p in packages() for imp, test in eaxle_imports(p)]
    assert found, "no eaxle import found at all: the parser is broken"
    assert forbidden(found, table_) == []


def test_a_forbidden_import_is_reported_with_its_place() -> None:
    """The check itself: a node package importing another node package, and a test allowance."""
    table_ = layers()
    plant_file = SRC / "eaxle_plant" / "eaxle_plant" / "x.py"
    sup_test = SRC / "eaxle_supervisor" / "test" / "test_x.py"
    found = [
        ("eaxle_plant", Import(plant_file, 3, "eaxle_tv"), False),
        ("eaxle_supervisor", Import(sup_test, 4, "eaxle_tv"), True),
        ("eaxle_supervisor", Import(sup_test, 5, "eaxle_tv"), False),
    ]
    assert forbidden(found, table_) == [
        "src/eaxle_plant/eaxle_plant/x.py:3: eaxle_plant imports eaxle_tv; "
        "allowed: eaxle_model, eaxle_params, eaxle_runtime",
        "src/eaxle_supervisor/test/test_x.py:5: eaxle_supervisor imports eaxle_tv; "
        "allowed: eaxle_model, eaxle_params, eaxle_runtime",
    ]


def _depends(package: str) -> tuple[set[str], set[str]]:
    """(depend + exec_depend + build_depend, test_depend) of a package.xml."""
    root = ET.parse(SRC / package / "package.xml").getroot()
    run = {e.text or "" for tag in ("depend", "exec_depend", "build_depend") for e in root.iter(tag)}
    return run, {e.text or "" for e in root.iter("test_depend")}


@pytest.mark.parametrize("package", packages())
def test_package_xml_declares_what_the_package_imports(package: str) -> None:
    """colcon builds in package.xml order: a library import is a <depend>, a test import at least a <test_depend>."""
    run, test_only = _depends(package)
    for imp, test in eaxle_imports(package):
        declared = run | test_only if test else run
        where = imp.path.relative_to(ROOT)
        assert imp.top in declared, f"{where}:{imp.line} imports {imp.top}, not declared in src/{package}/package.xml"


def _inside(path: Path, allowed: tuple[str, ...]) -> bool:
    return any(path == ROOT / a or (ROOT / a) in path.parents for a in allowed)


def test_confined_modules_are_imported_only_where_the_table_says() -> None:
    rules = confined()
    assert "rclpy" in rules and "numba" in rules
    wrong = [
        f"{imp.path.relative_to(ROOT)}:{imp.line}: imports {imp.top}; only under {', '.join(rules[imp.top])}"
        for path in python_files(SRC)
        for imp in imports(path)
        if imp.top in rules and "test" not in path.relative_to(SRC).parts and not _inside(path, rules[imp.top])
    ]
    assert wrong == []


def test_the_tables_name_real_places() -> None:
    """The confined paths exist (a renamed module must be renamed here too), the packages are eaxle's."""
    for module, where in confined().items():
        assert re.fullmatch(r"[a-z_0-9]+", module), module
        for place in where:
            assert (ROOT / place).exists(), f"ARCHITECTURE.md confines {module} to {place}, which does not exist"
    for name in layers():
        assert name.startswith("eaxle_"), name
