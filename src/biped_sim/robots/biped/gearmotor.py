"""The geared drive's motor and gearhead, an assumption (the paper names no motor): rounded
catalogue values of the class the robot's torques fit, what they make at the joint, and the
MJCF `geared` class that holds them; the hardware page's table of both.

    python -m biped_sim.robots.biped.gearmotor   # docs/model/hardware.md's `gearmotor` table
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass
from pathlib import Path

import mujoco

from biped_sim.markers import write_between_markers
from biped_sim.paths import ROBOT_DIR
from biped_sim.sim.actuators import GEARED

MARKER = "gearmotor"
PAGE = Path("docs") / "model" / "hardware.md"


@dataclass(frozen=True)
class Gearmotor:
    """A DC motor on a planetary gearhead, by its catalogue values (the motor side)."""

    motor: str = "maxon RE 25 (graphite brushes)"
    gearhead: str = "a GP 32 class three-stage planetary gearhead"
    rotor_g_cm2: float = 10.7
    gearhead_g_cm2: float = 0.7  # the gearhead's input stage, seen by the motor
    ratio: float = 100.0
    efficiency: float = 0.7  # the gearhead's best; its load-dependent loss is not modelled
    torque_constant_mnm_a: float = 23.4
    resistance_ohm: float = 2.32
    supply_v: float = 24.0  # the driver's voltage limit
    no_load_current_ma: float = 18.0

    def armature(self) -> float:
        """[kg m^2] the rotor's and gearhead's inertia reflected through the gear."""
        return (self.rotor_g_cm2 + self.gearhead_g_cm2) * 1e-7 * self.ratio**2

    def motorconst(self) -> float:
        """[N m/A] the torque constant at the joint."""
        return self.torque_constant_mnm_a * 1e-3 * self.ratio

    def coulomb_nm(self) -> float:
        """[N m] the motor's own friction (its no-load current's torque) at the joint."""
        return self.no_load_current_ma * 1e-3 * self.motorconst()


@dataclass(frozen=True)
class Drive:
    """The MJCF's values: the `geared` class, and the ideal model's hinges and ranges."""

    armature: float
    motorconst: float
    resistance_ohm: float
    supply_v: float
    frictionloss: float
    damping: float
    ideal_armature: float
    ideal_damping: float
    ranges: tuple[float, float]  # [N m] ankles, hips: ctrlrange = forcerange

    @classmethod
    def read(cls) -> Drive:
        """The values of the biped's MJCF (`biped.xml`)."""
        spec = mujoco.MjSpec.from_file(str(ROBOT_DIR / "biped" / "biped.xml"))
        geared = spec.find_default(GEARED)
        model = spec.compile()
        hinges = model.jnt_dofadr[model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE]
        (armature,), (damping,) = set(model.dof_armature[hinges]), set(model.dof_damping[hinges])
        limits = {
            model.actuator(i).name: float(model.actuator_ctrlrange[i, 1]) for i in range(model.nu)
        }
        return cls(
            armature=geared.actuator.armature,
            motorconst=float(geared.actuator.gainprm[1]),
            resistance_ohm=float(geared.actuator.gainprm[0]),
            supply_v=float(geared.actuator.gainprm[7]),
            frictionloss=geared.joint.frictionloss,
            damping=float(geared.actuator.damping[0]),
            ideal_armature=float(armature),
            ideal_damping=float(damping),
            ranges=(limits["left_ankle_pitch"], limits["hip_swing"]),
        )


ROWS = (
    "the class",
    "rotor inertia",
    "gear ratio",
    "torque constant K",
    "terminal resistance R",
    "supply: the driver's voltage limit",
    "no-load speed, stall torque",
    "peak current (the driver's limit)",
    "Coulomb friction",
    "viscous friction",
)
"""The table's quantities, one a row."""


def motor_side(m: Gearmotor, drive: Drive) -> list[str]:
    """The catalogue's values, a cell per row of `ROWS`."""
    k = m.torque_constant_mnm_a * 1e-3
    rpm = m.supply_v / k * 60.0 / (2.0 * math.pi)
    stall_mnm, friction_mnm = (
        k * m.supply_v / m.resistance_ohm * 1e3,
        m.coulomb_nm() / m.ratio * 1e3,
    )
    ankle, hip = drive.ranges
    return [
        f"{m.motor}, {m.supply_v:g} V winding, on {m.gearhead}",
        f"{m.rotor_g_cm2:g} g cm^2, and {m.gearhead_g_cm2:g} g cm^2 of the gearhead's input stage",
        f"{m.ratio:g}:1, efficiency up to about {m.efficiency:.0%}",
        f"{m.torque_constant_mnm_a:g} mN m/A",
        f"{m.resistance_ohm:g} Ohm",
        f"{m.supply_v:g} V",
        f"{round(rpm, -2):,.0f} rpm (V/K), {stall_mnm:.0f} mN m (K V/R)",
        f"{ankle / drive.motorconst:.1f} A (ankles), {hip / drive.motorconst:.1f} A (hips)",
        f"no-load current about {m.no_load_current_ma:g} mA: {friction_mnm:.1f} mN m",
        "",
    ]


def joint_side(m: Gearmotor, d: Drive) -> list[str]:
    """The MJCF's values, a cell per row of `ROWS`."""
    speed, stall = d.supply_v / d.motorconst, d.motorconst * d.supply_v / d.resistance_ohm
    ankle, hip = d.ranges
    inertia = f"({m.rotor_g_cm2:g} + {m.gearhead_g_cm2:g}) g cm^2 x {m.ratio:g}^2"
    loss = f"up to {ankle * (1 - m.efficiency):.1f} N m of an ankle's {ankle:g}"
    line = f"`tau <= {stall:.1f} N m (1 - w / {speed:.1f} rad/s)`"
    return [
        'the drive of `hardware.actuators = "geared"`',
        (
            f"`armature` {inertia} = {d.armature:g} kg m^2, in place of the ideal model's"
            f" {d.ideal_armature:g} kg m^2 per hinge"
        ),
        (
            "inside `motorconst` and `armature` (MuJoCo's gear 1); the load-dependent loss,"
            f" {loss}, left out"
        ),
        f"`motorconst` {d.motorconst:g} N m/A",
        f"`resistance` {d.resistance_ohm:g} Ohm",
        f"`controller` Vmax {d.supply_v:g} V",
        f"{speed:.1f} rad/s and {stall:.1f} N m: the line {line}",
        f"`ctrlrange` = `forcerange` +-{ankle:g} and +-{hip:g} N m, as the ideal model's",
        (
            f"`frictionloss` {d.frictionloss:g} N m (the motor's {m.coulomb_nm():.2f} N m"
            " through the gear, the gearhead's the rest)"
        ),
        (
            f"`damping` {d.damping:g} N m s/rad, in place of the ideal model's"
            f" {d.ideal_damping:g} per hinge"
        ),
    ]


def table(motor: Gearmotor, drive: Drive) -> str:
    """The page's table: the motor side from `motor`, the joint side from the MJCF's `drive`."""
    cells = zip(ROWS, motor_side(motor, drive), joint_side(motor, drive), strict=True)
    head = ["| | motor side | at the joint (the MJCF's `geared` class) |", "|---|---|---|"]
    return "\n".join(head + [f"| {a} | {b} | {c} |" for a, b, c in cells])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--page", type=Path, default=PAGE, help="the page (default: %(default)s)")
    args = parser.parse_args(argv)
    write_between_markers(args.page, MARKER, table(Gearmotor(), Drive.read()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
