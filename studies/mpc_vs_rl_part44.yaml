# Part 44 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2, part 26's frame-stacked PPO on the
# moderate level's distribution (5 training seeds, 500k steps) on the StationKeeping cells part 26 did not run - the
# Gauss-Markov currents of 0.2, 0.4 and 0.8 m/s, coefficient mismatch k = 2 and 3, unknown loads of 15 % and the
# `hard` navigation-noise preset, each from the nominal level -, so that it has every StationKeeping cell of the study
# (part 41: 0.9 and 1.0 m/s); 5 policies x 7 cells x 100 episodes = 3,500 episodes. Its twins, memoryless PPO on
# `moderate`, ran the same episodes in parts 25 and 28, the model-based controllers in parts 24 and 28 and SAC in
# part 33 (episode i of every cell uses seed i in all of them).
#
#   python studies/train_rl_variants.py --variants ppo_stack --envs StationKeeping --timesteps 500000
#   python -m agents.study studies/mpc_vs_rl_part44.yaml --out studies/results/mpc_vs_rl_part44 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part44
name: mpc_vs_rl_part44
description: >-
  StationKeeping-v2 at 100 episodes per cell: PPO seeing its last 4 observations (frame stacking), trained on the
  moderate level's distribution (5 training seeds), in Gauss-Markov currents of 0.2, 0.4 and 0.8 m/s, under plant
  coefficient mismatch k = 2 and 3, under unknown loads of 15 % of the thrust authority and under the hard
  navigation-noise preset, each from the nominal level. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # ppo_stack: PPO seeing its last 4 observations (frame stacking) on the moderate distribution
  - {name: ppo-stack.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed0}
  - {name: ppo-stack.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed1}
  - {name: ppo-stack.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed2}
  - {name: ppo-stack.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed3}
  - {name: ppo-stack.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed4}
envs:
  - auv_env/StationKeeping-v2
scenarios: []
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.2, 0.4, 0.8]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.15]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard]
