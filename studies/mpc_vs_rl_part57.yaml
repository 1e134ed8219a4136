# Part 57 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): SAC with +/-20 % coefficient randomisation on
# StationKeeping-v2, retrained (part 11's policies are lost), on every StationKeeping cell of the study's grid - the
# four levels, Gauss-Markov currents of 0.2-0.8 m/s, coefficient mismatch k = 1.25-3, unknown constant loads up to
# 5-30 % of each axis' authority and navigation noise `moderate`/`hard`/`extreme`, each from the nominal level -
# against SAC on the moderate level's distribution (parts 33, 41 and 55's policies, rerun here so that the two families pair
# within the part; their episodes repeat the earlier parts'). The model-based controllers and the PPO families ran
# every one of these cells in earlier parts with the same episode seeds; they are not rerun. 10 controllers x 19
# cells x 100 episodes = 19,000 episodes. Episode i of every cell uses seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --variants sac --envs StationKeeping --timesteps 80000
#   python studies/train_rl_variants.py --variants sac_moderate --envs StationKeeping --timesteps 100000
#   python -m agents.study studies/mpc_vs_rl_part57.yaml --out studies/results/mpc_vs_rl_part57 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part57
name: mpc_vs_rl_part57
description: >-
  StationKeeping-v2 at 100 episodes per cell: SAC with +/-20 % coefficient randomisation and SAC on the moderate
  level's distribution (5 training seeds each) at every level, in Gauss-Markov currents of 0.2-0.8 m/s, under
  coefficient mismatch k = 1.25-3, unknown constant loads of 5-30 % of the thrust authority and navigation noise
  moderate/hard/extreme, each from the nominal level. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # sac: SAC with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped SAC config)
  - {name: sac.StationKeeping.s0, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed0}
  - {name: sac.StationKeeping.s1, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed1}
  - {name: sac.StationKeeping.s2, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed2}
  - {name: sac.StationKeeping.s3, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed3}
  - {name: sac.StationKeeping.s4, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed4}
  # sac_moderate: SAC on the moderate level's distribution (the same as ppo_moderate's)
  - {name: sac-moderate.StationKeeping.s0, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed0}
  - {name: sac-moderate.StationKeeping.s1, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed1}
  - {name: sac-moderate.StationKeeping.s2, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed2}
  - {name: sac-moderate.StationKeeping.s3, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed3}
  - {name: sac-moderate.StationKeeping.s4, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed4}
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
    values: [1.25, 1.5, 2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.05, 0.1, 0.2, 0.3]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [moderate, hard, extreme]
compare:
  - [sac.StationKeeping.s0, sac-moderate.StationKeeping.s0]
  - [sac.StationKeeping.s1, sac-moderate.StationKeeping.s1]
  - [sac.StationKeeping.s2, sac-moderate.StationKeeping.s2]
  - [sac.StationKeeping.s3, sac-moderate.StationKeeping.s3]
  - [sac.StationKeeping.s4, sac-moderate.StationKeeping.s4]
