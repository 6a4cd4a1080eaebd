"""The simulated world: the scenes, the plants, the sensors, the run loop and the judge."""
