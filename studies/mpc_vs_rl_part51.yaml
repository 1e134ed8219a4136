# Part 51 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): Waypoint-v1 under unknown constant loads up to 20 % of
# each axis' authority, from the nominal level - an intermediate point of the study's load sweep, between the 15 %
# (parts 31, 35, 36 and 38) and 30 % (parts 10, 19, 27 and 38) that ran before - for part 46's controllers: the
# model-based controllers of part 31 (the NMPC with the nominal model, the offset-free NMPC with the four-axis
# disturbance estimate, the oracle NMPC with the true plant, LOS/PID) and every Waypoint policy family of the study
# (part 35's PPO trained on the nominal plant and with +/-20 % coefficient randomisation, part 27's PPO on the moderate
# level's distribution and frame-stacked on it, part 38's recurrent PPO on `moderate` and part 36's SAC with +/-20 %
# and on `moderate`, 5 training seeds each); 39 controllers x 100 episodes = 3,900 episodes. Episode i uses seed i, as
# in the other parts.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand,ppo_moderate,ppo_stack,ppo_memory \
#       --envs Waypoint --timesteps 300000
#   python studies/train_rl_variants.py --variants sac --envs Waypoint --timesteps 50000
#   python studies/train_rl_variants.py --variants sac_moderate --envs Waypoint --timesteps 80000
#   python -m agents.study studies/mpc_vs_rl_part51.yaml --out studies/results/mpc_vs_rl_part51 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part51
name: mpc_vs_rl_part51
description: >-
  Waypoint-v1 at 100 episodes per cell under unknown constant loads up to 20 % of each axis' thrust authority, from the
  nominal level: NMPC (nominal model, offset-free with a four-axis disturbance estimate, oracle with the true plant),
  LOS/PID, PPO trained on the nominal plant, with +/-20 % coefficient randomisation, on the moderate level's
  distribution, frame-stacked and recurrent (LSTM) on it, SAC with +/-20 % randomisation and on the moderate level's
  distribution (5 training seeds each). Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free-4dof, type: mpc, options: {offset_free: true, disturbance_axes: [surge, sway, heave, yaw]}}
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
  # ppo_stack: PPO on the moderate distribution seeing its last 4 observations (frame stacking)
  - {name: ppo-stack.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed0}
  - {name: ppo-stack.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed1}
  - {name: ppo-stack.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed2}
  - {name: ppo-stack.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed3}
  - {name: ppo-stack.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed4}
  # ppo_memory: recurrent PPO (sb3-contrib, LSTM; agents/configs/recurrent_ppo.yaml) on the moderate distribution
  - {name: ppo-memory.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_memory/Waypoint-v1/seed0}
  - {name: ppo-memory.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_memory/Waypoint-v1/seed1}
  - {name: ppo-memory.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_memory/Waypoint-v1/seed2}
  - {name: ppo-memory.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_memory/Waypoint-v1/seed3}
  - {name: ppo-memory.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_memory/Waypoint-v1/seed4}
  # sac: SAC with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped SAC config)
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
scenarios: []
sweeps:
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.2]
compare:
  - [nmpc-offset-free-4dof, nmpc]
  - [nmpc, los-pid]
  - [nmpc-oracle, nmpc]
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
  - [ppo-stack.Waypoint.s0, ppo-moderate.Waypoint.s0]
  - [ppo-stack.Waypoint.s1, ppo-moderate.Waypoint.s1]
  - [ppo-stack.Waypoint.s2, ppo-moderate.Waypoint.s2]
  - [ppo-stack.Waypoint.s3, ppo-moderate.Waypoint.s3]
  - [ppo-stack.Waypoint.s4, ppo-moderate.Waypoint.s4]
  - [ppo-memory.Waypoint.s0, ppo-moderate.Waypoint.s0]
  - [ppo-memory.Waypoint.s1, ppo-moderate.Waypoint.s1]
  - [ppo-memory.Waypoint.s2, ppo-moderate.Waypoint.s2]
  - [ppo-memory.Waypoint.s3, ppo-moderate.Waypoint.s3]
  - [ppo-memory.Waypoint.s4, ppo-moderate.Waypoint.s4]
  - [sac-moderate.Waypoint.s0, ppo-moderate.Waypoint.s0]
  - [sac-moderate.Waypoint.s1, ppo-moderate.Waypoint.s1]
  - [sac-moderate.Waypoint.s2, ppo-moderate.Waypoint.s2]
  - [sac-moderate.Waypoint.s3, ppo-moderate.Waypoint.s3]
  - [sac-moderate.Waypoint.s4, ppo-moderate.Waypoint.s4]
  - [sac.Waypoint.s0, ppo-rand.Waypoint.s0]
  - [sac.Waypoint.s1, ppo-rand.Waypoint.s1]
  - [sac.Waypoint.s2, ppo-rand.Waypoint.s2]
  - [sac.Waypoint.s3, ppo-rand.Waypoint.s3]
  - [sac.Waypoint.s4, ppo-rand.Waypoint.s4]
