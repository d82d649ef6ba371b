"""Training one policy in several processes started by torchrun: which one this process is, its device, and the
process group rsl-rl's PPO all-reduces its gradients over.

torchrun names each process's place in the environment (WORLD_SIZE, RANK, LOCAL_RANK); without those a run is a
world of one and nothing here starts. CPU processes join over gloo, CUDA ones over NCCL, each on cuda:LOCAL_RANK.
Rank 0 leads: it alone writes the run folder and the MLflow run; the others train beside it and write nothing.
"""

from __future__ import annotations

import datetime
import os
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from wavelander.errors import ConfigError

WAIT = datetime.timedelta(hours=2)
"""How long a process waits in a collective for the others: the ranks other than 0 wait in their next one while
rank 0 alone flies the baselines and the validation rounds, which a large ppo.validation_episodes makes long."""


@dataclass(frozen=True)
class Ranks:
    """This process's place among the processes that train one policy."""

    rank: int = 0
    """Global rank: 0 leads (run folder, checkpoints, validation, MLflow), the others only train."""
    local_rank: int = 0
    """Rank on this machine: the CUDA device the process trains on."""
    world_size: int = 1
    """Processes training the policy together."""

    @property
    def lead(self) -> bool:
        """Whether this process writes the run (rank 0)."""
        return self.rank == 0

    @property
    def distributed(self) -> bool:
        """Whether torchrun started more than this one process."""
        return self.world_size > 1


def launched() -> Ranks:
    """This process's ranks as torchrun set them (a world of one without torchrun)."""
    env = os.environ
    return Ranks(int(env.get("RANK", "0")), int(env.get("LOCAL_RANK", "0")), int(env.get("WORLD_SIZE", "1")))


def rank_device(device: str, ranks: Ranks) -> str:
    """The device of this rank, given the run's resolved device: under torchrun CUDA means cuda:LOCAL_RANK, one
    device per process, so a device index of its own is refused, as is a machine with fewer devices than ranks."""
    if not ranks.distributed or not device.startswith("cuda"):
        return device
    if device != "cuda":
        raise ConfigError(
            f"device={device} under torchrun, where each process trains on cuda:LOCAL_RANK",
            fix="use device=cuda or device=auto (CUDA_VISIBLE_DEVICES picks the devices)",
        )
    import torch

    count = torch.cuda.device_count()
    if ranks.local_rank >= count:
        raise ConfigError(
            f"torchrun started local rank {ranks.local_rank} but this machine has {count} CUDA device(s)",
            fix=f"set torchrun's --nproc_per_node to at most {count}",
        )
    return f"cuda:{ranks.local_rank}"


@contextmanager
def process_group(device: str, ranks: Ranks) -> Iterator[None]:
    """Join the other ranks for the block (nothing for a world of one): NCCL on CUDA, gloo on the CPU."""
    if not ranks.distributed:
        yield
        return
    import torch
    import torch.distributed as dist

    cuda = device.startswith("cuda")
    if cuda:
        torch.cuda.set_device(device)
    backend = "nccl" if cuda else "gloo"
    dist.init_process_group(backend, rank=ranks.rank, world_size=ranks.world_size, timeout=WAIT)
    try:
        yield
    finally:
        dist.destroy_process_group()


def from_lead(value: Any) -> Any:
    """Rank 0's value on every rank (value itself where no process group is joined)."""
    import torch.distributed as dist

    if not dist.is_initialized():
        return value
    shared = [value]
    dist.broadcast_object_list(shared, src=0)
    return shared[0]


def gather_at_lead(value: Any) -> list[Any]:
    """Every rank's value, by rank, on rank 0 ([] on the others; [value] where no process group is joined)."""
    import torch.distributed as dist

    if not dist.is_initialized():
        return [value]
    lead = dist.get_rank() == 0
    gathered: list[Any] = [None] * dist.get_world_size() if lead else []
    dist.gather_object(value, gathered if lead else None, dst=0)
    return gathered
