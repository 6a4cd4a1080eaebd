"""The stepper's control periods compiled (`biped_sim.jit`): a run's whole period (the external
force, the sensors with their noise, ADC and low-pass, the controller, the recorded row, the
physics through MuJoCo's own `mj_step`, MuJoCo's warnings and the fall test) in one compiled
loop, called once per chunk of periods, with what `sim.stepper`'s `observe`, `act` and
`advance` do in Python, in the same order and with the same arithmetic: the same numbers.

A controller takes this path when its state is a `NamedTuple` type registered with
`compiled_step` (its compiled step) and the plant's fall test one registered with
`compiled_fall`; anything else (a controller of one's own in Python, faulty cells) runs the
Python loop. The registry is read when the loop compiles: each state type gets its own loop.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import mujoco
import numba
import numpy as np
from numba.core import types
from numba.experimental import structref
from numba.extending import overload

from biped_sim.jit import njit, njit_nogil
from biped_sim.sim import native
from biped_sim.sim.sensing import REPLICA_N, Sensors, encoded, lowpass, sampled

STEPS: dict[type, Callable[..., None]] = {}
"""The compiled controller steps by state type: `step(state, time, q, qd, load, u, probe)`
writes the torques into `u` and the probes' row into `probe`."""
FALLS: dict[type, Callable[..., bool]] = {}
"""The compiled fall tests by their arrays' type: `fallen(test)`."""
OK, DIVERGED, FELL = range(3)
"""A chunk's outcome: `run_periods`' status."""


def compiled_step(state: type) -> Callable[[Callable[..., None]], Callable[..., None]]:
    """Register a compiled controller step for controller states of type `state`."""

    def register(step: Callable[..., None]) -> Callable[..., None]:
        STEPS[state] = step
        return step

    return register


def compiled_fall(test: type) -> Callable[[Callable[..., bool]], Callable[..., bool]]:
    """Register a plant's compiled fall test for its arrays of type `test`."""

    def register(fallen: Callable[..., bool]) -> Callable[..., bool]:
        FALLS[test] = fallen
        return fallen

    return register


def controller_step(
    state: Any, time: float, q: Any, qd: Any, load: Any, u: Any, probe: Any
) -> None:
    """The registered step of `state`'s type (compiled code only)."""
    raise NotImplementedError


def plant_fallen(test: Any) -> bool:
    """The registered fall test of `test`'s type (compiled code only)."""
    raise NotImplementedError


@overload(controller_step)
def _controller_step(state: Any, time: Any, q: Any, qd: Any, load: Any, u: Any, probe: Any) -> Any:
    step = STEPS.get(getattr(state, "instance_class", type(None)))
    if step is None:
        return None

    def impl(state: Any, time: Any, q: Any, qd: Any, load: Any, u: Any, probe: Any) -> None:
        step(state, time, q, qd, load, u, probe)

    return impl


@overload(plant_fallen)
def _plant_fallen(test: Any) -> Any:
    fallen = FALLS.get(getattr(test, "instance_class", type(None)))
    if fallen is None:
        return None

    def impl(test: Any) -> bool:
        return fallen(test)

    return impl


class Forces(NamedTuple):
    """`Plant.apply_forces`'s arrays: the body's row of `xfrc_applied`, the constant force from
    its start time, the push's control steps [start, stop) and its force."""

    xfrc: np.ndarray  # (6,) a view
    force: np.ndarray  # [N] (3,)
    force_start_s: float
    push_start: int
    push_stop: int
    push: np.ndarray  # [N] (3,)


class Sensing(NamedTuple):
    """`Sensors.observe`'s arrays: the addresses in `sensordata`, the noise drawn ahead (one
    row a period; no rows when off), the ADC and the encoders with their state, the low-pass."""

    sensordata: np.ndarray  # a view
    q_adr: np.ndarray
    qd_adr: np.ndarray
    cell_adr: np.ndarray
    noise: np.ndarray  # [N] (periods, cells), `LoadCellNoise`'s draws
    replica: np.ndarray  # [N] (periods, cells), its replica's
    adc: np.ndarray  # `LoadCellADC.state`: (hold, bits, control steps seen)
    adc_level: float  # [N]
    adc_held: np.ndarray  # [N] (cells,) `LoadCellADC.held`
    encoder_count: float  # [rad] an encoder count, 0 off
    rate_hz: float
    encoders: np.ndarray  # `Encoders.previous`
    filter: tuple[Any, Any, Any, Any]  # `LowPass`'s (on, step, steady, state)


class Recording(NamedTuple):
    """The run's preallocated rows, filled in place each period: the time, the applied torques,
    the sensed loads, the plant's raw state (each `MjData` array flat, beside its rows) and the
    controller's probes."""

    times: np.ndarray
    applied: np.ndarray
    loads: np.ndarray
    raw: tuple[tuple[np.ndarray, np.ndarray], ...]  # (rows (periods, size), source (size,))
    probes: np.ndarray


class PeriodArrays(NamedTuple):
    """Everything one compiled period reads and writes but the controller's state."""

    functions: tuple[int, ...]  # `native.functions()`
    model: int  # `native.address`
    data: int
    time_at: int  # the address of `mjData.time`
    substeps: int
    forces: Forces
    sensing: Sensing
    ctrl: np.ndarray  # a view
    actuator_force: np.ndarray  # a view
    warnings: np.ndarray  # `mjData.warning.number`, a view
    fall: Any  # the plant's fall test arrays (`compiled_fall`)
    recording: Recording
    q: np.ndarray  # the observation, rewritten each period
    qd: np.ndarray
    load: np.ndarray
    u: np.ndarray


@njit
def apply_forces(f: Forces, k: int, time: float) -> None:
    """`Plant.apply_forces` for control step `k` at `time`."""
    on = time >= f.force_start_s
    pushed = f.push_start <= k < f.push_stop
    for i in range(3):
        force = f.force[i] if on else 0.0
        f.xfrc[i] = force + f.push[i] if pushed else force


@njit
def sense(s: Sensing, k: int, q: np.ndarray, qd: np.ndarray, load: np.ndarray) -> None:
    """`Sensors.observe` of period `k` into `q`, `qd` and `load`: the cells with noise, through
    the ADC and the low-pass; the encoders."""
    data = s.sensordata
    for i in range(len(load)):
        load[i] = data[s.cell_adr[i]]
    if len(s.noise):
        for i in range(len(load)):
            load[i] = load[i] + s.noise[k, i]
    if len(s.replica):
        for i in range(len(load)):
            load[i] = load[i] + s.replica[k, i]
    sampled(s.adc, s.adc_level, s.adc_held, load)
    on, step, steady, state = s.filter
    if on:
        out = lowpass(step, steady, state, load)
        for i in range(len(load)):
            load[i] = out[i]
    for i in range(len(q)):
        q[i], qd[i] = data[s.q_adr[i]], data[s.qd_adr[i]]
    encoded(s.encoder_count, s.rate_hz, s.encoders, q, qd)


@njit
def record(r: Recording, k: int, time: float, applied: np.ndarray, load: np.ndarray) -> None:
    """Row `k` of the recording."""
    r.times[k] = time
    for i in range(len(applied)):
        r.applied[k, i] = applied[i]
    for i in range(len(load)):
        r.loads[k, i] = load[i]
    for rows, source in r.raw:
        for i in range(len(source)):
            rows[k, i] = source[i]


@njit
def observe(p: PeriodArrays, k: int) -> float:
    """`Stepper.observe` of period `k` into `p.q`, `p.qd` and `p.load`; returns the time."""
    time = native.read_float(p.time_at)
    apply_forces(p.forces, k, time)
    sense(p.sensing, k, p.q, p.qd, p.load)
    return time


@njit
def advance(p: PeriodArrays) -> int:
    """`Stepper.advance`: a period of physics, then `OK`, `DIVERGED` or `FELL`."""
    mj_step = p.functions[native.MJ_STEP]
    for _ in range(p.substeps):
        native.call(mj_step, p.model, p.data)
    for n in p.warnings:
        if n:
            return DIVERGED
    return FELL if plant_fallen(p.fall) else OK


@njit_nogil
def run_periods(p: PeriodArrays, control: Any, start: int, stop: int) -> tuple[int, int]:
    """Control periods `start` to `stop` (exclusive); returns the last one run and `OK`, or
    `DIVERGED` (MuJoCo warned) or `FELL` (the plant's fall test) where the run ends."""
    r = p.recording
    for k in range(start, stop):
        time = observe(p, k)
        controller_step(control, time, p.q, p.qd, p.load, p.u, r.probes[k])
        for i in range(len(p.u)):
            p.ctrl[i] = p.u[i]
        record(r, k, time, p.actuator_force if k else p.u, p.load)
        status = advance(p)
        if status != OK:
            return k, status
    return stop - 1, OK


run_periods_uncached = numba.njit(nogil=True)(run_periods.py_func)  # type: ignore[attr-defined]
"""`run_periods` compiled without the cache, for a controller state of a type from outside this
package: the cache's index would then name that type, and every later process reading the
index would have to import its module."""


def periods_function(state: Any) -> Any:
    """`run_periods`, or `run_periods_uncached` for a state type of another package's."""
    own = type(state).__module__.partition(".")[0] == __name__.partition(".")[0]
    return run_periods if own else run_periods_uncached


@njit_nogil
def driven(boxed: Boxed, k: int, torques: np.ndarray, limits: np.ndarray) -> tuple[int, float]:
    """Period `k` driven by `torques` clipped to +-`limits` (as `np.clip`): the command, the
    physics, and period k + 1's observation; returns the outcome and its time. `boxed` holds
    the `PeriodArrays`."""
    p = boxed.value
    for i in range(len(torques)):
        u = torques[i]
        p.ctrl[i] = -limits[i] if u < -limits[i] else (min(u, limits[i]))
    status = advance(p)
    return status, observe(p, k + 1)


@njit
def observed(boxed: Boxed, k: int) -> float:
    """`observe` of period `k` on the `PeriodArrays` `boxed` holds."""
    return observe(boxed.value, k)


@structref.register
class BoxedType(types.StructRef):
    def preprocess_fields(self, fields: Any) -> Any:
        return tuple((name, types.unliteral(kind)) for name, kind in fields)


class Boxed(structref.StructRefProxy):  # type: ignore[misc]
    """One value held for compiled code by reference: a call passes a pointer, where a tuple of
    arrays is unboxed array by array (some 35 us for `PeriodArrays` and a walk's state)."""

    @property
    def value(self) -> Any:
        return boxed_value(self)


@njit
def boxed_value(boxed: Boxed) -> Any:
    return boxed.value


structref.define_proxy(Boxed, BoxedType, ["value"])


def sensing_of(sensors: Sensors, data: mujoco.MjData, steps: int) -> Sensing | None:
    """The arrays of `Sensors` on `data` for `steps` periods (the ADC's and the encoders' state
    shared with theirs), its noise drawn ahead from its own streams (the same draws, in the same
    order); None with faulty cells (the Python loop runs those)."""
    if sensors.faults.faults:
        return None
    noise, adc, enc, lp = sensors.noise, sensors.adc, sensors.encoders, sensors.lowpass
    n = len(sensors.cell_adr)

    def drawn(rng: Any, std_n: float, on: bool) -> np.ndarray:
        return rng.normal(0.0, std_n, (steps, n)) if on else np.empty((0, n))

    return Sensing(
        data.sensordata,
        sensors.q_adr,
        sensors.qd_adr,
        sensors.cell_adr,
        drawn(noise.rng, noise.std_n, noise.std_n != 0.0),
        drawn(noise.replica, REPLICA_N, noise.replica is not None),
        adc.state,
        adc.level,
        adc.held,
        enc.count,
        enc.rate_hz,
        enc.previous,
        (lp.on, lp.step, lp.steady, lp.state),
    )
