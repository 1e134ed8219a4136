# Part 59 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): the current sweep's zero point - a Gauss-Markov current
# of mean speed 0 m/s (the sweep's base `speed_bounds: [0.0, 0.9]`; the speed, clipped at 0, runs at a few cm/s) - on all four tasks, for
# every controller of the full study: the four model-based controllers and the 140 policies (7 variants x 4 tasks x 5
# training seeds, each on its own task). Unlike the other sweeps' zero points (k = 1, no load, perfect navigation),
# which repeat `nominal` episode for episode, this cell is not `nominal` (parts 1, 2, 5, 6, 8 and 9 ran it at 20
# episodes; none of their episodes repeats `nominal`), and no part had run it at 100 episodes. 4 x (4 + 35) x 100 =
# 15,600 episodes. Episode i of every cell uses seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --jobs 2   # the 140 run folders (the parts' commands and budgets)
#   python -m agents.study studies/mpc_vs_rl_part59.yaml --out studies/results/mpc_vs_rl_part59 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part59
name: mpc_vs_rl_part59
description: >-
  Every controller of the full study (NMPC nominal, offset-free on four axes, oracle; LOS/PID; seven RL variants x 5
  training seeds) on all four tasks in a zero-mean Gauss-Markov current (mean speed 0 m/s), the current sweep's first
  point, at 100 episodes per cell. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # model-based (default horizon N = 20, rti)
  - {name: nmpc, type: mpc}
  # offset-free on all four axes: the two-axis estimator of parts 1-16 leaves the heave and yaw loads as offsets
  # (part 18: DepthHeading `hard` 69 % against 2 %)
  - {name: nmpc-offset-free-4dof, type: mpc, options: {offset_free: true, disturbance_axes: [surge, sway, heave, yaw]}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
  # ppo_nominal: PPO on the nominal plant (no coefficient randomisation; the default OU sway disturbance)
  - {name: ppo-nominal.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed0}
  - {name: ppo-nominal.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed1}
  - {name: ppo-nominal.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed2}
  - {name: ppo-nominal.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed3}
  - {name: ppo-nominal.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed4}
  - {name: ppo-nominal.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed0}
  - {name: ppo-nominal.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed1}
  - {name: ppo-nominal.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed2}
  - {name: ppo-nominal.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed3}
  - {name: ppo-nominal.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed4}
  - {name: ppo-nominal.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed0}
  - {name: ppo-nominal.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed1}
  - {name: ppo-nominal.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed2}
  - {name: ppo-nominal.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed3}
  - {name: ppo-nominal.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed4}
  - {name: ppo-nominal.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed0}
  - {name: ppo-nominal.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed1}
  - {name: ppo-nominal.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed2}
  - {name: ppo-nominal.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed3}
  - {name: ppo-nominal.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_nominal/StationKeeping-v2/seed4}
  # ppo_rand: PPO with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped config)
  - {name: ppo-rand.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed0}
  - {name: ppo-rand.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed1}
  - {name: ppo-rand.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed2}
  - {name: ppo-rand.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed3}
  - {name: ppo-rand.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed4}
  - {name: ppo-rand.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed0}
  - {name: ppo-rand.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed1}
  - {name: ppo-rand.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed2}
  - {name: ppo-rand.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed3}
  - {name: ppo-rand.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed4}
  - {name: ppo-rand.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed0}
  - {name: ppo-rand.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed1}
  - {name: ppo-rand.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed2}
  - {name: ppo-rand.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed3}
  - {name: ppo-rand.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed4}
  - {name: ppo-rand.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_rand/StationKeeping-v2/seed0}
  - {name: ppo-rand.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_rand/StationKeeping-v2/seed1}
  - {name: ppo-rand.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_rand/StationKeeping-v2/seed2}
  - {name: ppo-rand.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_rand/StationKeeping-v2/seed3}
  - {name: ppo-rand.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_rand/StationKeeping-v2/seed4}
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults, navigation noise, one-step delay)
  - {name: ppo-moderate.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed0}
  - {name: ppo-moderate.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed1}
  - {name: ppo-moderate.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed2}
  - {name: ppo-moderate.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed3}
  - {name: ppo-moderate.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed4}
  - {name: ppo-moderate.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed0}
  - {name: ppo-moderate.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed1}
  - {name: ppo-moderate.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed2}
  - {name: ppo-moderate.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed3}
  - {name: ppo-moderate.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed4}
  - {name: ppo-moderate.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed0}
  - {name: ppo-moderate.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed1}
  - {name: ppo-moderate.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed2}
  - {name: ppo-moderate.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed3}
  - {name: ppo-moderate.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed4}
  - {name: ppo-moderate.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed0}
  - {name: ppo-moderate.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed1}
  - {name: ppo-moderate.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed2}
  - {name: ppo-moderate.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed3}
  - {name: ppo-moderate.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_moderate/StationKeeping-v2/seed4}
  # ppo_memory: recurrent PPO (sb3-contrib, LSTM; agents/configs/recurrent_ppo.yaml) on the moderate distribution
  - {name: ppo-memory.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_memory/Waypoint-v1/seed0}
  - {name: ppo-memory.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_memory/Waypoint-v1/seed1}
  - {name: ppo-memory.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_memory/Waypoint-v1/seed2}
  - {name: ppo-memory.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_memory/Waypoint-v1/seed3}
  - {name: ppo-memory.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_memory/Waypoint-v1/seed4}
  - {name: ppo-memory.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed0}
  - {name: ppo-memory.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed1}
  - {name: ppo-memory.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed2}
  - {name: ppo-memory.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed3}
  - {name: ppo-memory.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_memory/PathFollowing-v1/seed4}
  - {name: ppo-memory.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed0}
  - {name: ppo-memory.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed1}
  - {name: ppo-memory.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed2}
  - {name: ppo-memory.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed3}
  - {name: ppo-memory.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed4}
  - {name: ppo-memory.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed0}
  - {name: ppo-memory.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed1}
  - {name: ppo-memory.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed2}
  - {name: ppo-memory.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed3}
  - {name: ppo-memory.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed4}
  # ppo_stack: PPO on the moderate distribution seeing its last 4 observations (VecFrameStack: frame stacking, the memory without recurrence)
  - {name: ppo-stack.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed0}
  - {name: ppo-stack.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed1}
  - {name: ppo-stack.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed2}
  - {name: ppo-stack.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed3}
  - {name: ppo-stack.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed4}
  - {name: ppo-stack.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed0}
  - {name: ppo-stack.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed1}
  - {name: ppo-stack.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed2}
  - {name: ppo-stack.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed3}
  - {name: ppo-stack.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed4}
  - {name: ppo-stack.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed0}
  - {name: ppo-stack.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed1}
  - {name: ppo-stack.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed2}
  - {name: ppo-stack.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed3}
  - {name: ppo-stack.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed4}
  - {name: ppo-stack.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed0}
  - {name: ppo-stack.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed1}
  - {name: ppo-stack.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed2}
  - {name: ppo-stack.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed3}
  - {name: ppo-stack.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_stack/StationKeeping-v2/seed4}
  # sac: SAC with +/-20 % coefficient randomisation (the shipped config)
  - {name: sac.Waypoint.s0, path: ../runs/mpc_vs_rl/sac/Waypoint-v1/seed0}
  - {name: sac.Waypoint.s1, path: ../runs/mpc_vs_rl/sac/Waypoint-v1/seed1}
  - {name: sac.Waypoint.s2, path: ../runs/mpc_vs_rl/sac/Waypoint-v1/seed2}
  - {name: sac.Waypoint.s3, path: ../runs/mpc_vs_rl/sac/Waypoint-v1/seed3}
  - {name: sac.Waypoint.s4, path: ../runs/mpc_vs_rl/sac/Waypoint-v1/seed4}
  - {name: sac.PathFollowing.s0, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed0}
  - {name: sac.PathFollowing.s1, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed1}
  - {name: sac.PathFollowing.s2, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed2}
  - {name: sac.PathFollowing.s3, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed3}
  - {name: sac.PathFollowing.s4, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed4}
  - {name: sac.DepthHeading.s0, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed0}
  - {name: sac.DepthHeading.s1, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed1}
  - {name: sac.DepthHeading.s2, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed2}
  - {name: sac.DepthHeading.s3, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed3}
  - {name: sac.DepthHeading.s4, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed4}
  - {name: sac.StationKeeping.s0, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed0}
  - {name: sac.StationKeeping.s1, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed1}
  - {name: sac.StationKeeping.s2, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed2}
  - {name: sac.StationKeeping.s3, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed3}
  - {name: sac.StationKeeping.s4, path: ../runs/mpc_vs_rl/sac/StationKeeping-v2/seed4}
  # sac_moderate: SAC on the moderate level's distribution (the same as ppo_moderate's)
  - {name: sac-moderate.Waypoint.s0, path: ../runs/mpc_vs_rl/sac_moderate/Waypoint-v1/seed0}
  - {name: sac-moderate.Waypoint.s1, path: ../runs/mpc_vs_rl/sac_moderate/Waypoint-v1/seed1}
  - {name: sac-moderate.Waypoint.s2, path: ../runs/mpc_vs_rl/sac_moderate/Waypoint-v1/seed2}
  - {name: sac-moderate.Waypoint.s3, path: ../runs/mpc_vs_rl/sac_moderate/Waypoint-v1/seed3}
  - {name: sac-moderate.Waypoint.s4, path: ../runs/mpc_vs_rl/sac_moderate/Waypoint-v1/seed4}
  - {name: sac-moderate.PathFollowing.s0, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed0}
  - {name: sac-moderate.PathFollowing.s1, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed1}
  - {name: sac-moderate.PathFollowing.s2, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed2}
  - {name: sac-moderate.PathFollowing.s3, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed3}
  - {name: sac-moderate.PathFollowing.s4, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed4}
  - {name: sac-moderate.DepthHeading.s0, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed0}
  - {name: sac-moderate.DepthHeading.s1, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed1}
  - {name: sac-moderate.DepthHeading.s2, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed2}
  - {name: sac-moderate.DepthHeading.s3, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed3}
  - {name: sac-moderate.DepthHeading.s4, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed4}
  - {name: sac-moderate.StationKeeping.s0, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed0}
  - {name: sac-moderate.StationKeeping.s1, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed1}
  - {name: sac-moderate.StationKeeping.s2, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed2}
  - {name: sac-moderate.StationKeeping.s3, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed3}
  - {name: sac-moderate.StationKeeping.s4, path: ../runs/mpc_vs_rl/sac_moderate/StationKeeping-v2/seed4}
envs:
  - auv_env/Waypoint-v1
  - auv_env/PathFollowing-v1
  - auv_env/DepthHeading-v3
  - auv_env/StationKeeping-v2
scenarios: []
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.0]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
compare:
  - [nmpc-offset-free-4dof, nmpc]
  - [nmpc, los-pid]
  # same task and training seed: randomised vs nominal training, level-distribution vs nominal, memory vs none
  - [ppo-rand.Waypoint.s0, ppo-nominal.Waypoint.s0]
  - [ppo-rand.Waypoint.s1, ppo-nominal.Waypoint.s1]
  - [ppo-rand.Waypoint.s2, ppo-nominal.Waypoint.s2]
  - [ppo-rand.Waypoint.s3, ppo-nominal.Waypoint.s3]
  - [ppo-rand.Waypoint.s4, ppo-nominal.Waypoint.s4]
  - [ppo-rand.PathFollowing.s0, ppo-nominal.PathFollowing.s0]
  - [ppo-rand.PathFollowing.s1, ppo-nominal.PathFollowing.s1]
  - [ppo-rand.PathFollowing.s2, ppo-nominal.PathFollowing.s2]
  - [ppo-rand.PathFollowing.s3, ppo-nominal.PathFollowing.s3]
  - [ppo-rand.PathFollowing.s4, ppo-nominal.PathFollowing.s4]
  - [ppo-rand.DepthHeading.s0, ppo-nominal.DepthHeading.s0]
  - [ppo-rand.DepthHeading.s1, ppo-nominal.DepthHeading.s1]
  - [ppo-rand.DepthHeading.s2, ppo-nominal.DepthHeading.s2]
  - [ppo-rand.DepthHeading.s3, ppo-nominal.DepthHeading.s3]
  - [ppo-rand.DepthHeading.s4, ppo-nominal.DepthHeading.s4]
  - [ppo-rand.StationKeeping.s0, ppo-nominal.StationKeeping.s0]
  - [ppo-rand.StationKeeping.s1, ppo-nominal.StationKeeping.s1]
  - [ppo-rand.StationKeeping.s2, ppo-nominal.StationKeeping.s2]
  - [ppo-rand.StationKeeping.s3, ppo-nominal.StationKeeping.s3]
  - [ppo-rand.StationKeeping.s4, ppo-nominal.StationKeeping.s4]
  - [ppo-moderate.Waypoint.s0, ppo-nominal.Waypoint.s0]
  - [ppo-moderate.Waypoint.s1, ppo-nominal.Waypoint.s1]
  - [ppo-moderate.Waypoint.s2, ppo-nominal.Waypoint.s2]
  - [ppo-moderate.Waypoint.s3, ppo-nominal.Waypoint.s3]
  - [ppo-moderate.Waypoint.s4, ppo-nominal.Waypoint.s4]
  - [ppo-moderate.PathFollowing.s0, ppo-nominal.PathFollowing.s0]
  - [ppo-moderate.PathFollowing.s1, ppo-nominal.PathFollowing.s1]
  - [ppo-moderate.PathFollowing.s2, ppo-nominal.PathFollowing.s2]
  - [ppo-moderate.PathFollowing.s3, ppo-nominal.PathFollowing.s3]
  - [ppo-moderate.PathFollowing.s4, ppo-nominal.PathFollowing.s4]
  - [ppo-moderate.DepthHeading.s0, ppo-nominal.DepthHeading.s0]
  - [ppo-moderate.DepthHeading.s1, ppo-nominal.DepthHeading.s1]
  - [ppo-moderate.DepthHeading.s2, ppo-nominal.DepthHeading.s2]
  - [ppo-moderate.DepthHeading.s3, ppo-nominal.DepthHeading.s3]
  - [ppo-moderate.DepthHeading.s4, ppo-nominal.DepthHeading.s4]
  - [ppo-moderate.StationKeeping.s0, ppo-nominal.StationKeeping.s0]
  - [ppo-moderate.StationKeeping.s1, ppo-nominal.StationKeeping.s1]
  - [ppo-moderate.StationKeeping.s2, ppo-nominal.StationKeeping.s2]
  - [ppo-moderate.StationKeeping.s3, ppo-nominal.StationKeeping.s3]
  - [ppo-moderate.StationKeeping.s4, ppo-nominal.StationKeeping.s4]
  - [ppo-memory.Waypoint.s0, ppo-moderate.Waypoint.s0]
  - [ppo-memory.Waypoint.s1, ppo-moderate.Waypoint.s1]
  - [ppo-memory.Waypoint.s2, ppo-moderate.Waypoint.s2]
  - [ppo-memory.Waypoint.s3, ppo-moderate.Waypoint.s3]
  - [ppo-memory.Waypoint.s4, ppo-moderate.Waypoint.s4]
  - [ppo-memory.PathFollowing.s0, ppo-moderate.PathFollowing.s0]
  - [ppo-memory.PathFollowing.s1, ppo-moderate.PathFollowing.s1]
  - [ppo-memory.PathFollowing.s2, ppo-moderate.PathFollowing.s2]
  - [ppo-memory.PathFollowing.s3, ppo-moderate.PathFollowing.s3]
  - [ppo-memory.PathFollowing.s4, ppo-moderate.PathFollowing.s4]
  - [ppo-memory.DepthHeading.s0, ppo-moderate.DepthHeading.s0]
  - [ppo-memory.DepthHeading.s1, ppo-moderate.DepthHeading.s1]
  - [ppo-memory.DepthHeading.s2, ppo-moderate.DepthHeading.s2]
  - [ppo-memory.DepthHeading.s3, ppo-moderate.DepthHeading.s3]
  - [ppo-memory.DepthHeading.s4, ppo-moderate.DepthHeading.s4]
  - [ppo-memory.StationKeeping.s0, ppo-moderate.StationKeeping.s0]
  - [ppo-memory.StationKeeping.s1, ppo-moderate.StationKeeping.s1]
  - [ppo-memory.StationKeeping.s2, ppo-moderate.StationKeeping.s2]
  - [ppo-memory.StationKeeping.s3, ppo-moderate.StationKeeping.s3]
  - [ppo-memory.StationKeeping.s4, ppo-moderate.StationKeeping.s4]
  # same task and training seed: frame-stacked vs memoryless PPO, both on the moderate level
  - [ppo-stack.Waypoint.s0, ppo-moderate.Waypoint.s0]
  - [ppo-stack.Waypoint.s1, ppo-moderate.Waypoint.s1]
  - [ppo-stack.Waypoint.s2, ppo-moderate.Waypoint.s2]
  - [ppo-stack.Waypoint.s3, ppo-moderate.Waypoint.s3]
  - [ppo-stack.Waypoint.s4, ppo-moderate.Waypoint.s4]
  - [ppo-stack.PathFollowing.s0, ppo-moderate.PathFollowing.s0]
  - [ppo-stack.PathFollowing.s1, ppo-moderate.PathFollowing.s1]
  - [ppo-stack.PathFollowing.s2, ppo-moderate.PathFollowing.s2]
  - [ppo-stack.PathFollowing.s3, ppo-moderate.PathFollowing.s3]
  - [ppo-stack.PathFollowing.s4, ppo-moderate.PathFollowing.s4]
  - [ppo-stack.DepthHeading.s0, ppo-moderate.DepthHeading.s0]
  - [ppo-stack.DepthHeading.s1, ppo-moderate.DepthHeading.s1]
  - [ppo-stack.DepthHeading.s2, ppo-moderate.DepthHeading.s2]
  - [ppo-stack.DepthHeading.s3, ppo-moderate.DepthHeading.s3]
  - [ppo-stack.DepthHeading.s4, ppo-moderate.DepthHeading.s4]
  - [ppo-stack.StationKeeping.s0, ppo-moderate.StationKeeping.s0]
  - [ppo-stack.StationKeeping.s1, ppo-moderate.StationKeeping.s1]
  - [ppo-stack.StationKeeping.s2, ppo-moderate.StationKeeping.s2]
  - [ppo-stack.StationKeeping.s3, ppo-moderate.StationKeeping.s3]
  - [ppo-stack.StationKeeping.s4, ppo-moderate.StationKeeping.s4]
  # same task and training seed: SAC vs PPO, both trained with +/-20 % coefficient randomisation
  - [sac.Waypoint.s0, ppo-rand.Waypoint.s0]
  - [sac.Waypoint.s1, ppo-rand.Waypoint.s1]
  - [sac.Waypoint.s2, ppo-rand.Waypoint.s2]
  - [sac.Waypoint.s3, ppo-rand.Waypoint.s3]
  - [sac.Waypoint.s4, ppo-rand.Waypoint.s4]
  - [sac.PathFollowing.s0, ppo-rand.PathFollowing.s0]
  - [sac.PathFollowing.s1, ppo-rand.PathFollowing.s1]
  - [sac.PathFollowing.s2, ppo-rand.PathFollowing.s2]
  - [sac.PathFollowing.s3, ppo-rand.PathFollowing.s3]
  - [sac.PathFollowing.s4, ppo-rand.PathFollowing.s4]
  - [sac.DepthHeading.s0, ppo-rand.DepthHeading.s0]
  - [sac.DepthHeading.s1, ppo-rand.DepthHeading.s1]
  - [sac.DepthHeading.s2, ppo-rand.DepthHeading.s2]
  - [sac.DepthHeading.s3, ppo-rand.DepthHeading.s3]
  - [sac.DepthHeading.s4, ppo-rand.DepthHeading.s4]
  - [sac.StationKeeping.s0, ppo-rand.StationKeeping.s0]
  - [sac.StationKeeping.s1, ppo-rand.StationKeeping.s1]
  - [sac.StationKeeping.s2, ppo-rand.StationKeeping.s2]
  - [sac.StationKeeping.s3, ppo-rand.StationKeeping.s3]
  - [sac.StationKeeping.s4, ppo-rand.StationKeeping.s4]
  # same task and training seed: SAC vs PPO, both trained on the moderate level's distribution
  - [sac-moderate.Waypoint.s0, ppo-moderate.Waypoint.s0]
  - [sac-moderate.Waypoint.s1, ppo-moderate.Waypoint.s1]
  - [sac-moderate.Waypoint.s2, ppo-moderate.Waypoint.s2]
  - [sac-moderate.Waypoint.s3, ppo-moderate.Waypoint.s3]
  - [sac-moderate.Waypoint.s4, ppo-moderate.Waypoint.s4]
  - [sac-moderate.PathFollowing.s0, ppo-moderate.PathFollowing.s0]
  - [sac-moderate.PathFollowing.s1, ppo-moderate.PathFollowing.s1]
  - [sac-moderate.PathFollowing.s2, ppo-moderate.PathFollowing.s2]
  - [sac-moderate.PathFollowing.s3, ppo-moderate.PathFollowing.s3]
  - [sac-moderate.PathFollowing.s4, ppo-moderate.PathFollowing.s4]
  - [sac-moderate.DepthHeading.s0, ppo-moderate.DepthHeading.s0]
  - [sac-moderate.DepthHeading.s1, ppo-moderate.DepthHeading.s1]
  - [sac-moderate.DepthHeading.s2, ppo-moderate.DepthHeading.s2]
  - [sac-moderate.DepthHeading.s3, ppo-moderate.DepthHeading.s3]
  - [sac-moderate.DepthHeading.s4, ppo-moderate.DepthHeading.s4]
  - [sac-moderate.StationKeeping.s0, ppo-moderate.StationKeeping.s0]
  - [sac-moderate.StationKeeping.s1, ppo-moderate.StationKeeping.s1]
  - [sac-moderate.StationKeeping.s2, ppo-moderate.StationKeeping.s2]
  - [sac-moderate.StationKeeping.s3, ppo-moderate.StationKeeping.s3]
  - [sac-moderate.StationKeeping.s4, ppo-moderate.StationKeeping.s4]
oracle: nmpc-oracle
