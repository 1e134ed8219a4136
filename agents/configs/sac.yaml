# SAC hyperparameters keyed by environment id, with a default entry.
default:
  n_timesteps: 200000
  n_envs: 1
  policy: MlpPolicy
  learning_rate: 3.0e-4
  buffer_size: 300000
  batch_size: 256
  learning_starts: 2000
  gamma: 0.99
  tau: 0.005
  train_freq: 1
  gradient_steps: 1
  normalize: false
  policy_kwargs: {net_arch: [128, 128]}
  eval_freq: 10000
  eval_episodes: 20
  env_kwargs: {perturbation: 0.2}
auv_env/Waypoint-v1: {}
auv_env/DepthHeading-v3: {gamma: 0.98}
auv_env/PathFollowing-v1: {}
auv_env/StationKeeping-v2: {gamma: 0.98}
