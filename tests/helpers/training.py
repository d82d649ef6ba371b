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
