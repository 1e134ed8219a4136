# Part 35 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): Waypoint-v1's one-stressor sweeps at the full study's 100
# episodes per cell for the two PPO variants part 31 did not run - PPO trained on the nominal plant and PPO with +-20 %
# coefficient randomisation, 5 training seeds each, part 10's variants retrained (300k steps) - in part 31's cells:
# Gauss-Markov currents of 0.2 and 0.4 m/s, coefficient mismatch k = 2 and 3, unknown loads up to 15 % and the `hard`
# and `extreme` navigation-noise presets, each from the nominal level; and the nominal level itself, which checks the
# retrained policies against part 10's episodes. 10 policies x 8 cells x 100 episodes = 8,000 episodes. The model-based
# controllers and PPO on `moderate` ran the same episodes in parts 10 and 31 (episode i of every cell uses seed i).
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand --envs Waypoint --timesteps 300000
#   python -m agents.study studies/mpc_vs_rl_part35.yaml --out studies/results/mpc_vs_rl_part35 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part35
name: mpc_vs_rl_part35
description: >-
  Waypoint-v1 at 100 episodes per cell: PPO trained on the nominal plant and PPO with +-20 % coefficient randomisation
  (5 training seeds each, 300k steps) at the nominal level, in Gauss-Markov currents of 0.2 and 0.4 m/s, under plant
  coefficient mismatch k = 2 and 3, under unknown loads up to 15 % of each axis' authority and under the hard and
  extreme navigation-noise presets, each from the nominal level. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # ppo_nominal: PPO on the nominal plant
  - {name: ppo-nominal.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed0}
  - {name: ppo-nominal.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed1}
  - {name: ppo-nominal.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed2}
  - {name: ppo-nominal.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed3}
  - {name: ppo-nominal.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_nominal/Waypoint-v1/seed4}
  # ppo_rand: PPO with +-20 % coefficient randomisation
  - {name: ppo-rand.Waypoint.s0, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed0}
  - {name: ppo-rand.Waypoint.s1, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed1}
  - {name: ppo-rand.Waypoint.s2, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed2}
  - {name: ppo-rand.Waypoint.s3, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed3}
  - {name: ppo-rand.Waypoint.s4, path: ../runs/mpc_vs_rl/ppo_rand/Waypoint-v1/seed4}
envs:
  - auv_env/Waypoint-v1
scenarios: [nominal]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.2, 0.4]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.15]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
compare:
  - [ppo-rand.Waypoint.s0, ppo-nominal.Waypoint.s0]
  - [ppo-rand.Waypoint.s1, ppo-nominal.Waypoint.s1]
  - [ppo-rand.Waypoint.s2, ppo-nominal.Waypoint.s2]
  - [ppo-rand.Waypoint.s3, ppo-nominal.Waypoint.s3]
  - [ppo-rand.Waypoint.s4, ppo-nominal.Waypoint.s4]
