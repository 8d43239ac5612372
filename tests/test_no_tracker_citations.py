"""The repository explains itself: no file cites the issue tracker, the original brief or files outside it.

Code, comments, parameter files and documents cite the paper's equations and this repository's own
documents (ARCHITECTURE.md, the READMEs). A tracker's issue numbers and sections, the brief's
sections and paths outside the repository mean nothing to a reader holding only the repository.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path

from .architecture import ROOT

#: What a citation of something outside the repository looks like.
PATTERNS = (
    re.compile(r"\bissues?\s+#?\d+", re.I),  # a tracker's issue number (and its section)
    re.compile(r"\(issues?\b", re.I),  # the "(issue N §M)" form, however it goes on
    re.compile(r"\bDESIGN(?:\.md)?\s*§"),  # a section of the original brief
    re.compile(r"\bDESIGN\.md\b"),  # the brief itself
    re.compile(r"/work/shared\b"),  # files outside the repository
)
#: Folders scanned whole, and the root's own files (README*.md, ARCHITECTURE.md, the build files).
FOLDERS = ("src", "tests", "benchmarks", "docker", "scripts", "ros2_ws")
ROOT_FILES = ("README*.md", "ARCHITECTURE.md", "Makefile", "pyproject.toml", "conftest.py", "requirements*.txt")
#: Build outputs, caches and environments: not the repository's text.
SKIP = {".git", ".venv", "__pycache__", ".pytest_cache", ".mypy_cache", ".ruff_cache", ".hypothesis", "build",
        "install", "log", "node_modules", "out"}  # fmt: skip


def text_files() -> Iterator[Path]:
    """Every text file of the scanned places (binary and non-UTF-8 files are not text)."""
    paths = [p for pattern in ROOT_FILES for p in ROOT.glob(pattern)]
    for folder in FOLDERS:
        paths.extend(p for p in (ROOT / folder).rglob("*") if p.is_file())
    for path in sorted(set(paths)):
        rel = path.relative_to(ROOT).parts
        if any(part in SKIP or part.endswith(".egg-info") for part in rel[:-1]) or path.is_symlink():
            continue
        if path == Path(__file__).resolve():  # its examples of what is refused
            continue
        data = path.read_bytes()
        if b"\0" in data:
            continue
        try:
            data.decode("utf-8")
        except UnicodeDecodeError:
            continue
        yield path


def citations(text: str) -> list[tuple[int, str]]:
    """(line number, line) of every line that cites outside the repository."""
    return [
        (n, line.strip()) for n, line in enumerate(text.splitlines(), start=1) if any(p.search(line) for p in PATTERNS)
    ]


def test_no_file_cites_the_tracker_or_the_brief() -> None:
    files = list(text_files())
    assert len(files) > 200 and ROOT / "README.md" in files
    found = [
        f"{path.relative_to(ROOT)}:{n}: {line[:140]}"
        for path in files
        for n, line in citations(path.read_text(encoding="utf-8"))
    ]
    cited_files = sorted({f.split(":", 1)[0] for f in found})
    assert found == [], f"{len(found)} citations in {len(cited_files)} files: {', '.join(cited_files)}"


def test_the_forms_a_citation_takes_are_caught() -> None:
    # assembled from parts, so that this file holds no citation itself
    issue, brief, shared = "Iss" + "ue", "DES" + "IGN", "/work/" + "shared"
    bad = [
        f'"""``eaxle can replay``: frames to a bus ({issue} 7 §5)."""',
        f"# Scenario I (paper §5.1, {brief} §6): split-μ escape",
        f"see {issue.lower()}s 3 and 4",
        f"as {issue.lower()} #12 asked",
        f"({issue.lower()}: the supervisor)",
        f"the keys of {brief}.md, section 7",
        f"read {shared}/EQUATIONS.md",
    ]
    good = [
        "the slip torque (eq. 46), §4.4 of the paper",
        "the main issue is not a higher acceleration",
        "issued at 100 Hz; an issuer",
        "src/eaxle_can/README.md, 'The data IDs'",
        "ARCHITECTURE.md, the design section of README.md",
    ]
    assert [n for n, _ in citations("\n".join(bad))] == list(range(1, len(bad) + 1))
    assert citations("\n".join(good)) == []
