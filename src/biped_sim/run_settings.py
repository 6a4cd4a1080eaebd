"""A run's settings read together: a scenario (`biped_sim.scenario`) says what is simulated, a
controller file (its type's schema, `control.registry`) how the robot is controlled. One
controller file serves every slope: the scenario never tunes it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from biped_sim.control.registry import controller_settings, fitting
from biped_sim.errors import ConfigError
from biped_sim.paths import CONTROLLER_DIR, SCENARIO_DIR
from biped_sim.plugins import absolute, load_class
from biped_sim.scenario import Scenario, latency_steps, load_cell_hold, substeps
from biped_sim.settings_files import apply_overrides, read_controller, read_toml, resolve, validate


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
    controller = with_class_found(controller_settings(data, str(controller_path)), controller_path)
    if controller.type not in fitting(scenario.model):
        kinds = " or ".join(map(repr, fitting(scenario.model)))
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
    """What the field types cannot say: the robot's own checks (`robots.ROBOTS`), its cells."""
    from biped_sim.robots import cell_names, load_robot, robot_check  # MuJoCo: only when needed

    robot_check(scenario.model)(scenario, source)
    hardware = scenario.hardware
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


def controller_file(name: str, overrides: dict[str, Any]) -> tuple[Any, Path]:
    """Read and validate a controller file alone, with dotted-key overrides applied."""
    path = resolve(name, CONTROLLER_DIR, "controller")
    data = apply_overrides(read_controller(path), overrides, str(path))
    return with_class_found(controller_settings(data, str(path)), path), path


def with_class_found(controller: Any, path: Path) -> Any:
    """A `python` controller's class found now (one line if not), its file made absolute."""
    if controller.type != "python":
        return controller
    spec = absolute(controller.class_, path.parent)
    load_class(spec, str(path))
    return controller.model_copy(update={"class_": spec})
