"""Train Stable-Baselines3 PPO on the Gymnasium landing env, export it to ONNX and fly it on the paper's grid.

    python examples/sb3_ppo_to_onnx.py --timesteps 100000 --seeds 100 --out outputs/sb3_example

Three steps, each with the library made for it: SB3 learns on one VecEnv over the training env's batch
(wavelander.gym.make_sb3_vec_env), torch.onnx writes the deterministic actor with wavelander's ONNX contract
(input `obs` [B, 4], output `actions` [B, 1] in m/s), and `wavelander eval --policy policy.onnx` flies it in MuJoCo
on both vehicles at 30/40/60 deg beside constant descent on the same paired seeds. No policy.json is needed: the
task's action clip (0.45 m/s) and control period (0.02 s) hold for a bare ONNX. PPO's mean action is in m/s
already; a SAC or TD3 actor's lies in [-1, 1] and is scaled by 0.45 before export.

The evaluation runs the installed `wavelander` command (the console script beside this Python), not
`python -m wavelander`, which inside a checkout would import the checkout's wavelander/ folder ahead of the install.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sysconfig
from pathlib import Path

import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecMonitor
from torch import nn

from wavelander.gym import make_sb3_vec_env


class DeterministicActor(nn.Module):
    """SB3's policy network without its value head or noise: obs -> mean action."""

    def __init__(self, model: PPO) -> None:
        super().__init__()
        self.policy = model.policy

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """Mean action [B, 1] of observations [B, 4]."""
        features = self.policy.extract_features(obs, self.policy.pi_features_extractor)
        return self.policy.action_net(self.policy.mlp_extractor.forward_actor(features))


def train(timesteps: int, num_envs: int, seed: int) -> PPO:
    """PPO with SB3's defaults but the rollout length, on the training distribution of waves; VecMonitor gives SB3's
    log its episode returns (rollout/ep_rew_mean)."""
    env = VecMonitor(make_sb3_vec_env(num_envs, seed=seed))
    model = PPO("MlpPolicy", env, n_steps=128, batch_size=2048, seed=seed, device="cpu", verbose=1)
    return model.learn(total_timesteps=timesteps)


def export(model: PPO, path: Path) -> Path:
    """Write the deterministic actor as ONNX with a dynamic batch axis."""
    path.parent.mkdir(parents=True, exist_ok=True)
    actor = DeterministicActor(model).cpu().eval()
    torch.onnx.export(
        actor,
        (torch.zeros(2, 4),),
        str(path),
        input_names=["obs"],
        output_names=["actions"],
        dynamic_shapes={"obs": {0: torch.export.Dim("batch", min=1)}},
        dynamo=True,
        external_data=False,
        verbose=False,
    )
    return path


def wavelander_command() -> str:
    """The `wavelander` console script installed with this Python (checked before training, not after it)."""
    found = shutil.which("wavelander", path=sysconfig.get_path("scripts"))
    if found is None:
        raise SystemExit(
            f"error: no `wavelander` command in {sysconfig.get_path('scripts')}; fix: pip install 'wavelander[rl]' "
            "with this Python"
        )
    return found


def main() -> int:
    """Train, export, evaluate; returns the evaluation's exit code."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=100_000, help="SB3 training steps (all envs together)")
    parser.add_argument("--envs", type=int, default=64, help="landings stepped together")
    parser.add_argument("--seeds", type=int, default=100, help="paired evaluation seeds per cell (paper: 100)")
    parser.add_argument("--seed", type=int, default=0, help="training seed")
    parser.add_argument("--out", type=Path, default=Path("outputs/sb3_example"), help="folder for policy and runs")
    parser.add_argument("overrides", nargs="*", help="extra overrides for `wavelander eval`")
    args = parser.parse_args()
    wavelander = wavelander_command()
    policy = export(train(args.timesteps, args.envs, args.seed), args.out / "policy.onnx")
    print(f"exported {policy}")
    command = [wavelander, "eval", "--grid", "paper", "--policy", str(policy)]
    command += ["--seeds", str(args.seeds), f"output_dir={args.out}", *args.overrides]
    print(" ".join(command))
    return subprocess.call(command)


if __name__ == "__main__":
    raise SystemExit(main())
