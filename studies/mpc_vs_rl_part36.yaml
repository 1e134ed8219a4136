# Part 36 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): Waypoint-v1's one-stressor sweeps at the full study's 100
# episodes per cell for part 10's two SAC variants, retrained with its budgets: SAC with +-20 % coefficient
# randomisation (5 training seeds, 50k steps) and SAC on the moderate level's distribution (5 seeds, 80k steps), in
# part 31's cells: Gauss-Markov currents of 0.2 and 0.4 m/s, coefficient mismatch k = 2 and 3, unknown loads up to
# 15 % and the `hard` and `extreme` navigation-noise presets, each from the nominal level; and the nominal level
# itself, which checks the retrained policies against part 10's episodes. 10 policies x 8 cells x 100 episodes = 8,000
# episodes. The model-based controllers and PPO ran the same episodes in parts 10, 31 and 35 (episode i of every cell
# uses seed i).
#
#   python studies/train_rl_variants.py --variants sac --envs Waypoint --timesteps 50000
#   python studies/train_rl_variants.py --variants sac_moderate --envs Waypoint --timesteps 80000
#   python -m agents.study studies/mpc_vs_rl_part36.yaml --out studies/results/mpc_vs_rl_part36 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part36
name: mpc_vs_rl_part36
description: >-
  Waypoint-v1 at 100 episodes per cell: SAC with +-20 % coefficient randomisation (5 training seeds, 50k steps) and
  SAC trained on the moderate level's distribution (5 training seeds, 80k steps) at the nominal level, in
  Gauss-Markov currents of 0.2 and 0.4 m/s, under plant coefficient mismatch k = 2 and 3, under unknown loads up to
  15 % of each axis' authority and under the hard and extreme navigation-noise presets, each from the nominal level.
  Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # sac: SAC with +/-20 % coefficient randomisation (the shipped config)
  - {name: sac.Waypoint.s0, path: ../runs/mpc_vs_rl/sac/Waypoint-v1/seed0}
  - {name: sac.Waypoint.s1, path: ../runs/mpc_vs_rl/sac/Waypoint-v1/seed1}
  - {name: sac.Waypoint.s2, path: ../runs/mpc_vs_rl/sac/Waypoint-v1/seed2}
  - {name: sac.Waypoint.s3, path: ../runs/mpc_vs_rl/sac/Waypoint-v1/seed3}
  - {name: sac.Waypoint.s4, path: ../runs/mpc_vs_rl/sac/Waypoint-v1/seed4}
  # sac_moderate: SAC on the moderate level's distribution (the same as ppo_moderate's)
  - {name: sac-moderate.Waypoint.s0, path: ../runs/mpc_vs_rl/sac_moderate/Waypoint-v1/seed0}
  - {name: sac-moderate.Waypoint.s1, path: ../runs/mpc_vs_rl/sac_moderate/Waypoint-v1/seed1}
  - {name: sac-moderate.Waypoint.s2, path: ../runs/mpc_vs_rl/sac_moderate/Waypoint-v1/seed2}
  - {name: sac-moderate.Waypoint.s3, path: ../runs/mpc_vs_rl/sac_moderate/Waypoint-v1/seed3}
  - {name: sac-moderate.Waypoint.s4, path: ../runs/mpc_vs_rl/sac_moderate/Waypoint-v1/seed4}
envs:
  - auv_env/Waypoint-v1
scenarios: [nominal]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.2, 0.4]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.15]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
compare:
  - [sac-moderate.Waypoint.s0, sac.Waypoint.s0]
  - [sac-moderate.Waypoint.s1, sac.Waypoint.s1]
  - [sac-moderate.Waypoint.s2, sac.Waypoint.s2]
  - [sac-moderate.Waypoint.s3, sac.Waypoint.s3]
  - [sac-moderate.Waypoint.s4, sac.Waypoint.s4]
