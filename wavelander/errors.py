"""User-facing errors: each carries a one-line problem and a one-line fix, printed without a traceback."""

from __future__ import annotations


class WavelanderError(Exception):
    """An error caused by the user's input or environment, not by a bug."""

    exit_code = 2

    def __init__(self, problem: str, fix: str | None = None) -> None:
        super().__init__(problem)
        self.problem = problem
        self.fix = fix

    def one_line(self) -> str:
        """The message as printed on the terminal: problem, then fix."""
        return f"{self.problem}; fix: {self.fix}" if self.fix else self.problem


class ConfigError(WavelanderError):
    """A config option that does not exist, has the wrong type or an out-of-range value."""


class CheckpointError(WavelanderError):
    """A checkpoint or exported policy that is missing, corrupt or does not fit."""


class TrackingError(WavelanderError):
    """The MLflow store could not be reached; results are on disk regardless."""

    exit_code = 3


class ActionError(WavelanderError, ValueError):
    """An action handed to the Gymnasium env that is not one finite vertical velocity per env (a ValueError too, as
    Gymnasium clients expect of a bad action)."""
