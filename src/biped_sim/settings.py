"""Controller settings, typed and validated at load, and a run's settings read together: a
scenario (`biped_sim.scenario`) says what is simulated, a controller file how the robot is
controlled (laws, gains, thresholds, filters). One controller file serves every slope: the
scenario never tunes it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal, get_args

from pydantic import ConfigDict, Field

from biped_sim.config import (
    _Settings,
    apply_overrides,
    read_controller,
    read_toml,
    resolve,
    validate,
)
from biped_sim.errors import ConfigError
from biped_sim.paths import CONTROLLER_DIR, SCENARIO_DIR
from biped_sim.plugins import absolute, load_class
from biped_sim.scenario import Scenario, latency_steps, load_cell_hold, substeps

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
    encoders' posture (control.walk.stability.kept_kf)."""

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
    params: dict[str, Any] = Field(default_factory=dict)
    rate_hz: float = Field(1000.0, gt=0.0, le=2000.0)  # [Hz] control rate
    filter: Filter = Filter()


SCHEMAS: dict[str, type[_Settings]] = {
    get_args(c.model_fields["type"].annotation)[0]: c
    for c in (PendulumController, StandController, WalkController, PythonController)
}
"""Each controller type's settings, by the controller file's `type`."""
FITS = {"pendulum": ("pendulum", "python"), "biped": ("stand", "walk", "python")}
"""The controller types each model can run."""


def controller_settings(data: dict[str, Any], source: str) -> Any:
    """A controller file's table validated against its `type`'s schema (`SCHEMAS`)."""
    kind = data.get("type")
    schema = SCHEMAS.get(kind) if isinstance(kind, str) else None
    if schema is None:
        expected = f"expected one of {', '.join(map(repr, SCHEMAS))} (got {kind!r})"
        raise ConfigError(source, "type", expected)
    return validate(schema, data, source)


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
    controller = checked(controller_settings(data, str(controller_path)), controller_path)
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
    return checked(controller_settings(data, str(path)), path), path


def checked(controller: Any, path: Path) -> Any:
    """A `python` controller's class found now (one line if not), its file made absolute."""
    if controller.type != "python":
        return controller
    spec = absolute(controller.class_, path.parent)
    load_class(spec, str(path))
    return controller.model_copy(update={"class_": spec})
