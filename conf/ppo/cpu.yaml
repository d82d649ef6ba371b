# CPU preset (2 cores, no GPU): the paper's networks and PPO settings at a scale that fits about 15 minutes.
# Changed from ppo/paper by measurement on a shared 2-core machine: 1024 envs x 32 steps (2.6-3.2 s per
# iteration, the GRU update about 90 % of it, the env under 2 %); 4 mini-batches of 256 envs; one torch thread
# (2.4-3.2 s per iteration against 2.9-9 s with two, under load from other processes); validation every 20.
name: cpu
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
num_learning_epochs: 5
num_mini_batches: 4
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
