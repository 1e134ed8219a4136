# Part 32 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing-v1, SAC trained on the moderate level's
# distribution (part 29's 5 runs, continued from 161k-163k to the issue's 300k-step budget with their replay buffers)
# on part 29's cells - the levels, Gauss-Markov currents of 0.6 and 0.8 m/s and the `hard` and `extreme`
# navigation-noise presets; 5 policies x 8 cells x 100 episodes = 4,000 episodes. They replace part 29's rows of the
# same runs at 161k-163k steps (the study loads each run's best model, chosen by its training evaluations). Its
# twins, PPO on `moderate`, ran the same episodes in parts 21 and 30, and the model-based controllers in parts 12,
# 19, 22 and 30 (episode i of every cell uses seed i in all of them).
#
#   python studies/train_rl_variants.py --variants sac_moderate --envs PathFollowing --timesteps 200000 --jobs 5
#   python studies/train_rl_variants.py --variants sac_moderate --envs PathFollowing --resume --timesteps 300000 --jobs 5
#   python -m agents.study studies/mpc_vs_rl_part32.yaml --out studies/results/mpc_vs_rl_part32 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part32
name: mpc_vs_rl_part32
description: >-
  PathFollowing-v1 at 100 episodes per cell: SAC trained on the moderate level's distribution for 300k steps (5
  training seeds), at every level, in Gauss-Markov currents of 0.6 and 0.8 m/s and under the hard and extreme
  navigation-noise presets. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # sac_moderate: SAC on the moderate level's distribution (the same as ppo_moderate's)
  - {name: sac-moderate.PathFollowing.s0, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed0}
  - {name: sac-moderate.PathFollowing.s1, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed1}
  - {name: sac-moderate.PathFollowing.s2, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed2}
  - {name: sac-moderate.PathFollowing.s3, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed3}
  - {name: sac-moderate.PathFollowing.s4, path: ../runs/mpc_vs_rl/sac_moderate/PathFollowing-v1/seed4}
envs:
  - auv_env/PathFollowing-v1
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.6, 0.8]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [hard, extreme]
