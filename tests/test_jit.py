"""The compiled arithmetic: Python's powers, and a cache that follows its sources."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from biped_sim import jit


@jit.njit
def squares(xs: np.ndarray) -> np.ndarray:
    out = np.empty_like(xs)
    for i in range(len(xs)):
        out[i] = jit.power(xs[i], 2.0)
    return out


def test_power_is_pythons_even_where_a_product_rounds_differently() -> None:
    xs = np.random.default_rng(0).uniform(0.0, 1.0, 20000)
    python = np.array([x**2 for x in xs.tolist()])
    assert (python != xs * xs).any()  # the case that matters
    assert np.array_equal(squares(xs), python)


def test_sources_name_every_module_that_compiles() -> None:
    compiling = {
        p.relative_to(jit.PACKAGE).as_posix()
        for p in jit.PACKAGE.rglob("*.py")
        if "from biped_sim.jit import" in p.read_text()
    }
    assert compiling and compiling <= set(jit.SOURCES)


def test_a_changed_source_moves_the_cache_to_a_new_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The cache's folder is named by its sources' digest (numba sees only a function's own
    file change); the stale folder of the same numba and Python is deleted."""
    (tmp_path / "control").mkdir()
    (tmp_path / "control" / "walk.py").write_text("a = 1\n")
    monkeypatch.setattr(jit, "PACKAGE", tmp_path)
    monkeypatch.setattr(jit, "SHIPPED", tmp_path / "_compiled")
    monkeypatch.setattr(jit, "SOURCES", ("control/walk.py",))
    monkeypatch.delenv(jit.CACHE_ENV, raising=False)
    clear = (jit.cache_key.cache_clear, jit.cache_root.cache_clear)
    for c in clear:
        c()
    try:
        first = jit.cache_root()
        first.mkdir(parents=True)
        (tmp_path / "control" / "walk.py").write_text("a = 2\n")
        for c in clear:
            c()
        second = jit.cache_root()
    finally:
        for c in clear:
            c()
    assert first.parent == second.parent == tmp_path / "_compiled"
    assert first.name != second.name and not first.exists()


def test_a_read_only_package_loads_its_shipped_functions_from_a_copy(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Where the package's folder is not writable, the cache is the user's, filled first from
    the package's `_compiled/` (what a wheel ships)."""
    shipped = tmp_path / "package" / "_compiled"
    (shipped / jit.cache_key() / "control").mkdir(parents=True)
    (shipped / jit.cache_key() / "control" / "walk.step-10.py311.nbi").write_text("compiled")
    monkeypatch.setattr(jit, "SHIPPED", shipped)
    monkeypatch.setattr(jit, "writable", lambda folder: False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "user"))
    monkeypatch.delenv(jit.CACHE_ENV, raising=False)
    jit.cache_root.cache_clear()
    try:
        root = jit.cache_root()
    finally:
        jit.cache_root.cache_clear()
    assert root == tmp_path / "user" / "biped_sim" / jit.cache_key()
    assert (root / "control" / "walk.step-10.py311.nbi").read_text() == "compiled"


def test_the_packages_functions_are_cached_in_its_own_folder() -> None:
    from biped_sim.sim import sensing

    (overload,) = [sensing.first_order._cache._cache_path]
    assert Path(overload) == jit.cache_root() / "sim"
