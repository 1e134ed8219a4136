# Part 16 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing-v1 at 100 episodes per cell on the
# one-stressor sweeps from `nominal` that part 12 did not repeat - a 0.2 m/s current, coefficient mismatch k = 2 and 3
# (where part 5, at 20 episodes, found the one place +/-20 % randomisation helped), unknown loads of 15 and 30 % -,
# with part 12's controllers and policies; 19 controllers x 5 cells x 100 episodes = 9,500 episodes. Its `nominal`
# level and the 0.4 / 0.6 m/s currents are part 12's cells, on the same episode seeds.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand,ppo_moderate --envs PathFollowing \
#       --timesteps 600000                                  # part 12's policies
#   python -m agents.study studies/mpc_vs_rl_part16.yaml --out studies/results/mpc_vs_rl_part16 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part16
name: mpc_vs_rl_part16
description: >-
  PathFollowing-v1 at 100 episodes per cell, the one-stressor sweeps part 12 left at 20 episodes (part 5): a
  Gauss-Markov current of 0.2 m/s, plant coefficient mismatch k = 2 and 3, unknown constant loads of 15 and 30 %, each
  from the nominal level; NMPC (nominal model, offset-free, oracle with the true plant), LOS/PID and part 12's PPO
  policies (nominal, +/-20 % coefficient randomisation, moderate level; 5 training seeds each). Episode i of every
  cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free, type: mpc, options: {offset_free: true}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
  # ppo_nominal: PPO on the nominal plant (no coefficient randomisation; the default OU sway disturbance)
  - {name: ppo-nominal.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed0}
  - {name: ppo-nominal.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed1}
  - {name: ppo-nominal.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed2}
  - {name: ppo-nominal.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed3}
  - {name: ppo-nominal.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed4}
  # ppo_rand: PPO with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped config)
  - {name: ppo-rand.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed0}
  - {name: ppo-rand.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed1}
  - {name: ppo-rand.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed2}
  - {name: ppo-rand.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed3}
  - {name: ppo-rand.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed4}
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults,
  # navigation noise, one-step delay)
  - {name: ppo-moderate.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed0}
  - {name: ppo-moderate.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed1}
  - {name: ppo-moderate.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed2}
  - {name: ppo-moderate.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed3}
  - {name: ppo-moderate.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed4}
envs:
  - auv_env/PathFollowing-v1
scenarios: []
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.2]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.15, 0.3]
compare:
  - [nmpc-offset-free, nmpc]
  - [nmpc, los-pid]
  - [ppo-rand.PathFollowing.s0, ppo-nominal.PathFollowing.s0]
  - [ppo-rand.PathFollowing.s1, ppo-nominal.PathFollowing.s1]
  - [ppo-rand.PathFollowing.s2, ppo-nominal.PathFollowing.s2]
  - [ppo-rand.PathFollowing.s3, ppo-nominal.PathFollowing.s3]
  - [ppo-rand.PathFollowing.s4, ppo-nominal.PathFollowing.s4]
  - [ppo-moderate.PathFollowing.s0, ppo-nominal.PathFollowing.s0]
  - [ppo-moderate.PathFollowing.s1, ppo-nominal.PathFollowing.s1]
  - [ppo-moderate.PathFollowing.s2, ppo-nominal.PathFollowing.s2]
  - [ppo-moderate.PathFollowing.s3, ppo-nominal.PathFollowing.s3]
  - [ppo-moderate.PathFollowing.s4, ppo-nominal.PathFollowing.s4]
  # learned against model-based: the nominal-model NMPC and LOS/PID as the anchors
  - [ppo-nominal.PathFollowing.s0, nmpc]
  - [ppo-nominal.PathFollowing.s1, nmpc]
  - [ppo-nominal.PathFollowing.s2, nmpc]
  - [ppo-nominal.PathFollowing.s3, nmpc]
  - [ppo-nominal.PathFollowing.s4, nmpc]
  - [ppo-rand.PathFollowing.s0, nmpc]
  - [ppo-rand.PathFollowing.s1, nmpc]
  - [ppo-rand.PathFollowing.s2, nmpc]
  - [ppo-rand.PathFollowing.s3, nmpc]
  - [ppo-rand.PathFollowing.s4, nmpc]
  - [ppo-moderate.PathFollowing.s0, nmpc]
  - [ppo-moderate.PathFollowing.s1, nmpc]
  - [ppo-moderate.PathFollowing.s2, nmpc]
  - [ppo-moderate.PathFollowing.s3, nmpc]
  - [ppo-moderate.PathFollowing.s4, nmpc]
  - [ppo-moderate.PathFollowing.s0, los-pid]
  - [ppo-moderate.PathFollowing.s1, los-pid]
  - [ppo-moderate.PathFollowing.s2, los-pid]
  - [ppo-moderate.PathFollowing.s3, los-pid]
  - [ppo-moderate.PathFollowing.s4, los-pid]
oracle: nmpc-oracle
