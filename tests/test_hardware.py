"""The scenario's `hardware` keys (docs: How real it is): each reaches the model or the sensors
as stated; off, as by default, the robot is the MJCF's and the sensors the simulator's; the
default gait walks geared with a 2 ms latency (the docs' row, within the bands of
tests/test_readme.py)."""

from __future__ import annotations

import math
import re
from typing import Any

import mujoco
import numpy as np
import pages
import pytest
from test_readme import NUMBER, table, within

from biped_sim.api import load_scenario
from biped_sim.paths import ROBOT_DIR, SWEEP_DIR
from biped_sim.robots.biped.plant import BipedPlant
from biped_sim.scenario import Hardware
from biped_sim.sim.actuators import driven_joints
from biped_sim.sim.model import load_scene
from biped_sim.sim.sensing import Encoders, LoadCellADC
from biped_sim.studies import real
from biped_sim.studies.frontier import cell
from biped_sim.sweeping.pool import figures, run_job, run_many
from biped_sim.sweeping.spec import Run, SweepSpec
from biped_sim.sweeping.spec_file import load_spec

pytestmark = (
    pytest.mark.slow
)  # the whole suite runs it; the quick tier (-m "not slow") leaves it out

SCENE = ROBOT_DIR / "biped" / "scene.xml"
GEARED = Hardware(actuators="geared")


def arrays(model: mujoco.MjModel) -> dict[str, np.ndarray]:
    return {
        name: value
        for name in dir(model)
        if not name.startswith("_") and isinstance(value := getattr(model, name), np.ndarray)
    }


def test_the_keys_off_compile_the_mjcf_as_it_is() -> None:
    plain, scene = arrays(mujoco.MjModel.from_xml_path(str(SCENE))), arrays(load_scene("biped"))
    assert plain.keys() == scene.keys()
    assert [k for k in plain if not np.array_equal(plain[k], scene[k])] == []


def plant(**hardware: object) -> BipedPlant:
    scenario = load_scenario("flat", {f"hardware.{k}": v for k, v in hardware.items()})
    out = BipedPlant(scenario, 0.0, 1000.0)
    out.reset()
    return out


def observations(p: BipedPlant, steps: int) -> list[tuple[np.ndarray, ...]]:
    """(q, qd, load) observed and (q, qd, load) in the simulator, each control step under small
    random torques."""
    rng = np.random.default_rng(1)
    lo, hi = p.model.actuator_ctrlrange.T
    rows = []
    for _ in range(steps):
        p.data.ctrl[:] = 0.2 * rng.uniform(lo, hi)
        obs = p.sensors.observe(p.data)
        sensed = p.data.sensordata
        truth = sensed[p.sensors.q_adr], sensed[p.sensors.qd_adr], p.sensors.raw_load(p.data)
        rows.append((obs.q, obs.qd, obs.load, *truth))
        mujoco.mj_step(p.model, p.data, 2)
    return rows


def test_the_keys_off_observe_the_simulator_as_it_is() -> None:
    for q, qd, load, q_true, qd_true, load_true in observations(plant(), 50):
        assert np.array_equal(q, q_true) and np.array_equal(qd, qd_true)
        assert np.array_equal(load, load_true)


def test_geared_puts_the_mjcfs_geared_class_on_every_actuator() -> None:
    geared = mujoco.MjSpec.from_file(str(SCENE)).find_default("geared")
    ideal = load_scene("biped")
    model = load_scene("biped", hardware=Hardware(actuators="geared", armature_scale=2.0))
    drive = geared.actuator
    for i in range(model.nu):
        assert model.actuator_gaintype[i] == mujoco.mjtGain.mjGAIN_DCMOTOR
        assert model.actuator_gainprm[i] == pytest.approx(drive.gainprm)
        assert model.actuator_damping[i] == pytest.approx(drive.damping[0])
    for name in ("actuator_trntype", "actuator_trnid", "actuator_gear", "actuator_ctrlrange"):
        assert np.array_equal(getattr(model, name), getattr(ideal, name)), name
    assert np.array_equal(model.actuator_forcerange, ideal.actuator_forcerange)
    assert model.na == 0  # no inductance: the current follows the command at once
    joints = driven_joints(model)
    assert len(joints) == 8  # four ankles and, through the hip tendons, four hips
    for name, coef in joints:
        dof = model.joint(name).dofadr[0]
        assert model.dof_armature[dof] == pytest.approx(2.0 * drive.armature * abs(coef)), name
        assert model.dof_damping[dof] == 0.0
    friction = geared.joint.frictionloss
    for name in ("left_ankle_roll", "left_ankle_pitch", "right_ankle_roll", "right_ankle_pitch"):
        assert model.dof_frictionloss[model.joint(name).dofadr[0]] == friction
    assert model.tendon_frictionloss.tolist() == [friction, friction]  # on the hip motors


MOTOR_MOTIONS = {
    "left_ankle_roll": {"left_ankle_roll": 1.0},
    "right_ankle_pitch": {"right_ankle_pitch": 1.0},
    "hip_sway": {"left_hip_roll": 1.0, "right_hip_roll": 1.0},
    "hip_swing": {"left_hip_pitch": 1.0, "right_hip_pitch": -1.0},
}
"""Joint velocities that turn each motor at 1 rad/s, the hips' coupling holding."""


@pytest.mark.parametrize("motor", MOTOR_MOTIONS)
def test_the_reflected_inertia_is_on_each_motors_own_coordinate(motor: str) -> None:
    """Turning a motor at 1 rad/s, the geared robot's kinetic energy exceeds the ideal's by the
    class's armature A / 2, less the ideal joints' own armature: v' (M_geared - M_ideal) v =
    A - sum of the ideal armature over the joints that move."""

    def inertia(model: mujoco.MjModel) -> np.ndarray:
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
        mujoco.mj_forward(model, data)
        full = np.empty((model.nv, model.nv))
        mujoco.mj_fullM(model, data, full)
        return full

    ideal, model = load_scene("biped"), load_scene("biped", hardware=GEARED)
    v = np.zeros(model.nv)
    for name, rate in MOTOR_MOTIONS[motor].items():
        v[model.joint(name).dofadr[0]] = rate
    armature = mujoco.MjSpec.from_file(str(SCENE)).find_default("geared").actuator.armature
    extra = v @ (inertia(model) - inertia(ideal)) @ v
    assert extra == pytest.approx(armature - ideal.dof_armature @ v**2, abs=1e-12)


@pytest.mark.parametrize("speed", [0.0, 3.0, -3.0, 6.0, 9.0, 11.0])
def test_a_geared_motor_delivers_its_command_up_to_the_torque_speed_line(speed: float) -> None:
    """A current driver: the voltage that makes the commanded torque u at joint speed w,
    v = (R / K) u + K w, within the supply +-V; the torque (K / R) (v - K w). So u itself up to
    the line (K / R) (V - K w), which it follows beyond (K, R at the joint: the motor's through
    the gear)."""
    model = load_scene("biped", hardware=GEARED)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    act = model.actuator("left_ankle_roll")
    r, k, v = act.gainprm[0], act.gainprm[1], act.gainprm[7]
    data.qvel[model.joint("left_ankle_roll").dofadr[0]] = speed
    for command in (4.0, 1.0, -4.0):
        data.ctrl[:] = 0.0
        data.ctrl[act.id] = command
        mujoco.mj_forward(model, data)
        voltage = min(v, max(-v, r / k * command + k * speed))
        expected = k / r * (voltage - k * speed)
        assert data.actuator_force[act.id] == pytest.approx(expected, abs=1e-9), command
        assert (expected == pytest.approx(command)) == (abs(voltage) < v)


@pytest.mark.parametrize("latency_s, steps", [(0.0005, 1), (0.002, 4), (0.0105, 21)])
def test_latency_applies_each_command_whole_physics_steps_later(
    latency_s: float, steps: int
) -> None:
    p = plant(latency_s=latency_s)
    applied = []
    for k in range(400):  # a new command every physics step, so each step's can be told apart
        p.data.ctrl[:] = 1e-3 * (k + 1)
        mujoco.mj_step(p.model, p.data)
        applied.append(p.data.actuator_force[0])
    expected = [1e-3 * (k - steps + 1) if k >= steps else 0.0 for k in range(400)]
    assert applied == pytest.approx(expected, abs=1e-15)


def test_encoders_count_and_difference_their_counts() -> None:
    counts, rate = 1024, 1000.0
    count = 2.0 * math.pi / counts
    q_true = 0.3 * np.sin(np.linspace(0.0, 3.0, 200))[:, None] * np.array([1.0, -0.5])
    enc = Encoders(counts, rate, 2)
    q, qd = zip(*(enc(x, np.full(2, np.nan)) for x in q_true), strict=True)
    q_out = np.array(q)
    assert np.abs(q_out - q_true).max() <= count / 2 + 1e-15
    assert np.allclose(q_out / count, np.round(q_out / count), atol=1e-9)
    assert np.array_equal(qd[0], [0.0, 0.0])
    assert np.array(qd[1:]) == pytest.approx(np.diff(q_out, axis=0) * rate)


def test_the_load_cells_are_held_between_samples_and_read_in_adc_levels() -> None:
    adc = LoadCellADC(hold=4, bits=8, full_scale_n=50.0, n=2)
    level = 100.0 / 256
    forces = np.linspace(-60.0, 60.0, 41)
    out = np.array([adc(np.array([f, 10.0 + 0.01 * k])) for k, f in enumerate(forces)])
    sampled = np.arange(41) // 4 * 4
    top = 50.0 - level
    assert out[:, 0] == pytest.approx(np.clip(np.round(forces[sampled] / level) * level, -50, top))
    assert out[:, 1] == pytest.approx(np.round((10.0 + 0.01 * sampled) / level) * level)
    assert out[:, 0].min() == -50.0 and out[:, 0].max() == pytest.approx(top)


def test_the_sensor_keys_reach_the_observation() -> None:
    """1024 counts per turn; the cells sampled at 250 Hz (every 4th control step) by a 10-bit ADC
    over +-50 N, the 25 Hz filter off."""
    count, level = 2.0 * math.pi / 1024, 100.0 / 1024
    rows = observations(plant(encoder_counts=1024, load_cell_rate_hz=250.0, adc_bits=10), 40)
    for k, (q, qd, load, q_true, _, load_true) in enumerate(rows):
        assert np.abs(q - q_true).max() <= count / 2 + 1e-15
        previous = rows[k - 1][0] if k else q
        assert qd == pytest.approx((q - previous) * 1000.0)
        assert load == pytest.approx(np.round(rows[k // 4 * 4][5] / level) * level)
    assert np.abs(load - load_true).max() > 0.0


def test_geared_with_a_2ms_latency_walks_as_the_readme_says() -> None:
    """The docs' `walks-real` row for flat ground without noise: 60 s, geared, 2 ms."""
    cells = next(c for c in table("walks-real") if c[:2] == ["+0", "no noise, 25 Hz filter"])
    sets = {"hardware.actuators": "geared", "hardware.latency_s": 0.002}
    s = run_job(("flat", sets, None)).summary
    assert cells[2] == s.outcome == "ok", s
    checks = {
        "steps": within(cells[3], s.steps, 2),
        "distance": within(cells[4], s.distance_m, 0.05, rel=True),
        "clearance": within(cells[7], s.min_swing_clearance_mm, 1.0),
        "CoP RMS": within(cells[9], s.cop_ds_rms_mm, 1.5),
    }
    assert all(checks.values()), ([k for k, ok in checks.items() if not ok], s)


def same_cell(readme: str, now: str) -> bool:
    """A run's cell (`frontier.cell`) as the page states it and as it reads now: the same words,
    the distance within 5 % or the fall within 0.5 s (the bands of tests/test_frontier.py)."""
    words = [re.sub(NUMBER, "#", c) for c in (readme, now)]
    was, got = (float(re.findall(NUMBER, c)[0]) for c in (readme, now))
    band = 0.5 if now.startswith("fell") else 0.05 * abs(got)
    return words[0] == words[1] and abs(got - was) <= band


def picked(spec: SweepSpec, wanted: list[dict[str, Any]]) -> list[Run]:
    """The spec's runs whose swept values include one of `wanted`'s, in `wanted`'s order."""
    return [r for w in wanted for r in spec.runs() if w.items() <= r.params.items()]


def test_the_keys_alone_where_they_break_it_hold() -> None:
    """The docs' `real` table (each key alone, 60 s on flat ground): twice the armature, which
    drifts, and 12 ms of latency, which falls, read as the table's entries for them, their steps
    within 2."""
    spec = load_spec(SWEEP_DIR / "real.toml")
    runs = picked(spec, [{"variant": "geared, armature x2"}, {"variant": "latency 12 ms"}])
    lines = {cells[0].split(",")[0].strip("`"): cells[-1] for cells in table("real")}
    for run, result in zip(runs, run_many([spec.job(r.overrides) for r in runs]), strict=True):
        key = real.swept(run.overrides)
        assert key is not None, run
        fmt, unit = real.VALUES[key]
        value = fmt(getattr(spec.settings(run.overrides)[0].hardware, key)) + unit
        entry = next(e for e in lines[key].split("; ") if e.startswith(f"{value}: "))
        now = figures(result)
        steps = int(re.search(r"\((\d+) steps?", entry)[1])  # type: ignore[index]
        assert same_cell(entry[len(value) + 2 : entry.rindex(" (")], cell(now)), (entry, now)
        assert abs(now["steps"] - steps) <= 2, (entry, now)


def test_the_keys_together_on_the_geared_drives_hold() -> None:
    """The docs' `real_geared` table: 4096 counts downhill, which falls, and with the sampled
    load cells on flat ground, which walks."""
    spec = load_spec(SWEEP_DIR / "real_geared.toml")
    runs = picked(
        spec,
        [
            {"variant": "4096 encoder counts", "slope": -5.0, "noise": 0.0},
            {"variant": "4096 counts, 500 Hz, 12 bits", "slope": 0.0, "noise": 0.0},
        ],
    )
    heads = [c.strip() for c in pages.block("real_geared").splitlines()[0].strip("|").split("|")]
    lines = {
        cells[0]: dict(zip(heads[1:], cells[1:], strict=True)) for cells in table("real_geared")
    }
    for run, result in zip(runs, run_many([spec.job(r.overrides) for r in runs]), strict=True):
        readme = lines[run.params["variant"]][real.ground(run.params["slope"], run.params["noise"])]
        assert same_cell(readme, cell(figures(result))), (readme, result.summary)
