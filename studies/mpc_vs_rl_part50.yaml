# Part 50 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing-v1 under unknown constant loads up to 20 %
# of each axis' authority, from the nominal level - an intermediate point of the study's load sweep, between the 15 %
# (parts 16, 23, 37 and 40) and 30 % (parts 16, 19 and 45) that ran before, where the learned policies start to lose
# paths and the model-based controllers do not - for the five model-based controllers of part 30 (the NMPC with the
# nominal model, the offset-free NMPC with the two-axis and with the four-axis disturbance estimate, the oracle NMPC
# with the true plant, LOS/PID), part 21's PPO trained on the nominal plant, with +/-20 % coefficient randomisation,
# on the moderate level's distribution and frame-stacked on it, part 40's recurrent PPO on `moderate` and part 32's
# SAC on `moderate` (5 training seeds each); 35 controllers x 1 cell x 100 episodes = 3,500 episodes. Episode i uses
# seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand,ppo_moderate,ppo_stack,ppo_memory \
#       --envs PathFollowing --timesteps 600000
#   python studies/train_rl_variants.py --variants sac_moderate --envs PathFollowing --timesteps 300000 --jobs 5
#   python -m agents.study studies/mpc_vs_rl_part50.yaml --out studies/results/mpc_vs_rl_part50 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part50
name: mpc_vs_rl_part50
description: >-
  PathFollowing-v1 at 100 episodes per cell under unknown constant loads up to 20 % of each axis' thrust authority, from
  the nominal level: NMPC (nominal model, offset-free with a two-axis and with a four-axis disturbance estimate,
  oracle with the true plant), LOS/PID, PPO trained on the nominal plant, with +/-20 % coefficient randomisation, on
  the moderate level's distribution, frame-stacked on it and recurrent (LSTM) on it, and SAC on the moderate level's
  distribution (5 training seeds each). Episode i of every cell uses seed i.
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
  # ppo_memory: recurrent PPO (sb3-contrib, LSTM; agents/configs/recurrent_ppo.yaml) on the moderate distribution
  - {name: ppo-memory.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed0}
  - {name: ppo-memory.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed1}
  - {name: ppo-memory.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed2}
  - {name: ppo-memory.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed3}
  - {name: ppo-memory.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed4}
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
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.2]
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
  - [ppo-memory.PathFollowing.s0, ppo-moderate.PathFollowing.s0]
  - [ppo-memory.PathFollowing.s1, ppo-moderate.PathFollowing.s1]
  - [ppo-memory.PathFollowing.s2, ppo-moderate.PathFollowing.s2]
  - [ppo-memory.PathFollowing.s3, ppo-moderate.PathFollowing.s3]
  - [ppo-memory.PathFollowing.s4, ppo-moderate.PathFollowing.s4]
