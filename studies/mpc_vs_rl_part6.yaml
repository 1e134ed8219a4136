# Part 6 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): Waypoint-v1, the four levels and the four stressors
# (current speed, coefficient mismatch, unknown constant loads, navigation noise) each from the nominal level, with
# PPO trained on the nominal plant, with +/-20 % coefficient randomisation and on the moderate level's distribution
# (5 training seeds each); 20 episodes per cell.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand,ppo_moderate --envs Waypoint \
#       --timesteps 300000                                  # ~1.5 min per run on one core
#   python -m agents.study studies/mpc_vs_rl_part6.yaml --out studies/results/mpc_vs_rl_part6 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part6
name: mpc_vs_rl_part6
description: >-
  Waypoint-v1: NMPC (nominal model, offset-free, oracle with the true plant), LOS/PID and PPO trained on the nominal
  plant, with +/-20 % coefficient randomisation and on the moderate level's distribution (5 training seeds each), at
  every level and over current speed, plant mismatch, unknown loads and navigation noise. Episode i of every cell
  uses seed i.
episodes: 20
seed: 0
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free, type: mpc, options: {offset_free: true}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
  # ppo_nominal: PPO on the nominal plant (no coefficient randomisation; the default OU sway disturbance)
  - {name: ppo-nominal.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed0}
  - {name: ppo-nominal.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed1}
  - {name: ppo-nominal.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed2}
  - {name: ppo-nominal.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed3}
  - {name: ppo-nominal.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed4}
  # ppo_rand: PPO with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped config)
  - {name: ppo-rand.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed0}
  - {name: ppo-rand.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed1}
  - {name: ppo-rand.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed2}
  - {name: ppo-rand.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed3}
  - {name: ppo-rand.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed4}
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults, navigation noise, one-step delay)
  - {name: ppo-moderate.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed0}
  - {name: ppo-moderate.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed1}
  - {name: ppo-moderate.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed2}
  - {name: ppo-moderate.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed3}
  - {name: ppo-moderate.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed4}
envs:
  - auv_env/Waypoint-v1
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.0, 0.2, 0.4, 0.6]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.0, 2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.0, 0.15, 0.3]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [perfect, hard, extreme]
compare:
  - [nmpc-offset-free, nmpc]
  - [nmpc, los-pid]
  - [ppo-rand.Waypoint.s0, ppo-nominal.Waypoint.s0]
  - [ppo-rand.Waypoint.s1, ppo-nominal.Waypoint.s1]
  - [ppo-rand.Waypoint.s2, ppo-nominal.Waypoint.s2]
  - [ppo-rand.Waypoint.s3, ppo-nominal.Waypoint.s3]
  - [ppo-rand.Waypoint.s4, ppo-nominal.Waypoint.s4]
  - [ppo-moderate.Waypoint.s0, ppo-nominal.Waypoint.s0]
  - [ppo-moderate.Waypoint.s1, ppo-nominal.Waypoint.s1]
  - [ppo-moderate.Waypoint.s2, ppo-nominal.Waypoint.s2]
  - [ppo-moderate.Waypoint.s3, ppo-nominal.Waypoint.s3]
  - [ppo-moderate.Waypoint.s4, ppo-nominal.Waypoint.s4]
  - [ppo-nominal.Waypoint.s0, nmpc]
  - [ppo-nominal.Waypoint.s1, nmpc]
  - [ppo-nominal.Waypoint.s2, nmpc]
  - [ppo-nominal.Waypoint.s3, nmpc]
  - [ppo-nominal.Waypoint.s4, nmpc]
