"""The import graph stays a layered house: no cycles (function-level imports count, so that none can hide one),
deploy never imports evaluation, and no library module imports a stage or the CLI."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def module_files(root: Path) -> dict[str, Path]:
    """Dotted module name -> file, for wavelander/ and cli/ (which installs as wavelander.cli)."""
    found = {}
    for top, prefix in (("wavelander", ("wavelander",)), ("cli", ("wavelander", "cli"))):
        for path in (root / top).rglob("*.py"):
            parts = (*prefix, *path.relative_to(root / top).with_suffix("").parts)
            found[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return found


def import_graph(root: Path) -> dict[str, set[str]]:
    """Module -> the project modules it imports anywhere in its body (module level or inside functions)."""
    files = module_files(root)
    graph: dict[str, set[str]] = {name: set() for name in files}
    for name, path in files.items():
        for node in ast.walk(ast.parse(path.read_text())):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [f"{node.module}.{alias.name}" for alias in node.names]
                targets = [t if t in files else node.module for t in targets]
            graph[name] |= {t for t in targets if t in files and t != name}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        for nxt in sorted(graph[node]):
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found


def test_the_package_has_no_import_cycle() -> None:
    assert cycles(import_graph(ROOT)) == []


def test_the_check_finds_a_cycle_hidden_in_a_function_level_import(tmp_path: Path) -> None:
    (tmp_path / "cli").mkdir()
    package = tmp_path / "wavelander"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "a.py").write_text("from wavelander.b import f\n")
    (package / "b.py").write_text("def f():\n    from wavelander import a\n    return a\n")
    assert cycles(import_graph(tmp_path)) == [["wavelander.a", "wavelander.b"]]


def test_deploy_never_imports_evaluation() -> None:
    graph = import_graph(ROOT)
    crossings = {
        (module, target)
        for module, targets in graph.items()
        if module.startswith("wavelander.deploy")
        for target in targets
        if target.startswith("wavelander.evaluation")
    }
    assert crossings == set()


def test_only_the_cli_and_stages_import_stages_and_nothing_imports_the_cli() -> None:
    graph = import_graph(ROOT)
    for module, targets in graph.items():
        if not module.startswith(("wavelander.stages", "wavelander.cli", "wavelander.__main__")):
            assert not {t for t in targets if t.startswith(("wavelander.stages", "wavelander.cli"))}, module


def test_no_module_is_over_400_lines() -> None:
    long = {name: n for name, path in module_files(ROOT).items() if (n := len(path.read_text().splitlines())) > 400}
    assert long == {}
