# The paper's PPO settings (Sec. III-G): 30000 envs x 64 steps, 1000 iterations, GRU actor [128, 64] and critic
# [256, 128] with hidden size 64, ELU, init noise std 1.5, lr 1e-3 adaptive KL 0.01, 5 epochs x 16 mini-batches.
name: paper
num_envs: 30000
num_steps_per_env: 64
max_iterations: 1000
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
num_mini_batches: 16
gamma: 0.995
lam: 0.97
clip_param: 0.2
entropy_coef: 0.008
value_loss_coef: 1.0
use_clipped_value_loss: true
max_grad_norm: 1.0
