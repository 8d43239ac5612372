"""ARCHITECTURE.md cannot rot: its equation index covers the paper, and every place it names exists.

Every equation 1–56 in exactly one row; every ``file.py::name`` in the document (index, determinism
tests, checklists) a function, class, method or constant of that file; every row's definition
documented with one of its equations; every repository path the document names present.
"""

from __future__ import annotations

import re

from .architecture import DOC, ROOT, cited, code_spans, find, numbers, reference, table

#: The paper's numbered equations: (1)–(56).
EQUATIONS = range(1, 57)
_PATH = re.compile(r"(?:src|tests|benchmarks|docker|scripts)/[\w./-]+")


def index() -> list[tuple[list[int], list[str], str]]:
    """(equation numbers, `file::name` definitions, defined-in cell) of each index row."""
    rows = table("equations")
    return [(numbers(eq), [s for s in code_spans(defined) if "::" in s], defined) for eq, _what, defined, _by in rows]


def test_every_equation_is_in_exactly_one_row() -> None:
    seen = [n for eqs, _, _ in index() for n in eqs]
    duplicates = sorted({n for n in seen if seen.count(n) > 1})
    assert duplicates == [], f"equations in more than one row: {duplicates}"
    assert sorted(seen) == list(EQUATIONS), f"missing: {sorted(set(EQUATIONS) - set(seen))}"


def test_a_row_without_a_definition_says_why() -> None:
    for eqs, defs, cell in index():
        if not defs:
            assert cell.startswith("—") and len(cell) > 20, f"eq. {eqs}: neither a definition nor a reason"


def test_every_name_the_document_gives_exists() -> None:
    spans = code_spans(DOC.read_text(encoding="utf-8"))
    refs = [r for r in map(reference, spans) if r is not None]
    assert len(refs) > 60
    missing = []
    for path, name in refs:
        rel = path.relative_to(ROOT)
        if not path.is_file():
            missing.append(f"{rel} (no such file)")
        elif find(path, name) is None:
            missing.append(f"{rel}::{name}")
    assert missing == []


def test_every_definition_cites_its_equation() -> None:
    """A row's first name (its definition) cites one of the row's equations: the row points at the right code."""
    silent = []
    for eqs, defs, _ in index():
        for ref in defs[:1]:
            target = reference(ref)
            assert target is not None
            found = find(*target)
            assert found is not None, ref
            if not cited(found.documentation()) & set(eqs):
                silent.append(f"{ref} cites none of eqs. {eqs}")
    assert silent == []


def test_every_path_the_document_names_exists() -> None:
    """Paths in code spans (placeholders like ``<package>`` aside), with or without a ``::name``."""
    paths = {
        m.group(0).rstrip(".")
        for span in code_spans(DOC.read_text(encoding="utf-8"))
        for m in _PATH.finditer(span.split("::")[0])
        if "<" not in span
    }
    assert "src/eaxle_runtime/eaxle_runtime/interface.py" in paths
    assert sorted(p for p in paths if not (ROOT / p).exists()) == []


def test_the_citation_parser() -> None:
    """The helpers the checks rest on read the forms the docstrings use."""
    assert numbers("24–26, 28, 30") == [24, 25, 26, 28, 30]
    assert numbers("3–4") == [3, 4] and numbers("56") == [56]
    assert cited("sat(…) (eq. 46), inverse of eqs. 15–17, 20; eqs. 23 and 30") == {46, 15, 16, 17, 20, 23, 30}
    assert cited("the Magic Formula (Pacejka 2012 eq. 4.49)") == set()
    assert cited("Table 3, §4.4, 46 N") == set()
