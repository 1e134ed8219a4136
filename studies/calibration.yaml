# Level calibration (issue 10): NMPC and LOS/PID at every scenario level of every task, same seeds everywhere.
#   python -m agents.study studies/calibration.yaml --out runs/calibration && python -m agents.study report runs/calibration
# The issue asks for >= 50 episodes per cell for the README table; benchmarks/calibrate_levels.py runs the same
# cells with run_episodes and checks the ordering / biting criteria (python benchmarks/calibrate_levels.py --episodes 50).
name: calibration
episodes: 50
seed: 0
controllers:
  - pid
  - {name: nmpc, type: mpc}
envs:
  - auv_env/Waypoint-v1
  - auv_env/PathFollowing-v1
  - auv_env/DepthHeading-v3
  - auv_env/StationKeeping-v2
scenarios:
  - nominal
  - moderate
  - hard
  - extreme
compare:
  - [nmpc, pid]
