"""arith: fixed-order products against plain Python sums, the solve against numpy's, and no
module of a run calling BLAS, LAPACK, numpy's SIMD elementary functions or fast-math."""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest

from biped_sim import arith

PACKAGE = Path(arith.__file__).parent
RUN_PATH = ["arith.py", "jit.py", "sim", "control", "envs", "examples", "show/record.py"]
"""What feeds a run, its summary or its recording."""
BANNED = {"dot", "matmul", "einsum", "inner", "vdot", "tensordot", "linalg", "exp", "log",
          "sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "sinh", "cosh", "tanh",
          "power", "hypot", "expm1", "log1p", "log2", "log10", "cbrt", "exp2"}  # fmt: skip
"""numpy's functions that call BLAS or LAPACK or take their own SIMD code on some CPUs."""


def ordered(a: np.ndarray, b: np.ndarray) -> float:
    total = 0.0
    for x, y in zip(a.tolist(), b.tolist(), strict=True):
        total += x * y
    return total


def test_products_sum_in_order() -> None:
    rng = np.random.default_rng(0)
    a, b, v = rng.normal(size=(5, 7)), rng.normal(size=(7, 3)), rng.normal(size=7)
    assert arith.dot(v, a[0]) == ordered(v, a[0])
    assert arith.mat_vec(a, v).tolist() == [ordered(row, v) for row in a]
    assert arith.mat_mat(a, b).tolist() == [[ordered(r, c) for c in b.T] for r in a]
    stacked = rng.normal(size=(4, 2, 7))
    flat = arith.mat_mat(stacked.reshape(8, 7), b).reshape(4, 2, 3)
    assert np.array_equal(arith.times(stacked, b), flat)
    m = rng.normal(size=(4, 7, 3))
    assert arith.rows_times(a[:4], m).tolist() == [
        [ordered(a[r], m[r, :, j]) for j in range(3)] for r in range(4)
    ]
    rot, points = rng.normal(size=(4, 3, 3)), rng.normal(size=(2, 3))
    assert arith.rotated(rot, points).tolist() == [
        [[ordered(rot[r, i], p) for i in range(3)] for p in points] for r in range(4)
    ]


def test_solve_is_numpys_within_rounding() -> None:
    rng = np.random.default_rng(1)
    for _ in range(100):
        a, b = rng.normal(size=(6, 6)), rng.normal(size=6)
        np.testing.assert_allclose(arith.solve(a, b), np.linalg.solve(a, b), rtol=1e-9, atol=1e-12)
    with pytest.raises(ValueError, match="singular"):
        arith.solve(np.zeros((2, 2)), np.ones(2))


def test_elementary_functions_are_the_c_librarys() -> None:
    x = np.linspace(-1.0, 1.0, 101)
    assert arith.arccos(x).tolist() == [math.acos(v) for v in x.tolist()]
    assert arith.arctan2(x, x[::-1].copy()).tolist() == [
        math.atan2(y, z) for y, z in zip(x.tolist(), x[::-1].tolist(), strict=True)
    ]


def modules() -> list[Path]:
    out: list[Path] = []
    for part in RUN_PATH:
        path = PACKAGE / part
        out += sorted(path.rglob("*.py")) if path.is_dir() else [path]
    return out


@pytest.mark.parametrize("path", modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_cpu_dependent_arithmetic_on_the_run_path(path: Path) -> None:
    """No `@`, no numpy function of `BANNED` (np.roots, in the two-link analysis, is LAPACK's: it
    reports roots and feeds no run), no fast-math."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.BinOp | ast.AugAssign) and isinstance(node.op, ast.MatMult):
            found.append(f"line {node.lineno}: @")
        if (
            isinstance(node, ast.Attribute)
            and isinstance(node.value, ast.Name)
            and node.value.id == "np"
            and node.attr in BANNED
        ):
            found.append(f"line {node.lineno}: np.{node.attr}")
        if isinstance(node, ast.keyword) and node.arg == "fastmath":
            found.append(f"line {node.lineno}: fastmath")
    assert found == []
