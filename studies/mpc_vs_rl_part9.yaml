# Part 9 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing-v1, SAC against PPO trained on the same
# distribution (+/-20 % coefficient randomisation, the OU sway disturbance), 3 SAC and 5 PPO training seeds, with the
# nominal-model NMPC as the anchor, at every level and over current speed (to 0.8 m/s), plant mismatch, unknown loads
# and navigation noise; 20 episodes per cell.
#
#   python studies/train_rl_variants.py --variants sac --envs PathFollowing --seeds 0,1,2 --timesteps 100000
#   (seed 0 ran with --timesteps 300000 and was stopped with Ctrl-C at 100k steps)
#   (ppo_rand: python studies/train_rl_variants.py --variants ppo_rand --envs PathFollowing --timesteps 600000)
#   python -m agents.study studies/mpc_vs_rl_part9.yaml --out studies/results/mpc_vs_rl_part9 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part9
name: mpc_vs_rl_part9
description: >-
  PathFollowing-v1: SAC and PPO, both trained with +/-20 % coefficient randomisation (3 and 5 training
  seeds), and the nominal-model NMPC, at every level and over current speed, plant mismatch, unknown loads and
  navigation noise. Episode i of every cell uses seed i.
episodes: 20
seed: 0
controllers:
  - {name: nmpc, type: mpc}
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
envs:
  - auv_env/PathFollowing-v1
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.0, 0.2, 0.4, 0.6, 0.8]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.0, 2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.0, 0.15, 0.3]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [perfect, hard, extreme]
compare:
  - [sac.PathFollowing.s0, ppo-rand.PathFollowing.s0]
  - [sac.PathFollowing.s1, ppo-rand.PathFollowing.s1]
  - [sac.PathFollowing.s2, ppo-rand.PathFollowing.s2]
  - [sac.PathFollowing.s0, nmpc]
  - [sac.PathFollowing.s1, nmpc]
  - [sac.PathFollowing.s2, nmpc]
