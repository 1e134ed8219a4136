# Part 33 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2, SAC trained on the moderate level's
# distribution (5 training seeds, 100k steps; part 11 had two seeds, since lost, retrained here) on every
# StationKeeping cell of the study at 100 episodes: the four levels, Gauss-Markov currents of 0.2-0.8 m/s, coefficient
# mismatch k = 2 and 3, unknown loads of 15 and 30 % and the `hard` and `extreme` navigation-noise presets, each
# sweep from the nominal level; 5 policies x 14 cells x 100 episodes = 7,000 episodes. Its twins, PPO on `moderate`,
# ran the same episodes in parts 25, 26 and 28, and the model-based controllers in parts 11, 19, 24 and 28 (episode
# i of every cell uses seed i in all of them).
#
#   python studies/train_rl_variants.py --variants sac_moderate --envs StationKeeping --timesteps 100000 --jobs 5
#   python -m agents.study studies/mpc_vs_rl_part33.yaml --out studies/results/mpc_vs_rl_part33 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part33
name: mpc_vs_rl_part33
description: >-
  StationKeeping-v2 at 100 episodes per cell: SAC trained on the moderate level's distribution (5 training seeds), at
  every level, in Gauss-Markov currents of 0.2, 0.4, 0.6 and 0.8 m/s, under plant coefficient mismatch k = 2 and 3,
  under unknown loads of 15 and 30 % and under the hard and extreme navigation-noise presets, each sweep from the
  nominal level. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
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
    values: [2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.15, 0.3]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
