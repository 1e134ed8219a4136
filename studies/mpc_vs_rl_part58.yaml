# Part 58 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): SAC with +/-20 % coefficient randomisation on
# PathFollowing-v1, retrained with part 13's command (part 13's policies are lost), on every PathFollowing cell of the
# study's grid - the four levels, Gauss-Markov currents of 0.2-0.8 m/s, coefficient mismatch k = 1.25-3, unknown
# constant loads up to 5-30 % of each axis' authority (and parts 16-40's 15 %) and navigation noise
# `moderate`/`hard`/`extreme`, each from the nominal level - against SAC on the moderate level's distribution (the
# 300k-step policies of parts 32-52, rerun here so that the two families pair within the part; their episodes repeat
# the earlier parts'). Part 13's cells (the levels, 0.4 and 0.6 m/s) check that the retrained policies reproduce the
# lost ones. The model-based controllers and the PPO families ran every one of these cells in earlier parts with the
# same episode seeds; they are not rerun. 10 controllers x 20 cells x 100 episodes = 20,000 episodes. Episode i of
# every cell uses seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --variants sac --envs PathFollowing --timesteps 100000
#   python studies/train_rl_variants.py --variants sac_moderate --envs PathFollowing --timesteps 300000
#   python -m agents.study studies/mpc_vs_rl_part58.yaml --out studies/results/mpc_vs_rl_part58 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part58
name: mpc_vs_rl_part58
description: >-
  PathFollowing-v1 at 100 episodes per cell: SAC with +/-20 % coefficient randomisation and SAC on the moderate
  level's distribution (5 training seeds each) at every level, in Gauss-Markov currents of 0.2-0.8 m/s, under
  coefficient mismatch k = 1.25-3, unknown constant loads of 5-30 % of the thrust authority (and 15 %) and navigation noise
  moderate/hard/extreme, each from the nominal level. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # sac: SAC with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped SAC config)
  - {name: sac.PathFollowing.s0, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed0}
  - {name: sac.PathFollowing.s1, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed1}
  - {name: sac.PathFollowing.s2, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed2}
  - {name: sac.PathFollowing.s3, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed3}
  - {name: sac.PathFollowing.s4, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed4}
  # sac_moderate: SAC on the moderate level's distribution (the same as ppo_moderate's)
  - {name: sac-moderate.PathFollowing.s0, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed0}
  - {name: sac-moderate.PathFollowing.s1, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed1}
  - {name: sac-moderate.PathFollowing.s2, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed2}
  - {name: sac-moderate.PathFollowing.s3, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed3}
  - {name: sac-moderate.PathFollowing.s4, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed4}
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
    values: [1.25, 1.5, 2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.05, 0.1, 0.15, 0.2, 0.3]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [moderate, hard, extreme]
compare:
  - [sac.PathFollowing.s0, sac-moderate.PathFollowing.s0]
  - [sac.PathFollowing.s1, sac-moderate.PathFollowing.s1]
  - [sac.PathFollowing.s2, sac-moderate.PathFollowing.s2]
  - [sac.PathFollowing.s3, sac-moderate.PathFollowing.s3]
  - [sac.PathFollowing.s4, sac-moderate.PathFollowing.s4]
