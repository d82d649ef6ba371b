"""The composed configuration of one wavelander run."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from wavelander.config.ablation import AblationConfig
from wavelander.config.curriculum import CurriculumConfig
from wavelander.config.deploy import DeployConfig
from wavelander.config.env import EnvConfig
from wavelander.config.evaluation import EvalConfig
from wavelander.config.fields import bounded
from wavelander.config.ppo import PPOConfig
from wavelander.config.reward import RewardConfig
from wavelander.config.stages import ExportConfig, WavesConfig
from wavelander.config.tracking import TrackingConfig
from wavelander.config.tune import TuneConfig
from wavelander.config.vehicle import VehicleConfig
from wavelander.config.wave import WaveConfig


@dataclass
class RootConfig:
    """Top level: seed, device, shared control rate, and one entry per config group."""

    seed: int = bounded(0, ge=0)
    """Master seed: Python, NumPy and torch are seeded from it, and every per-episode stream derives from it."""
    device: str = "auto"
    """Torch device for training and policy inference: 'auto' (CUDA when present), 'cpu', 'cuda', 'cuda:N'."""
    control_dt: float = bounded(0.02, gt=0.0)
    """Period of the high-level policy in seconds (50 Hz), shared by training and evaluation."""
    output_dir: str = "outputs"
    """Folder under which run folders (and the embedded MLflow store) are written."""
    run_name: str | None = None
    """Name of the run folder and MLflow run; None derives it from the stage and the overrides."""
    resume: str | None = None
    """train: the run folder or MLflow run id to resume training from; eval: the interrupted eval run folder to
    finish (same plan), keeping its episodes and writing into it."""
    init_from: str | None = None
    """train: a checkpoint file (or a run folder or MLflow run id: its best.pt) whose actor and critic weights, the
    observation normaliser included, start this run; the optimiser, the iteration count and the curriculum start
    afresh (fine-tuning, e.g. under a new env.command_rate_max). Not together with resume."""
    init_from_required: bool = False
    """Set by the presets that fine-tune (experiment=smooth, experiment=finetune): train refuses to start without
    init_from (or resume) rather than train from scratch under a fine-tuning schedule."""
    wave: WaveConfig = field(default_factory=WaveConfig)
    """Pad motion: the wave preset."""
    vehicle: VehicleConfig = field(default_factory=VehicleConfig)
    """Vehicle and its controller gains."""
    reward: RewardConfig = field(default_factory=RewardConfig)
    """Reward terms."""
    curriculum: CurriculumConfig = field(default_factory=CurriculumConfig)
    """Tilt curriculum."""
    ppo: PPOConfig = field(default_factory=PPOConfig)
    """PPO and network."""
    env: EnvConfig = field(default_factory=EnvConfig)
    """Training environment."""
    eval: EvalConfig = field(default_factory=EvalConfig)
    """Evaluation protocol."""
    tracking: TrackingConfig = field(default_factory=TrackingConfig)
    """Experiment tracking."""
    ablation: AblationConfig = field(default_factory=AblationConfig)
    """Ablation sweep settings."""
    deploy: DeployConfig = field(default_factory=DeployConfig)
    """Deployment path: MAVLink offboard node, MAVLink-in-the-loop endpoint, perception and video."""
    export: ExportConfig = field(default_factory=ExportConfig)
    """What `wavelander export` exports."""
    waves: WavesConfig = field(default_factory=WavesConfig)
    """What `wavelander waves` samples."""
    tune: TuneConfig = field(default_factory=TuneConfig)
    """What `wavelander tune` runs."""

    def check(self) -> tuple[list[str], str] | None:
        """The device must name a torch device; a run either resumes or starts from other weights, not both; the
        foresight loss needs the foresight it predicts."""
        if not re.fullmatch(r"auto|cpu|cuda(:\d+)?", self.device):
            return ["device"], f"'{self.device}' is not one of auto, cpu, cuda, cuda:N"
        if self.resume is not None and self.init_from is not None:
            return ["resume", "init_from"], "resume continues a run and init_from starts a new one: give only one"
        if self.ppo.foresight_loss_coef > 0 and self.env.critic_foresight_s <= 0:
            return (
                ["ppo.foresight_loss_coef", "env.critic_foresight_s"],
                "the foresight loss predicts the pad's tilt over env.critic_foresight_s, which is 0",
            )
        return None
