# ppo/cpu at a fifth of its update cost (#15): one epoch over 16 mini-batches of 64 envs (16 gradient steps of
# 2048 samples, against ppo/cpu's 20 steps of 8192 samples, each sample seen 5 times) and a bfloat16 update
# (rsl-rl's use_mixed_precision; collection stays float32). The networks, rollout and every other setting are
# ppo/cpu's. Measured by benchmarks/bench_train.py on a shared, heavily loaded 2-core CPU: 2.96x ppo/cpu's
# iteration samples/s side by side. Its learning at equal sample count is under validation (docs/performance/
# training.md): use ppo/cpu where results must match earlier runs.
name: cpu_fast
num_envs: 1024
num_steps_per_env: 32
max_iterations: 250
actor_hidden_dims: [128, 64]
critic_hidden_dims: [256, 128]
rnn_hidden_dim: 64
rnn_num_layers: 1
activation: elu
init_noise_std: 1.5
obs_normalization: true
learning_rate: 1.0e-3
schedule: adaptive
desired_kl: 0.01
num_learning_epochs: 1
num_mini_batches: 16
gamma: 0.995
lam: 0.97
clip_param: 0.2
entropy_coef: 0.008
value_loss_coef: 1.0
use_clipped_value_loss: true
max_grad_norm: 1.0
save_interval: 25
validation_interval: 20
validation_episodes: 256
torch_threads: 1
mixed_precision: true
