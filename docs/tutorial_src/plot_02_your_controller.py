"""
Write a controller, judge it beside the paper's
===============================================

A controller is any object with ``reset(robot)`` and ``step(obs)``: it is told the robot's
motors, torque limits and load cells once, then reads the six encoders, their velocities, the
eight load cells and the clock each period, and returns six torques. It is never told the
slope, the terrain, the base pose or the contact forces. The judge that measures it is the
same as for the paper's controller.
"""

# %%
# A standing controller of one's own: a PD on every joint toward zero, and each ankle pitch
# pushing its foot's sagittal CoP (from its four cells) toward the sole's centre.
import matplotlib.pyplot as plt
import numpy as np

import biped_sim


class AnkleCop:
    """PD toward the zero posture; the ankle pitches by feedback of their foot's sagittal CoP."""

    def __init__(self, kp=20.0, kd=0.5, k_cop=30.0):
        self.kp, self.kd, self.k_cop = kp, kd, k_cop

    def reset(self, robot):
        self.limits = robot.torque_limits
        self.pitch = [robot.motors.index(f"{side}_ankle_pitch") for side in ("left", "right")]
        self.cell_x = robot.cell_positions[:, 0]  # each cell along its foot [m]

    def step(self, obs):
        u = -self.kp * obs.q - self.kd * obs.qd
        for foot, motor in enumerate(self.pitch):
            cells = slice(4 * foot, 4 * foot + 4)
            load = obs.load[cells]
            cop_x = (load * self.cell_x[cells]).sum() / max(load.sum(), 1e-3)
            u[motor] = self.k_cop * cop_x - self.kd * obs.qd[motor]
        return np.clip(u, -self.limits, self.limits)


# %%
# Both on the same scenario, standing 10 s, on flat ground and on a 5 degree slope that neither
# is told of. The shipped ``stand`` controller file is the paper's eq. (24) on the ankle
# pitches. The judge reports each run's outcome, the torso's final tilt from upright and the
# true CoP at the end.
controllers = {"paper (stand.toml)": biped_sim.load_controller("stand"), "AnkleCop": AnkleCop()}
runs = {}
for slope in (0.0, 5.0):
    scenario = biped_sim.load_scenario("stand", seconds=10.0, slope=slope)
    for name, controller in controllers.items():
        result = biped_sim.simulate(scenario, controller)
        runs[name, slope] = result
        final = result.summary.final
        print(
            f"{slope:+.0f} deg  {name:20} {result.outcome:5} tilt {final.tilt_deg:5.2f} deg"
            + (f", fell at {result.fell_at_s:.2f} s" if result.fell_at_s else "")
        )

# %%
# The judge's series are the same for both: the torso's tilt from upright over each run.
fig, ax = plt.subplots(figsize=(7, 3))
for (name, slope), result in runs.items():
    ax.plot(result.series["time"], np.degrees(result.series["tilt"]), label=f"{name}, {slope:+.0f} deg")
ax.set_xlabel("time [s]")
ax.set_ylabel("torso tilt [deg]")
ax.legend()
fig.tight_layout()

# %%
# From the command line a controller of one's own is a TOML file naming its class
# (``type = "python"``, ``class = "file.py:Class"``, ``[params]``): ``biped-sim run stand
# --controller mine.toml``; the shipped example is ``examples/cop_stepper.toml``, and the
# ``compare_controllers`` sweep runs it beside the paper's walk on five slopes.
