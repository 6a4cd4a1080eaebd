"""Arithmetic whose rounding is the same on every x86-64 CPU: products, solves and elementary
functions of arrays as plain loops in a fixed order, compiled without fast-math.

numpy's and numba's `a @ b`, `np.dot`, `np.linalg` and `np.einsum` call BLAS and LAPACK (or
SIMD loops), whose kernels the wheels' OpenBLAS and numpy pick by CPU at run time; kernels sum in
other orders and fuse multiplies and adds, so the last bit differs between machines, and a walk,
which is chaotic, ends elsewhere. numpy's array functions `np.arccos`, `np.arctan2`, ... take
their own SIMD code on some CPUs. What feeds a run or its summary uses these instead; each
element's elementary function is the C library's (glibc's `libm`, as MuJoCo's own). What this
guarantees, and what not: docs, "The same numbers on every machine".
"""

from __future__ import annotations

import math

import numpy as np

from biped_sim.jit import njit


@njit
def dot(a: np.ndarray, b: np.ndarray) -> float:
    """sum_i a_i b_i, from i = 0 up."""
    total = 0.0
    for i in range(len(a)):
        total += a[i] * b[i]
    return total


@njit
def mat_vec(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """m @ v for m (n, k), v (k,): each row's `dot`."""
    out = np.empty(m.shape[0])
    for i in range(m.shape[0]):
        total = 0.0
        for k in range(m.shape[1]):
            total += m[i, k] * v[k]
        out[i] = total
    return out


@njit
def mat_mat(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b for a (n, k), b (k, m): each element's sum over k from 0 up."""
    out = np.empty((a.shape[0], b.shape[1]))
    for i in range(a.shape[0]):
        for j in range(b.shape[1]):
            total = 0.0
            for k in range(a.shape[1]):
                total += a[i, k] * b[k, j]
            out[i, j] = total
    return out


def times(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b for a (..., k) and b (k,) or (k, m), in `mat_vec`'s or `mat_mat`'s order."""
    rows = np.ascontiguousarray(a, dtype=float).reshape(-1, a.shape[-1])
    right = np.ascontiguousarray(b, dtype=float)
    if right.ndim == 1:
        return mat_vec(rows, right).reshape(a.shape[:-1])
    return mat_mat(rows, right).reshape(*a.shape[:-1], right.shape[1])


@njit
def rows_times(v: np.ndarray, m: np.ndarray) -> np.ndarray:
    """Row by row v[r] @ m[r] for v (n, k), m (n, k, j): (n, j), each sum over k from 0 up."""
    out = np.empty((m.shape[0], m.shape[2]))
    for r in range(m.shape[0]):
        for j in range(m.shape[2]):
            total = 0.0
            for k in range(m.shape[1]):
                total += v[r, k] * m[r, k, j]
            out[r, j] = total
    return out


@njit
def rotated(rot: np.ndarray, points: np.ndarray) -> np.ndarray:
    """rot[r] @ points[p] for each row r and point p, rot (n, 3, 3), points (k, 3): (n, k, 3)."""
    out = np.empty((rot.shape[0], points.shape[0], 3))
    for r in range(rot.shape[0]):
        for p in range(points.shape[0]):
            for i in range(3):
                total = 0.0
                for j in range(3):
                    total += rot[r, i, j] * points[p, j]
                out[r, p, i] = total
    return out


@njit
def solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x of a x = b for a square a (n, n): Gaussian elimination with partial pivoting (the
    first of equal pivots), rows eliminated and substituted from 0 up."""
    n = len(b)
    m = a.astype(np.float64)
    x = b.astype(np.float64)
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(m[r, c]) > abs(m[p, c]):
                p = r
        if m[p, c] == 0.0:
            raise ValueError("solve: a singular matrix")
        if p != c:
            for k in range(n):
                m[c, k], m[p, k] = m[p, k], m[c, k]
            x[c], x[p] = x[p], x[c]
        for r in range(c + 1, n):
            f = m[r, c] / m[c, c]
            for k in range(c, n):
                m[r, k] -= f * m[c, k]
            x[r] -= f * x[c]
    for c in range(n - 1, -1, -1):
        total = x[c]
        for k in range(c + 1, n):
            total -= m[c, k] * x[k]
        x[c] = total / m[c, c]
    return x


@njit
def arccos(x: np.ndarray) -> np.ndarray:
    """Each element's acos (the C library's)."""
    out = np.empty(len(x))
    for i in range(len(x)):
        out[i] = math.acos(x[i])
    return out


@njit
def arctan2(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Each element's atan2(y, x) (the C library's)."""
    out = np.empty(len(y))
    for i in range(len(y)):
        out[i] = math.atan2(y[i], x[i])
    return out
