# Part 21 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing-v1 at 100 episodes per cell, the learned
# policies - PPO trained on the nominal plant, with +/-20 % coefficient randomisation and on the moderate level's
# distribution, and PPO on `moderate` seeing its last 4 observations (frame stacking) - at every level, in a 0.6 m/s
# Gauss-Markov current and under the `hard` and `extreme` navigation-noise presets; 20 policies x 7 cells x 100
# episodes = 14,000 episodes. The model-based controllers' rows on the same episodes are parts 12 (levels, 0.6 m/s),
# 19 (the four-axis offset-free NMPC there) and 22 (navigation): episode i of every cell uses seed i in all of them.
# Part 12's policies were not kept; these are retrained with its command in a later session on another machine,
# which reproduces them only approximately (part 17), so pairs compare policies trained in the same session.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand,ppo_moderate,ppo_stack \
#       --envs PathFollowing --timesteps 600000
#   python -m agents.study studies/mpc_vs_rl_part21.yaml --out studies/results/mpc_vs_rl_part21 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part21
name: mpc_vs_rl_part21
description: >-
  PathFollowing-v1 at 100 episodes per cell: PPO trained on the nominal plant, with +/-20 % coefficient
  randomisation, on the moderate level's distribution, and frame-stacked (last 4 observations) on the moderate level
  (5 training seeds each), at every level, in a 0.6 m/s Gauss-Markov current and under the hard and extreme
  navigation-noise presets. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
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
  # ppo_stack: PPO on the moderate distribution seeing its last 4 observations (VecFrameStack: frame stacking, the memory without recurrence)
  - {name: ppo-stack.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed0}
  - {name: ppo-stack.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed1}
  - {name: ppo-stack.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed2}
  - {name: ppo-stack.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed3}
  - {name: ppo-stack.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed4}
envs:
  - auv_env/PathFollowing-v1
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.6]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
compare:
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
  - [ppo-stack.PathFollowing.s0, ppo-moderate.PathFollowing.s0]
  - [ppo-stack.PathFollowing.s1, ppo-moderate.PathFollowing.s1]
  - [ppo-stack.PathFollowing.s2, ppo-moderate.PathFollowing.s2]
  - [ppo-stack.PathFollowing.s3, ppo-moderate.PathFollowing.s3]
  - [ppo-stack.PathFollowing.s4, ppo-moderate.PathFollowing.s4]
