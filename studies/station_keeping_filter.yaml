# StationKeeping-v2 under the `extreme` navigation noise (parts 24-25's cell, 20 episodes): the NMPC with its
# navigation filter's velocity process noise (auv_env.sensing.FilterSettings.velocity_noise, default
# [2e-3, 2e-3, 1e-3, 2e-3]) raised x10 and x100, and without a heading cost; the README's follow-up "why the NMPCs lose
# the station under extreme navigation noise". Run with the analysis script (or as a study):
#
#   python studies/station_keeping_navigation.py --study studies/station_keeping_filter.yaml
#   python -m agents.study studies/station_keeping_filter.yaml --out runs/station_keeping_filter --workers 2
name: station_keeping_filter
description: >-
  StationKeeping-v2 under the extreme navigation noise: the NMPC with its navigation filter's default settings, with
  its velocity process noise x10 and x100, and without a heading cost. Episode i of every cell uses seed i.
episodes: 20
seed: 0
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-filter-velocity-x10, type: mpc, options: {filter_settings: {velocity_noise: [2.0e-2, 2.0e-2, 1.0e-2, 2.0e-2]}}}
  - {name: nmpc-filter-velocity-x100, type: mpc, options: {filter_settings: {velocity_noise: [0.2, 0.2, 0.1, 0.2]}}}
  - {name: nmpc-no-heading, type: mpc, options: {weights: {heading: 0.0}}}
envs:
  - auv_env/StationKeeping-v2
scenarios: []
sweeps:
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [extreme]
