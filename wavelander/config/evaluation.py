"""Schema of the MuJoCo evaluation protocol (paper, "MuJoCo Evaluation and Baseline Comparison")."""

from __future__ import annotations

from dataclasses import dataclass, field

from wavelander.config.disturbance import DisturbanceConfig
from wavelander.config.fields import bounded
from wavelander.config.settle import SettleConfig
from wavelander.config.strategies import EnergyGateConfig, OracleConfig, PredictiveConfig, WaitCalmConfig


@dataclass
class ConstantStrategyConfig:
    """The paper's baseline: a fixed descent speed once laterally aligned."""

    descent_speed: float = bounded(0.3, gt=0.0)
    """Commanded descent speed in m/s (v_ref_z = -descent_speed)."""


@dataclass
class EvalConfig:
    """Which cells to run, how many paired seeds, and the episode protocol.

    Episode: the UAV starts at rest, level, init_height above the pad centre with a lateral offset, and holds its
    altitude (v_ref_z = 0) while the lateral controller centres it. It is laterally aligned once the horizontal
    distance of its body origin from the pad centre stays <= align_radius_m and its horizontal speed
    <= align_speed_mps for align_hold_s; from then on (latched) the strategy commands v_ref_z. The episode ends at
    the first vehicle-pad contact (touchdown) or at time_limit_s (no landing).
    """

    name: str = "default"
    """Preset label."""
    seeds: int = bounded(100, ge=1)
    """Paired seeds per cell: seed i gives every strategy and vehicle the same pad motion and initial state."""
    strategies: list[str] = field(default_factory=lambda: ["wavelander", "constant"])
    """Vertical strategies to compare (registry: wavelander.evaluation.strategies)."""
    vehicles: list[str] | None = None
    """Vehicle presets to evaluate (conf/vehicle/), the run's vehicle.* overrides applied to each; None: the
    composed `vehicle` only."""
    waves: list[str] | None = None
    """Wave presets to evaluate (conf/wave/), the run's wave.* overrides applied to each; None: the composed
    `wave` only."""
    policy: str | None = None
    """Exported TorchScript policy (policy.pt or its folder), or any ONNX policy file (landing/policy.py's
    contract); None picks the newest exported policy under output_dir, else the shipped one."""
    success_threshold: float = bounded(0.10, gt=0.0)
    """Touchdown attitude mismatch (rad) at or below which a landing counts as a success (paper, Sec. IV); the one
    definition: evaluation, the deploy plant, training's success metric and validation, and the calm fraction of
    `wavelander waves` all read it."""
    time_limit_s: float = bounded(30.0, gt=0.0)
    """Episode time limit; no touchdown by then is a failure."""
    physics_dt: float = bounded(0.002, gt=0.0)
    """MuJoCo time step in seconds (500 Hz); the cascaded controller runs every physics step, the strategy every
    control_dt. control_dt and wave.dt must be whole multiples of it."""
    init_height_min: float = bounded(1.0, gt=0.0)
    """Lowest initial gear-to-pad height h at t = 0, in metres."""
    init_height_max: float = bounded(1.5, gt=0.0)
    """Highest initial height, in metres."""
    init_offset_min: float = bounded(0.1, ge=0.0)
    """Smallest initial horizontal offset from the pad centre (random direction), in metres."""
    init_offset_max: float = bounded(0.3, ge=0.0)
    """Largest initial horizontal offset, in metres."""
    align_radius_m: float = bounded(0.05, gt=0.0)
    """Lateral alignment: horizontal distance to the pad centre at most this, in metres."""
    align_speed_mps: float = bounded(0.1, gt=0.0)
    """Lateral alignment: horizontal speed at most this, in m/s."""
    align_hold_s: float = bounded(0.2, ge=0.0)
    """Lateral alignment: both conditions held this long, in seconds."""
    pad_half_size_m: float = bounded(0.5, gt=0.0)
    """Half side of the square pad, in metres."""
    pad_thickness_m: float = bounded(0.05, gt=0.0)
    """Pad thickness below its top surface, in metres."""
    retreat_height_m: float = bounded(0.5, gt=0.0)
    """Retreat count: an upward command (v_ref_z > retreat_speed_mps) starting while h < retreat_height_m."""
    retreat_speed_mps: float = bounded(0.05, ge=0.0)
    """Smallest upward command counted as a retreat, in m/s."""
    obs_noise: bool = False
    """Add the training's Gaussian observation noise (env.obs_noise_height, env.obs_noise_attitude) to the
    policy's input, from each episode's own noise stream."""
    batch_size: int = bounded(1024, ge=0)
    """Most episodes ticked together in one MuJoCo model, which bounds a worker's memory whatever eval.seeds is
    (0 = all episodes of a vehicle in one batch, memory growing with the seeds); results do not depend on it."""
    compact_fraction: float = bounded(0.5, ge=0.0, lt=1.0)
    """Rebuild a batch without its finished episodes once fewer than this fraction are still flying (0 = never)."""
    threads: int = bounded(0, ge=0)
    """Worker processes running batches concurrently (0 = one per CPU core, 1 = all in this process); each vehicle
    is at least one batch. Processes rather than threads, because a batch's per-step work is largely Python; the
    name stays for existing overrides. Results do not depend on the count."""
    worker_timeout_s: float = bounded(60.0, gt=0.0)
    """A worker process that sends nothing, not even its once-a-second heartbeat, for this long is taken as hung:
    the others are stopped and the run ends with the resume line, its finished episodes kept."""
    traces: int = bounded(0, ge=0)
    """Write per-step traces of the first K seeds and the policy-behaviour figure."""
    shards: int = bounded(1, ge=1)
    """Jobs the paired seeds are split over (contiguous blocks of seeds), each writing its episodes into this run's
    folder; the summary, table and figures are made once, after every shard has finished. 1: no jobs, this
    process flies every episode. Results do not depend on it."""
    launcher: str = "joblib"
    """Hydra launcher the shards run through: joblib (processes on this machine), submitit_local (local jobs
    through submitit) or submitit_slurm (a SLURM cluster)."""
    constant: ConstantStrategyConfig = field(default_factory=ConstantStrategyConfig)
    """Parameters of the `constant` strategy."""
    wait_calm: WaitCalmConfig = field(default_factory=WaitCalmConfig)
    """Parameters of the `wait_calm` strategy."""
    predictive: PredictiveConfig = field(default_factory=PredictiveConfig)
    """Parameters of the `predictive` strategy."""
    energy_gate: EnergyGateConfig = field(default_factory=EnergyGateConfig)
    """Parameters of the `energy_gate` strategy (the Landing Period Designator's energy index)."""
    oracle: OracleConfig = field(default_factory=OracleConfig)
    """Parameters of the `oracle` strategy (an upper bound that reads the pad's future)."""
    disturbance: DisturbanceConfig = field(default_factory=DisturbanceConfig)
    """Sensing and actuation disturbances of the generalisation suite (presets: disturbance=NAME)."""
    settle: SettleConfig = field(default_factory=SettleConfig)
    """The second after first contact: tip-over and rebound (episodes.csv tipped_over, peak_rebound)."""

    def check(self) -> tuple[list[str], str] | None:
        """Cross-field consistency: ranges must not be inverted."""
        if self.init_height_min > self.init_height_max:
            return ["init_height_min", "init_height_max"], "init_height_min must not exceed init_height_max"
        if self.init_offset_min > self.init_offset_max:
            return ["init_offset_min", "init_offset_max"], "init_offset_min must not exceed init_offset_max"
        if self.launcher not in SHARD_LAUNCHERS:
            return ["launcher"], f"'{self.launcher}' is not one of {', '.join(SHARD_LAUNCHERS)}"
        if self.shards > self.seeds:
            return ["shards", "seeds"], f"{self.shards} shards for {self.seeds} paired seeds leave a shard with none"
        return None


SHARD_LAUNCHERS = ("joblib", "submitit_local", "submitit_slurm")
"""Hydra launchers a sharded evaluation can use."""


@dataclass
class ShardJobConfig:
    """One launched job of a sharded evaluation (the Hydra app wavelander.stages.eval_shard_app); set by the
    evaluation that launches it, not by users."""

    run_dir: str = ""
    """The evaluation's run folder, which holds the shards' plan (shards/jobs.json)."""
    index: int = 0
    """Which shard of that plan this job flies."""
