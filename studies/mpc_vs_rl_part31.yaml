# Part 31 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): Waypoint-v1's remaining one-stressor sweeps at the full
# study's 100 episodes per cell - Gauss-Markov currents of 0.2 and 0.4 m/s, coefficient mismatch k = 2 and 3, unknown
# loads up to 15 % and the `hard` and `extreme` navigation-noise presets (part 6 ran them at 20 episodes) -, each from
# the nominal level, for the model-based controllers (the NMPC with the nominal model, the offset-free NMPC with the
# four-axis disturbance estimate, the oracle NMPC with the true plant, LOS/PID) and part 27's policies (memoryless and
# frame-stacked PPO, both trained on the moderate level's distribution, 5 training seeds each); 14 controllers x 7
# cells x 100 episodes = 9,800 episodes. Their other cells are parts 10, 19 and 27; episode i of every cell uses seed
# i in all of them.
#
#   python studies/train_rl_variants.py --variants ppo_moderate,ppo_stack --envs Waypoint --timesteps 300000
#   python -m agents.study studies/mpc_vs_rl_part31.yaml --out studies/results/mpc_vs_rl_part31 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part31
name: mpc_vs_rl_part31
description: >-
  Waypoint-v1 at 100 episodes per cell: NMPC (nominal model, offset-free with a four-axis disturbance estimate,
  oracle with the true plant), LOS/PID, and memoryless and frame-stacked PPO trained on the moderate level's
  distribution (5 training seeds each), in Gauss-Markov currents of 0.2 and 0.4 m/s, under plant coefficient mismatch
  k = 2 and 3, under unknown loads up to 15 % of each axis' authority and under the hard and extreme
  navigation-noise presets, each from the nominal level. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free-4dof, type: mpc, options: {offset_free: true, disturbance_axes: [surge, sway, heave, yaw]}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults,
  # navigation noise, one-step delay)
  - {name: ppo-moderate.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed0}
  - {name: ppo-moderate.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed1}
  - {name: ppo-moderate.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed2}
  - {name: ppo-moderate.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed3}
  - {name: ppo-moderate.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_moderate/Waypoint-v1/seed4}
  # ppo_stack: PPO on the moderate distribution seeing its last 4 observations (VecFrameStack: frame stacking, the memory without recurrence)
  - {name: ppo-stack.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed0}
  - {name: ppo-stack.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed1}
  - {name: ppo-stack.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed2}
  - {name: ppo-stack.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed3}
  - {name: ppo-stack.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_stack/Waypoint-v1/seed4}
envs:
  - auv_env/Waypoint-v1
scenarios: []
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.2, 0.4]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.15]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
compare:
  - [nmpc-offset-free-4dof, nmpc]
  - [nmpc, los-pid]
  - [nmpc-oracle, nmpc]
  - [ppo-stack.Waypoint.s0, ppo-moderate.Waypoint.s0]
  - [ppo-stack.Waypoint.s1, ppo-moderate.Waypoint.s1]
  - [ppo-stack.Waypoint.s2, ppo-moderate.Waypoint.s2]
  - [ppo-stack.Waypoint.s3, ppo-moderate.Waypoint.s3]
  - [ppo-stack.Waypoint.s4, ppo-moderate.Waypoint.s4]
