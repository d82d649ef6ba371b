seed: 1
device: auto
control_dt: 0.02
output_dir: outputs
run_name: null
resume: null
init_from: outputs/train/<stage 1 run>/checkpoints/model_175.pt
wave:
  name: train
  kind: multisine
  tilt_bound_deg: 60.0
  heave_bound_m: 0.2
  components_min: 3
  components_max: 8
  freq_min_hz: 0.04
  freq_max_hz: 1.2
  band_jitter: 0.5
  ou_rho: 0.99
  ou_sigma_min: 0.0
  ou_sigma_max: 0.04
  smoothing_alpha: 0.05
  dt: 0.01
  amplitude_scale_min: 0.0
  sea:
    sea_state: 4
    grow_to_sea_state: 0
    growth_s: 30.0
    gamma: 3.3
    components: 200
    heading_deg: 45.0
    spreading: 2
    froude_scale: 0.1
    heave_period_s: 5.0
    heave_damping: 0.3
    roll_period_s: 9.0
    roll_damping: 0.1
    pitch_period_s: 5.0
    pitch_damping: 0.3
    angle_scale: 1.0
  replay:
    path: null
    time_column: time
    sample_rate_hz: null
    heave_column: heave
    roll_column: roll
    pitch_column: pitch
    angle_unit: deg
    heave_unit: m
    amplitude_scale: 1.0
    time_scale: 1.0
    random_start: true
vehicle:
  name: cf2
  source: builtin
  menagerie_path: null
  menagerie_moment_limit_nm:
  - 0.0083
  - 0.0083
  - 0.0075
  menagerie_gear:
  - 0.028
  - 0.028
  - 0.015
  - 0.003
  lateral_kp: 1.5
  lateral_ki: 0.1
  lateral_kd: 0.0
  lateral_feedforward: 1.0
  lateral_integral_max: 0.5
  lateral_speed_max: 0.5
  vel_kp:
  - 4.0
  - 4.0
  - 6.5
  vel_ki:
  - 1.0
  - 1.0
  - 0.5
  vel_kd:
  - 0.0
  - 0.0
  - 0.0
  vel_integral_max: 2.0
  att_kr:
  - 400.0
  - 400.0
  - 100.0
  att_kw:
  - 32.0
  - 32.0
  - 16.0
  tilt_limit_deg: 30.0
  min_vertical_accel: 2.0
  hover_thrust_estimation: true
  hover_thrust_err_init: 0.5
  hover_thrust_noise: 0.0072
  hover_accel_noise: 1.0
  hover_accel_gate: 3.0
  hover_thrust_range:
  - 0.3
  - 3.0
  min_thrust_to_weight: 1.1
reward:
  name: recommended
  sigma_h: 1.1
  theta_safe: 0.08
  sigma_theta: 0.012
  sigma_td_theta: 0.06
  sigma_td_hdot: 0.45
  w_prog: 10.0
  w_td: 1000.0
  w_a: 0.1
  w_time: 0.5
curriculum:
  name: none
  start_scale: 1.0
  ramp_fraction: 0.0
ppo:
  name: cpu
  num_envs: 1024
  num_steps_per_env: 32
  max_iterations: 200
  actor_hidden_dims:
  - 128
  - 64
  critic_hidden_dims:
  - 256
  - 128
  rnn_hidden_dim: 64
  rnn_num_layers: 1
  activation: elu
  init_noise_std: 1.5
  obs_normalization: true
  learning_rate: 0.001
  schedule: adaptive
  desired_kl: 0.01
  num_learning_epochs: 5
  num_mini_batches: 4
  gamma: 0.999
  lam: 0.97
  clip_param: 0.2
  entropy_coef: 0.008
  value_loss_coef: 1.0
  use_clipped_value_loss: true
  max_grad_norm: 1.0
  save_interval: 25
  validation_interval: 20
  validation_episodes: 256
  validation_waves:
  - 30deg
  - 40deg
  - 60deg
  select_checkpoint: bounds
  select_episodes: 1024
  torch_threads: 1
  mixed_precision: false
  torch_compile_mode: null
env:
  episode_length_s: 30.0
  init_height_min: 0.3
  init_height_max: 2.0
  init_speed_max: 0.1
  action_clip: 0.45
  command_rate_max: 0.2
  delay_steps_max: 3
  mass_range: 0.3
  damping_min: 3.0
  damping_max: 12.0
  gear_half_span_min: 0.02
  gear_half_span_max: 0.12
  reward_times_dt: true
  obs_noise_height: 0.02
  obs_noise_attitude: 0.01
eval:
  name: default
  seeds: 100
  strategies:
  - wavelander
  - constant
  vehicles: null
  waves: null
  policy: null
  success_threshold: 0.1
  time_limit_s: 30.0
  physics_dt: 0.002
  init_height_min: 1.0
  init_height_max: 1.5
  init_offset_min: 0.1
  init_offset_max: 0.3
  align_radius_m: 0.05
  align_speed_mps: 0.1
  align_hold_s: 0.2
  pad_half_size_m: 0.5
  pad_thickness_m: 0.05
  retreat_height_m: 0.5
  retreat_speed_mps: 0.05
  obs_noise: false
  batch_size: 0
  compact_fraction: 0.5
  threads: 0
  traces: 0
  constant:
    descent_speed: 0.3
  wait_calm:
    descent_speed: 0.45
    tilt_max: 0.06
    tilt_rate_max: 0.3
    hold_height: 0.15
    climb_height: 0.05
    climb_speed: 0.2
  predictive:
    approach_height: 0.25
    approach_speed: 0.3
    final_speed: 0.45
    history_s: 12.0
    min_history_s: 5.0
    ar_order: 30
    decimate: 5
    horizon_s: 2.0
    calm_tilt: 0.06
    min_window_s: 0.3
    replan_s: 0.2
    response_tau_s: 0.2
  oracle:
    horizon_s: 30.0
    slack_s: 0.1
    tie_tol: 0.005
    replan_s: 0.5
    dive_speed: 0.4
    track_gain: 2.0
    response_tau_s: 0.2
  disturbance:
    name: none
    obs_latency_s: 0.0
    obs_noise_height: 0.0
    obs_noise_attitude: 0.0
    dropout_prob: 0.0
    gust_accel: 0.0
    gust_duration_s: 1.5
    gust_start_min_s: 2.0
    gust_start_max_s: 8.0
    mass_scale: 1.0
tracking:
  uri: null
  experiment: wavelander
  enabled: true
ablation:
  seeds: 20
  train_seeds: 1
  vehicles:
  - cf2
  waves: null
  launcher: basic
  n_jobs: 2
  max_cells: 16
  cell: null
  sweep_dir: null
  parent_run_id: null
deploy:
  connect: udpin:127.0.0.1:14540
  baud: 921600
  policy: null
  backend: torchscript
  autopilot: auto
  arm: false
  failsafe: climb
  climb_speed_mps: 0.3
  failsafe_climb_s: 3.0
  link_timeout_s: 1.5
  state_timeout_s: 0.25
  tag_timeout_s: 0.25
  filter_alpha: 0.6
  tag_period_s: 0.03333333333333333
  warmup_measurements: 3
  gear_offset_m: null
  camera_position_m:
  - 0.0
  - 0.0
  - -0.01
  camera_rotation:
  - 0.0
  - -1.0
  - 0.0
  - -1.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - -1.0
  camera: null
  camera_size:
  - 640
  - 480
  camera_intrinsics: null
  tags:
  - id: 0
    size_m: 0.2
    x_m: 0.0
    y_m: -0.25
  - id: 1
    size_m: 0.05
    x_m: 0.0
    y_m: 0.0
  heartbeat_timeout_s: 5.0
  command_timeout_s: 3.0
  command_attempts: 3
  max_duration_s: 120.0
  sim:
    connect: udpout:127.0.0.1:14540
    autopilot: ardupilot
    position_rate_hz: 50.0
    attitude_rate_hz: 50.0
    tag_rate_hz: 30.0
    latency_s: 0.0
    loss: 0.0
    setpoint_timeout_s: 0.5
    perception: state
    tag_noise_m: 0.0
    tag_noise_rad: 0.0
    tag_dropout_after_s: null
    link_dropout_after_s: null
    refuse_mode: false
    refuse_arm: false
    start_armed: true
    init_height_m: 1.2
    init_offset_m:
    - 0.15
    - -0.1
    duration_s: 60.0
    wave_seed: 0
    with_node: false
    origin:
    - 47.397742
    - 8.545594
    - 488.0
  render:
    episodes: 1
    perception: state
    fps: 25
    width: 320
    height: 240
  perception_seeds: 10
export:
  source: null
waves:
  seeds: 20
  duration_s: 30.0
