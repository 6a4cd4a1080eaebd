"""The house's shape: no module over 400 lines, no function over 60, no import cycle (counting
every import statement, inside functions too, `if TYPE_CHECKING:` aside), no import from a layer
above (the layers the development page draws), the page's layout naming every module, and no
test of a robot's name outside its own folder (`robots/<name>/`)."""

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


def type_checking_only(tree: ast.Module) -> set[int]:
    """The nodes inside an `if TYPE_CHECKING:` block: imports that never run."""
    skipped = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skipped |= {id(inner) for child in node.body for inner in ast.walk(child)}
    return skipped


def module_imports(text: str) -> set[str]:
    """The package's modules that the module `text` imports, at its top level or inside a
    function (a deferred import closes a cycle as surely)."""
    tree = ast.parse(text)
    skipped, out = type_checking_only(tree), set()
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("biped_sim"):
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("biped_sim")}
    return out


def cycle(graph: dict[str, set[str]]) -> list[str]:
    """An import cycle of `graph` (module -> the modules it imports), or []."""
    state: dict[str, int] = {}

    def visit(module: str, path: list[str]) -> list[str]:
        state[module] = 1
        for other in sorted(graph[module]):
            if state.get(other) == 1:
                return [*path, module, other]
            if other not in state and (found := visit(other, [*path, module])):
                return found
        state[module] = 2
        return []

    for module in sorted(graph):
        if module not in state and (found := visit(module, [])):
            return found
    return []


def test_no_import_runs_in_a_circle() -> None:
    dotted = {p: "biped_sim." + name(p).removesuffix(".py").replace("/", ".") for p in MODULES}
    dotted = {p: d.removesuffix(".__init__") for p, d in dotted.items()}
    known = set(dotted.values())
    graph = {dotted[p]: module_imports(p.read_text()) & known - {dotted[p]} for p in MODULES}
    assert cycle(graph) == [], " -> ".join(cycle(graph))


DEVELOPMENT = PACKAGE.parents[1] / "docs" / "development.md"
EXAMPLES = "examples"  # a user's controller, shipped as data: no layer of the package


def layers() -> dict[str, int]:
    """The development page's layers: each top-level module or package of biped_sim, its rank."""
    block = (
        DEVELOPMENT.read_text().split("<!-- layers:start -->", 1)[1].split("<!-- layers:end -->")[0]
    )
    return {
        part: rank
        for rank, line in enumerate(l for l in block.splitlines() if l.strip())
        for part in re.findall(r"`(\w+)`", line)
    }


def part_of(module: str) -> str:
    """`biped_sim.sim.run` -> `sim`: the top-level module or package a module is in."""
    return module.split(".")[1] if "." in module else ""


def test_no_module_imports_from_a_layer_above_its_own() -> None:
    rank = layers()
    tops = {name(p).split("/")[0].removesuffix(".py") for p in MODULES} - {"__init__", EXAMPLES}
    assert tops == set(rank), f"in the package but not the layers: {tops - set(rank)}; " + (
        f"in the layers but not the package: {set(rank) - tops}"
    )
    for path in MODULES:
        mine = name(path).split("/")[0].removesuffix(".py")
        for imported in module_imports(path.read_text()):
            theirs = part_of(imported)
            if mine in rank and theirs in rank:
                assert rank[theirs] <= rank[mine], f"{name(path)} imports {imported}"


def test_the_development_pages_layout_names_every_module() -> None:
    """Every module file of the package is named in the page's layout block (by file name,
    `__init__.py` aside), and every `.py` the block names exists."""
    page = DEVELOPMENT.read_text()
    block = page.split("## Layout", 1)[1].split("```", 2)[1].split("\nsrc/biped_sim/\n", 1)[1]
    named = set(re.findall(r"\b(\w+\.py)\b", block))
    files = {p.name for p in MODULES if p.name != "__init__.py"}
    assert files - named == set(), f"not in the layout: {sorted(files - named)}"
    assert named - files - {"__init__.py"} == set(), f"no such module: {sorted(named - files)}"


def test_an_import_inside_a_function_closes_a_cycle() -> None:
    """The rule reads deferred imports; `TYPE_CHECKING` imports never run."""
    a = "from biped_sim.b import f\n"
    b = "def f():\n    from biped_sim.a import g\n    return g\n"
    assert module_imports(b) == {"biped_sim.a", "biped_sim.a.g"}
    graph = {"biped_sim.a": module_imports(a) - {"biped_sim.b.f"}, "biped_sim.b": {"biped_sim.a"}}
    assert cycle(graph) == ["biped_sim.a", "biped_sim.b", "biped_sim.a"]
    hinted = "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from biped_sim.a import g\n"
    assert module_imports(hinted) == set()


def test_a_robots_name_is_tested_in_its_own_folder_only() -> None:
    for path in MODULES:
        where = name(path)
        if where.startswith("robots/") or where in OWN_ROBOT:
            continue
        found = ROBOT_TEST.search(path.read_text())
        assert found is None, f"{where}: {found.group(0)}"
