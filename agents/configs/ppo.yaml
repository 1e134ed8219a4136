# PPO hyperparameters keyed by environment id, with a default entry (the RL Zoo's convention).
# Keys: SB3 PPO constructor arguments, plus n_timesteps, n_envs, normalize, env_kwargs, eval_freq, eval_episodes.
# Learning rates may be schedules: "lin_3e-4" decays linearly to 0.
default:
  n_timesteps: 300000
  n_envs: 16
  policy: MlpPolicy
  n_steps: 256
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
  policy_kwargs: {net_arch: [64, 64], log_std_init: -0.5}
  eval_freq: 20000
  eval_episodes: 20
  env_kwargs: {perturbation: 0.2}
# Waypoint: 64 native-vector envs x 64 steps (same 4096-step rollout, batch and epochs): 1.62x the steps/s of
# 16 x 256 when it was introduced, equal success at 98k steps (benchmarks/ppo_throughput.py; 95 % vs 100 % at 49k,
# 2 seeds). With the fused Adam and train()'s unchecked distributions the shipped config runs 1.57-1.64x `today`.
auv_env/Waypoint-v1:
  n_envs: 64
  n_steps: 64
# The longer tasks evaluate every 50k steps (20 episodes of 500-600 steps cost about as much as 20k training steps).
auv_env/PathFollowing-v1:
  n_timesteps: 1000000
  eval_freq: 50000
auv_env/DepthHeading-v3:
  n_timesteps: 1000000
  gamma: 0.98
  eval_freq: 50000
auv_env/StationKeeping-v2:
  n_timesteps: 1000000
  gamma: 0.98
  eval_freq: 50000
