"""ARCHITECTURE.md's machine-read tables and the repository's Python sources, parsed for the tests.

A table is marked in the document by ``<!-- NAME:begin -->`` and ``<!-- NAME:end -->`` comments;
its rows are returned without the header and separator, cells stripped, ``\\|`` unescaped.
"""

from __future__ import annotations

import ast
import dataclasses
import re
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "ARCHITECTURE.md"
SRC = ROOT / "src"

_CELL = re.compile(r"(?<!\\)\|")
_CODE = re.compile(r"`([^`]+)`")
_FENCE = re.compile(r"^```.*?^```", re.M | re.S)
#: "eq. 46", "eqs. 15–19, 46", "eqs. 41, 49", "eq. (12)", "eqs. 23 and 30"; not a book's "eq. 4.49"
_NUMBER = r"\(?\d+(?!\d|\.\d)\)?"
_CITATION = re.compile(rf"\beqs?\.\s*({_NUMBER}(?:\s*(?:[–-]|,|and)\s*{_NUMBER})*)")


def table(name: str, text: str | None = None) -> list[list[str]]:
    """The rows of the table marked ``name`` in ARCHITECTURE.md (or in ``text``)."""
    text = DOC.read_text(encoding="utf-8") if text is None else text
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    if begin not in text or end not in text:
        raise LookupError(f"ARCHITECTURE.md: no table marked {begin} … {end}")
    lines = [ln.strip() for ln in text.split(begin, 1)[1].split(end, 1)[0].strip().splitlines()]
    rows = [[c.strip().replace("\\|", "|") for c in _CELL.split(ln.strip("|"))] for ln in lines if ln]
    return rows[2:]


def code_spans(text: str) -> list[str]:
    """The `code` spans of a cell or a whole document (fenced blocks left out), in order."""
    return _CODE.findall(_FENCE.sub("", text))


def numbers(spec: str) -> list[int]:
    """Equation numbers of "3–4", "24–26, 28, 30", "(46)" or "15–19, 46 and 47", in order."""
    out: list[int] = []
    for part in re.split(r",|\band\b", spec):
        bounds = [int(n) for n in re.findall(r"\d+", part)]
        if len(bounds) == 1:
            out.append(bounds[0])
        elif len(bounds) == 2 and re.search(r"[–-]", part):
            out.extend(range(bounds[0], bounds[1] + 1))
        elif bounds:
            raise ValueError(f"not an equation list: {spec!r}")
    return out


def cited(text: str) -> set[int]:
    """Every equation number a text cites as "eq. N" / "eqs. N–M, K"."""
    return {n for m in _CITATION.finditer(text) for n in numbers(m.group(1))}


@dataclasses.dataclass(frozen=True)
class Definition:
    """A name found in a module: its node, the classes around it and the module's docstring."""

    node: ast.AST
    parents: tuple[ast.ClassDef, ...]
    module: ast.Module
    lines: tuple[str, ...]

    def documentation(self) -> str:
        """Its docstring, comments, strings (an assignment's ``#:`` comment), its classes' and module's docstring."""
        parts = [ast.get_docstring(c) or "" for c in self.parents]
        parts.append(ast.get_docstring(self.module) or "")
        if isinstance(self.node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            parts.append(ast.get_docstring(self.node) or "")
            first, last = self.node.lineno, self.node.end_lineno or self.node.lineno
            parts.extend(ln for ln in self.lines[first - 1 : last] if ln.lstrip().startswith("#"))
            strings = (n.value for n in ast.walk(self.node) if isinstance(n, ast.Constant))
            parts.extend(s for s in strings if isinstance(s, str))
        else:
            row = getattr(self.node, "lineno", 1) - 2
            while row >= 0 and self.lines[row].lstrip().startswith("#:"):
                parts.append(self.lines[row])
                row -= 1
        return "\n".join(parts)


def _named(body: list[ast.stmt], name: str) -> ast.stmt | None:
    for node in body:
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef) and node.name == name:
            return node
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == name for t in node.targets):
            return node
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and node.target.id == name:
            return node
    return None


def find(path: Path, dotted: str) -> Definition | None:
    """``Class.method``, ``function`` or ``CONSTANT`` defined in the Python file ``path``, or None."""
    text = path.read_text(encoding="utf-8")
    module = ast.parse(text, str(path))
    body: list[ast.stmt] = module.body
    parents: list[ast.ClassDef] = []
    node: ast.stmt | None = None
    for part in dotted.split("."):
        node = _named(body, part)
        if node is None:
            return None
        if isinstance(node, ast.ClassDef):
            parents.append(node)
            body = node.body
        else:
            body = []
    assert node is not None
    if isinstance(node, ast.ClassDef):
        parents.pop()
    return Definition(node, tuple(parents), module, tuple(text.splitlines()))


def reference(span: str) -> tuple[Path, str] | None:
    """(file, name) of a ``path/to/file.py::name`` span, else None."""
    if ".py::" not in span:
        return None
    path, name = span.split("::", 1)
    return ROOT / path, name


def python_files(directory: Path) -> Iterator[Path]:
    """The Python sources under ``directory``, build outputs left out."""
    for path in sorted(directory.rglob("*.py")):
        if not any(part.endswith(".egg-info") or part in {"__pycache__", "build", "install"} for part in path.parts):
            yield path


@dataclasses.dataclass(frozen=True)
class Import:
    """One imported top-level module: the importing file, its line and the module's first component."""

    path: Path
    line: int
    top: str


def imports(path: Path) -> list[Import]:
    """Every absolute import of ``path`` (also inside functions), by top-level package."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    out: list[Import] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.extend(Import(path, node.lineno, a.name.split(".")[0]) for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.append(Import(path, node.lineno, node.module.split(".")[0]))
    return out
