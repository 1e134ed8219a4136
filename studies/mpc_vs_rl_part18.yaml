# Part 18 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): DepthHeading-v3, the offset-free NMPC estimating
# disturbances on all four axes (surge, sway, heave, yaw: disturbance_axes) instead of surge and sway only, on part
# 14's cells (the four levels, unknown loads of 15 and 30 %, a 3-step actuation delay) and episodes, 100 per cell;
# 1 controller x 7 cells x 100 episodes = 700 episodes. The other controllers' rows on the same episodes are part
# 14's, 15's and 17's (episode i of every cell uses seed i in all of them). The loads act in surge, heave (W - B) and
# yaw; the two-axis estimator of part 14 leaves the heave and yaw loads to the depth and heading loops.
#
#   python -m agents.study studies/mpc_vs_rl_part18.yaml --out studies/results/mpc_vs_rl_part18 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part18
name: mpc_vs_rl_part18
description: >-
  DepthHeading-v3 at 100 episodes per cell: the offset-free NMPC with a four-axis disturbance estimate (surge, sway,
  heave, yaw) at every level, under unknown constant loads of 15 and 30 % of the thrust authority and under a
  3-step actuation delay (part 14's cells and episodes). Episode i of every cell uses seed i.
episodes: 100
seed: 0
controllers:
  - {name: nmpc-offset-free-4dof, type: mpc, options: {offset_free: true, disturbance_axes: [surge, sway, heave, yaw]}}
envs:
  - auv_env/DepthHeading-v3
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: loads             # unknown constant loads (surge, W - B, yaw), +/- this fraction of the thrust authority
    stressor: loads
    values: [0.15, 0.3]
  - name: delay             # actuation delay in control steps (the first k apply zero thrust)
    stressor: delay
    values: [3]
