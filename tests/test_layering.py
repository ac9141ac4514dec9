"""The one-way data flow of STYLE.md: the numba kernels take plain arrays and never import the
high-level package, and no library module imports the CLI or the report generator."""

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "sailsim"


def _imports(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            out.add("." * node.level + (node.module or ""))
    return out


def test_kernels_import_only_numerics():
    allowed = {"__future__", "os", "math", "numpy", "numba", ".jit", "."}
    for path in (SRC / "kernels").glob("*.py"):
        assert _imports(path) <= allowed, (path.name, _imports(path) - allowed)


def test_library_does_not_import_cli_or_report():
    for path in SRC.rglob("*.py"):
        if path.parent.name == "cli" or path.name == "report.py":
            continue
        bad = {m for m in _imports(path) if m.lstrip(".").split(".")[0] in ("cli", "report")}
        assert not bad, (path.relative_to(SRC), bad)
