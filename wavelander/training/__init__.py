"""Training: the batched landing env, the paper's reward, rsl-rl PPO with a GRU actor-critic, export."""
