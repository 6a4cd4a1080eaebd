"""The compiled arithmetic (numba): `njit` with an on-disk cache that knows its sources and
ships in the wheel, and `power`, Python's power.

`njit` is numba's `njit(cache=True)`, each compiled function loaded by the next process
instead of compiled again, from a cache of this package's own (`Locator`): one folder per
digest of `SOURCES` and numba's version (`cache_key`), since numba notices a change of the
function's own file only, not of the functions it calls from other modules, which it compiles
into it (numba issue #1833), nor of the globals it froze in (the motor order read from the
model, say). The folder is `BIPED_SIM_NUMBA_CACHE` if set, else `_compiled/` in the package
where that is writable, else the user's cache folder, first filled from the package's own
`_compiled/` (a wheel ships the functions a run needs compiled, `biped_sim.precompile`: then a
read-only install does not compile either). It imports nothing of the package. The code is compiled for numba's `generic`
CPU unless `NUMBA_CPU_NAME` says otherwise (`biped_sim/__init__.py`), so that it loads on any
x86-64 machine; the numbers are the same either way (tests/test_same_numbers.py).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any, TypeVar, cast

import numba
from llvmlite import ir
from numba.core import caching, cgutils
from numba.extending import intrinsic
from numba.misc.appdirs import AppDirs

PACKAGE = Path(__file__).parent
SOURCES = (
    "jit.py",
    "arith.py",
    "sim/model.py",
    "robots/__init__.py",
    "robots/biped/__init__.py",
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
    "control/walk/joints.py",
    "control/walk/stepping.py",
    "control/walk/phases.py",
    "control/walk/operating_point.py",
    "control/walk/stability.py",
    "control/walk/keeping.py",
    "control/walk/gait.py",
    "control/walk/slope.py",
    "control/walk/controller.py",
    "control/stand/controller.py",
    "control/pendulum/controller.py",
)
"""What the compiled functions are made of: the modules that define them, and what they read."""
SHIPPED = PACKAGE / "_compiled"
"""The package's own cache folders, one per `cache_key`."""
CACHE_ENV = "BIPED_SIM_NUMBA_CACHE"


@cache
def cache_key() -> str:
    """The digest of `SOURCES` with numba's version and Python's: a cache folder's name."""
    digest = hashlib.sha256(b"".join((PACKAGE / s).read_bytes() for s in SOURCES)).hexdigest()
    python = f"py{sys.version_info[0]}{sys.version_info[1]}"
    return f"{digest[:16]}-numba{numba.__version__}-{python}"


@cache
def cache_root() -> Path:
    """Where the compiled functions are cached (the module docstring's order)."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    if writable(SHIPPED):
        return without_stale_siblings(SHIPPED / cache_key())
    root = Path(AppDirs(appname="biped_sim", appauthor=False).user_cache_dir) / cache_key()
    shipped = SHIPPED / cache_key()
    if shipped.is_dir() and not root.exists():
        shutil.copytree(shipped, root, dirs_exist_ok=True)
    return without_stale_siblings(root)


def without_stale_siblings(root: Path) -> Path:
    """`root`, its stale siblings deleted: the folders of other sources under the same numba
    and Python (a changed source leaves them unused)."""
    suffix = root.name.partition("-")[2]
    for old in root.parent.glob(f"*-{suffix}"):
        if old != root and old.is_dir():
            shutil.rmtree(old, ignore_errors=True)
    return root


def writable(folder: Path) -> bool:
    try:
        folder.mkdir(exist_ok=True)
        return os.access(folder, os.W_OK)
    except OSError:
        return False


class Locator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):  # type: ignore[misc,name-defined]
    """numba's cache locator for this package's functions: `cache_root()`, then the module's
    folder in the package (source stamps are numba's, the file's content)."""

    def __init__(self, py_func: Any, py_file: str) -> None:
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        folder = Path(py_file).resolve().parent.relative_to(PACKAGE.resolve())
        self._cache_path = str(cache_root() / folder)

    def get_cache_path(self) -> str:
        return self._cache_path

    @classmethod
    def from_function(cls, py_func: Any, py_file: str) -> Locator | None:
        if not Path(py_file).resolve().is_relative_to(PACKAGE.resolve()):
            return None
        return cast("Locator | None", super().from_function(py_func, py_file))


caching.CacheImpl._locator_classes.insert(0, Locator)
Function = TypeVar("Function", bound=Callable[..., Any])


def njit(function: Function) -> Function:
    """numba's `njit(cache=True)`: `function` compiled on its first call with each argument types
    (or loaded from the cache)."""
    return cast(Function, numba.njit(cache=True)(function))


def njit_nogil(function: Function) -> Function:
    """`njit` releasing the GIL while it runs: a run's compiled periods, so that runs in threads
    of one process (a Dask worker's) step their physics side by side."""
    return cast(Function, numba.njit(cache=True, nogil=True)(function))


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
