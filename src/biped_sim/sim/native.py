"""MuJoCo's own C functions called from compiled code (`biped_sim.jit`), so that a control period
runs without returning to Python: the functions' addresses in the library the bindings loaded,
the `mjModel` and `mjData` addresses of the bindings' objects, and `call`, which calls one.

The addresses are arguments, not constants frozen into the compiled code, so the on-disk cache
holds across processes (the library loads elsewhere in each).
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable
from functools import cache
from itertools import chain
from pathlib import Path
from typing import Any, cast

import mujoco
import numba
from llvmlite import ir
from numba.extending import intrinsic

# The functions compiled code calls, and their order in `functions()`.
FUNCTIONS = ("mj_step", "mj_kinematics", "mj_comPos")
MJ_STEP, MJ_KINEMATICS, MJ_COMPOS = range(len(FUNCTIONS))


@cache
def library() -> ctypes.CDLL:
    """MuJoCo's shared library, the one the bindings loaded (the same file: the same copy, its
    timers and warning handlers)."""
    folder = Path(mujoco.__file__).parent
    found = sorted(
        p for p in folder.iterdir() if p.name.startswith(("libmujoco", "mujoco.")) and is_lib(p)
    )
    if not found:
        raise RuntimeError(f"MuJoCo's shared library is not in {folder}")
    return ctypes.CDLL(str(found[0]))


def is_lib(path: Path) -> bool:
    return any(part in (".so", ".dylib", ".dll") for part in path.suffixes) or ".so." in path.name


@cache
def functions() -> tuple[int, ...]:
    """The addresses of `FUNCTIONS`, in order."""
    lib = library()
    return tuple(
        int(ctypes.cast(getattr(lib, name), ctypes.c_void_p).value or 0) for name in FUNCTIONS
    )


def address(struct: mujoco.MjModel | mujoco.MjData) -> int:
    """The C struct behind a bindings' `MjModel` or `MjData`."""
    return int(struct._address)


@cache
def time_offset() -> int:
    """[bytes] where `mjData.time` sits in the struct: found by writing two marks through the
    bindings and reading them back by address, from the solver's statistics on (the fields
    before it in MuJoCo's `mjData`), else from the struct's start."""
    data = mujoco.MjData(mujoco.MjModel.from_xml_string("<mujoco/>"))
    base = address(data)
    near = data.solver_fwdinv.ctypes.data - base
    for offset in chain(range(near, near + 4096, 8), range(0, 1 << 24, 8)):  # in the struct
        data.time = 1.25e-300
        if ctypes.c_double.from_address(base + offset).value != 1.25e-300:
            continue
        data.time = -3.5e299
        if ctypes.c_double.from_address(base + offset).value == -3.5e299:
            return offset
    raise RuntimeError("mjData.time not found in the struct")


@intrinsic
def _call(typingctx: Any, function: Any, model: Any, data: Any) -> Any:
    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        pointer = ir.IntType(8).as_pointer()
        kind = ir.FunctionType(ir.VoidType(), [pointer, pointer])
        target = builder.inttoptr(args[0], kind.as_pointer())
        builder.call(target, [builder.inttoptr(a, pointer) for a in args[1:]])
        return context.get_dummy_value()

    int64 = numba.types.int64
    return numba.types.void(int64, int64, int64), codegen


@intrinsic
def _read_float(typingctx: Any, at: Any) -> Any:
    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        double = ir.DoubleType()
        return builder.load(builder.inttoptr(args[0], double.as_pointer()))

    return numba.types.float64(numba.types.int64), codegen


call = cast(Callable[[int, int, int], None], _call)
"""`call(function, model, data)`: a MuJoCo function of (const mjModel*, mjData*) by its
address, in compiled code."""
read_float = cast(Callable[[int], float], _read_float)
"""`read_float(at)`: the double at address `at`, in compiled code."""
