# Part 27 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): Waypoint-v1, PPO seeing its last 4 observations (frame
# stacking) against memoryless PPO, both trained on the moderate level's distribution (5 training seeds each, 300k
# steps), on part 10's cells - the four levels, a 0.6 m/s current and unknown loads of 30 %, where memoryless PPO
# stopped short of the goal (a history could integrate the offset away) -; 10 policies x 6 cells x 100 episodes =
# 6,000 episodes. The model-based controllers' rows on the same episodes are parts 10 and 19: episode i of every cell
# uses seed i in all of them. Part 10's policies were not kept; the memoryless ones here are retrained with its
# command in a later session on another machine.
#
#   python studies/train_rl_variants.py --variants ppo_moderate,ppo_stack --envs Waypoint --timesteps 300000
#   python -m agents.study studies/mpc_vs_rl_part27.yaml --out studies/results/mpc_vs_rl_part27 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part27
name: mpc_vs_rl_part27
description: >-
  Waypoint-v1 at 100 episodes per cell: frame-stacked PPO (last 4 observations) against memoryless PPO, both trained
  on the moderate level's distribution (5 training seeds each), at every level, in a 0.6 m/s Gauss-Markov current
  and under unknown constant loads of 30 % of the thrust authority (part 10's cells). Episode i of every cell uses
  seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults,
  # navigation noise, one-step delay)
  - {name: ppo-moderate.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed0}
  - {name: ppo-moderate.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed1}
  - {name: ppo-moderate.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed2}
  - {name: ppo-moderate.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed3}
  - {name: ppo-moderate.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed4}
  # ppo_stack: PPO on the moderate distribution seeing its last 4 observations (VecFrameStack: frame stacking, the memory without recurrence)
  - {name: ppo-stack.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed0}
  - {name: ppo-stack.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed1}
  - {name: ppo-stack.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed2}
  - {name: ppo-stack.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed3}
  - {name: ppo-stack.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed4}
envs:
  - auv_env/Waypoint-v1
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.6]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.3]
compare:
  - [ppo-stack.Waypoint.s0, ppo-moderate.Waypoint.s0]
  - [ppo-stack.Waypoint.s1, ppo-moderate.Waypoint.s1]
  - [ppo-stack.Waypoint.s2, ppo-moderate.Waypoint.s2]
  - [ppo-stack.Waypoint.s3, ppo-moderate.Waypoint.s3]
  - [ppo-stack.Waypoint.s4, ppo-moderate.Waypoint.s4]
