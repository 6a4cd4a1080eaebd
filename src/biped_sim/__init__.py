"""biped_sim: Ito et al.'s biped and its ground-reaction-force balance control, in MuJoCo."""

from biped_sim.errors import BipedSimError
from biped_sim.show.display import choose_gl

choose_gl()  # before anything imports mujoco, which fixes its OpenGL backend then

__all__ = ["BipedSimError"]
