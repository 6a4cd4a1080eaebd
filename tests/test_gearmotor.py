"""The geared drive's assumed motor and gearhead (docs: the hardware model): the MJCF's `geared`
class is what the catalogue values make at the joint, and the page's table is what its command
writes."""

from __future__ import annotations

import pages
import pytest

from biped_sim.robots.biped.gearmotor import MARKER, Drive, Gearmotor, table


def test_the_mjcfs_geared_class_is_the_catalogues_drive_at_the_joint() -> None:
    motor, drive = Gearmotor(), Drive.read()
    assert drive.armature == pytest.approx(motor.armature(), rel=1e-9)
    assert drive.motorconst == pytest.approx(motor.motorconst(), rel=1e-9)
    assert (drive.resistance_ohm, drive.supply_v) == (motor.resistance_ohm, motor.supply_v)
    assert motor.coulomb_nm() < drive.frictionloss  # the gearhead's friction on top of the motor's


def test_the_pages_table_is_what_its_command_writes() -> None:
    assert pages.block(MARKER) == table(Gearmotor(), Drive.read()), (
        "regenerate with `python -m biped_sim.robots.biped.gearmotor`"
    )
