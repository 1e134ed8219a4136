# Scaling of the study runner on an MPC study (NMPC, default rti route, N = 20; 24 Waypoint episodes of 150 steps).
# Episodes per second with 1 and 2 workers, and the Ray backend against the local pool (the last line of each run):
#   python -m agents.study studies/scaling.yaml --out /tmp/scaling_w1 --workers 1 --no-progress
#   python -m agents.study studies/scaling.yaml --out /tmp/scaling_w2 --workers 2 --no-progress
#   python -m agents.study studies/scaling.yaml --out /tmp/scaling_ray --workers 2 --backend ray --no-progress
# Run it on a quiet machine, after one warm-up run (the MPC's compiled C code is cached on disk after its first build).
name: scaling
episodes: 12
seed: 0
max_episode_steps: 150
controllers:
  - {name: nmpc, type: mpc}
envs:
  - auv_env/Waypoint-v1
scenarios:
  - nominal
  - {name: mismatch-20, kwargs: {perturbation: 0.2}}
