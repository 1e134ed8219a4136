# The model-based controllers at the extreme level, rerun with the NMPC solver fix (a failed HPIPM solve no longer
# poisons the workspace): in parts 1, 3, 5, 6 and 7 the oracle NMPC's extreme cell (and part 6's offset-free NMPC's)
# had cascades of failed solves, and those parts cannot be resumed (their policies are gone, and the runner checks every
# controller before it starts). Episode i uses seed i, as in every part, so episodes 0-19 are those parts' episodes;
# the NMPC runs with today's defaults (one QP a step, HPIPM tolerance 1e-5; parts 1-3 had two QPs a step, parts 1-7
# tolerance 1e-6), and the nominal-model NMPC, which had no cascade, shows what the settings alone change.
#
#   python -m agents.study studies/mpc_vs_rl_extreme_rerun.yaml --out studies/results/mpc_vs_rl_extreme_rerun --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_extreme_rerun
name: mpc_vs_rl_extreme_rerun
description: >-
  NMPC with the nominal model, offset-free NMPC and the oracle NMPC (true plant) on all four tasks at the extreme
  level, 20 episodes per cell (the parts' episodes 0-19), rerun after the solver fix.
episodes: 20
seed: 0
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free, type: mpc, options: {offset_free: true}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
envs:
  - auv_env/StationKeeping-v2
  - auv_env/DepthHeading-v3
  - auv_env/PathFollowing-v1
  - auv_env/Waypoint-v1
scenarios: [extreme]
compare:
  - [nmpc-oracle, nmpc]
  - [nmpc-offset-free, nmpc]
oracle: nmpc-oracle
