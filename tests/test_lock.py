"""The lock (`requirements/lock.txt`): every dependency and extra pinned within pyproject.toml's
ranges, the documented versions kept, every install command of the project using it, the
reproducibility page's table its versions, this environment installed from it, and the file what
its command writes."""

from __future__ import annotations

import importlib.util
import re
import tomllib
import urllib.request
from importlib.metadata import version
from pathlib import Path

import pytest
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("lock", ROOT / "requirements" / "lock.py")
assert _spec and _spec.loader
lock = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(lock)
PINS = lock.versions(lock.LOCK.read_text())
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
REQUIREMENTS = [
    Requirement(r)
    for group in [PROJECT["dependencies"], *PROJECT["optional-dependencies"].values()]
    for r in group
]
INSTALL = '-e ".[{extras}]" -c requirements/lock.txt'


def normal(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def test_every_dependency_is_pinned_within_its_range() -> None:
    assert len(REQUIREMENTS) >= 20
    for requirement in REQUIREMENTS:
        pinned = PINS.get(normal(requirement.name))
        assert pinned and requirement.specifier.contains(pinned), (requirement, pinned)
    lines = [line for line in lock.LOCK.read_text().splitlines() if line and line[0] not in " #"]
    assert all("==" in line for line in lines) and len(lines) == len(PINS)


def test_the_documented_versions_are_the_locks() -> None:
    kept = lock.versions(lock.DOCUMENTED.read_text())
    assert set(kept) >= {"mujoco", "numpy", "numba"}
    assert {name: PINS[name] for name in kept} == kept


def test_every_install_of_the_project_uses_the_lock() -> None:
    readme = (ROOT / "README.md").read_text()
    assert INSTALL.format(extras="dev") in readme
    assert INSTALL.format(extras="dev") in (ROOT / "docs" / "install.md").read_text()
    assert INSTALL.format(extras="dev,gym,docs") in (ROOT / ".ci" / "run").read_text()
    assert INSTALL.format(extras="docs") in (ROOT / ".readthedocs.yaml").read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    assert "/*.whl -c requirements/lock.txt" in ci  # the wheel's own venv


def test_the_reproducibility_page_names_the_locked_versions() -> None:
    page = lock.PAGE.read_text()
    assert (
        f"<!-- {lock.MARKER}:start -->\n{lock.table(PINS)}\n<!-- {lock.MARKER}:end -->" in page
    ), f"the page's versions are not the lock's: regenerate with `{lock.COMMAND}`"


def test_this_environment_is_installed_from_the_lock() -> None:
    """The numbers the tests hold were made with the lock's versions: a suite run on others
    says so here first (`benchmarks/drift.py` measures what moves)."""
    installed = {name: version(name) for name in lock.NUMERIC}
    assert installed == {name: PINS[name] for name in lock.NUMERIC}, (
        f"installed {installed}, locked { {n: PINS[n] for n in lock.NUMERIC} }: install with "
        f"`{INSTALL.format(extras='dev')}`"
    )


def _registry() -> bool:
    try:
        urllib.request.urlopen("https://pypi.org/simple/uv/", timeout=10).close()
    except OSError:
        return False
    return True


@pytest.mark.slow
def test_the_lock_is_what_its_command_writes(tmp_path: Path) -> None:
    if not _registry():
        pytest.skip("no package registry to compile the lock from (https://pypi.org unreachable)")
    made = tmp_path / "lock.txt"
    lock.compile_lock(made)
    assert made.read_text() == lock.LOCK.read_text(), f"regenerate with `{lock.COMMAND}`"
