# Part 60 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml), a follow-up outside its grid: SAC on PathFollowing-v1
# trained on a two-stage curriculum - +/-20 % coefficient randomisation (the `sac` variant's distribution) for the
# first 50k steps, then the moderate level's distribution (the `sac_moderate` variant's) to 300k, evaluated on
# `moderate` throughout - x 5 training seeds, on the 21 PathFollowing cells of parts 58 and 59: the four levels,
# Gauss-Markov currents of 0-0.8 m/s, coefficient mismatch k = 1.25-3, unknown constant loads of 5-30 % of each axis'
# authority (and 15 %) and navigation noise `moderate`/`hard`/`extreme`, each from the nominal level. Why: SAC
# trained on `moderate` from the start reaches 90 % in training on 3 of 5 seeds within 300k steps (part 32), while
# SAC trained only on +/-20 % coefficients keeps 94 % at `moderate` (part 58). The other families ran every one of
# these cells in parts 58 and earlier with the same episode seeds; they are compared across parts
# (studies/compare_parts.py). 5 controllers x 21 cells x 100 episodes = 10,500 episodes. Episode i of every cell
# uses seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --variants sac_curriculum --envs PathFollowing --jobs 5
#   python -m agents.study studies/mpc_vs_rl_part60.yaml --out studies/results/mpc_vs_rl_part60 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part60
name: mpc_vs_rl_part60
description: >-
  PathFollowing-v1 at 100 episodes per cell: SAC trained on a curriculum (+/-20 % coefficient randomisation for 50k
  steps, then the moderate level's distribution to 300k; 5 training seeds) at every level, in Gauss-Markov currents
  of 0-0.8 m/s, under coefficient mismatch k = 1.25-3, unknown constant loads of 5-30 % of the thrust authority
  (and 15 %) and navigation noise moderate/hard/extreme, each from the nominal level. Episode i of every cell uses
  seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # sac_curriculum: SAC on a two-stage curriculum: +/-20 % coefficient randomisation for the first 50k steps, then
  # the moderate level's distribution (evaluated on moderate throughout)
  - {name: sac-curriculum.PathFollowing.s0, path: ../runs/mpc_vs_rl/sac_curriculum/PathFollowing-v1/seed0}
  - {name: sac-curriculum.PathFollowing.s1, path: ../runs/mpc_vs_rl/sac_curriculum/PathFollowing-v1/seed1}
  - {name: sac-curriculum.PathFollowing.s2, path: ../runs/mpc_vs_rl/sac_curriculum/PathFollowing-v1/seed2}
  - {name: sac-curriculum.PathFollowing.s3, path: ../runs/mpc_vs_rl/sac_curriculum/PathFollowing-v1/seed3}
  - {name: sac-curriculum.PathFollowing.s4, path: ../runs/mpc_vs_rl/sac_curriculum/PathFollowing-v1/seed4}
envs:
  - auv_env/PathFollowing-v1
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.0, 0.2, 0.4, 0.6, 0.8]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.25, 1.5, 2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.05, 0.1, 0.15, 0.2, 0.3]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [moderate, hard, extreme]
