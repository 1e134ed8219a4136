# Part 55 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2's intermediate sweep points of the
# study's grid - coefficient mismatch k = 1.25 and 1.5, unknown constant loads up to 5, 10 and 20 % of each axis'
# authority and the `moderate` navigation-noise preset, each from the nominal level, which parts 50-54 ran on the
# other three tasks - for the model-based controllers of part 41 (the NMPC with the nominal model, the offset-free
# NMPC with the four-axis disturbance estimate, the oracle NMPC with the true plant, LOS/PID) and every kept
# StationKeeping policy family (part 25's PPO trained on the nominal plant, with +/-20 % coefficient randomisation and
# on the moderate level's distribution, part 26's frame-stacked and part 48's recurrent PPO on `moderate`, part 33's
# SAC on `moderate`; 5 training seeds each); 34 controllers x 6 cells x 100 episodes = 20,400 episodes. Episode i
# of every cell uses seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand --envs StationKeeping --timesteps 400000
#   python studies/train_rl_variants.py --variants ppo_moderate,ppo_stack,ppo_memory --envs StationKeeping --timesteps 500000
#   python studies/train_rl_variants.py --variants sac_moderate --envs StationKeeping --timesteps 100000
#   python -m agents.study studies/mpc_vs_rl_part55.yaml --out studies/results/mpc_vs_rl_part55 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part55
name: mpc_vs_rl_part55
description: >-
  StationKeeping-v2 at 100 episodes per cell under plant coefficient mismatch k = 1.25 and 1.5, unknown constant
  loads up to 5, 10 and 20 % of each axis' thrust authority and the moderate navigation-noise preset, each from the
  nominal level: NMPC (nominal model, offset-free with a four-axis disturbance estimate, oracle with the true plant),
  LOS/PID, PPO trained on the nominal plant, with +/-20 % coefficient randomisation, on the moderate level's
  distribution, frame-stacked and recurrent (LSTM) on it, and SAC on the moderate level's distribution (5 training
  seeds each). Episode i of every cell uses seed i.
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
  # ppo_memory: recurrent PPO (sb3-contrib, LSTM; agents/configs/recurrent_ppo.yaml) on the moderate distribution
  - {name: ppo-memory.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed0}
  - {name: ppo-memory.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed1}
  - {name: ppo-memory.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed2}
  - {name: ppo-memory.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed3}
  - {name: ppo-memory.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed4}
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
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.25, 1.5]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.05, 0.1, 0.2]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [moderate]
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
  - [ppo-memory.StationKeeping.s0, ppo-moderate.StationKeeping.s0]
  - [ppo-memory.StationKeeping.s1, ppo-moderate.StationKeeping.s1]
  - [ppo-memory.StationKeeping.s2, ppo-moderate.StationKeeping.s2]
  - [ppo-memory.StationKeeping.s3, ppo-moderate.StationKeeping.s3]
  - [ppo-memory.StationKeeping.s4, ppo-moderate.StationKeeping.s4]
