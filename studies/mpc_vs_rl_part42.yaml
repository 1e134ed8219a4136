# Part 42 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing-v1 in Gauss-Markov currents of 0.9 and
# 1.0 m/s, beyond the study's 0.8 m/s (parts 29, 30 and 40) and up to MAX_CURRENT_SPEED, about the vehicle's top speed
# (1.02 m/s with 20 N per thruster), each from the nominal level, for the five model-based controllers of part 30 (the
# NMPC with the nominal model, the offset-free NMPC with the two-axis and with the four-axis disturbance estimate, the
# oracle NMPC with the true plant, LOS/PID), part 21's PPO trained on the nominal plant, with +/-20 % coefficient
# randomisation, on the moderate level's distribution and frame-stacked on it, and part 32's SAC on `moderate` (5
# training seeds each); 30 controllers x 2 cells x 100 episodes = 6,000 episodes. Part 43 runs part 40's recurrent PPO
# on the same episodes.
# The speed limit is 1.0 m/s (the study's current cells use 0.9): at a mean of 1.0 m/s the speed (std 0.05 m/s) sits
# on the limit about half the time. Episode i of every cell uses seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand,ppo_moderate,ppo_stack --envs PathFollowing \
#       --timesteps 600000
#   python studies/train_rl_variants.py --variants sac_moderate --envs PathFollowing --timesteps 200000 --jobs 5
#   python studies/train_rl_variants.py --variants sac_moderate --envs PathFollowing --resume --timesteps 300000 --jobs 5
#   python -m agents.study studies/mpc_vs_rl_part42.yaml --out studies/results/mpc_vs_rl_part42 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part42
name: mpc_vs_rl_part42
description: >-
  PathFollowing-v1 at 100 episodes per cell in Gauss-Markov currents of 0.9 and 1.0 m/s (speed limited to 1.0 m/s,
  about the vehicle's top speed), from the nominal level: NMPC (nominal model, offset-free with a two-axis and with a
  four-axis disturbance estimate, oracle with the true plant), LOS/PID, PPO trained on the nominal plant, with +/-20 %
  coefficient randomisation, on the moderate level's distribution and frame-stacked on it, and SAC on the moderate
  level's distribution (5 training seeds each). Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free, type: mpc, options: {offset_free: true}}
  - {name: nmpc-offset-free-4dof, type: mpc, options: {offset_free: true, disturbance_axes: [surge, sway, heave, yaw]}}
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
  # ppo_stack: PPO on the moderate distribution seeing its last 4 observations (frame stacking)
  - {name: ppo-stack.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed0}
  - {name: ppo-stack.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed1}
  - {name: ppo-stack.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed2}
  - {name: ppo-stack.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed3}
  - {name: ppo-stack.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed4}
  # sac_moderate: SAC on the moderate level's distribution (the same as ppo_moderate's)
  - {name: sac-moderate.PathFollowing.s0, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed0}
  - {name: sac-moderate.PathFollowing.s1, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed1}
  - {name: sac-moderate.PathFollowing.s2, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed2}
  - {name: sac-moderate.PathFollowing.s3, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed3}
  - {name: sac-moderate.PathFollowing.s4, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed4}
envs:
  - auv_env/PathFollowing-v1
scenarios: []
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.9, 1.0]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 1.0]}}
compare:
  - [nmpc-offset-free-4dof, nmpc]
  - [los-pid, nmpc-offset-free-4dof]
  - [nmpc-oracle, nmpc]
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
  - [sac-moderate.PathFollowing.s0, ppo-moderate.PathFollowing.s0]
  - [sac-moderate.PathFollowing.s1, ppo-moderate.PathFollowing.s1]
  - [sac-moderate.PathFollowing.s2, ppo-moderate.PathFollowing.s2]
  - [sac-moderate.PathFollowing.s3, ppo-moderate.PathFollowing.s3]
  - [sac-moderate.PathFollowing.s4, ppo-moderate.PathFollowing.s4]
