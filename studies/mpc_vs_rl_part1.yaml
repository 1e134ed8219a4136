# Part 1 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping, the task RL failed before v2.
# The same controllers, levels and seeds as the full study, restricted to StationKeeping-v2, with the two PPO
# variants trained so far (5 training seeds each) and the current-speed sweep; 20 episodes per cell.
#
#   python studies/train_rl_variants.py --variants ppo_nominal --envs StationKeeping --timesteps 400000
#   python studies/train_rl_variants.py --variants ppo_moderate --envs StationKeeping --timesteps 500000
#   python -m agents.study studies/mpc_vs_rl_part1.yaml --out studies/results/mpc_vs_rl_part1 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part1
name: mpc_vs_rl_part1
description: >-
  StationKeeping-v2: NMPC (nominal model, offset-free, oracle with the true plant), LOS/PID, PPO trained on the
  nominal plant and PPO trained on the moderate level's distribution (5 training seeds each), at every level and
  over the current speed. Episode i of every cell uses seed i.
episodes: 20
seed: 0
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free, type: mpc, options: {offset_free: true}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
  - {name: ppo-nominal.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed0}
  - {name: ppo-nominal.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed1}
  - {name: ppo-nominal.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed2}
  - {name: ppo-nominal.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed3}
  - {name: ppo-nominal.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed4}
  - {name: ppo-moderate.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed0}
  - {name: ppo-moderate.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed1}
  - {name: ppo-moderate.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed2}
  - {name: ppo-moderate.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed3}
  - {name: ppo-moderate.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed4}
envs:
  - auv_env/StationKeeping-v2
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.0, 0.2, 0.4, 0.6]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
compare:
  - [nmpc-offset-free, nmpc]
  - [nmpc, los-pid]
  - [ppo-moderate.StationKeeping.s0, ppo-nominal.StationKeeping.s0]
  - [ppo-moderate.StationKeeping.s1, ppo-nominal.StationKeeping.s1]
  - [ppo-moderate.StationKeeping.s2, ppo-nominal.StationKeeping.s2]
  - [ppo-moderate.StationKeeping.s3, ppo-nominal.StationKeeping.s3]
  - [ppo-moderate.StationKeeping.s4, ppo-nominal.StationKeeping.s4]
  - [ppo-nominal.StationKeeping.s0, nmpc]
  - [ppo-nominal.StationKeeping.s1, nmpc]
  - [ppo-nominal.StationKeeping.s2, nmpc]
  - [ppo-nominal.StationKeeping.s3, nmpc]
  - [ppo-nominal.StationKeeping.s4, nmpc]
