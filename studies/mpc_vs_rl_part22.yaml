# Part 22 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing-v1's navigation-noise sweep at the full
# study's 100 episodes per cell (part 5 and part 9 ran it at 20) for the model-based controllers: the NMPC with the
# nominal model, the offset-free NMPC with the two-axis (surge, sway) and the four-axis disturbance estimate, the
# oracle NMPC with the true plant and LOS/PID, each reading its own EKF's navigation solution; 5 controllers x 2 cells
# x 100 episodes = 1,000 episodes. The learned policies' rows on the same episodes, and the perfect-navigation
# `nominal` level, are part 21's (episode i of every cell uses seed i in both parts).
#
#   python -m agents.study studies/mpc_vs_rl_part22.yaml --out studies/results/mpc_vs_rl_part22 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part22
name: mpc_vs_rl_part22
description: >-
  PathFollowing-v1 at 100 episodes per cell under the `hard` and `extreme` navigation-noise presets (from the nominal
  level): NMPC (nominal model, offset-free with a two-axis and with a four-axis disturbance estimate, oracle with the
  true plant) and LOS/PID. Episode i of every cell uses seed i.
episodes: 100
seed: 0
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free, type: mpc, options: {offset_free: true}}
  - {name: nmpc-offset-free-4dof, type: mpc, options: {offset_free: true, disturbance_axes: [surge, sway, heave, yaw]}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
envs:
  - auv_env/PathFollowing-v1
scenarios: []
sweeps:
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
compare:
  - [nmpc-offset-free, nmpc]
  - [nmpc-offset-free-4dof, nmpc-offset-free]
  - [nmpc, los-pid]
  - [nmpc-oracle, nmpc]
