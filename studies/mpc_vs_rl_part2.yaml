# Part 2 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing, the task with a path geometry where
# line-of-sight guidance is the classical answer. The same controllers, levels and seeds as the full study,
# restricted to PathFollowing-v1, with three PPO variants x 3 training seeds (nominal plant, +/-20 % coefficient
# randomisation, the moderate level's distribution), the current-speed and the mismatch sweeps; 20 episodes per
# cell.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand,ppo_moderate --envs PathFollowing \
#       --seeds 0-2 --timesteps 600000                      # ~5 min per run on one core
#   python -m agents.study studies/mpc_vs_rl_part2.yaml --out studies/results/mpc_vs_rl_part2 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part2
name: mpc_vs_rl_part2
description: >-
  PathFollowing-v1: NMPC (nominal model, offset-free, oracle with the true plant), LOS/PID, and PPO trained on the
  nominal plant, with +/-20 % coefficient randomisation and on the moderate level's distribution (3 training seeds
  each), at every level, over the current speed and over the plant mismatch. Episode i of every cell uses seed i.
episodes: 20
seed: 0
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free, type: mpc, options: {offset_free: true}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
  - {name: ppo-nominal.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed0}
  - {name: ppo-nominal.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed1}
  - {name: ppo-nominal.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed2}
  - {name: ppo-rand.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed0}
  - {name: ppo-rand.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed1}
  - {name: ppo-rand.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed2}
  - {name: ppo-moderate.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed0}
  - {name: ppo-moderate.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed1}
  - {name: ppo-moderate.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed2}
envs:
  - auv_env/PathFollowing-v1
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.0, 0.2, 0.4, 0.6]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.0, 1.5, 2.0, 3.0]
compare:
  - [nmpc-offset-free, nmpc]
  - [nmpc, los-pid]
  - [ppo-rand.PathFollowing.s0, ppo-nominal.PathFollowing.s0]
  - [ppo-rand.PathFollowing.s1, ppo-nominal.PathFollowing.s1]
  - [ppo-rand.PathFollowing.s2, ppo-nominal.PathFollowing.s2]
  - [ppo-moderate.PathFollowing.s0, ppo-nominal.PathFollowing.s0]
  - [ppo-moderate.PathFollowing.s1, ppo-nominal.PathFollowing.s1]
  - [ppo-moderate.PathFollowing.s2, ppo-nominal.PathFollowing.s2]
  - [ppo-nominal.PathFollowing.s0, nmpc]
  - [ppo-nominal.PathFollowing.s1, nmpc]
  - [ppo-nominal.PathFollowing.s2, nmpc]
