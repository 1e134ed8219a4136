# Part 11 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2 at the full study's 100 episodes per
# cell - the four levels, a 0.6 m/s current and unknown loads of 30 % -, with PPO trained on the nominal plant, with
# +/-20 % coefficient randomisation and on the moderate level's distribution, and SAC with +/-20 % randomisation (5
# training seeds each), plus SAC on the moderate level (two training seeds); 26 controllers x 6 cells x 100
# episodes = 15,600 episodes.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand --envs StationKeeping --timesteps 400000
#   python studies/train_rl_variants.py --variants ppo_moderate --envs StationKeeping --timesteps 500000
#   python studies/train_rl_variants.py --variants sac --envs StationKeeping --timesteps 80000
#   (new models: part 8's SAC runs in the same folders had 100k steps, seed 0 195k, and were not kept)
#   python studies/train_rl_variants.py --variants sac_moderate --envs StationKeeping --seeds 0,1 --timesteps 100000
#   python -m agents.study studies/mpc_vs_rl_part11.yaml --out studies/results/mpc_vs_rl_part11 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part11
name: mpc_vs_rl_part11
description: >-
  StationKeeping-v2 at 100 episodes per cell: NMPC (nominal model, offset-free, oracle with the true plant), LOS/PID,
  PPO trained on the nominal plant, with +/-20 % coefficient randomisation and on the moderate level's distribution,
  SAC with +/-20 % randomisation (5 training seeds each) and SAC on the moderate level (2 training seeds), at every
  level, in a 0.6 m/s current and under unknown loads of 30 % of each axis' authority. Episode i of every cell uses
  seed i.
episodes: 100
seed: 0
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free, type: mpc, options: {offset_free: true}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
  # ppo_nominal: PPO on the nominal plant (no coefficient randomisation; the default OU sway disturbance)
  - {name: ppo-nominal.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed0}
  - {name: ppo-nominal.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed1}
  - {name: ppo-nominal.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed2}
  - {name: ppo-nominal.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed3}
  - {name: ppo-nominal.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed4}
  # ppo_rand: PPO with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped config)
  - {name: ppo-rand.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_rand/StationKeeping-v2/seed0}
  - {name: ppo-rand.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_rand/StationKeeping-v2/seed1}
  - {name: ppo-rand.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_rand/StationKeeping-v2/seed2}
  - {name: ppo-rand.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_rand/StationKeeping-v2/seed3}
  - {name: ppo-rand.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_rand/StationKeeping-v2/seed4}
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults,
  # navigation noise, one-step delay)
  - {name: ppo-moderate.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed0}
  - {name: ppo-moderate.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed1}
  - {name: ppo-moderate.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed2}
  - {name: ppo-moderate.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed3}
  - {name: ppo-moderate.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed4}
  # sac: SAC with +/-20 % coefficient randomisation (the shipped config)
  - {name: sac.StationKeeping.s0, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed0}
  - {name: sac.StationKeeping.s1, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed1}
  - {name: sac.StationKeeping.s2, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed2}
  - {name: sac.StationKeeping.s3, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed3}
  - {name: sac.StationKeeping.s4, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed4}
  # sac_moderate: SAC on the moderate level's distribution (the same as ppo_moderate's)
  - {name: sac-moderate.StationKeeping.s0, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed0}
  - {name: sac-moderate.StationKeeping.s1, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed1}
envs:
  - auv_env/StationKeeping-v2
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
  - [ppo-rand.StationKeeping.s0, ppo-nominal.StationKeeping.s0]
  - [ppo-rand.StationKeeping.s1, ppo-nominal.StationKeeping.s1]
  - [ppo-rand.StationKeeping.s2, ppo-nominal.StationKeeping.s2]
  - [ppo-rand.StationKeeping.s3, ppo-nominal.StationKeeping.s3]
  - [ppo-rand.StationKeeping.s4, ppo-nominal.StationKeeping.s4]
  - [ppo-moderate.StationKeeping.s0, ppo-nominal.StationKeeping.s0]
  - [ppo-moderate.StationKeeping.s1, ppo-nominal.StationKeeping.s1]
  - [ppo-moderate.StationKeeping.s2, ppo-nominal.StationKeeping.s2]
  - [ppo-moderate.StationKeeping.s3, ppo-nominal.StationKeeping.s3]
  - [ppo-moderate.StationKeeping.s4, ppo-nominal.StationKeeping.s4]
  - [sac.StationKeeping.s0, ppo-rand.StationKeeping.s0]
  - [sac.StationKeeping.s1, ppo-rand.StationKeeping.s1]
  - [sac.StationKeeping.s2, ppo-rand.StationKeeping.s2]
  - [sac.StationKeeping.s3, ppo-rand.StationKeeping.s3]
  - [sac.StationKeeping.s4, ppo-rand.StationKeeping.s4]
  - [sac-moderate.StationKeeping.s0, ppo-moderate.StationKeeping.s0]
  - [sac-moderate.StationKeeping.s1, ppo-moderate.StationKeeping.s1]
  # learned against model-based: the nominal-model NMPC as the anchor
  - [ppo-moderate.StationKeeping.s0, nmpc]
  - [ppo-moderate.StationKeeping.s1, nmpc]
  - [ppo-moderate.StationKeeping.s2, nmpc]
  - [ppo-moderate.StationKeeping.s3, nmpc]
  - [ppo-moderate.StationKeeping.s4, nmpc]
  - [sac.StationKeeping.s0, nmpc]
  - [sac.StationKeeping.s1, nmpc]
  - [sac.StationKeeping.s2, nmpc]
  - [sac.StationKeeping.s3, nmpc]
  - [sac.StationKeeping.s4, nmpc]
  # same training seed: SAC on the moderate level vs SAC with +/-20 % coefficients; the budgets differ (100k vs
  # 80k steps, each past its first evaluation at >= 90 %): two trained controllers, not the distributions alone
  - [sac-moderate.StationKeeping.s0, sac.StationKeeping.s0]
  - [sac-moderate.StationKeeping.s1, sac.StationKeeping.s1]
oracle: nmpc-oracle
