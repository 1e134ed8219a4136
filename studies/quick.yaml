# A CI-sized study (about a minute on 2 idle cores: 52 s of CPU measured): LOS/PID and the NMPC on two tasks,
# two scenarios, one sweep.
#   python -m agents.study studies/quick.yaml --out runs/study_quick && python -m agents.study report runs/study_quick
name: quick
episodes: 4
seed: 0
max_episode_steps: 150
controllers:
  - pid
  - {name: pid-slow, type: pid, options: {cruise_speed: 0.6}}
  - {name: nmpc, type: mpc, options: {horizon: 10}}
envs:
  - auv_env/Waypoint-v1
  - auv_env/StationKeeping-v2
scenarios:
  - nominal
  - {name: mismatch-40, kwargs: {perturbation: 0.4}}
sweeps:
  - {stressor: disturbance.std, values: [0.5, 4.0, 8.0], base: {disturbance: ou}}
compare:
  - [nmpc, pid]
