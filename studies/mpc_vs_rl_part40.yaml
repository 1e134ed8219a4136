# Part 40 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing-v1, recurrent PPO (sb3-contrib RecurrentPPO,
# LSTM) trained on the moderate level's distribution (5 training seeds, 600k steps, the budget of its memoryless twin)
# on every PathFollowing cell of the study - the four levels, Gauss-Markov currents of 0.2, 0.4, 0.6 and 0.8 m/s,
# coefficient mismatch k = 2 and 3, unknown loads of 15 % and the `hard` and `extreme` navigation-noise presets, each
# sweep from the nominal level; 5 policies x 13 cells x 100 episodes = 6,500 episodes. Its twins, memoryless and
# frame-stacked PPO on `moderate`, ran the same episodes in parts 21, 30 and 37, the model-based controllers in parts
# 12, 16, 19, 22, 23 and 30 (episode i of every cell uses seed i in all of them).
#
#   python studies/train_rl_variants.py --variants ppo_memory --envs PathFollowing --timesteps 600000
#   python -m agents.study studies/mpc_vs_rl_part40.yaml --out studies/results/mpc_vs_rl_part40 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part40
name: mpc_vs_rl_part40
description: >-
  PathFollowing-v1 at 100 episodes per cell: recurrent PPO (LSTM) trained on the moderate level's distribution (5
  training seeds, 600k steps) at every level, in Gauss-Markov currents of 0.2, 0.4, 0.6 and 0.8 m/s, under plant
  coefficient mismatch k = 2 and 3, under unknown constant loads of 15 % of the thrust authority and under the hard
  and extreme navigation-noise presets (the cells of parts 12, 16, 21, 23, 30 and 37, on their episodes). Episode i
  of every cell uses seed i.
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
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.2, 0.4, 0.6, 0.8]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.15]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
