# Part 20 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): DepthHeading-v3, SAC trained on the moderate level's
# distribution against PPO trained on the same distribution (5 training seeds each), on part 14's cells (the four
# levels, loads of 15 and 30 %, a 3-step actuation delay) and episodes, 100 per cell; 10 controllers x 7 cells x 100
# episodes = 7,000 episodes. The model-based controllers' rows on the same episodes are parts 14 and 18 (episode i
# of every cell uses seed i in all of them); the PPO policies are part 17's (the same run folders and chunks).
#
#   python studies/train_rl_variants.py --variants sac_moderate --envs DepthHeading --timesteps 100000
#   (ppo_moderate: python studies/train_rl_variants.py --variants ppo_moderate --envs DepthHeading --timesteps 400000)
#   python -m agents.study studies/mpc_vs_rl_part20.yaml --out studies/results/mpc_vs_rl_part20 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part20
name: mpc_vs_rl_part20
description: >-
  DepthHeading-v3 at 100 episodes per cell: SAC on the moderate level's distribution against PPO trained on the
  same distribution (5 training seeds each), at every level, under unknown constant loads of 15 and 30 % and under a
  3-step actuation delay (part 14's cells; its model-based controllers ran on the same episodes). Episode i of every
  cell uses seed i.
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
  # sac_moderate: SAC on the moderate level's distribution (the same as ppo_moderate's)
  - {name: sac-moderate.DepthHeading.s0, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed0}
  - {name: sac-moderate.DepthHeading.s1, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed1}
  - {name: sac-moderate.DepthHeading.s2, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed2}
  - {name: sac-moderate.DepthHeading.s3, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed3}
  - {name: sac-moderate.DepthHeading.s4, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed4}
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
  - [sac-moderate.DepthHeading.s0, ppo-moderate.DepthHeading.s0]
  - [sac-moderate.DepthHeading.s1, ppo-moderate.DepthHeading.s1]
  - [sac-moderate.DepthHeading.s2, ppo-moderate.DepthHeading.s2]
  - [sac-moderate.DepthHeading.s3, ppo-moderate.DepthHeading.s3]
  - [sac-moderate.DepthHeading.s4, ppo-moderate.DepthHeading.s4]
