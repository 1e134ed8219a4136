# Part 53 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): Waypoint-v1's remaining intermediate sweep points of
# the study's grid - coefficient mismatch k = 1.25 and 1.5, unknown constant loads up to 5 and 10 % of each axis'
# authority and the `moderate` navigation-noise preset, each from the nominal level; with part 51's 20 % loads every
# value of the study's sweeps has run on this task at 100 episodes - for part 51's controllers (the model-based
# controllers and every policy family of the task that is kept, 5 training seeds each); 39 controllers x 5 cells x
# 100 episodes = 19,500 episodes. Episode i of every cell uses seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand,ppo_moderate,ppo_stack,ppo_memory \
#       --envs Waypoint --timesteps 300000
#   python studies/train_rl_variants.py --variants sac --envs Waypoint --timesteps 50000
#   python studies/train_rl_variants.py --variants sac_moderate --envs Waypoint --timesteps 80000
#   python -m agents.study studies/mpc_vs_rl_part53.yaml --out studies/results/mpc_vs_rl_part53 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part53
name: mpc_vs_rl_part53
description: >-
  Waypoint-v1 at 100 episodes per cell under plant coefficient mismatch k = 1.25 and 1.5, unknown constant loads up
  to 5 and 10 % of each axis' thrust authority and the moderate navigation-noise preset, each from the nominal
  level: the model-based controllers (NMPC with the nominal model, offset-free, oracle with the true plant; LOS/PID)
  and every policy family of the task that is kept (5 training seeds each). Episode i of every cell uses seed i.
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
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.25, 1.5]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.05, 0.1]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [moderate]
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
