"""Resuming an interrupted training run as if it had never stopped.

rsl-rl's checkpoint holds the weights, normalisers, optimiser and iteration, and wavelander's training state the
curriculum and the best validation; the next iteration also reads state no checkpoint held, so a resume from those
alone trained on other draws than the uninterrupted run. The CONTINUATION entry of every checkpoint adds it: the
global generators (torch's samples the actions and shuffles the mini-batches), the env's state and its generators
(its episodes are mid-flight when an iteration ends), the actor's and critic's GRU states, and the logger's episode
buffers (the mean reward it reports). With it, an interrupted-then-resumed run writes the same checkpoints,
validation rows and export as an uninterrupted one. The validation rows up to the checkpoint are kept
(`kept_history`); those after it are flown again with the iterations they belong to. Under torchrun each rank steps
its own env with its own generators: rank 0's checkpoint keeps the other ranks' states too (PEERS), so that a
resume with as many processes goes on as the uninterrupted run; with another number of processes it cannot.
"""

from __future__ import annotations

import json
import random
from pathlib import Path
from typing import Any

import numpy as np
import torch
from rsl_rl.algorithms import PPO
from rsl_rl.utils.logger import Logger

from wavelander.training.env import LandingEnv

CONTINUATION = "continuation"
"""Key of a checkpoint's continuation state (absent in checkpoints written before it existed)."""
PEERS = "continuation_peers"
"""Key of the continuation states of ranks 1, 2, ... of a torchrun run, in rank order (absent for one process)."""
HISTORY_FILE = "validation.json"
"""A training run's validation rounds, one entry per round (validation.csv is the same table, rounded)."""


def generator_states() -> dict[str, Any]:
    """The process-wide generators: torch's (and CUDA's once initialised), NumPy's legacy one and Python's."""
    numpy_state = np.random.get_state(legacy=False)
    numpy_state["state"]["key"] = numpy_state["state"]["key"].tolist()  # plain ints: weights_only loading
    states: dict[str, Any] = {"torch": torch.get_rng_state(), "numpy": numpy_state, "python": random.getstate()}
    if torch.cuda.is_available() and torch.cuda.is_initialized():
        states["cuda"] = torch.cuda.get_rng_state_all()
    return states


def restore_generators(states: dict[str, Any]) -> None:
    """Put back what generator_states() returned."""
    torch.set_rng_state(states["torch"].cpu())
    numpy_state = dict(states["numpy"])
    numpy_state["state"] = {**numpy_state["state"], "key": np.asarray(numpy_state["state"]["key"], dtype=np.uint32)}
    np.random.set_state(numpy_state)
    kind, internal, gauss = states["python"]
    random.setstate((kind, tuple(internal), gauss))
    if "cuda" in states and torch.cuda.is_available():
        torch.cuda.set_rng_state_all([state.cpu() for state in states["cuda"]])


def capture(env: LandingEnv, alg: PPO, logger: Logger) -> dict[str, Any]:
    """The continuation state of a runner's env, algorithm and logger between two iterations."""
    return {
        "generators": generator_states(),
        "env": env.state_dict(),
        "hidden": {"actor": alg.actor.get_hidden_state(), "critic": alg.critic.get_hidden_state()},
        "logger": {
            "rewards": list(logger.rewbuffer),
            "lengths": list(logger.lenbuffer),
            "reward_sum": logger.cur_reward_sum,
            "episode_length": logger.cur_episode_length,
            "timesteps": logger.tot_timesteps,
        },
    }


def on_cpu(state: Any) -> Any:
    """A captured state with every tensor on the CPU, as it travels from one rank to another."""
    if isinstance(state, torch.Tensor):
        return state.cpu()
    if isinstance(state, dict):
        return {key: on_cpu(value) for key, value in state.items()}
    if isinstance(state, list | tuple):
        return type(state)(on_cpu(value) for value in state)
    return state


def own_state(payload: dict[str, Any], rank: int, world_size: int) -> dict[str, Any] | None:
    """This rank's continuation state in a checkpoint, None where it has none: one written before continuation
    states existed, or by a run of another number of processes (whose envs were split otherwise)."""
    peers = payload.get(PEERS, [])
    if CONTINUATION not in payload or 1 + len(peers) != world_size:
        return None
    return payload[CONTINUATION] if rank == 0 else peers[rank - 1]


def restore(state: dict[str, Any], env: LandingEnv, alg: PPO, logger: Logger) -> None:
    """Put a captured continuation state back into a runner's env, algorithm and logger (built with the same
    config)."""
    env.load_state_dict(state["env"])
    alg.actor.reset(hidden_state=state["hidden"]["actor"])
    alg.critic.reset(hidden_state=state["hidden"]["critic"])
    saved = state["logger"]
    logger.rewbuffer.clear()
    logger.rewbuffer.extend(saved["rewards"])
    logger.lenbuffer.clear()
    logger.lenbuffer.extend(saved["lengths"])
    logger.cur_reward_sum = saved["reward_sum"].to(logger.device)
    logger.cur_episode_length = saved["episode_length"].to(logger.device)
    logger.tot_timesteps = int(saved["timesteps"])
    restore_generators(state["generators"])


def kept_history(run_dir: Path, iteration: int) -> list[dict[str, float]]:
    """The validation rounds run_dir recorded up to `iteration` (the checkpoint a resume starts from); none when
    the file is missing or unreadable (the rounds after that are recorded again as they are flown)."""
    try:
        rows = json.loads((run_dir / HISTORY_FILE).read_text())
    except (OSError, ValueError):
        return []
    if not isinstance(rows, list):
        return []
    return [row for row in rows if isinstance(row, dict) and int(row.get("iteration", iteration + 1)) <= iteration]
