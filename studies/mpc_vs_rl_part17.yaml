# Part 17 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): DepthHeading-v3, PPO with memory against memoryless
# PPO, all three trained on the moderate level's distribution (5 training seeds each): recurrent PPO (sb3-contrib
# LSTM) and PPO seeing its last 4 observations (frame stacking). Part 14's cells (the four levels, loads of 15 and
# 30 %, a 3-step actuation delay, the stressor a memoryless policy cannot see) and episodes, 100 per cell;
# 15 controllers x 7 cells x 100 episodes = 10,500 episodes. The model-based controllers' rows on the same episodes
# are part 14's (episode i of every cell uses seed i in both parts). The memoryless PPO policies here are retrained
# with part 14's command in a later session on another machine, which reproduces them only approximately (episode
# returns differ by a median 0.2 %; 3,491 of 3,500 episodes end the same way), so the pairs compare policies trained
# in the same session.
#
#   python studies/train_rl_variants.py --variants ppo_moderate,ppo_stack,ppo_memory --envs DepthHeading \
#       --timesteps 400000                   # PPO 4-7 min a run, recurrent PPO 15-32 min, on a busy core
#   python -m agents.study studies/mpc_vs_rl_part17.yaml --out studies/results/mpc_vs_rl_part17 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part17
name: mpc_vs_rl_part17
description: >-
  DepthHeading-v3 at 100 episodes per cell: recurrent PPO (LSTM) and frame-stacked PPO (last 4 observations)
  against memoryless PPO, all trained on the moderate level's distribution (5 training seeds each), at every level,
  under unknown constant loads of 15 and 30 % and under a 3-step actuation delay (part 14's cells; its model-based
  controllers ran on the same episodes). Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults, navigation noise, one-step delay)
  - {name: ppo-moderate.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed0}
  - {name: ppo-moderate.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed1}
  - {name: ppo-moderate.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed2}
  - {name: ppo-moderate.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed3}
  - {name: ppo-moderate.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed4}
  # ppo_memory: recurrent PPO (sb3-contrib, LSTM; agents/configs/recurrent_ppo.yaml) on the moderate distribution
  - {name: ppo-memory.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed0}
  - {name: ppo-memory.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed1}
  - {name: ppo-memory.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed2}
  - {name: ppo-memory.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed3}
  - {name: ppo-memory.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed4}
  # ppo_stack: PPO on the moderate distribution seeing its last 4 observations (VecFrameStack: frame stacking, the memory without recurrence)
  - {name: ppo-stack.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed0}
  - {name: ppo-stack.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed1}
  - {name: ppo-stack.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed2}
  - {name: ppo-stack.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed3}
  - {name: ppo-stack.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed4}
envs:
  - auv_env/DepthHeading-v3
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: loads             # unknown constant loads (surge, W - B, yaw), +/- this fraction of the thrust authority
    stressor: loads
    values: [0.15, 0.3]
  - name: delay             # actuation delay in control steps (the first k apply zero thrust)
    stressor: delay
    values: [3]
compare:
  - [ppo-memory.DepthHeading.s0, ppo-moderate.DepthHeading.s0]
  - [ppo-memory.DepthHeading.s1, ppo-moderate.DepthHeading.s1]
  - [ppo-memory.DepthHeading.s2, ppo-moderate.DepthHeading.s2]
  - [ppo-memory.DepthHeading.s3, ppo-moderate.DepthHeading.s3]
  - [ppo-memory.DepthHeading.s4, ppo-moderate.DepthHeading.s4]
  - [ppo-stack.DepthHeading.s0, ppo-moderate.DepthHeading.s0]
  - [ppo-stack.DepthHeading.s1, ppo-moderate.DepthHeading.s1]
  - [ppo-stack.DepthHeading.s2, ppo-moderate.DepthHeading.s2]
  - [ppo-stack.DepthHeading.s3, ppo-moderate.DepthHeading.s3]
  - [ppo-stack.DepthHeading.s4, ppo-moderate.DepthHeading.s4]
