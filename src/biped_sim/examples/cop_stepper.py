"""A user's controller: a simpler stepping law by CoP feedback, for the biped.

It implements biped_sim's `Controller` (`reset(robot)`, `step(obs)`): a fixed-period gait that
sways the body with the hip_sway motor toward the foot to stand on, swings the legs with
hip_swing, and keeps each ankle roll's CoP at the sole's centre by a PD on the lateral CoP of
the cells under that foot. It knows only what `robot` and `obs` give it. Run it:

    biped-sim run flat --controller examples/cop_stepper.toml --seconds 20
"""

from __future__ import annotations

import math

import numpy as np


class CopStepper:
    """Period `period_s`; sway amplitude `sway_rad`, swing amplitude `swing_rad`; ankle-roll
    CoP feedback `k_cop` [N m/m]; joint PD gains `kp`, `kd`."""

    probes = (("cop_y", 0, float),)

    def __init__(
        self,
        period_s: float = 1.6,
        sway_rad: float = 0.10,
        swing_rad: float = 0.08,
        k_cop: float = 20.0,
        kp: float = 40.0,
        kd: float = 1.5,
    ) -> None:
        self.period_s, self.sway_rad, self.swing_rad = period_s, sway_rad, swing_rad
        self.k_cop, self.kp, self.kd = k_cop, kp, kd

    def reset(self, robot) -> None:  # robot: a biped_sim.Robot
        self.motors = {name: i for i, name in enumerate(robot.motors)}
        self.limits = robot.torque_limits
        self.cells_y = robot.cell_positions[:, 1]  # each cell across its foot
        self.cop_y = 0.0

    def probe(self) -> tuple[float, ...]:
        return (self.cop_y,)

    def step(self, obs) -> np.ndarray:  # obs: a biped_sim.Observation
        m, u = self.motors, np.zeros(len(self.motors))
        phase = 2.0 * math.pi * obs.time / self.period_s
        sway_d = self.sway_rad * math.sin(phase)
        swing_d = self.swing_rad * math.sin(phase - math.pi / 2.0)
        q, qd, load = obs.q, obs.qd, obs.load
        u[m["hip_sway"]] = self.kp * (sway_d - q[m["hip_sway"]]) - self.kd * qd[m["hip_sway"]]
        u[m["hip_swing"]] = self.kp * (swing_d - q[m["hip_swing"]]) - self.kd * qd[m["hip_swing"]]
        cops = []
        for side, cells in (("left", slice(0, 4)), ("right", slice(4, 8))):
            f = load[cells]
            cop = float((f * self.cells_y[cells]).sum() / f.sum()) if f.sum() > 1.0 else 0.0
            cops.append(cop)
            roll, pitch = m[f"{side}_ankle_roll"], m[f"{side}_ankle_pitch"]
            u[roll] = -self.k_cop * cop - self.kd * qd[roll]
            u[pitch] = -self.kp * q[pitch] - self.kd * qd[pitch]
        self.cop_y = cops[0] if load[:4].sum() >= load[4:].sum() else cops[1]
        return np.clip(u, -self.limits, self.limits)
