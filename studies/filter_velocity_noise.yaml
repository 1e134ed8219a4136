# The model-based controllers' navigation filter with its velocity process noise raised, on every task: the test the
# StationKeeping follow-up (README, "why the NMPCs lose the station under extreme navigation noise") asks for before
# the default of auv_env.sensing.FilterSettings.velocity_noise ([2e-3, 2e-3, 1e-3, 2e-3]) could change. The NMPC and
# LOS/PID with that noise x10 and x100 at the `moderate` level and under the `hard` and `extreme` navigation presets
# from `nominal`, 20 episodes per cell. Episode i of every cell uses seed i, so these episodes pair with the first 20
# of the published default-filter rows: Waypoint parts 10 and 31, PathFollowing parts 12 and 22, StationKeeping parts
# 11 and 24, DepthHeading parts 14 and 34.
#
#   python -m agents.study studies/filter_velocity_noise.yaml --out studies/results/filter_velocity_noise --workers 2
#   python -m agents.study report studies/results/filter_velocity_noise
name: filter_velocity_noise
description: >-
  Every task at the moderate level and under the hard and extreme navigation presets: the NMPC and LOS/PID with
  their navigation filter's velocity process noise x10 and x100. Episode i of every cell uses seed i.
episodes: 20
seed: 0
controllers:
  - {name: nmpc-filter-velocity-x10, type: mpc, options: {filter_settings: {velocity_noise: [2.0e-2, 2.0e-2, 1.0e-2, 2.0e-2]}}}
  - {name: nmpc-filter-velocity-x100, type: mpc, options: {filter_settings: {velocity_noise: [0.2, 0.2, 0.1, 0.2]}}}
  - {name: los-pid-filter-velocity-x10, type: pid, options: {filter_settings: {velocity_noise: [2.0e-2, 2.0e-2, 1.0e-2, 2.0e-2]}}}
  - {name: los-pid-filter-velocity-x100, type: pid, options: {filter_settings: {velocity_noise: [0.2, 0.2, 0.1, 0.2]}}}
envs:
  - auv_env/Waypoint-v1
  - auv_env/PathFollowing-v1
  - auv_env/StationKeeping-v2
  - auv_env/DepthHeading-v3
scenarios: [moderate]
sweeps:
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
