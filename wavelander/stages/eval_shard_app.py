"""The Hydra application a sharded evaluation's shards are launched through (joblib or submitit launchers).

The evaluate stage starts `python -m wavelander.stages.eval_shard_app --multirun index=0,1,... run_dir=<run>`
with the launcher the user chose (wavelander.stages.eval_shards); each job flies one shard of that run's plan.
"""

from __future__ import annotations

from pathlib import Path

import hydra
from hydra.core.config_store import ConfigStore

from wavelander.config.evaluation import ShardJobConfig

ConfigStore.instance().store(name="eval_shard_job", node=ShardJobConfig)


@hydra.main(config_path=None, config_name="eval_shard_job", version_base=None)
def job(cfg: ShardJobConfig) -> None:
    """Fly one shard."""
    from wavelander.stages.eval_shards import run_shard

    run_shard(Path(cfg.run_dir), int(cfg.index))


if __name__ == "__main__":
    job()
