# Part 25 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2, PPO trained on the nominal plant,
# with +/-20 % coefficient randomisation and on the moderate level's distribution (5 training seeds each) on part
# 24's cells - a Gauss-Markov current of 0.2 and 0.4 m/s, coefficient mismatch k = 3, the `hard` and `extreme`
# navigation-noise presets - and the `nominal` level as every policy's baseline; 15 policies x 6 cells x 100
# episodes = 9,000 episodes. The model-based controllers' rows on the same episodes are parts 24 (the sweeps) and 11
# and 19 (`nominal`): episode i of every cell uses seed i in all of them. Part 11's policies were not kept; these
# are retrained with its commands in a later session on another machine. Unlike PathFollowing's and DepthHeading's
# (parts 17 and 21), they reproduce part 11's closely: their `nominal` episodes end as part 11's did, with returns
# within 2e-6 relative.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand --envs StationKeeping --timesteps 400000
#   python studies/train_rl_variants.py --variants ppo_moderate --envs StationKeeping --timesteps 500000
#   python -m agents.study studies/mpc_vs_rl_part25.yaml --out studies/results/mpc_vs_rl_part25 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part25
name: mpc_vs_rl_part25
description: >-
  StationKeeping-v2 at 100 episodes per cell: PPO trained on the nominal plant, with +/-20 % coefficient
  randomisation and on the moderate level's distribution (5 training seeds each), at the nominal level and, from it,
  in a Gauss-Markov current of 0.2 and 0.4 m/s, under plant coefficient mismatch k = 3 and under the hard and extreme
  navigation-noise presets. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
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
envs:
  - auv_env/StationKeeping-v2
scenarios: [nominal]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.2, 0.4]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [3.0]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
compare:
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
