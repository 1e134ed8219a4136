# Part 19 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): the offset-free NMPC with a four-axis disturbance
# estimate (surge, sway, heave, yaw: disturbance_axes) on Waypoint, PathFollowing and StationKeeping, on the cells
# those tasks share at 100 episodes (parts 10, 11 and 12/16: the four levels, a 0.6 m/s Gauss-Markov current and
# unknown loads of 30 %) and their episodes; 1 controller x 3 tasks x 6 cells x 100 episodes = 1,800 episodes.
# The other controllers' rows on the same episodes are parts 10 (Waypoint), 11 (StationKeeping) and 12 and 16
# (PathFollowing): episode i of every cell uses seed i in all of them. Part 18 is the same controller on DepthHeading.
#
#   python -m agents.study studies/mpc_vs_rl_part19.yaml --out studies/results/mpc_vs_rl_part19 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part19
name: mpc_vs_rl_part19
description: >-
  Waypoint-v1, PathFollowing-v1 and StationKeeping-v2 at 100 episodes per cell: the offset-free NMPC with a
  four-axis disturbance estimate (surge, sway, heave, yaw) at every level, in a 0.6 m/s Gauss-Markov current and
  under unknown constant loads of 30 % of the thrust authority (the cells of parts 10, 11 and 12/16, on their
  episodes). Episode i of every cell uses seed i.
episodes: 100
seed: 0
controllers:
  - {name: nmpc-offset-free-4dof, type: mpc, options: {offset_free: true, disturbance_axes: [surge, sway, heave, yaw]}}
envs:
  - auv_env/Waypoint-v1
  - auv_env/PathFollowing-v1
  - auv_env/StationKeeping-v2
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.6]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.3]
