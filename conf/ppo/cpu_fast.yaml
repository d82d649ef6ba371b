# ppo/cpu at a fifth of its update cost (#15): one epoch over 16 mini-batches of 64 envs (16 gradient steps of
# 2048 samples each seen once, against ppo/cpu's 20 steps of 8192 samples each seen 5 times). Networks, rollout
# and every other setting are ppo/cpu's. bench_train.py: 3.21x ppo/cpu's iteration samples/s side by side. Not a replacement for ppo/cpu: in a 70-iteration run the adaptive
# learning rate sat at its 1e-2 cap and validation success stayed at 0.465 (docs/performance/training.md).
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
