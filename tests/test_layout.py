"""The house's shape: no module over 400 lines, no function over 60, no import cycle at module
level, and no test of a robot's name outside its own folder (`robots/<name>/`)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "biped_sim"
MODULES = sorted(PACKAGE.rglob("*.py"))
MAX_MODULE, MAX_FUNCTION = 400, 60
ROBOT_TEST = re.compile(r"""[!=]=\s*["'](biped|pendulum)["']|["'](biped|pendulum)["']\s*[!=]=""")
OWN_ROBOT = {"envs/walk.py"}  # biped_sim/Walk-v0 is the biped's environment


def name(path: Path) -> str:
    return path.relative_to(PACKAGE).as_posix()


@pytest.mark.parametrize("path", MODULES, ids=name)
def test_a_module_and_its_functions_are_short(path: Path) -> None:
    text = path.read_text()
    assert len(text.splitlines()) <= MAX_MODULE, f"{name(path)}: {len(text.splitlines())} lines"
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            length = node.end_lineno - node.lineno + 1  # type: ignore[operator]
            assert length <= MAX_FUNCTION, f"{name(path)}: {node.name} is {length} lines"


def module_imports(path: Path) -> set[str]:
    """The package's modules that `path` imports at its top level."""
    out = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("biped_sim"):
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("biped_sim")}
    return out


def test_no_import_runs_in_a_circle() -> None:
    dotted = {p: "biped_sim." + name(p).removesuffix(".py").replace("/", ".") for p in MODULES}
    dotted = {p: d.removesuffix(".__init__") for p, d in dotted.items()}
    known = set(dotted.values())
    graph = {dotted[p]: module_imports(p) & known - {dotted[p]} for p in MODULES}
    state: dict[str, int] = {}

    def visit(module: str, path: list[str]) -> None:
        state[module] = 1
        for other in sorted(graph[module]):
            assert state.get(other) != 1, " -> ".join([*path, module, other])
            if other not in state:
                visit(other, [*path, module])
        state[module] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [])


def test_a_robots_name_is_tested_in_its_own_folder_only() -> None:
    for path in MODULES:
        where = name(path)
        if where.startswith("robots/") or where in OWN_ROBOT:
            continue
        found = ROBOT_TEST.search(path.read_text())
        assert found is None, f"{where}: {found.group(0)}"
