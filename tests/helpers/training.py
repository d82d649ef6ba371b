"""The tiniest training budget that still validates and checkpoints every iteration (seconds per run)."""

TINY = [
    "ppo.num_envs=32",
    "ppo.num_steps_per_env=8",
    "ppo.num_mini_batches=2",
    "ppo.num_learning_epochs=1",
    "ppo.validation_episodes=16",
    "ppo.validation_waves=[]",
    "ppo.validation_interval=1",
    "ppo.save_interval=1",
    "env.episode_length_s=0.1",
]


def with_settings(budget: list[str], *settings: str) -> list[str]:
    """budget with each `key=value` of settings in place of that key's entry (after the rest where budget has none):
    the CLI refuses a key given twice."""
    keys = {setting.split("=", 1)[0] for setting in settings}
    return [entry for entry in budget if entry.split("=", 1)[0] not in keys] + list(settings)
