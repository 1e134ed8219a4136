# Part 4 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2 under the stressors part 1 did not
# sweep - coefficient mismatch, unknown constant loads, navigation noise -, each from the nominal level, with the PPO
# variants trained on the nominal plant, with +/-20 % coefficient randomisation, on the moderate level's
# distribution and recurrent PPO on moderate; 20 episodes per cell.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand --envs StationKeeping --timesteps 400000
#   python studies/train_rl_variants.py --variants ppo_moderate --envs StationKeeping --timesteps 500000
#   python studies/train_rl_variants.py --variants ppo_memory --envs StationKeeping --timesteps 400000
#   python -m agents.study studies/mpc_vs_rl_part4.yaml --out studies/results/mpc_vs_rl_part4 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part4
name: mpc_vs_rl_part4
description: >-
  StationKeeping-v2: NMPC (nominal model, offset-free, oracle with the true plant), LOS/PID and the PPO variants at
  the nominal level and over plant mismatch, unknown loads and navigation noise. Episode i of every cell uses seed
  i.
episodes: 20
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
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults, navigation noise, one-step delay)
  - {name: ppo-moderate.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed0}
  - {name: ppo-moderate.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed1}
  - {name: ppo-moderate.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed2}
  - {name: ppo-moderate.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed3}
  - {name: ppo-moderate.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed4}
  # ppo_memory: recurrent PPO (sb3-contrib, LSTM; agents/configs/recurrent_ppo.yaml) on the moderate distribution
  - {name: ppo-memory.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed0}
  - {name: ppo-memory.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed1}
  - {name: ppo-memory.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed2}
envs:
  - auv_env/StationKeeping-v2
scenarios: [nominal]
sweeps:
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.0, 2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.0, 0.15, 0.3]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [perfect, hard, extreme]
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
  - [ppo-memory.StationKeeping.s0, ppo-moderate.StationKeeping.s0]
  - [ppo-memory.StationKeeping.s1, ppo-moderate.StationKeeping.s1]
  - [ppo-memory.StationKeeping.s2, ppo-moderate.StationKeeping.s2]
  - [ppo-nominal.StationKeeping.s0, nmpc]
  - [ppo-nominal.StationKeeping.s1, nmpc]
  - [ppo-nominal.StationKeeping.s2, nmpc]
  - [ppo-nominal.StationKeeping.s3, nmpc]
  - [ppo-nominal.StationKeeping.s4, nmpc]
