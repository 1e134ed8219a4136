# Part 26 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2, PPO seeing its last 4 observations
# (frame stacking) against memoryless PPO, both trained on the moderate level's distribution (5 training seeds each,
# the memoryless ones part 25's), at every level, in a 0.6 m/s Gauss-Markov current, under unknown loads of 30 %
# (part 11's cells) and under the `extreme` navigation noise; 10 policies x 7 cells x 100 episodes = 7,000 episodes.
# The memoryless policies' `nominal` and navigation episodes repeat part 25's. The model-based controllers' rows on
# the same episodes are parts 11 and 19 (levels, current, loads) and 24 (navigation): episode i of every cell uses
# seed i in all of them.
#
#   python studies/train_rl_variants.py --variants ppo_moderate,ppo_stack --envs StationKeeping --timesteps 500000
#   python -m agents.study studies/mpc_vs_rl_part26.yaml --out studies/results/mpc_vs_rl_part26 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part26
name: mpc_vs_rl_part26
description: >-
  StationKeeping-v2 at 100 episodes per cell: frame-stacked PPO (last 4 observations) against memoryless PPO, both
  trained on the moderate level's distribution (5 training seeds each), at every level, in a 0.6 m/s Gauss-Markov
  current, under unknown constant loads of 30 % of the thrust authority and under the extreme navigation-noise
  preset. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults,
  # navigation noise, one-step delay)
  - {name: ppo-moderate.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed0}
  - {name: ppo-moderate.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed1}
  - {name: ppo-moderate.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed2}
  - {name: ppo-moderate.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed3}
  - {name: ppo-moderate.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed4}
  # ppo_stack: PPO on the moderate distribution seeing its last 4 observations (VecFrameStack: frame stacking, the memory without recurrence)
  - {name: ppo-stack.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed0}
  - {name: ppo-stack.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed1}
  - {name: ppo-stack.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed2}
  - {name: ppo-stack.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed3}
  - {name: ppo-stack.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed4}
envs:
  - auv_env/StationKeeping-v2
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.6]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.3]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [extreme]
compare:
  - [ppo-stack.StationKeeping.s0, ppo-moderate.StationKeeping.s0]
  - [ppo-stack.StationKeeping.s1, ppo-moderate.StationKeeping.s1]
  - [ppo-stack.StationKeeping.s2, ppo-moderate.StationKeeping.s2]
  - [ppo-stack.StationKeeping.s3, ppo-moderate.StationKeeping.s3]
  - [ppo-stack.StationKeeping.s4, ppo-moderate.StationKeeping.s4]
