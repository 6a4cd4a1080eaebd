"""The package's exceptions; the command line turns each into one line and an exit code."""


class BipedSimError(Exception):
    """Base class of every error this package raises on purpose."""


class ConfigError(BipedSimError):
    """Bad input: a missing or malformed file, an unknown key, a wrong type or range.

    The message names the file, the key and what was expected, on one line.
    """

    def __init__(self, source: str, key: str | None, expected: str) -> None:
        where = f"{source}: {key}" if key else source
        super().__init__(f"{where}: {expected}")
        self.source, self.key, self.expected = source, key, expected


class DisplayError(BipedSimError):
    """The machine cannot draw: no OpenGL library for the offscreen renderer, or no display for
    the interactive viewer. The message says what to install or set, on one line."""


class Interrupted(BipedSimError):
    """The user stopped the work (Ctrl-C): the message says what was kept; exit 130."""


class AnalysisError(BipedSimError):
    """The runs cannot give what a spec's analysis asks of them (a walk that fell has no gait
    cycle to average): the message says which, on one line; exit 1, the runs kept."""
