"""
The Gymnasium environment, with the paper's controller as the policy
====================================================================

``import biped_sim`` registers ``biped_sim/Walk-v0`` (the ``gym`` extra installs Gymnasium).
Its observation is what a controller reads, its action the six torques; here the paper's
walking controller is the policy, so an agent of one's own can start from the same loop. The
environment card in the reference lists the observation, the action, the reward and the
arguments.
"""

# %%
# Make the environment on a 5 degree up-slope, 3 s, and the paper's controller from its
# shipped file.
import gymnasium
import matplotlib.pyplot as plt
import numpy as np

import biped_sim
from biped_sim.control.walk.controller import WalkBalance

env = gymnasium.make("biped_sim/Walk-v0", scenario="uphill_5deg", overrides={"seconds": 3.0})
print(env.observation_space.shape, env.action_space.shape)
policy = WalkBalance(biped_sim.load_controller("walk"))
policy.reset(env.unwrapped.robot)

# %%
# Step it until the episode ends. The observation is the six encoders, their velocities and
# the eight load cells; the policy takes them as a ``biped_sim.Observation``.
obs, info = env.reset(seed=0)
rewards, loads, done = [], [], False
while not done:
    o = biped_sim.Observation(info["time"], obs[:6], obs[6:12], obs[12:])
    obs, reward, terminated, truncated, info = env.step(policy.step(o))
    rewards.append(reward)
    loads.append(obs[12:].copy())
    done = terminated or truncated
print(f"{len(rewards)} steps, terminated {terminated}, truncated {truncated}, {info['outcome']}")
print(f"return {sum(rewards):.3f} m (the torso's progress along the floor)")
env.close()

# %%
# The load cells as the policy read them, summed per foot: the weight passing from foot to foot.
load = np.array(loads).reshape(-1, 2, 4).sum(axis=2)
fig, ax = plt.subplots(figsize=(7, 3))
ax.plot(np.arange(len(load)) / 1000.0, load)
ax.set_xlabel("time [s]")
ax.set_ylabel("sensed load [N]")
ax.legend(["left foot", "right foot"])
fig.tight_layout()
