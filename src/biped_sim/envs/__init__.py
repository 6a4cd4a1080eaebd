"""Gymnasium environments (the `gym` extra): `gymnasium.make("biped_sim/Walk-v0")`."""
