"""The biped's judge: its walking metrics from the simulated world (`metrics.walk_metrics`), the
same for every controller, and the scenario's success criterion."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from biped_sim.arith import dot
from biped_sim.robots.biped.metrics import walk_metrics
from biped_sim.scenario import Scenario, Success
from biped_sim.sim.summary import Summary

END_LOAD_S = 2.0  # [s] the final window of the load sum


@dataclass
class Final:
    """The biped at the run's end."""

    #: [deg] the torso's tilt from upright
    tilt_deg: float
    #: [mm] the true CoP from the soles' midpoint (the mean over the soles' frames)
    cop_mm: list[float]


@dataclass(kw_only=True)
class BipedSummary(Summary):
    """A biped run's summary: the load sum against the weight, the torso's drift, the final
    posture, and the walk's metrics from the simulated world (`metrics.walk_metrics`)."""

    #: [N] the eight true cells' sum over the last END_LOAD_S
    load_sum_n: float
    #: [%] the load sum against the weight
    load_error_pct: float
    #: [mm] the torso's travel after it settled (5 s or half the run)
    torso_drift_mm: float
    #: the torso's tilt and the true CoP at the run's end
    final: Final
    #: touchdowns of either sole
    steps: int
    #: [m] the torso's travel along x (floor frame)
    distance_m: float
    #: [m] its drift along y
    lateral_m: float
    #: [m/s] distance over the simulated time
    speed_mps: float
    #: [mm] the lowest of each step's highest swing sole
    min_swing_clearance_mm: float | None
    #: the share of control periods with a motor at its limit
    saturation: float
    #: [mm] the furthest a sole slid on the floor while on it
    max_slip_mm: float
    #: [%] the support sole's CoP on its heel row, % of the single support
    cop_heel_pct: float
    #: [%] the support sole's CoP on its toe row, % of the single support
    cop_toe_pct: float
    #: [%] the support sole's CoP on its outer or inner column, % of the single support
    cop_side_pct: float
    #: [%] the heel row's share over the run's last 0.5 s
    cop_heel_end_pct: float
    #: [%] the toe row's share over the run's last 0.5 s
    cop_toe_end_pct: float
    #: [%] the side columns' share over the run's last 0.5 s
    cop_side_end_pct: float
    #: [mm] RMS of the true CoP against P_d in double support
    cop_ds_rms_mm: float
    #: [ms] the CoP's lag behind P_d (negative: it leads)
    cop_ds_lag_ms: float
    #: [mm] RMS of the true CoP against P_d over a single support's first 0.1 s
    cop_ss_start_mm: float
    #: [mm] RMS of the true CoP against P_d over the rest of each single support
    cop_ss_rest_mm: float
    #: [mm] RMS of the true CoP against P_d over a double support's first 0.1 s
    cop_ds_start_mm: float
    #: [mm] RMS of the true CoP against P_d over the rest of each double support
    cop_ds_rest_mm: float

    def missed(self, criterion: Success) -> list[str]:
        """The parts of the walking criterion a run that did not fall missed."""
        c, out = criterion, list[str]()
        if not c.walk:
            return out
        distance, clearance = self.distance_m, self.min_swing_clearance_mm
        if not self.steps:
            out.append("no steps")
        if self.speed_mps < c.min_speed_mps:
            out.append(
                f"speed {round(1000 * self.speed_mps, 1) + 0.0:.1f} mm/s < "
                f"{1000 * c.min_speed_mps:.1f} mm/s ({round(distance, 2) + 0.0:.2f} m in "
                f"{self.sim_s:g} s)"
            )
        if self.steps and abs(self.lateral_m) > c.max_lateral_fraction * max(distance, 0):
            out.append(
                f"lateral drift {self.lateral_m:.3f} m > {c.max_lateral_fraction:.0%} of the distance"
            )
        if clearance is not None and clearance < c.min_clearance_mm:
            out.append(f"swing clearance {clearance:.1f} mm < {c.min_clearance_mm} mm")
        if self.saturation > c.max_saturation:
            out.append(f"saturation {self.saturation:.3f} > {c.max_saturation}")
        return out

    def report(self) -> list[str]:
        """A walk's steps, distance, clearance, saturation and CoP tracking; a stand's tilt,
        CoP and load sum."""
        if self.steps or "no steps" in self.unmet:  # a walk, or a run that should have been
            clearance = self.min_swing_clearance_mm
            parts = [
                f"{self.steps} steps, {self.distance_m:.2f} m, lateral {self.lateral_m:+.3f} m",
                f"clearance >= {clearance:.1f} mm" if clearance is not None else "no complete step",
                f"saturation {100 * self.saturation:.2f} %",
            ]
            if math.isfinite(self.cop_ds_rms_mm):
                lag = self.cop_ds_lag_ms
                parts.append(
                    f"double-support CoP error {self.cop_ds_rms_mm:.1f} mm RMS"
                    + (f", lag {lag:+.0f} ms" if math.isfinite(lag) else "")
                )
            return parts
        f = self.final
        return [
            f"torso tilt {f.tilt_deg:.2f} deg, CoP ({f.cop_mm[0]:+.2f}, {f.cop_mm[1]:+.2f}) mm",
            f"load sum error {self.load_error_pct:+.2f} %",
        ]


def judge(scenario: Scenario, plant: Any, result: Any, common: dict[str, Any]) -> BipedSummary:
    """A biped run's summary from `common` (`sim.run.summarise`): the load sum against the
    weight over the last `END_LOAD_S`, the torso's drift, the final tilt and CoP, and the walk's
    metrics."""
    s = result.series
    t = s["time"]
    last = t >= t[-1] - END_LOAD_S
    load_sum = float(s["load_raw"][last].sum(axis=1).mean())
    weight = common["model"]["weight_n"]
    torso = s["torso"]
    settled = t >= min(5.0, t[-1] / 2)
    drift = torso[-1] - torso[settled][0]
    return BipedSummary(
        **common,
        load_sum_n=load_sum,
        load_error_pct=100.0 * (load_sum / weight - 1.0),
        torso_drift_mm=1000.0 * math.sqrt(dot(drift, drift)),
        final=Final(
            math.degrees(float(s["tilt"][-1])),
            (1000.0 * s["cop_in_sole"][-1].mean(axis=0)).tolist(),
        ),
        **walk_metrics(
            s, plant.model.actuator_ctrlrange[:, 1], common["sim_s"], result.outcome != "ok"
        ),
    )
