# Part 28 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2's remaining one-stressor sweeps at the
# full study's 100 episodes per cell - a Gauss-Markov current of 0.8 m/s, coefficient mismatch k = 2 and unknown
# loads up to 15 % of each axis' authority (parts 4 and 8 ran them at 20 episodes) -, each from the nominal level, for
# the model-based controllers of part 24 (the NMPC with the nominal model, the offset-free NMPC with the four-axis
# disturbance estimate, the oracle NMPC with the true plant, LOS/PID) and part 25's learned policies (PPO trained on
# the nominal plant, with +/-20 % coefficient randomisation and on the moderate level's distribution, 5 training
# seeds each); 19 controllers x 3 cells x 100 episodes = 5,700 episodes. Their other cells are parts 11, 19, 24, 25
# and 26; episode i of every cell uses seed i in all of them.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand --envs StationKeeping --timesteps 400000
#   python studies/train_rl_variants.py --variants ppo_moderate --envs StationKeeping --timesteps 500000
#   python -m agents.study studies/mpc_vs_rl_part28.yaml --out studies/results/mpc_vs_rl_part28 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part28
name: mpc_vs_rl_part28
description: >-
  StationKeeping-v2 at 100 episodes per cell: NMPC (nominal model, offset-free with a four-axis disturbance
  estimate, oracle with the true plant), LOS/PID and PPO trained on the nominal plant, with +/-20 % coefficient
  randomisation and on the moderate level's distribution (5 training seeds each), in a Gauss-Markov current of
  0.8 m/s, under plant coefficient mismatch k = 2 and under unknown loads up to 15 % of each axis' authority, each
  from the nominal level. Episode i of every cell uses seed i.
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
envs:
  - auv_env/StationKeeping-v2
scenarios: []
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.8]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [2.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.15]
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
