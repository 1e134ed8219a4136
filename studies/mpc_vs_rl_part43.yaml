# Part 43 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing-v1 in Gauss-Markov currents of 0.9 and
# 1.0 m/s (speed limited to 1.0 m/s), from the nominal level, for part 40's recurrent PPO (sb3-contrib RecurrentPPO,
# LSTM) trained on the moderate level's distribution (5 training seeds, 600k steps): part 42's cells, where the
# model-based controllers and the memoryless, frame-stacked and SAC policies ran; 5 policies x 2 cells x 100
# episodes = 1,000 episodes. Episode i of every cell uses seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --variants ppo_memory --envs PathFollowing --timesteps 600000
#   python -m agents.study studies/mpc_vs_rl_part43.yaml --out studies/results/mpc_vs_rl_part43 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part43
name: mpc_vs_rl_part43
description: >-
  PathFollowing-v1 at 100 episodes per cell in Gauss-Markov currents of 0.9 and 1.0 m/s (speed limited to 1.0 m/s,
  about the vehicle's top speed), from the nominal level: recurrent PPO (LSTM) trained on the moderate level's
  distribution (5 training seeds, 600k steps), on part 42's episodes. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # ppo_memory: recurrent PPO (sb3-contrib, LSTM; agents/configs/recurrent_ppo.yaml) on the moderate distribution
  - {name: ppo-memory.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed0}
  - {name: ppo-memory.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed1}
  - {name: ppo-memory.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed2}
  - {name: ppo-memory.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed3}
  - {name: ppo-memory.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed4}
envs:
  - auv_env/PathFollowing-v1
scenarios: []
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.9, 1.0]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 1.0]}}
