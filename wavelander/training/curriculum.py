"""The tilt curriculum (paper, "Training Setup"): small pad tilt first, then progressively larger."""

from __future__ import annotations

from wavelander.config.curriculum import CurriculumConfig


class TiltCurriculum:
    """Scale of the training tilt bound as a function of the PPO iteration; its state goes into checkpoints."""

    def __init__(self, cfg: CurriculumConfig, max_iterations: int) -> None:
        self.start_scale = cfg.start_scale
        self.ramp_iterations = cfg.ramp_fraction * max_iterations
        self.iteration = 0

    @property
    def scale(self) -> float:
        """Tilt scale of the current iteration: start_scale rising linearly to 1 over the ramp."""
        if self.ramp_iterations <= 0:
            return 1.0
        progress = min(1.0, self.iteration / self.ramp_iterations)
        return self.start_scale + (1.0 - self.start_scale) * progress

    def advance(self, iteration: int) -> float:
        """Move to `iteration` and return its scale."""
        self.iteration = iteration
        return self.scale

    def state_dict(self) -> dict[str, float]:
        """Plain values only, so that checkpoints load with weights_only=True."""
        return {"iteration": self.iteration, "scale": self.scale}

    def load_state_dict(self, state: dict[str, float]) -> None:
        """Restore the iteration a checkpoint was taken at."""
        self.iteration = int(state["iteration"])
