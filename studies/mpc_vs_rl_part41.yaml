# Part 41 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2 in Gauss-Markov currents of 0.9 and
# 1.0 m/s, beyond the study's 0.8 m/s (parts 28 and 33) and up to MAX_CURRENT_SPEED, about the vehicle's top speed
# (1.02 m/s with 20 N per thruster), each from the nominal level, for the model-based controllers of part 28 (the NMPC
# with the nominal model, the offset-free NMPC with the four-axis disturbance estimate, the oracle NMPC with the true
# plant, LOS/PID), part 25's PPO trained on the nominal plant, with +/-20 % coefficient randomisation and on the
# moderate level's distribution, part 26's frame-stacked PPO on `moderate` and part 33's SAC on `moderate` (5 training
# seeds each); 29 controllers x 2 cells x 100 episodes = 5,800 episodes. The speed limit is 1.0 m/s (the study's
# current cells use 0.9): at a mean of 1.0 m/s the speed (std 0.05 m/s) sits on the limit about half the time. Episode
# i of every cell uses seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand --envs StationKeeping --timesteps 400000
#   python studies/train_rl_variants.py --variants ppo_moderate,ppo_stack --envs StationKeeping --timesteps 500000
#   python studies/train_rl_variants.py --variants sac_moderate --envs StationKeeping --timesteps 100000
#   python -m agents.study studies/mpc_vs_rl_part41.yaml --out studies/results/mpc_vs_rl_part41 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part41
name: mpc_vs_rl_part41
description: >-
  StationKeeping-v2 at 100 episodes per cell in Gauss-Markov currents of 0.9 and 1.0 m/s (speed limited to 1.0 m/s,
  about the vehicle's top speed), from the nominal level: NMPC (nominal model, offset-free with a four-axis
  disturbance estimate, oracle with the true plant), LOS/PID, PPO trained on the nominal plant, with +/-20 %
  coefficient randomisation, on the moderate level's distribution and frame-stacked on it, and SAC on the moderate
  level's distribution (5 training seeds each). Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free-4dof, type: mpc, options: {offset_free: true, disturbance_axes: [surge, sway, heave, yaw]}}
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
  # ppo_stack: PPO seeing its last 4 observations (frame stacking) on the moderate distribution
  - {name: ppo-stack.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed0}
  - {name: ppo-stack.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed1}
  - {name: ppo-stack.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed2}
  - {name: ppo-stack.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed3}
  - {name: ppo-stack.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed4}
  # sac_moderate: SAC on the moderate level's distribution (the same as ppo_moderate's)
  - {name: sac-moderate.StationKeeping.s0, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed0}
  - {name: sac-moderate.StationKeeping.s1, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed1}
  - {name: sac-moderate.StationKeeping.s2, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed2}
  - {name: sac-moderate.StationKeeping.s3, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed3}
  - {name: sac-moderate.StationKeeping.s4, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed4}
envs:
  - auv_env/StationKeeping-v2
scenarios: []
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.9, 1.0]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 1.0]}}
compare:
  - [nmpc-offset-free-4dof, nmpc]
  - [nmpc, los-pid]
  - [nmpc-oracle, nmpc]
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
  - [ppo-stack.StationKeeping.s0, ppo-moderate.StationKeeping.s0]
  - [ppo-stack.StationKeeping.s1, ppo-moderate.StationKeeping.s1]
  - [ppo-stack.StationKeeping.s2, ppo-moderate.StationKeeping.s2]
  - [ppo-stack.StationKeeping.s3, ppo-moderate.StationKeeping.s3]
  - [ppo-stack.StationKeeping.s4, ppo-moderate.StationKeeping.s4]
  - [sac-moderate.StationKeeping.s0, ppo-moderate.StationKeeping.s0]
  - [sac-moderate.StationKeeping.s1, ppo-moderate.StationKeeping.s1]
  - [sac-moderate.StationKeeping.s2, ppo-moderate.StationKeeping.s2]
  - [sac-moderate.StationKeeping.s3, ppo-moderate.StationKeeping.s3]
  - [sac-moderate.StationKeeping.s4, ppo-moderate.StationKeeping.s4]
