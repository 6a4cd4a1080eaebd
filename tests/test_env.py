"""The Gymnasium environment `biped_sim/Walk-v0` (the `gym` extra)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from test_video import needs_gl

import biped_sim
from biped_sim.control.walk.controller import WalkBalance
from biped_sim.sim.sensing import Observation

gymnasium = pytest.importorskip("gymnasium", reason="the gym extra: pip install -e '.[gym]'")


def test_the_environment_passes_gymnasiums_checker() -> None:
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make("biped_sim/Walk-v0", scenario="flat", overrides={"seconds": 0.5})
    check_env(env.unwrapped, skip_render_check=True)
    assert env.observation_space.shape == (20,) and env.action_space.shape == (6,)
    assert env.action_space.high.tolist() == [4.0, 4.0, 4.0, 4.0, 8.0, 8.0]


def test_the_papers_walk_as_the_policy_gives_the_walk_of_simulate() -> None:
    """The same 3 s walk, step for step: the environment's states equal `simulate`'s, its reward
    sums to the torso's progress, and it ends truncated at the scenario's time."""
    scenario = biped_sim.load_scenario("uphill_5deg", seconds=3.0, noise=1.0)
    settings = biped_sim.load_controller("walk")
    expected = biped_sim.simulate(scenario, settings).series["qpos"]
    env = gymnasium.make(
        "biped_sim/Walk-v0", scenario="uphill_5deg", overrides={"seconds": 3.0, "noise_n": 1.0}
    ).unwrapped
    policy = WalkBalance(settings)
    policy.reset(env.robot)
    obs, info = env.reset()
    start = env.x  # [m] the torso along the floor
    qpos, total, done = [], 0.0, False
    while not done:
        qpos.append(env.plant.data.qpos.copy())
        o = Observation(info["time"], obs[:6], obs[6:12], obs[12:])
        obs, reward, terminated, truncated, info = env.step(policy.step(o))
        total, done = total + reward, terminated or truncated
    assert truncated and not terminated and info["outcome"] == "ok"
    np.testing.assert_array_equal(np.array(qpos), expected)
    assert total == pytest.approx(env.x - start, abs=1e-12) and total > 0.05


def test_a_fall_terminates_with_the_penalty() -> None:
    env = gymnasium.make("biped_sim/Walk-v0", overrides={"seconds": 5.0}).unwrapped
    env.reset(seed=0)
    done, reward = False, 0.0
    while not done:  # no torque: the biped folds and falls
        _, reward, terminated, truncated, info = env.step(np.zeros(6))
        done = terminated or truncated
    assert terminated and info["outcome"] == "fell" and reward < -0.9


def test_the_torque_box_samples_what_gymnasiums_box_samples() -> None:
    env = gymnasium.make("biped_sim/Walk-v0").unwrapped
    box = gymnasium.spaces.Box(env.action_space.low, env.action_space.high, dtype=np.float32)
    env.action_space.seed(3)
    box.seed(3)
    for _ in range(1000):
        a, b = env.action_space.sample(), box.sample()
        assert a.dtype == b.dtype and np.array_equal(a, b)


def test_a_truncated_episode_is_reset_before_it_steps_again() -> None:
    env = gymnasium.make("biped_sim/Walk-v0", overrides={"seconds": 0.002}).unwrapped
    env.reset()
    assert env.step(np.zeros(6))[3] is False and env.step(np.zeros(6))[3] is True
    with pytest.raises(RuntimeError, match="truncated"):
        env.step(np.zeros(6))


def test_a_reset_reuses_the_scene_with_the_numbers_of_a_new_environment() -> None:
    """Episodes after the first run on the first's model and data (reset): each gives what a
    new environment's first episode gives, noise seed for noise seed."""

    def episode(env: object, seed: int) -> list[np.ndarray]:
        obs, _ = env.reset(seed=seed)  # type: ignore[attr-defined]
        out, rng = [obs], np.random.default_rng(seed)
        for _ in range(300):
            obs, _, terminated, truncated, _ = env.step(rng.uniform(-1.0, 1.0, 6))  # type: ignore[attr-defined]
            out.append(obs)
            if terminated or truncated:
                break
        return out

    def make() -> object:
        return gymnasium.make("biped_sim/Walk-v0", overrides={"seconds": 1.0, "noise_n": 1.0})

    reused = make()
    models = set()
    for seed in (1, 2, 3):
        got = episode(reused, seed)
        models.add(id(reused.unwrapped.plant.model))  # type: ignore[attr-defined]
        fresh = episode(make(), seed)
        assert len(got) == len(fresh)
        for a, b in zip(got, fresh, strict=True):
            np.testing.assert_array_equal(a, b)
    assert len(models) == 1


def test_the_environment_card_lists_every_index() -> None:
    """docs, the environment card: a row per observation and action index, made from the env."""
    pytest.importorskip("docutils", reason="the docs extra: pip install -e '.[docs]'")
    sys.path.insert(0, str(Path(__file__).parents[1] / "docs" / "_ext"))
    from env_card import card

    lines = card()
    assert (
        sum(line.startswith("| 19 | load cell `right_sole_rear_inner` | N |") for line in lines)
        == 1
    )
    assert "| 5 | `hip_sway` | +-8 |" in lines and "| FALL_PENALTY | -1 |" in lines


@needs_gl
def test_a_rendered_environment_left_open_exits_silently() -> None:
    """The renderer is released at the interpreter's exit even without `close()`: nothing is
    printed (MuJoCo's own `__del__` would run after the GL library is gone)."""
    script = (
        "import gymnasium, biped_sim\n"
        "env = gymnasium.make('biped_sim/Walk-v0', render_mode='rgb_array',"
        " overrides={'seconds': 0.1})\n"
        "env.reset(seed=0)\nenv.step(env.action_space.sample())\nprint(env.render().shape)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0 and done.stdout.strip() == "(240, 320, 3)"
    assert done.stderr == ""
