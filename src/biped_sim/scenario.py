"""A scenario's settings: what is simulated (the robot, the floor, forces, pushes, sensor noise
and faults, the physics, the hardware, the duration, the success criterion); never how the robot
is controlled."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator
from pydantic_core import PydanticCustomError

from biped_sim.errors import ConfigError
from biped_sim.robots import ROBOTS
from biped_sim.settings_files import _Settings

MAX_SLOPE_DEG = 30.0  # [deg] beyond what the robot walks (docs: robustness)


class Success(_Settings):
    """What a run must do to count as a success (exit code 0), besides not falling."""

    settle: bool = False  # the pendulum must come to rest by the end
    walk: bool = False  # the biped must step (touchdowns of its soles), with the bounds below
    min_speed_mps: float = Field(0.0, ge=0.0)  # [m/s] mean speed forward along the slope
    max_lateral_fraction: float = Field(1.0, gt=0.0)  # |lateral drift| / distance
    min_clearance_mm: float = Field(0.0, ge=0.0)  # [mm] every step's swing clearance
    max_saturation: float = Field(1.0, ge=0.0, le=1.0)  # fraction of control steps at a motor limit
    settle_tol_deg: float = Field(0.02, gt=0.0)  # [deg] peak-to-peak theta in the final 2 s


class Push(_Settings):
    """A force impulse on the body/torso at its CoM: impulse / duration over the window."""

    impulse_ns: list[float] = Field(
        [0.0, 0.0, 0.0], min_length=3, max_length=3
    )  # [N s] world frame; zero: no push
    start_s: float = Field(1.0, ge=0.0)  # [s]
    duration_s: float = Field(0.1, gt=0.0, le=5.0)  # [s]


FaultKind = Literal["dead", "stuck", "spikes"]
"""`dead` reads 0 N; `stuck` holds its reading at `start_s`; `spikes` adds +-`magnitude_n` at
random samples, `rate_hz` on average (Poisson)."""


class Fault(_Settings):
    """A load-cell fault from `start_s` on, in what the controller reads (after the noise)."""

    cell: str | int  # a load cell's name (kinematics.CELLS, or F_H, F_T) or its index
    kind: FaultKind  # a dead cell (0 N), a stuck one, or spikes
    start_s: float = Field(0.0, ge=0.0)  # [s]
    magnitude_n: float = Field(0.0, ge=0.0, le=1000.0)  # [N] spikes only
    rate_hz: float = Field(0.0, ge=0.0, le=1000.0)  # [Hz] spikes only


class Physics(_Settings):
    """MuJoCo's solver options for the scene (its `<option>`) and the floor contacts' torsion and
    impedance: a key left out keeps the model's (the MJCF's). The timestep must divide the
    control period."""

    timestep_s: float | None = Field(None, gt=0.0, le=0.01)  # [s]
    cone: Literal["pyramidal", "elliptic"] | None = None  # friction cone
    impratio: float | None = Field(None, ge=1.0, le=1000.0)  # frictional-to-normal impedance
    iterations: int | None = Field(None, ge=1, le=10000)  # the solver's maximum
    tolerance: float | None = Field(None, ge=0.0, le=1.0)  # the solver's early-exit tolerance
    # [m] torsional friction of every floor contact (MuJoCo's condim 4): the moment about the
    # contact normal it resists per newton of normal force, a contact patch's; None: the MJCF's
    # point contacts, which resist none (a sole on one cell pivots freely)
    torsion_m: float | None = Field(None, ge=0.0, le=0.02)
    # the floor contacts' impedance (docs: the contacts' chatter), MuJoCo's solimp (dmin, dmax,
    # width [m], midpoint, power); None: the MJCF's near-rigid cells, "0.95 0.99 0.001"
    contact_solimp: list[float] | None = Field(None, min_length=3, max_length=5)
    # the floor contacts' solref (time constant [s], damping ratio); None: the MJCF's "0.004 1"
    contact_solref: list[float] | None = Field(None, min_length=2, max_length=2)


class Hardware(_Settings):
    """How far the robot is from ideal (docs: how real it is); each key off by default."""

    actuators: Literal["ideal", "geared"] = "ideal"  # torque sources, or the MJCF's `geared` drives
    armature_scale: float = Field(1.0, gt=0.0, le=10.0)  # the geared drives' reflected inertia, x
    latency_s: float = Field(0.0, ge=0.0, le=0.05)  # [s] each command applied this much later
    encoder_counts: int = Field(0, ge=0, le=2**24)  # per joint turn; 0: exact angles, velocities
    load_cell_rate_hz: float = Field(0.0, ge=0.0, le=2000.0)  # [Hz] sample-and-hold; 0: each step
    adc_bits: int = Field(0, ge=0, le=24)  # the load cells' ADC; 0: exact
    adc_full_scale_n: float = Field(50.0, gt=0.0, le=1000.0)  # [N] the ADC reads -this to +this


def whole(ratio: float, source: str, key: str, expected: str) -> int:
    """`ratio` as a whole number of at least 1; any other is a `ConfigError` on `key`."""
    n = round(ratio)
    if n < 1 or abs(n / ratio - 1.0) > 1e-6:
        raise ConfigError(source, key, expected)
    return n


def substeps(timestep_s: float, rate_hz: float, source: str) -> int:
    """Physics steps per control period; a timestep that does not divide it is a `ConfigError`."""
    return whole(
        1.0 / (rate_hz * timestep_s),
        source,
        "physics.timestep_s",
        f"expected the control period ({1000.0 / rate_hz:g} ms) divided by a whole number "
        f"(got {1000.0 * timestep_s:g} ms)",
    )


def latency_steps(hardware: Hardware, timestep_s: float, source: str) -> int:
    """Physics steps of the command latency (0: none); a latency that is not a whole number of
    them is a `ConfigError`."""
    if not hardware.latency_s:
        return 0
    return whole(
        hardware.latency_s / timestep_s,
        source,
        "hardware.latency_s",
        f"expected a whole number of physics steps ({1000.0 * timestep_s:g} ms) "
        f"(got {1000.0 * hardware.latency_s:g} ms)",
    )


def load_cell_hold(hardware: Hardware, rate_hz: float, source: str) -> int:
    """Control steps between load-cell samples (1: every step); a sampling rate that does not
    divide the control rate is a `ConfigError`."""
    if not hardware.load_cell_rate_hz:
        return 1
    return whole(
        rate_hz / hardware.load_cell_rate_hz,
        source,
        "hardware.load_cell_rate_hz",
        f"expected the control rate ({rate_hz:g} Hz) divided by a whole number "
        f"(got {hardware.load_cell_rate_hz:g} Hz)",
    )


class Scenario(_Settings):
    """What is simulated."""

    model: str  # the robot: a name in `robots.ROBOTS` (robots/)
    controller: str = Field(min_length=1)  # name in controllers/ or a path
    seconds: float = Field(gt=0.0, le=600.0)  # [s] simulated time
    slope_deg: float = Field(0.0, ge=-MAX_SLOPE_DEG, le=MAX_SLOPE_DEG)  # [deg], + rises toward +x
    cross_slope_deg: float = Field(
        0.0, ge=-MAX_SLOPE_DEG, le=MAX_SLOPE_DEG
    )  # [deg] roll about the walking direction, + rises toward +y (biped only)
    friction: float | None = Field(
        None, gt=0.0, le=5.0
    )  # floor's sliding coefficient; None: MJCF's
    force_n: list[float] = Field(
        [0.0, 0.0, 0.0], min_length=3, max_length=3
    )  # [N] world, at the CoM
    force_start_s: float = Field(0.0, ge=0.0)  # [s] the force acts from this time on
    push: Push = Push()
    payload_kg: float = Field(0.0, ge=0.0, le=5.0)  # [kg] added to the body/torso, at its CoM
    initial_theta_deg: float = Field(0.0, ge=-10.0, le=10.0)  # [deg] pendulum's initial ankle angle
    noise_n: float = Field(0.0, ge=0.0, le=10.0)  # [N] std of Gaussian noise on each load cell
    seed: int = Field(0, ge=0)  # of the load-cell noise's stream
    # 0: the run itself; k > 0: its replica k, 1e-6 N more noise on each cell from a stream seeded
    # by the seed and k (sensing.REPLICA_N): how an outcome near an edge is stated
    replica: int = Field(0, ge=0)
    faults: list[Fault] = Field(default_factory=list)
    success: Success = Success()
    physics: Physics = Physics()
    hardware: Hardware = Hardware()

    @field_validator("model")
    @classmethod
    def _a_robot(cls, model: str) -> str:
        """`model` names a robot of `robots.ROBOTS` (those shipped and any registered)."""
        if model not in ROBOTS:
            names = " or ".join(repr(name) for name in ROBOTS)
            raise PydanticCustomError("robot", names)
        return model


RUN_FLAGS = {
    "seconds": "seconds",
    "slope": "slope_deg",
    "cross_slope": "cross_slope_deg",
    "payload": "payload_kg",
    "friction": "friction",
    "noise": "noise_n",
    "seed": "seed",
    "replica": "replica",
}
"""The `run` command's scalar flags (`--cross-slope` is `cross_slope`) and the scenario keys they
set; `force` and `push` (three numbers each) set `force_n` and `push.impulse_ns`."""
VECTOR_FLAGS = {"force": "force_n", "push": "push.impulse_ns"}
