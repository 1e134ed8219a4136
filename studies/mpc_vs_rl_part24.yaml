# Part 24 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2's one-stressor sweeps at the full
# study's 100 episodes per cell where part 11 ran only a 0.6 m/s current and 30 % loads - a Gauss-Markov current of
# 0.2 and 0.4 m/s, coefficient mismatch k = 3 and the `hard` and `extreme` navigation-noise presets (parts 4 and 8 ran
# them at 20 episodes: navigation noise was the one stressor that broke station keeping there) -, each from the
# nominal level, for the model-based controllers: the NMPC with the nominal model, the offset-free NMPC with the
# four-axis disturbance estimate, the oracle NMPC with the true plant and LOS/PID; 4 controllers x 5 cells x 100
# episodes = 2,000 episodes. The two-axis offset-free NMPC, which part 19 found no different from the four-axis one on
# this task, is not rerun. Their `nominal` rows are parts 11 and 19; the learned policies' rows on the same episodes
# are part 25's (episode i of every cell uses seed i in all of them).
#
#   python -m agents.study studies/mpc_vs_rl_part24.yaml --out studies/results/mpc_vs_rl_part24 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part24
name: mpc_vs_rl_part24
description: >-
  StationKeeping-v2 at 100 episodes per cell: NMPC (nominal model, offset-free with a four-axis disturbance
  estimate, oracle with the true plant) and LOS/PID in a Gauss-Markov current of 0.2 and 0.4 m/s, under plant
  coefficient mismatch k = 3 and under the hard and extreme navigation-noise presets, each from the nominal level.
  Episode i of every cell uses seed i.
episodes: 100
seed: 0
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free-4dof, type: mpc, options: {offset_free: true, disturbance_axes: [surge, sway, heave, yaw]}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
envs:
  - auv_env/StationKeeping-v2
scenarios: []
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.2, 0.4]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [3.0]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
compare:
  - [nmpc-offset-free-4dof, nmpc]
  - [nmpc, los-pid]
  - [nmpc-oracle, nmpc]
