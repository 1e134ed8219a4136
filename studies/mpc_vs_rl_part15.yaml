# Part 15 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): DepthHeading-v3, SAC with +/-20 % coefficient
# randomisation against PPO trained on the same distribution (5 training seeds each), on part 14's cells (the four
# levels, loads of 15 and 30 %, a 3-step delay) and episodes, 100 per cell; 10 controllers x 7 cells x 100 episodes =
# 7,000 episodes. The model-based controllers' rows on the same episodes are part 14's (episode i of every cell uses
# seed i in both parts); PPO's here are part 14's rows again (the same policies and chunks).
#
#   python studies/train_rl_variants.py --variants sac --envs DepthHeading --timesteps 100000
#   (ppo_rand: python studies/train_rl_variants.py --variants ppo_rand --envs DepthHeading --timesteps 400000)
#   python -m agents.study studies/mpc_vs_rl_part15.yaml --out studies/results/mpc_vs_rl_part15 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part15
name: mpc_vs_rl_part15
description: >-
  DepthHeading-v3 at 100 episodes per cell: SAC with +/-20 % coefficient randomisation against PPO trained on the
  same distribution (5 training seeds each), at every level, under unknown constant loads of 15 and 30 % and under a
  3-step actuation delay (part 14's cells; its model-based controllers ran on the same episodes). Episode i of every
  cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # ppo_rand: PPO with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped config)
  - {name: ppo-rand.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed0}
  - {name: ppo-rand.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed1}
  - {name: ppo-rand.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed2}
  - {name: ppo-rand.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed3}
  - {name: ppo-rand.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed4}
  # sac: SAC with +/-20 % coefficient randomisation (the shipped config)
  - {name: sac.DepthHeading.s0, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed0}
  - {name: sac.DepthHeading.s1, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed1}
  - {name: sac.DepthHeading.s2, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed2}
  - {name: sac.DepthHeading.s3, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed3}
  - {name: sac.DepthHeading.s4, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed4}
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
  - [sac.DepthHeading.s0, ppo-rand.DepthHeading.s0]
  - [sac.DepthHeading.s1, ppo-rand.DepthHeading.s1]
  - [sac.DepthHeading.s2, ppo-rand.DepthHeading.s2]
  - [sac.DepthHeading.s3, ppo-rand.DepthHeading.s3]
  - [sac.DepthHeading.s4, ppo-rand.DepthHeading.s4]
