# Part 13 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing-v1, SAC with +/-20 % coefficient
# randomisation against PPO trained on the same distribution (5 training seeds each), on part 12's cells (the four
# levels and the Gauss-Markov current at 0.4 and 0.6 m/s) and episodes, 100 per cell; 10 controllers x 6 cells x 100
# episodes = 6,000 episodes. The model-based controllers' rows on the same episodes are part 12's (episode i
# of every cell uses seed i in both parts); PPO's here are part 12's rows again (the same policies and chunks).
#
#   python studies/train_rl_variants.py --variants sac --envs PathFollowing --timesteps 100000
#   (ppo_rand: python studies/train_rl_variants.py --variants ppo_rand --envs PathFollowing --timesteps 600000)
#   python -m agents.study studies/mpc_vs_rl_part13.yaml --out studies/results/mpc_vs_rl_part13 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part13
name: mpc_vs_rl_part13
description: >-
  PathFollowing-v1 at 100 episodes per cell: SAC with +/-20 % coefficient randomisation against PPO trained on the
  same distribution (5 training seeds each), at every level and in a Gauss-Markov current of 0.4 and
  0.6 m/s (part 12's cells; its model-based controllers ran on the same episodes). Episode i of every cell uses
  seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # ppo_rand: PPO with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped config)
  - {name: ppo-rand.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed0}
  - {name: ppo-rand.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed1}
  - {name: ppo-rand.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed2}
  - {name: ppo-rand.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed3}
  - {name: ppo-rand.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed4}
  # sac: SAC with +/-20 % coefficient randomisation (the shipped config)
  - {name: sac.PathFollowing.s0, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed0}
  - {name: sac.PathFollowing.s1, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed1}
  - {name: sac.PathFollowing.s2, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed2}
  - {name: sac.PathFollowing.s3, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed3}
  - {name: sac.PathFollowing.s4, path: ../runs/mpc_vs_rl/sac/PathFollowing-v1/seed4}
envs:
  - auv_env/PathFollowing-v1
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.4, 0.6]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
compare:
  - [sac.PathFollowing.s0, ppo-rand.PathFollowing.s0]
  - [sac.PathFollowing.s1, ppo-rand.PathFollowing.s1]
  - [sac.PathFollowing.s2, ppo-rand.PathFollowing.s2]
  - [sac.PathFollowing.s3, ppo-rand.PathFollowing.s3]
  - [sac.PathFollowing.s4, ppo-rand.PathFollowing.s4]
