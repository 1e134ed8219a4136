# Part 48 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2, recurrent PPO (sb3-contrib RecurrentPPO,
# LSTM) trained on the moderate level's distribution (5 training seeds, 500k steps, the budget of its memoryless and
# frame-stacked twins) on every StationKeeping cell of the study up to 0.8 m/s - the four levels, Gauss-Markov currents
# of 0.2, 0.4, 0.6 and 0.8 m/s, coefficient mismatch k = 2 and 3, unknown loads of 15 and 30 % and the `hard` and
# `extreme` navigation-noise presets, each sweep from the nominal level; 5 policies x 14 cells x 100 episodes = 7,000
# episodes (part 49: 0.9 and 1.0 m/s). Part 4 ran three seeds of this variant at 20 episodes. Its twins, memoryless
# PPO on `moderate`, ran the same episodes in parts 25, 26 and 28, frame-stacked PPO in parts 26 and 44, the model-based
# controllers in parts 11, 19, 24 and 28 and SAC in part 33 (episode i of every cell uses seed i in all of them).
#
#   python studies/train_rl_variants.py --variants ppo_memory --envs StationKeeping --timesteps 500000
#   python -m agents.study studies/mpc_vs_rl_part48.yaml --out studies/results/mpc_vs_rl_part48 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part48
name: mpc_vs_rl_part48
description: >-
  StationKeeping-v2 at 100 episodes per cell: recurrent PPO (LSTM) trained on the moderate level's distribution (5
  training seeds) at every level, in Gauss-Markov currents of 0.2, 0.4, 0.6 and 0.8 m/s, under plant coefficient
  mismatch k = 2 and 3, under unknown loads of 15 and 30 % of the thrust authority and under the hard and extreme
  navigation-noise presets, each sweep from the nominal level. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # ppo_memory: recurrent PPO (sb3-contrib, LSTM; agents/configs/recurrent_ppo.yaml) on the moderate distribution
  - {name: ppo-memory.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed0}
  - {name: ppo-memory.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed1}
  - {name: ppo-memory.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed2}
  - {name: ppo-memory.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed3}
  - {name: ppo-memory.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed4}
envs:
  - auv_env/StationKeeping-v2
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
    values: [0.15, 0.3]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
