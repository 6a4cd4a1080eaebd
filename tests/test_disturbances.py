"""The scenario's disturbances: the cross-slope, a push, floor friction, load-cell faults, and
a diverging simulation that ends with MuJoCo's warning instead of a traceback."""

from __future__ import annotations

import json
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import run_scenario
from test_record import read

from biped_sim.cli import main
from biped_sim.robots.biped import CELLS
from biped_sim.run_settings import load_settings
from biped_sim.scenario import Fault
from biped_sim.sim.model import G, home_state, load_scene, slope_quat
from biped_sim.sim.sensing import LoadCellFaults
from biped_sim.sim.stepper import build


def floor_axes(slope_deg: float, cross_slope_deg: float) -> np.ndarray:
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, slope_quat(slope_deg, cross_slope_deg))
    return rot.reshape(3, 3)


@pytest.mark.parametrize("slope, cross", [(0.0, 6.0), (5.0, -4.0), (-8.0, 10.0)])
def test_cross_slope_rolls_the_floor_about_the_walking_direction(
    slope: float, cross: float
) -> None:
    """The walking direction is the slope's; the normal turns by the cross-slope about it, so
    the lateral axis rises by sin(cross) cos(slope) (+ toward +y)."""
    axes, pitched = floor_axes(slope, cross), floor_axes(slope, 0.0)
    assert axes[:, 0] == pytest.approx(pitched[:, 0], abs=1e-12)
    assert axes[2, 0] == pytest.approx(math.sin(math.radians(slope)), abs=1e-12)
    assert axes[:, 2] @ pitched[:, 2] == pytest.approx(math.cos(math.radians(cross)), abs=1e-12)
    rise = math.sin(math.radians(cross)) * math.cos(math.radians(slope))
    assert axes[2, 1] == pytest.approx(rise, abs=1e-12)


@pytest.mark.parametrize("slope, cross", [(0.0, 6.0), (5.0, -4.0)])
def test_the_biped_starts_square_to_a_rolled_floor(slope: float, cross: float) -> None:
    model = load_scene("biped", slope, cross_slope_deg=cross)
    data = mujoco.MjData(model)
    home_state(model, data, "biped", slope, cross)
    normal = floor_axes(slope, cross)[:, 2]
    soles = np.array([data.geom_xpos[model.geom(c).id] for c in CELLS])
    radius = model.geom_size[model.geom(CELLS[0]).id, 0]
    assert soles @ normal - radius == pytest.approx(np.zeros(8), abs=1e-9)


def test_standing_on_a_rolled_slope_loads_the_cells_with_the_normal_weight() -> None:
    """Standing still, the cells carry the weight's component along the floor normal:
    W cos(slope) cos(cross-slope), 3 s runs, within 0.5 % of W."""
    result = run_scenario("stand", seconds=3.0, slope_deg=3.0, cross_slope_deg=4.0)
    assert result.outcome == "ok"
    weight = result.summary.model["weight_n"]
    expected = weight * math.cos(math.radians(3.0)) * math.cos(math.radians(4.0))
    assert result.summary.load_sum_n == pytest.approx(expected, abs=0.005 * weight)


@pytest.mark.parametrize("start, duration", [(1.0, 0.1), (0.3337, 0.0123)])
def test_the_push_delivers_its_impulse_exactly(start: float, duration: float) -> None:
    """The force set step by step integrates to the impulse, over the window rounded to steps."""
    impulse = [1.5, -2.0, 0.5]
    sets = {"push.impulse_ns": impulse, "push.start_s": start, "push.duration_s": duration}
    scenario, settings, _, _ = load_settings("pendulum", sets | {"force_n": [0.0, 0.0, 0.0]})
    plant, *_ = build(scenario, settings)
    rate, applied = settings.rate_hz, []
    for k in range(round(2.0 * rate)):
        plant.data.time = k / rate
        plant.apply_forces(k)
        applied.append(plant.data.xfrc_applied[plant.body_id].copy())
    forces = np.array(applied)
    assert forces[:, :3].sum(axis=0) / rate == pytest.approx(impulse, rel=1e-12)
    assert np.all(forces[:, 3:] == 0.0)
    on = np.flatnonzero(forces.any(axis=1))
    assert on[0] / rate == pytest.approx(start, abs=0.5 / rate)
    assert len(on) / rate == pytest.approx(duration, abs=0.5 / rate)


def test_a_push_turns_the_pendulum_by_its_angular_impulse(pendulum_params) -> None:
    """About the ankle, I dtheta/dt jumps by J L plus the motor's and gravity's angular impulse
    over a 50 ms push; within 6 % (the soft contact lets the foot creep, which this ignores)."""
    j, p, d = 0.1, pendulum_params, 0.05
    result = run_scenario(
        "pendulum",
        seconds=1.2,
        force_n=[0.0, 0.0, 0.0],
        push={"impulse_ns": [j, 0.0, 0.0], "start_s": 1.0, "duration_s": d},
    )
    t, theta, tau = (result.series[k] for k in ("time", "theta", "ankle_torque"))
    a, b = np.searchsorted(t, 1.0), np.searchsorted(t, 1.0 + d)
    angular = j * p.L + (tau[a:b].sum() + p.M * G * p.L * np.sin(theta[a:b]).sum()) * (t[1] - t[0])
    rate = np.gradient(theta, t)
    assert rate[b] - rate[a] == pytest.approx(angular / p.I, rel=0.06)


def sole_positions(qpos: np.ndarray, slope_deg: float) -> np.ndarray:
    """[m] the two soles' centres along the slope at the pose `qpos`."""
    model = load_scene("biped", slope_deg)
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    sites = [model.site(f"{side}_sole").id for side in ("left", "right")]
    return data.site_xpos[sites] @ floor_axes(slope_deg, 0.0)[:, 0]


def test_floor_friction_is_the_contacts_and_a_slippery_floor_lets_the_feet_slide() -> None:
    """The floor's coefficient is every contact's. With mu 0.05 < tan(10 deg) both soles of the
    standing biped slide 1/2 g (sin 10 - mu cos 10) t^2 down a 10 degree slope in 1 s (within
    2 %); with the MJCF's 1.0 they stay within 0.01 mm."""
    model = load_scene("biped", friction=0.05)
    data = mujoco.MjData(model)
    home_state(model, data, "biped", 0.0)
    mujoco.mj_step(model, data, 10)
    assert data.ncon == 8 and np.all(data.contact.friction[:, 0] == 0.05)
    slope = math.radians(10.0)
    for mu, expected, tol in (
        (0.05, 0.5 * G * (math.sin(slope) - 0.05 * math.cos(slope)), 0.02),
        (1.0, 0.0, 1e-5),
    ):
        qpos = run_scenario("stand", seconds=1.0, slope_deg=10.0, friction=mu).series["qpos"]
        slid = sole_positions(qpos[0], 10.0) - sole_positions(qpos[-1], 10.0)
        assert slid == pytest.approx([expected] * 2, rel=tol, abs=tol), mu


def faults(*specs: dict) -> LoadCellFaults:
    return LoadCellFaults([Fault(**s) for s in specs], ("a", "b", "c"), 1000.0, seed=2)


def test_dead_and_stuck_cells_from_their_start_time() -> None:
    f = faults(
        {"cell": "b", "kind": "dead", "start_s": 0.5}, {"cell": 2, "kind": "stuck", "start_s": 1.0}
    )
    assert f(0.4, np.array([1.0, 2.0, 3.0])) == pytest.approx([1.0, 2.0, 3.0])
    assert f(0.5, np.array([1.0, 2.0, 3.0])) == pytest.approx([1.0, 0.0, 3.0])
    assert f(1.0, np.array([1.0, 2.0, 7.0])) == pytest.approx([1.0, 0.0, 7.0])
    assert f(1.5, np.array([4.0, 5.0, 9.0])) == pytest.approx([4.0, 0.0, 7.0])


def test_spikes_have_the_stated_magnitude_and_rate() -> None:
    """20 Hz of +-15 N spikes at 1 kHz for 100 s: 2000 expected, Poisson sd 45; within 5 sd."""
    f = faults({"cell": "a", "kind": "spikes", "magnitude_n": 15.0, "rate_hz": 20.0})
    out = np.array([f(k / 1000.0, np.array([5.0, 5.0, 5.0])) for k in range(100_000)])
    spikes = out[:, 0] - 5.0
    hit = spikes != 0.0
    assert abs(hit.sum() - 2000) < 5 * math.sqrt(2000)
    assert set(np.abs(spikes[hit])) == {15.0}
    assert abs((spikes[hit] > 0).mean() - 0.5) < 0.05
    assert np.all(out[:, 1:] == 5.0)


FAULTS = {
    "dead": {"cell": "left_sole_front_outer", "kind": "dead"},
    "stuck": {"cell": "right_sole_rear_inner", "kind": "stuck", "start_s": 1.0},
    "spikes": {"cell": 1, "kind": "spikes", "magnitude_n": 20.0, "rate_hz": 10.0},
}


@pytest.mark.parametrize("kind", FAULTS)
def test_a_faulty_cell_ends_the_walk_with_a_clear_outcome(kind: str) -> None:
    """3 s on flat ground: ok or fell, never a crash or NaN; the controller saw the fault, the
    recorded truth did not."""
    fault = FAULTS[kind]
    result = run_scenario("flat", seconds=3.0, faults=[fault])
    s = result.summary
    assert s.outcome in ("ok", "fell")
    assert all(math.isfinite(s.get(k)) for k in ("distance_m", "lateral_m", "saturation", "sim_s"))
    cell = CELLS.index(fault["cell"]) if isinstance(fault["cell"], str) else fault["cell"]
    seen, truth = result.series["load"][:, cell], result.series["load_raw"][:, cell]
    if kind == "dead":  # from t = 0, so the filter starts at 0 and stays there
        assert np.all(seen == 0.0) and truth.max() > 1.0
    if kind == "stuck":
        late = result.series["time"] >= 1.5
        assert np.ptp(seen[late]) < 1e-9 and np.ptp(truth[late]) > 1.0


def test_a_diverging_run_ends_with_mujocos_warning_and_is_written_whole(tmp_path: Path) -> None:
    """1e12 N from t = 1 s (eq. (2) cannot diverge by its gains: the motors saturate): the run
    ends "diverged" at the control step MuJoCo warned in, its summary and recording written."""
    out, rrd = tmp_path / "run.json", tmp_path / "run.rrd"
    argv = ["run", "pendulum", "--force", "1e12,0,0", "--quiet", "--json", str(out)]
    assert main([*argv, "--rrd", str(rrd)]) == 1
    s = json.loads(out.read_text())
    assert s["outcome"] == "diverged" and not s["success"]
    assert s["warning"]["kind"] == "mjWARN_BADQACC"
    assert "Nan, Inf or huge value in QACC" in s["warning"]["text"]
    assert 1.0 <= s["fell_at_s"] == s["warning"]["at_s"] == s["sim_s"] < 1.01
    n = round(1000 * s["fell_at_s"]) + 1  # every control step up to the one that diverged
    assert read(rrd)[0]["/series/theta"] == n + 1


def test_a_run_that_does_not_diverge_has_no_warning() -> None:
    assert run_scenario("pendulum", seconds=0.5).summary.warning is None


@pytest.mark.parametrize(
    "overrides, expected",
    [
        ({"cross_slope_deg": 2.0}, "cross_slope_deg: expected 0 for the planar pendulum model"),
        ({"faults": [{"cell": "toe", "kind": "dead"}]}, "faults.0.cell: expected one of F_H, F_T"),
        ({"faults": [{"cell": 0, "kind": "spikes"}]}, "faults.0.magnitude_n: expected > 0"),
        (
            {"faults": [{"cell": 0, "kind": "dead", "rate_hz": 3.0}]},
            "faults.0.rate_hz: expected only with kind 'spikes'",
        ),
        ({"push.duration_s": 0.0}, "push.duration_s: expected greater than 0"),
        ({"friction": 0.0}, "friction: expected greater than 0"),
    ],
)
def test_bad_disturbances_give_one_line_errors(overrides: dict, expected: str) -> None:
    from biped_sim.errors import ConfigError

    with pytest.raises(ConfigError, match=expected.replace("(", r"\(")) as e:
        run_scenario("pendulum", **overrides)
    assert "scenarios/pendulum.toml" in str(e.value) and "\n" not in str(e.value)


def test_a_non_finite_gain_is_bad_input() -> None:
    from biped_sim.errors import ConfigError

    with pytest.raises(
        ConfigError, match="controllers/pendulum.toml: balance.kf: expected a finite"
    ):
        run_scenario("pendulum", balance__kf=float("nan"))
