"""What the real robot sensed: encoder angles and velocities and the load cells, and the CoP.

The controller sees an `Observation` and nothing else: never the floor's slope, the base pose or
the simulator's contacts. Load cells get optional seeded Gaussian noise, optional faults, an
optional sample-and-hold and ADC, and a streaming low-pass filter before they reach it; encoders
optionally count.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from biped_sim.arith import mat_mat
from biped_sim.jit import njit
from biped_sim.scenario import Fault


@dataclass(frozen=True)
class Observation:
    """One sample of the robot's own sensors."""

    time: float  # [s]
    q: np.ndarray  # [rad] encoder angles, in the plant's joint order
    qd: np.ndarray  # [rad/s] encoder velocities
    load: np.ndarray  # [N] vertical load cells, after noise and filter


@njit
def cop_1d(f_heel: float, f_toe: float, l: float) -> float:
    """Eq. (23): P_CoP = (F_T - F_H) / (F_T + F_H) l, from the foot's centre, + toward the toe. [m]"""
    total = f_heel + f_toe
    return (f_toe - f_heel) / total * l if total > 0.0 else 0.0


@njit
def cop(forces: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Centre of pressure of vertical forces `forces` (n,) at `points` (n, k): sum f p / sum f,
    (k,) [m]. The same as eq. (23) along each axis; zeros when nothing is loaded."""
    total = 0.0
    for f in forces:
        total += f
    out = np.zeros(points.shape[1])
    if not total > 0.0:
        return out
    for axis in range(points.shape[1]):
        moment = 0.0
        for i in range(len(forces)):
            moment += forces[i] * points[i, axis]
        out[axis] = moment / total
    return out


REPLICA_N = 1e-6
"""[N] a replica's noise on each cell: far below any sensor's, yet enough to move a chaotic walk
as a last-bit difference does (docs/reproducibility.md)."""


class LoadCellNoise:
    """Seeded zero-mean Gaussian noise on each cell, `std_n`; and, for `replica` k > 0, `REPLICA_N`
    more from a stream of its own (seeded by the seed and k), which leaves the first's draws."""

    def __init__(self, std_n: float, n: int, seed: int, replica: int = 0) -> None:
        self.std_n, self.n = std_n, n
        self.rng = np.random.default_rng(seed)
        self.replica = np.random.default_rng([seed, 2, replica]) if replica else None

    def __call__(self, forces: np.ndarray) -> np.ndarray:
        if self.std_n != 0.0:
            forces = forces + self.rng.normal(0.0, self.std_n, self.n)
        if self.replica is not None:
            forces = forces + self.replica.normal(0.0, REPLICA_N, self.n)
        return forces


class LoadCellFaults:
    """Faulty cells, each from its `start_s` on: `dead` reads 0 N, `stuck` holds its reading at
    `start_s`, `spikes` adds +-`magnitude_n` (random sign) to a sample with probability
    `rate_hz / sample rate`. Seeded apart from the noise, whose draws it leaves unchanged."""

    def __init__(
        self, faults: Sequence[Fault], cells: Sequence[str], rate_hz: float, seed: int
    ) -> None:
        self.faults = [
            (f, cells.index(f.cell) if isinstance(f.cell, str) else f.cell) for f in faults
        ]
        self.rate_hz = rate_hz
        self.held: dict[int, float] = {}
        self.rng = np.random.default_rng([seed, 1])

    def __call__(self, time: float, forces: np.ndarray) -> np.ndarray:
        if not self.faults:
            return forces
        out = forces.copy()
        for i, (fault, cell) in enumerate(self.faults):
            if time < fault.start_s:
                continue
            if fault.kind == "dead":
                out[cell] = 0.0
            elif fault.kind == "stuck":
                out[cell] = self.held.setdefault(i, float(out[cell]))
            elif self.rng.random() < fault.rate_hz / self.rate_hz:
                out[cell] += fault.magnitude_n * (1.0 if self.rng.random() < 0.5 else -1.0)
        return out


def butterworth2(cutoff_hz: float, rate_hz: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The second-order Butterworth low-pass in discrete time: (b0, b1, b2), (1, a1, a2) of
    H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2), by the bilinear transform with the
    cut-off pre-warped (what `scipy.signal.butter(2, cutoff_hz, fs=rate_hz)` designs)."""
    k = math.tan(math.pi * cutoff_hz / rate_hz)
    norm = 1.0 / (1.0 + math.sqrt(2.0) * k + k * k)
    b0 = k * k * norm
    return (b0, 2.0 * b0, b0), (
        1.0,
        2.0 * (k * k - 1.0) * norm,
        (1.0 - math.sqrt(2.0) * k + k * k) * norm,
    )


class LowPass:
    """Second-order Butterworth low-pass filter (`butterworth2`), run sample by sample on n
    channels in direct form II transposed (`lowpass`). A cut-off of 0 passes the signal through.
    The state starts at the first sample's steady state."""

    def __init__(self, cutoff_hz: float, rate_hz: float, n: int) -> None:
        self.n = n
        self.on = cutoff_hz > 0
        # One step is a 3 x 3 matrix on (input, state): y = b0 x + z1, z1' = b1 x - a1 y + z2,
        # z2' = b2 x - a2 y with y substituted; one matrix product per sample for all channels.
        self.step, self.steady = np.zeros((3, 3)), (0.0, 0.0)
        if self.on:
            (b0, b1, b2), (_, a1, a2) = butterworth2(cutoff_hz, rate_hz)
            self.step = np.array(
                [[b0, 1.0, 0.0], [b1 - a1 * b0, -a1, 1.0], [b2 - a2 * b0, -a2, 0.0]]
            )
            self.steady = (b1 + b2 - a1 - a2, b2 - a2)  # z1, z2 per unit of a constant input
        self.state = np.full((3, n), np.nan)  # rows: the input, z1, z2; NaN before a sample

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return lowpass(self.step, self.steady, self.state, x) if self.on else x


@njit
def lowpass(
    step: np.ndarray, steady: tuple[float, float], state: np.ndarray, x: np.ndarray
) -> np.ndarray:
    """One sample of `LowPass` on its arrays: the output for input `x` (n,); updates `state`.
    (Element by element: numba compiles an array assignment slowly.)"""
    first = np.isnan(state[0, 0])
    for i in range(len(x)):
        if first:
            state[1, i], state[2, i] = steady[0] * x[i], steady[1] * x[i]
        state[0, i] = x[i]
    out = mat_mat(step, state)
    for i in range(len(x)):
        state[1, i], state[2, i] = out[1, i], out[2, i]
    return out[0]


class Encoders:
    """Encoders of `counts` per joint turn: each angle rounded to the nearest count, each velocity
    the difference quotient of two such angles one control period apart (0 at the first sample).
    0 counts passes the simulator's angles and velocities through (`encoded`)."""

    def __init__(self, counts: int, rate_hz: float, n: int) -> None:
        self.count = 2.0 * math.pi / counts if counts else 0.0  # [rad]
        self.rate_hz = rate_hz
        self.previous = np.zeros((2, n))  # the last n angles; [1, 0]: whether there are any

    def __call__(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if not self.count:
            return q, qd
        if len(q) != self.previous.shape[1]:  # compiled code checks no index
            raise ValueError(f"Encoders: {len(q)} angles for {self.previous.shape[1]} joints")
        q, qd = q.copy(), qd.copy()
        encoded(self.count, self.rate_hz, self.previous, q, qd)
        return q, qd


@njit
def encoded(
    count: float, rate_hz: float, previous: np.ndarray, q: np.ndarray, qd: np.ndarray
) -> None:
    """`Encoders` in place on `q` and `qd` (a count of `count` rad; `previous` its state)."""
    if not count:
        return
    seen = previous[1, 0]
    for i in range(len(q)):
        q[i] = np.round(q[i] / count) * count
        qd[i] = (q[i] - previous[0, i]) * rate_hz if seen else 0.0
        previous[0, i] = q[i]
    previous[1, 0] = 1.0


class LoadCellADC:
    """The load cells' sampling: a sample every `hold` control steps (the first at the first
    step), held between samples, converted by an ADC of `bits` over -`full_scale_n` to
    +`full_scale_n` (the nearest of its 2^bits levels, spaced 2 full_scale_n / 2^bits, clipped at
    the ends). A hold of 1 and 0 bits pass the forces through (`sampled`)."""

    def __init__(self, hold: int, bits: int, full_scale_n: float, n: int) -> None:
        self.hold, self.bits = hold, bits
        self.level = 2.0 * full_scale_n / 2**bits  # [N]
        self.state = np.array([hold, bits, 0], dtype=np.int64)  # and the control steps seen
        self.held = np.zeros(n)

    def __call__(self, forces: np.ndarray) -> np.ndarray:
        if self.hold == 1 and not self.bits:
            return forces
        if len(forces) != len(self.held):  # compiled code checks no index
            raise ValueError(f"LoadCellADC: {len(forces)} cells for {len(self.held)}")
        forces = forces.copy()
        sampled(self.state, self.level, self.held, forces)
        return forces


@njit
def sampled(adc: np.ndarray, level: float, held: np.ndarray, load: np.ndarray) -> None:
    """`LoadCellADC` in place on `load`: `adc` its (hold, bits, control steps seen), `level`
    [N] its spacing, `held` the sample it holds."""
    hold, bits = adc[0], adc[1]
    if hold == 1 and not bits:
        return
    if adc[2] % hold == 0:
        top = 2.0 ** (bits - 1)
        for i in range(len(load)):
            if bits:
                held[i] = min(max(np.round(load[i] / level), -top), top - 1) * level
            else:
                held[i] = load[i]
    adc[2] += 1
    for i in range(len(load)):
        load[i] = held[i]


class Sensors:
    """Reads the named encoder and load-cell sensors of a compiled model into `Observation`s."""

    def __init__(
        self,
        model: mujoco.MjModel,
        joints: Sequence[str],
        cells: Sequence[str],
        noise: LoadCellNoise,
        lowpass: LowPass,
        faults: LoadCellFaults | None = None,
        encoders: Encoders | None = None,
        adc: LoadCellADC | None = None,
    ) -> None:
        def adr(name: str) -> int:
            return int(model.sensor(name).adr[0])

        self.q_adr = np.array([adr(f"{j}_pos") for j in joints])
        self.qd_adr = np.array([adr(f"{j}_vel") for j in joints])
        self.cell_adr = np.array([adr(c) for c in cells])
        self.noise, self.lowpass = noise, lowpass
        self.faults = faults or LoadCellFaults((), cells, 1.0, 0)
        self.encoders = encoders or Encoders(0, 1.0, len(joints))
        self.adc = adc or LoadCellADC(1, 0, 1.0, len(cells))

    def raw_load(self, data: mujoco.MjData) -> np.ndarray:
        """[N] the cells as the simulator measures them, before noise and filter (a copy)."""
        return data.sensordata.take(self.cell_adr)

    def observe(self, data: mujoco.MjData) -> Observation:
        load = self.lowpass(self.adc(self.faults(data.time, self.noise(self.raw_load(data)))))
        sensed = data.sensordata
        q, qd = self.encoders(sensed.take(self.q_adr), sensed.take(self.qd_adr))
        return Observation(data.time, q, qd, load)


@njit
def first_order(previous: float, x: float, cutoff_hz: float, dt: float) -> float:
    """One step of a first-order low-pass, starting at the first sample (`previous` NaN)."""
    if math.isnan(previous):
        return x
    a = dt / (dt + 1.0 / (2.0 * math.pi * cutoff_hz))
    return previous + a * (x - previous)
