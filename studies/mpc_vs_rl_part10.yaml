# Part 10 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): Waypoint-v1 at the full study's 100 episodes per cell -
# the four levels, the strongest current and the largest unknown load of part 6 -, with every RL variant but the
# recurrent one: PPO trained on the nominal plant, with +/-20 % coefficient randomisation and on the moderate level's
# distribution, SAC with +/-20 % randomisation and SAC on the moderate level (5 training seeds each); 29 controllers x
# 6 cells x 100 episodes = 17,400 episodes.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand,ppo_moderate --envs Waypoint \
#       --timesteps 300000                                  # ~1.5 min per run on one core
#   python studies/train_rl_variants.py --variants sac --envs Waypoint --timesteps 50000          # ~9 min per run
#   python studies/train_rl_variants.py --variants sac_moderate --envs Waypoint --timesteps 80000  # ~14 min per run
#   python -m agents.study studies/mpc_vs_rl_part10.yaml --out studies/results/mpc_vs_rl_part10 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part10
name: mpc_vs_rl_part10
description: >-
  Waypoint-v1 at 100 episodes per cell: NMPC (nominal model, offset-free, oracle with the true plant), LOS/PID, PPO
  trained on the nominal plant, with +/-20 % coefficient randomisation and on the moderate level's distribution, SAC
  with +/-20 % randomisation and on the moderate level (5 training seeds each), at every level, in a 0.6 m/s current
  and under unknown loads of 30 % of each axis' authority. Episode i of every cell uses seed i.
episodes: 100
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
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults,
  # navigation noise, one-step delay)
  - {name: ppo-moderate.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed0}
  - {name: ppo-moderate.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed1}
  - {name: ppo-moderate.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed2}
  - {name: ppo-moderate.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed3}
  - {name: ppo-moderate.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed4}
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
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.6]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.3]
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
  - [sac.Waypoint.s0, ppo-rand.Waypoint.s0]
  - [sac.Waypoint.s1, ppo-rand.Waypoint.s1]
  - [sac.Waypoint.s2, ppo-rand.Waypoint.s2]
  - [sac.Waypoint.s3, ppo-rand.Waypoint.s3]
  - [sac.Waypoint.s4, ppo-rand.Waypoint.s4]
  - [sac-moderate.Waypoint.s0, ppo-moderate.Waypoint.s0]
  - [sac-moderate.Waypoint.s1, ppo-moderate.Waypoint.s1]
  - [sac-moderate.Waypoint.s2, ppo-moderate.Waypoint.s2]
  - [sac-moderate.Waypoint.s3, ppo-moderate.Waypoint.s3]
  - [sac-moderate.Waypoint.s4, ppo-moderate.Waypoint.s4]
  # same training seed: SAC on the moderate level vs SAC with +/-20 % coefficients; the budgets differ (80k vs
  # 50k steps, each past its first evaluation at >= 90 %): two trained controllers, not the distributions alone
  - [sac-moderate.Waypoint.s0, sac.Waypoint.s0]
  - [sac-moderate.Waypoint.s1, sac.Waypoint.s1]
  - [sac-moderate.Waypoint.s2, sac.Waypoint.s2]
  - [sac-moderate.Waypoint.s3, sac.Waypoint.s3]
  - [sac-moderate.Waypoint.s4, sac.Waypoint.s4]
oracle: nmpc-oracle
