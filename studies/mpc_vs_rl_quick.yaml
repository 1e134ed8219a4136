# CI size of studies/mpc_vs_rl.yaml: the same controllers' model-based half, keys, levels and sweeps, shrunk
# (no trained models exist in CI; tests/test_mpc_vs_rl_study.py adds a tiny policy trained in the test).
#   python -m agents.study studies/mpc_vs_rl_quick.yaml --out runs/study_mpc_vs_rl_quick --workers 2
#   python -m agents.study report runs/study_mpc_vs_rl_quick
# Shrunk: 2 tasks (the sweeps' StationKeeping and PathFollowing), 2 levels, 2 sweep values each, 2 episodes of
# 60 steps (12 s), NMPC horizon 10. Numbers from it say nothing; it checks that the study runs and reports.
name: mpc_vs_rl_quick
description: CI-sized structure check of the MPC-vs-RL study (numbers are not meaningful).
episodes: 2
seed: 0
batch_episodes: 2                 # as the full study batches its policies' episodes
max_episode_steps: 60
controllers:
  - {name: nmpc, type: mpc, options: {horizon: 10}}
  - {name: nmpc-offset-free-4dof, type: mpc, options: {horizon: 10, offset_free: true,
                                                disturbance_axes: [surge, sway, heave, yaw]}}
  - {name: nmpc-oracle, type: mpc, options: {horizon: 10, oracle: true}}
  - {name: los-pid, type: pid}
envs:
  - auv_env/PathFollowing-v1
  - auv_env/StationKeeping-v2
scenarios:
  - nominal
  - moderate
sweeps:
  - name: current-speed
    stressor: current.mean_speed
    values: [0.0, 0.6]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k
    stressor: mismatch
    values: [1.0, 2.0]
  - name: unknown-load
    stressor: loads
    values: [0.0, 0.2]
  - name: navigation-noise
    stressor: navigation
    values: [perfect, hard]
compare:
  - [nmpc-offset-free-4dof, nmpc]
  - [nmpc, los-pid]
oracle: nmpc-oracle
