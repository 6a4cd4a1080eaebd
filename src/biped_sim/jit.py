"""The compiled arithmetic (numba): `njit` with an on-disk cache that knows its sources, and
`power`, Python's power.

`njit` is numba's `njit(cache=True)`: each compiled function is written beside its module
(`__pycache__/*.nbi`, `*.nbc`) and loaded by the next process instead of compiled again. numba
notices a change of the function's own file only, not of the functions it calls from other
modules, which it compiles into it (numba issue #1833), nor of the globals it froze in (the
motor order read from the model, say). So this module drops every cached function of `SOURCES`'
modules when any of `SOURCES` changed since they were written.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar, cast

import numba
from llvmlite import ir
from numba.core import cgutils
from numba.extending import intrinsic

PACKAGE = Path(__file__).parent
SOURCES = (
    "jit.py",
    "arith.py",
    "sim/model.py",
    "robots/__init__.py",
    "robots/biped/biped.xml",
    "sim/sensing.py",
    "sim/native.py",
    "sim/periods.py",
    "robots/biped/plant.py",
    "control/kinematics.py",
    "control/laws.py",
    "control/stability.py",
    "control/references.py",
    "control/walk/sway.py",
    "control/walk/params.py",
    "control/walk/phases.py",
    "control/walk/stability.py",
    "control/walk/keeping.py",
    "control/walk/gait.py",
    "control/walk/controller.py",
    "control/stand/controller.py",
    "control/pendulum/controller.py",
)
"""What the compiled functions are made of: the modules that define them, and what they read."""
STAMP = PACKAGE / "__pycache__" / "numba-sources.sha256"


def drop_stale_caches() -> None:
    """Delete the cached compiled functions of `SOURCES` unless `STAMP` holds their digest."""
    digest = hashlib.sha256(b"".join((PACKAGE / s).read_bytes() for s in SOURCES)).hexdigest()
    try:
        if STAMP.read_text() == digest:
            return
        for source in SOURCES:
            path = PACKAGE / source
            for cached in (path.parent / "__pycache__").glob(f"{path.stem}.*.nb[ic]"):
                cached.unlink(missing_ok=True)
    except OSError:
        pass
    try:
        STAMP.parent.mkdir(exist_ok=True)
        STAMP.write_text(digest)
    except OSError:  # a read-only install: numba then caches elsewhere, and nothing is edited
        pass


drop_stale_caches()
Function = TypeVar("Function", bound=Callable[..., Any])


def njit(function: Function) -> Function:
    """numba's `njit(cache=True)`: `function` compiled on its first call with each argument types
    (or loaded from the cache)."""
    return cast(Function, numba.njit(cache=True)(function))


@intrinsic
def _pow(typingctx: Any, x: Any, y: Any) -> Any:

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        double = ir.DoubleType()
        pow_ = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(double, [double, double]), "pow"
        )
        pow_.attributes.add("nobuiltin")  # call it as it is
        return builder.call(pow_, args)

    return numba.float64(numba.float64, numba.float64), codegen


power = cast(Callable[[float, float], float], _pow)
"""x ** y as Python computes it, C's `pow`, in compiled functions: numba multiplies integer
exponents out, and LLVM rewrites pow(x, 2.0) as x * x, which rounds differently (glibc's pow is
within 0.52 ulp)."""
