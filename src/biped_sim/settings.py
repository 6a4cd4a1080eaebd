"""Scenario and controller settings: typed, validated at load, read from TOML files.

A scenario says what is simulated (model, slope, external force, sensor noise, duration); a
controller file says how the robot is controlled (laws, gains, thresholds, filters). One
controller file serves every slope: the scenario never tunes it.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Annotated, Any, Literal, get_args

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter, ValidationError

from biped_sim.errors import ConfigError
from biped_sim.paths import CONTROLLER_DIR, SCENARIO_DIR
from biped_sim.plugins import absolute, load_class

MAX_SLOPE_DEG = 30.0  # [deg] beyond what the robot walks (README: robustness)


class _Settings(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


# --- controller settings -------------------------------------------------------------------------

GravityTerm = Literal["model", "cop", "none"]
"""The gravity-compensation term: `model` is eq. (2)'s M g L sin(theta) from the encoders and the
model's mass geometry; `cop` is the paper's slope form M g P_CoP from the load cells; `none` is
eq. (1)."""


class Gains(_Settings):
    """Gains of eqs. (1), (2) and (24): tau = -kd thetadot + kp (theta_d - theta) + kf int(e) dt - G."""

    kp: float = Field(ge=0.0)  # [N m/rad]
    kd: float = Field(ge=0.0)  # [N m s/rad]
    kf: float  # [m/s] on F_H - F_T (eqs. 1, 2); [N/s] on P_CoP - P_d (eq. 24)
    theta_d: float = Field(0.0, ge=-0.5, le=0.5)  # [rad]


class Filter(_Settings):
    """Low-pass filter on the load-cell signals (second-order Butterworth)."""

    cutoff_hz: float = Field(0.0, ge=0.0, le=200.0)  # [Hz]; 0 turns the filter off


class GainTuning(_Settings):
    """Online gain tuning (the paper's future work). The two-link model: estimate the equilibrium
    theta_f and the external force from the encoder and the load sum (eq. 15 read backwards), and
    keep kp, kf inside the Routh-Hurwitz conditions there (stability.tuned_gains). The walk: the
    extra mass from the load sum, each phase's kf kept inside its window at that mass and the
    encoders' posture (walk_stability.kept_kf)."""

    enabled: bool = False
    cutoff_hz: float = Field(0.5, gt=0.0, le=50.0)  # [Hz] first-order low-pass on the estimates
    margin: float = Field(0.5, gt=0.0, lt=1.0)  # kf within [margin/2, 1 - margin/2] of its window


class PendulumController(_Settings):
    """The two-link model's ankle law, eq. (1), (2) or (24)."""

    type: Literal["pendulum"]
    feedback: Literal["force", "cop"] = (
        "force"  # integrand F_H - F_T (eq. 2) or P_CoP - P_d (eq. 24)
    )
    gravity: GravityTerm = "model"
    rate_hz: float = Field(1000.0, gt=0.0, le=2000.0)  # [Hz] control rate
    p_d: float = Field(0.0, ge=-0.08, le=0.08)  # [m] desired CoP for eq. (24)
    balance: Gains
    tuning: GainTuning = GainTuning()
    filter: Filter = Filter()


class StandController(_Settings):
    """Full biped standing in double support.

    Sagittal: eq. (24) on both ankle pitches with the whole-robot CoP along the soles' x axis.
    Elsewhere (ankle rolls, hip motors): a joint-space PD holding the home posture.
    """

    type: Literal["stand"]
    gravity: GravityTerm = "model"
    rate_hz: float = Field(1000.0, gt=0.0, le=2000.0)  # [Hz]
    p_d: float = Field(0.0, ge=-0.08, le=0.08)  # [m] desired CoP, soles' x, from the soles' centre
    sagittal: Gains
    hold_kp: float = Field(ge=0.0)  # [N m/rad] joint PD on the other motors
    hold_kd: float = Field(ge=0.0)  # [N m s/rad]
    filter: Filter = Filter()


class Sagittal(_Settings):
    """The ankle pitches of the support foot (feet, in double support).

    `square` holds each sole square to the torso (hip pitch + ankle pitch = 0, the phases'
    `pitch_kp`, `pitch_kd`): the robot tilts with the floor. `cop` is eq. (24) on the sagittal CoP
    (x in the sole frame) with the selected gravity term, in both phases: the posture finds the
    slope. Its integral is carried over phase changes, or with `reset_integral` reset at each,
    as the lateral one is.
    """

    mode: Literal["square", "cop"]
    balance: (
        Gains  # kp, kd on the torso's lean on the soles, -(hip + ankle pitch); kf on P_x - p_d_m
    )
    p_d_m: float = Field(ge=-0.06, le=0.06)  # [m] desired CoP x from the sole's centre
    reset_integral: bool = False  # for "cop": the integral of P_x - p_d_m reset at phase changes


class DoubleSupport(_Settings):
    """Eqs. (24)-(26) on the sway coordinate phi, with P_d(t) a quintic to the front foot's centre."""

    balance: Gains  # kp, kd on a CoM posture reference; kf on P_CoP - P_d
    duration_s: float = Field(gt=0.0, le=5.0)  # [s] of the P_d and CoM quintics
    switch_m: float = Field(
        gt=0.0, le=0.1
    )  # [m] CoP this close (laterally) to the new foot: single
    switch_cutoff_hz: float = Field(
        gt=0.0, le=200.0
    )  # [Hz] first-order low-pass on the switching CoP
    start_cutoff_hz: float = Field(gt=0.0, le=200.0)  # [Hz] the CoP P_d starts from, low-passed
    min_dwell_s: float = Field(ge=0.0, le=2.0)  # [s] before lift-off may fire
    pitch_kp: float = Field(ge=0.0)  # [N m/rad] each sole held square to the torso
    pitch_kd: float = Field(ge=0.0)  # [N m s/rad]


class SingleSupport(_Settings):
    """Eq. (24) on the support ankle roll with a constant P_d, the slant late in the phase."""

    balance: Gains  # kp, kd on a CoM posture reference; kf on P_CoP - P_d
    p_d_m: float = Field(ge=0.0, le=0.065)  # [m] P_d from the support foot's centre, inward
    slant_m: float = Field(ge=0.0, le=0.065)  # [m] more inward P_d late in the phase
    slant_start_s: float = Field(ge=0.0, le=5.0)  # [s] into single support
    min_dwell_s: float = Field(ge=0.0, le=2.0)  # [s] before touchdown may fire
    pitch_kp: float = Field(ge=0.0)  # [N m/rad] support sole square to the torso
    pitch_kd: float = Field(ge=0.0)


class Hips(_Settings):
    """Single support's hip motors: PD trajectories, no gravity compensation of the swing."""

    swing_rad: float = Field(ge=0.0, le=0.5)  # [rad] hip_swing target, +- by support side
    swing_s: float = Field(gt=0.0, le=5.0)  # [s] quintic to it
    swing_kp: float = Field(ge=0.0)  # [N m/rad]
    swing_kd: float = Field(ge=0.0)
    sway_kp: float = Field(ge=0.0)  # [N m/rad] on the torso's roll relative to the support sole
    sway_kd: float = Field(ge=0.0)
    lift_rad: float = Field(
        ge=0.0, le=0.5
    )  # [rad] sin^2 bump of torso roll that lifts the swing foot
    lift_s: float = Field(gt=0.0, le=5.0)  # [s]
    sway_feedforward: bool  # hold the swing leg's weight (encoder kinematics)
    # [N] the swing's torque scaled by the support sole's second-most-loaded cell over this
    # (at most 1): a sole on one cell resists no turn, so the swing waits; 0: off
    swing_grip_n: float = Field(0.0, ge=0.0)


class SwingAnkle(_Settings):
    """The swing sole held parallel to the support sole, softened late in the swing."""

    kp: float = Field(ge=0.0)  # [N m/rad]
    kd: float = Field(ge=0.0)
    soften_after_s: float = Field(ge=0.0, le=5.0)  # [s]
    soften: float = Field(ge=0.0, le=1.0)  # kp factor after that


class Switching(_Settings):
    """Touchdown and fall thresholds, fractions of the robot's weight W (40.4 N)."""

    touchdown: float = Field(gt=0.0, lt=1.0)  # swing-foot load above this W: touchdown...
    unloaded: float = Field(gt=0.0, lt=1.0)  # ...once it first fell below this W (hysteresis)
    fallen: float = Field(gt=0.0, lt=1.0)  # total load below this W...
    fallen_s: float = Field(gt=0.0, le=5.0)  # ...for this long: FALLEN


class WalkController(_Settings):
    """The phase-switching gait of the paper's "Actual control" and "Switching" sections."""

    type: Literal["walk"]
    gravity: GravityTerm = "model"
    gravity_cop_cutoff_hz: float = Field(
        0.0, ge=0.0, le=200.0
    )  # [Hz] low-pass on `cop`'s P_CoP; 0 off
    rate_hz: float = Field(1000.0, gt=0.0, le=2000.0)  # [Hz]
    double_support: DoubleSupport
    single_support: SingleSupport
    sagittal: Sagittal
    hips: Hips
    swing_ankle: SwingAnkle
    switching: Switching
    tuning: GainTuning = GainTuning()
    filter: Filter = Filter()


class PythonController(_Settings):
    """A controller of one's own: `class` names it, `module:Class` (importable) or
    `file.py:Class` (relative to the controller file), built as `Class(**params)`; it implements
    `sim.controller.Controller`. Loading such a file runs that code."""

    model_config = ConfigDict(
        extra="forbid", frozen=True, strict=True, allow_inf_nan=False, populate_by_name=True
    )

    type: Literal["python"]
    class_: str = Field(alias="class", min_length=1)
    params: dict[str, Any] = {}
    rate_hz: float = Field(1000.0, gt=0.0, le=2000.0)  # [Hz] control rate
    filter: Filter = Filter()


_CONTROLLERS = (PendulumController, StandController, WalkController, PythonController)
ControllerSettings = Annotated[
    PendulumController | StandController | WalkController | PythonController,
    Field(discriminator="type"),
]
CONTROLLER_TYPES = tuple(get_args(c.model_fields["type"].annotation)[0] for c in _CONTROLLERS)
FITS = {"pendulum": ("pendulum", "python"), "biped": ("stand", "walk", "python")}
"""The controller types each model can run."""


# --- scenario settings ---------------------------------------------------------------------------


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
    kind: FaultKind
    start_s: float = Field(0.0, ge=0.0)  # [s]
    magnitude_n: float = Field(0.0, ge=0.0, le=1000.0)  # [N] spikes only
    rate_hz: float = Field(0.0, ge=0.0, le=1000.0)  # [Hz] spikes only


class Physics(_Settings):
    """MuJoCo's solver options for the scene (its `<option>`) and the floor contacts' torsion: a
    key left out keeps the model's (the MJCF's). The timestep must divide the control period."""

    timestep_s: float | None = Field(None, gt=0.0, le=0.01)  # [s]
    cone: Literal["pyramidal", "elliptic"] | None = None  # friction cone
    impratio: float | None = Field(None, ge=1.0, le=1000.0)  # frictional-to-normal impedance
    iterations: int | None = Field(None, ge=1, le=10000)  # the solver's maximum
    tolerance: float | None = Field(None, ge=0.0, le=1.0)  # the solver's early-exit tolerance
    # [m] torsional friction of every floor contact (MuJoCo's condim 4): the moment about the
    # contact normal it resists per newton of normal force, a contact patch's; None: the MJCF's
    # point contacts, which resist none (a sole on one cell pivots freely)
    torsion_m: float | None = Field(None, ge=0.0, le=0.02)


class Hardware(_Settings):
    """How far the robot is from ideal (README: How real it is); each key off by default."""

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

    model: Literal["pendulum", "biped"]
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
    seed: int = Field(0, ge=0)
    # 0: the run itself; k > 0: its replica k, 1e-6 N more noise on each cell from a stream seeded
    # by the seed and k (sensing.REPLICA_N): how an outcome near an edge is stated
    replica: int = Field(0, ge=0)
    faults: list[Fault] = []
    success: Success = Success()
    physics: Physics = Physics()
    hardware: Hardware = Hardware()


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


# --- loading -------------------------------------------------------------------------------------


def resolve(name_or_path: str, directory: Path, what: str) -> Path:
    """Find a settings file by name in `directory`, or as a path."""
    path = Path(name_or_path)
    candidates = [path] if path.suffix == ".toml" else [directory / f"{name_or_path}.toml", path]
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    names = ", ".join(sorted(p.stem for p in directory.glob("*.toml")))
    raise ConfigError(
        name_or_path,
        None,
        f"no such {what} file (expected a name in {directory.name}/: {names}; or a path)",
    )


def read_toml(path: Path) -> dict[str, Any]:
    """Parse a TOML file, turning syntax errors into one-line `ConfigError`s."""
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(str(path), None, f"malformed TOML ({e})") from None
    except UnicodeDecodeError as e:
        raise ConfigError(
            str(path),
            None,
            f"expected a UTF-8 text file (byte {e.object[e.start]:#04x} at offset {e.start})",
        ) from None
    except OSError as e:
        raise ConfigError(str(path), None, f"cannot read ({e.strerror})") from None


def read_controller(path: Path, seen: tuple[Path, ...] = ()) -> dict[str, Any]:
    """A controller file's table, on top of its `base` file's when it names one (a shipped
    controller's name, or a `.toml` path from the file's folder): tables merged key by key, the
    file's values winning."""
    data = read_toml(path)
    base = data.pop("base", None)
    if base is None:
        return data
    if not isinstance(base, str) or not base:
        raise ConfigError(str(path), "base", f"expected a controller's name or path (got {base!r})")
    name = str(path.parent / base) if Path(base).suffix == ".toml" else base
    try:
        base_path = resolve(name, CONTROLLER_DIR, "controller")
    except ConfigError as e:
        raise ConfigError(str(path), "base", str(e)) from None
    if base_path.resolve() in (path.resolve(), *seen):
        raise ConfigError(str(path), "base", f"expected no cycle of base files (at {base})")
    return _merged(read_controller(base_path, (*seen, path.resolve())), data)


def _merged(base: dict[str, Any], data: dict[str, Any]) -> dict[str, Any]:
    out = _deep_copy(base)
    for key, value in data.items():
        both = isinstance(value, dict) and isinstance(out.get(key), dict)
        out[key] = _merged(out[key], value) if both else value
    return out


def validate(kind: Any, data: dict[str, Any], source: str) -> Any:
    """Validate `data` against `kind`; the first problem becomes a one-line `ConfigError`."""
    try:
        return TypeAdapter(kind).validate_python(data)
    except ValidationError as e:
        err = e.errors()[0]
        key = ".".join(str(p) for p in err["loc"] if not _is_union_tag(p)) or None
        kind_ = err["type"]
        if kind_ == "extra_forbidden":
            expected = "unknown key"
        elif kind_ == "missing":
            expected = "missing (required)"
        elif kind_ in ("union_tag_invalid", "union_tag_not_found"):
            key = f"{key}.type" if key else "type"
            got = err["input"].get("type") if isinstance(err["input"], dict) else None
            expected = f"expected one of {', '.join(map(repr, CONTROLLER_TYPES))} (got {got!r})"
        elif kind_ in ("too_short", "too_long"):
            length = err["ctx"]["min_length" if kind_ == "too_short" else "max_length"]
            expected = f"expected {length} numbers (got {err['input']!r})"
        else:
            msg = err["msg"].removeprefix("Input should be ")
            expected = f"expected {msg[0].lower()}{msg[1:]} (got {err['input']!r})"
        raise ConfigError(source, key, expected) from None


def _is_union_tag(part: object) -> bool:
    return part in CONTROLLER_TYPES


def apply_overrides(data: dict[str, Any], overrides: dict[str, Any], source: str) -> dict[str, Any]:
    """Set dotted keys (`balance.kf`) in a nested dict; the result is validated by the caller."""
    out = _deep_copy(data)
    for dotted, value in overrides.items():
        node = out
        *parents, leaf = dotted.split(".")
        for part in parents:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ConfigError(source, dotted, f"'{part}' is not a table")
            node = child
        node[leaf] = value
    return out


def _deep_copy(data: dict[str, Any]) -> dict[str, Any]:
    return {k: _deep_copy(v) if isinstance(v, dict) else v for k, v in data.items()}


def parse_set_value(text: str) -> Any:
    """A `--set` value as TOML (`0.4`, `true`, `"eq1"`, `[1, 2]`); bare words are strings."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def load_settings(
    scenario_name: str, overrides: dict[str, Any], controller_name: str | None = None
) -> tuple[Scenario, Any, Path, Path]:
    """Read and validate a scenario and its controller, with dotted-key overrides applied.

    Keys whose first part is a scenario field go to the scenario, the rest to the controller.
    Returns (scenario, controller settings, scenario path, controller path).
    """
    scenario_path = resolve(scenario_name, SCENARIO_DIR, "scenario")
    ours = {k: v for k, v in overrides.items() if k.split(".")[0] in Scenario.model_fields}
    theirs = {k: v for k, v in overrides.items() if k not in ours}
    if controller_name is not None:
        ours["controller"] = controller_name
    data = apply_overrides(read_toml(scenario_path), ours, str(scenario_path))
    scenario: Scenario = validate(Scenario, data, str(scenario_path))
    check_scenario(scenario, str(scenario_path))
    controller_path = resolve(scenario.controller, CONTROLLER_DIR, "controller")
    data = apply_overrides(read_controller(controller_path), theirs, str(controller_path))
    controller = checked(validate(ControllerSettings, data, str(controller_path)), controller_path)
    if controller.type not in FITS[scenario.model]:
        kinds = " or ".join(map(repr, FITS[scenario.model]))
        raise ConfigError(
            str(controller_path),
            "type",
            f"expected {kinds} for a {scenario.model} scenario (got {controller.type!r})",
        )
    if scenario.physics.timestep_s is not None and hasattr(controller, "rate_hz"):
        substeps(scenario.physics.timestep_s, controller.rate_hz, str(scenario_path))
    if hasattr(controller, "rate_hz"):
        load_cell_hold(scenario.hardware, controller.rate_hz, str(scenario_path))
    return scenario, controller, scenario_path, controller_path


def check_scenario(scenario: Scenario, source: str) -> None:
    """What the field types cannot say: the model's own cells, the pendulum's plane."""
    from biped_sim.sim.robots import cell_names, load_robot  # MuJoCo: imported only when needed

    if scenario.model == "pendulum" and scenario.cross_slope_deg:
        raise ConfigError(
            source,
            "cross_slope_deg",
            f"expected 0 for the planar pendulum model (got {scenario.cross_slope_deg!r})",
        )
    hardware = scenario.hardware
    if scenario.model == "pendulum" and hardware.actuators != "ideal":
        raise ConfigError(
            source,
            "hardware.actuators",
            f"expected 'ideal' for the two-link model of Fig. 2 (got {hardware.actuators!r})",
        )
    if hardware.actuators == "ideal" and hardware.armature_scale != 1.0:
        raise ConfigError(
            source,
            "hardware.armature_scale",
            f"expected only with actuators 'geared' (got {hardware.armature_scale!r})",
        )
    robot = load_robot(scenario.model)
    latency_steps(hardware, scenario.physics.timestep_s or float(robot.opt.timestep), source)
    cells = cell_names(robot)
    for i, fault in enumerate(scenario.faults):
        key = f"faults.{i}"
        if fault.cell not in cells and fault.cell not in range(len(cells)):
            raise ConfigError(
                source,
                f"{key}.cell",
                f"expected one of {', '.join(cells)} or an index below {len(cells)} "
                f"(got {fault.cell!r})",
            )
        spikes = fault.kind == "spikes"
        for name in ("magnitude_n", "rate_hz"):
            value = getattr(fault, name)
            if spikes and value <= 0.0:
                raise ConfigError(
                    source, f"{key}.{name}", f"expected > 0 for spikes (got {value!r})"
                )
            if not spikes and value:
                raise ConfigError(
                    source, f"{key}.{name}", f"expected only with kind 'spikes' (got {value!r})"
                )


def load_controller(name: str, overrides: dict[str, Any]) -> tuple[Any, Path]:
    """Read and validate a controller file alone, with dotted-key overrides applied."""
    path = resolve(name, CONTROLLER_DIR, "controller")
    data = apply_overrides(read_controller(path), overrides, str(path))
    return checked(validate(ControllerSettings, data, str(path)), path), path


def checked(controller: Any, path: Path) -> Any:
    """A `python` controller's class found now (one line if not), its file made absolute."""
    if controller.type != "python":
        return controller
    spec = absolute(controller.class_, path.parent)
    load_class(spec, str(path))
    return controller.model_copy(update={"class_": spec})
