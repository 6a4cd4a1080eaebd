"""The `env-card` directive: the card of `biped_sim/Walk-v0` made from the environment itself
when the docs are built: its registration, arguments, observation and action layouts with their
units and bounds, and the reward, termination and info its module documents."""

from __future__ import annotations

import inspect
from typing import Any

from docutils import nodes
from markdown_nodes import parsed
from sphinx.util.docutils import SphinxDirective

ENV_ID = "biped_sim/Walk-v0"


def card() -> list[str]:
    """The card's Markdown lines."""
    import gymnasium

    import biped_sim  # noqa: F401 (registers the environment)
    from biped_sim.envs import walk

    spec = gymnasium.spec(ENV_ID)
    env = gymnasium.make(ENV_ID).unwrapped
    robot = env.robot
    n = len(robot.motors)
    lines = [
        "| | |",
        "|---|---|",
        f"| id | `{spec.id}` |",
        f"| entry point | `{spec.entry_point}` |",
        f"| max_episode_steps | {spec.max_episode_steps} (the scenario's `seconds` truncates) |",
        f"| control period | {1000.0 / env.rate_hz:g} ms |",
        f"| observation space | `Box({env.observation_space.shape}, {env.observation_space.dtype})` |",
        f"| action space | `Box({env.action_space.shape}, {env.action_space.dtype})` |",
        f"| render modes | {', '.join(f'`{m}`' for m in env.metadata['render_modes'])} |",
        f"| FALL_PENALTY | {walk.FALL_PENALTY:g} |",
        "",
        '**Arguments** (`gymnasium.make("biped_sim/Walk-v0", ...)`):',
        "",
        "| argument | default |",
        "|---|---|",
    ]
    for name, p in inspect.signature(walk.WalkEnv.__init__).parameters.items():
        if name != "self":
            lines.append(f"| `{name}` | `{p.default!r}` |")
    lines += [
        "",
        "**Observation** (index: what, unit):",
        "",
        "| index | what | unit |",
        "|---|---|---|",
    ]
    rows = [(f"encoder `{m}`", "rad") for m in robot.motors]
    rows += [(f"velocity of `{m}`", "rad/s") for m in robot.motors]
    rows += [(f"load cell `{c}`", "N") for c in robot.cells]
    lines += [f"| {i} | {what} | {unit} |" for i, (what, unit) in enumerate(rows)]
    lines += [
        "",
        "**Action** (index: motor, bound):",
        "",
        "| index | motor | bound [N m] |",
        "|---|---|---|",
    ]
    lines += [f"| {i} | `{m}` | +-{robot.torque_limits[i]:g} |" for i, m in enumerate(robot.motors)]
    assert len(rows) == env.observation_space.shape[0] and n == env.action_space.shape[0]
    doc = inspect.getdoc(walk) or ""
    lines += ["", "**Reward, termination, info** (the module's docstring):", ""]
    lines += [line for line in doc.split("\n\n", 1)[1].splitlines()]
    env.close()
    return lines


class EnvCard(SphinxDirective):
    """The environment's card."""

    def run(self) -> list[nodes.Node]:
        return parsed(self, card(), "env-card")


def setup(app: Any) -> dict[str, Any]:
    app.add_directive("env-card", EnvCard)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
