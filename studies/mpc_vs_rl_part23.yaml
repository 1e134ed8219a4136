# Part 23 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): the offset-free NMPC with the four-axis disturbance
# estimate (part 19) on PathFollowing-v1's remaining one-stressor cells at 100 episodes - a Gauss-Markov current of
# 0.2 and 0.4 m/s, coefficient mismatch k = 2 and 3, unknown loads of 15 % -, each from the nominal level;
# 1 controller x 5 cells x 100 episodes = 500 episodes. The other controllers' rows on the same episodes are parts 12
# (0.4 m/s) and 16 (the rest): episode i of every cell uses seed i in all of them.
#
#   python -m agents.study studies/mpc_vs_rl_part23.yaml --out studies/results/mpc_vs_rl_part23 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part23
name: mpc_vs_rl_part23
description: >-
  PathFollowing-v1 at 100 episodes per cell: the offset-free NMPC with a four-axis disturbance estimate (surge, sway,
  heave, yaw) in a Gauss-Markov current of 0.2 and 0.4 m/s, under plant coefficient mismatch k = 2 and 3 and under
  unknown constant loads of 15 % of the thrust authority (the cells of parts 12 and 16, on their episodes). Episode i
  of every cell uses seed i.
episodes: 100
seed: 0
controllers:
  - {name: nmpc-offset-free-4dof, type: mpc, options: {offset_free: true, disturbance_axes: [surge, sway, heave, yaw]}}
envs:
  - auv_env/PathFollowing-v1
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
