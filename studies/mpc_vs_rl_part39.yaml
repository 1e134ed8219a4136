# Part 39 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): DepthHeading-v3, SAC with +/-20 % coefficient
# randomisation (the study's `sac` variant, the shipped agents/configs/sac.yaml; 5 training seeds, 60k steps) on every
# DepthHeading cell of the study - the four levels, unknown loads of 15 and 30 %, a 3-step actuation delay, coefficient
# mismatch k = 1.5, 2 and 3 and the `moderate`, `hard` and `extreme` navigation-noise presets, each sweep from the
# nominal level; 5 policies x 13 cells x 100 episodes = 6,500 episodes. SAC on `moderate` (part 20's runs) ran the
# same episodes in parts 20 and 34, PPO on `moderate` in parts 17 and 34, the model-based controllers in parts 14, 18
# and 34 (episode i of every cell uses seed i in all of them).
#
#   python studies/train_rl_variants.py --variants sac --envs DepthHeading --timesteps 60000
#   python -m agents.study studies/mpc_vs_rl_part39.yaml --out studies/results/mpc_vs_rl_part39 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part39
name: mpc_vs_rl_part39
description: >-
  DepthHeading-v3 at 100 episodes per cell: SAC with +/-20 % coefficient randomisation (5 training seeds, 60k steps)
  at every level, under unknown constant loads of 15 and 30 % of the thrust authority, a 3-step actuation delay,
  plant coefficient mismatch k = 1.5, 2 and 3 and the moderate, hard and extreme navigation-noise presets (the cells
  of parts 14, 20 and 34, on their episodes). Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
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
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.5, 2.0, 3.0]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [moderate, hard, extreme]
