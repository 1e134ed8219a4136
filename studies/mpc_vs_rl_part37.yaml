# Part 37 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PathFollowing-v1, SAC trained on the moderate level's
# distribution (part 32's five 300k-step runs, loaded by their best models) on PathFollowing's remaining one-stressor
# cells - a Gauss-Markov current of 0.2 and 0.4 m/s, coefficient mismatch k = 2 and 3, unknown loads of 15 % -, each
# from the nominal level. With parts 29 and 32 this puts SAC on `moderate` on every PathFollowing cell of the study but
# the 30 % loads.
# Part 16 ran PPO on these cells with part 12's policies, which were not kept; part 21 retrained them (nominal, +/-20 %,
# on `moderate`, frame-stacked on `moderate`), and they run here too, so every SAC policy has its same-session PPO
# twin; 25 policies x 5 cells x 100 episodes = 12,500 episodes. The model-based controllers ran the same episodes in
# parts 12, 16 and 23 (episode i of every cell uses seed i in all of them).
#
#   python studies/train_rl_variants.py --variants sac_moderate --envs PathFollowing --timesteps 200000 --jobs 5
#   python studies/train_rl_variants.py --variants sac_moderate --envs PathFollowing --resume --timesteps 300000 --jobs 5
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand,ppo_moderate,ppo_stack \
#       --envs PathFollowing --timesteps 600000          # part 21's policies
#   python -m agents.study studies/mpc_vs_rl_part37.yaml --out studies/results/mpc_vs_rl_part37 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part37
name: mpc_vs_rl_part37
description: >-
  PathFollowing-v1 at 100 episodes per cell: SAC trained on the moderate level's distribution for 300k steps and part
  21's PPO policies (nominal, +/-20 % coefficient randomisation, moderate level, frame-stacked on the moderate level;
  600k steps), 5 training seeds each, in a Gauss-Markov current of 0.2 and 0.4 m/s, under plant coefficient mismatch k
  = 2 and 3 and under unknown constant loads of 15 % of the thrust authority (the cells of parts 12, 16 and 23, on
  their episodes). Episode i of every cell uses seed i.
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
  # ppo_nominal: PPO on the nominal plant (no coefficient randomisation; the default OU sway disturbance); part 21's runs
  - {name: ppo-nominal.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed0}
  - {name: ppo-nominal.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed1}
  - {name: ppo-nominal.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed2}
  - {name: ppo-nominal.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed3}
  - {name: ppo-nominal.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_nominal/PathFollowing-v1/seed4}
  # ppo_rand: PPO with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped config); part 21's runs
  - {name: ppo-rand.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed0}
  - {name: ppo-rand.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed1}
  - {name: ppo-rand.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed2}
  - {name: ppo-rand.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed3}
  - {name: ppo-rand.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_rand/PathFollowing-v1/seed4}
  # ppo_moderate: PPO on the moderate level's distribution; part 21's runs
  - {name: ppo-moderate.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed0}
  - {name: ppo-moderate.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed1}
  - {name: ppo-moderate.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed2}
  - {name: ppo-moderate.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed3}
  - {name: ppo-moderate.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_moderate/PathFollowing-v1/seed4}
  # ppo_stack: PPO on the moderate distribution seeing its last 4 observations (frame stacking); part 21's runs
  - {name: ppo-stack.PathFollowing.s0, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed0}
  - {name: ppo-stack.PathFollowing.s1, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed1}
  - {name: ppo-stack.PathFollowing.s2, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed2}
  - {name: ppo-stack.PathFollowing.s3, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed3}
  - {name: ppo-stack.PathFollowing.s4, path: ../runs/mpc_vs_rl/ppo_stack/PathFollowing-v1/seed4}
envs:
  - auv_env/PathFollowing-v1
scenarios: []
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
compare:
  - [sac-moderate.PathFollowing.s0, ppo-moderate.PathFollowing.s0]
  - [sac-moderate.PathFollowing.s1, ppo-moderate.PathFollowing.s1]
  - [sac-moderate.PathFollowing.s2, ppo-moderate.PathFollowing.s2]
  - [sac-moderate.PathFollowing.s3, ppo-moderate.PathFollowing.s3]
  - [sac-moderate.PathFollowing.s4, ppo-moderate.PathFollowing.s4]
  - [ppo-rand.PathFollowing.s0, ppo-nominal.PathFollowing.s0]
  - [ppo-rand.PathFollowing.s1, ppo-nominal.PathFollowing.s1]
  - [ppo-rand.PathFollowing.s2, ppo-nominal.PathFollowing.s2]
  - [ppo-rand.PathFollowing.s3, ppo-nominal.PathFollowing.s3]
  - [ppo-rand.PathFollowing.s4, ppo-nominal.PathFollowing.s4]
  - [ppo-moderate.PathFollowing.s0, ppo-nominal.PathFollowing.s0]
  - [ppo-moderate.PathFollowing.s1, ppo-nominal.PathFollowing.s1]
  - [ppo-moderate.PathFollowing.s2, ppo-nominal.PathFollowing.s2]
  - [ppo-moderate.PathFollowing.s3, ppo-nominal.PathFollowing.s3]
  - [ppo-moderate.PathFollowing.s4, ppo-nominal.PathFollowing.s4]
  - [ppo-stack.PathFollowing.s0, ppo-moderate.PathFollowing.s0]
  - [ppo-stack.PathFollowing.s1, ppo-moderate.PathFollowing.s1]
  - [ppo-stack.PathFollowing.s2, ppo-moderate.PathFollowing.s2]
  - [ppo-stack.PathFollowing.s3, ppo-moderate.PathFollowing.s3]
  - [ppo-stack.PathFollowing.s4, ppo-moderate.PathFollowing.s4]
