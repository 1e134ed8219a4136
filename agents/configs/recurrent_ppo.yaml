# Recurrent PPO (sb3-contrib RecurrentPPO, LSTM policy) keyed by environment id, with a default entry.
# For scenarios where the current observation is not enough: action delays, unknown constant loads, noisy
# navigation. Same keys as ppo.yaml (n_steps is the sequence length per env and rollout); frame_stack: K is the
# memoryless alternative (VecFrameStack) and works with every algorithm.
default:
  n_timesteps: 1000000
  n_envs: 16
  policy: MlpLstmPolicy
  n_steps: 128
  batch_size: 512
  n_epochs: 10
  learning_rate: 3.0e-4
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  normalize: true
  policy_kwargs: {net_arch: [64, 64], lstm_hidden_size: 64, n_lstm_layers: 1, log_std_init: -0.5}
  eval_freq: 20000
  eval_episodes: 20
  env_kwargs: {perturbation: 0.2}
auv_env/Waypoint-v1: {}
auv_env/PathFollowing-v1: {}
auv_env/DepthHeading-v3:
  gamma: 0.98
auv_env/StationKeeping-v2:
  gamma: 0.98
