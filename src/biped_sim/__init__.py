"""biped_sim: Ito et al.'s biped and its ground-reaction-force balance control, in MuJoCo."""

from biped_sim.errors import BipedSimError

__all__ = ["BipedSimError"]
