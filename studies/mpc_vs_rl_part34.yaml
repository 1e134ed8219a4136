# Part 34 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): DepthHeading-v3's mismatch and navigation-noise sweeps at
# the full study's 100 episodes per cell (parts 3 and 7 ran them at 20 episodes): coefficient mismatch k = 1.5, 2
# and 3 and navigation noise `moderate`, `hard` and `extreme`, each from the nominal level (k = 1 and `perfect` are
# the nominal level itself, parts 14-20's). The model-based controllers (the NMPC with the nominal model, the
# offset-free NMPC with the four-axis disturbance estimate, the oracle NMPC with the true plant, LOS/PID) and the
# learned policies trained on the moderate level's distribution (5 training seeds each): memoryless PPO, recurrent
# PPO and frame-stacked PPO (part 17's) and SAC (part 20's); 24 controllers x 6 cells x 100 episodes = 14,400
# episodes. Episode i of every cell uses seed i, as in parts 14-20.
#
#   python studies/train_rl_variants.py --variants ppo_moderate,ppo_stack,ppo_memory --envs DepthHeading --timesteps 400000
#   python studies/train_rl_variants.py --variants sac_moderate --envs DepthHeading --timesteps 100000
#   python -m agents.study studies/mpc_vs_rl_part34.yaml --out studies/results/mpc_vs_rl_part34 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part34
name: mpc_vs_rl_part34
description: >-
  DepthHeading-v3 at 100 episodes per cell: NMPC (nominal model, offset-free with a four-axis disturbance estimate,
  oracle with the true plant), LOS/PID and the policies trained on the moderate level's distribution (memoryless,
  recurrent and frame-stacked PPO, SAC; 5 training seeds each) under plant coefficient mismatch k = 1.5, 2 and 3 and
  under navigation noise `moderate`, `hard` and `extreme`, each from the nominal level. Episode i of every cell uses
  seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free-4dof, type: mpc, options: {offset_free: true, disturbance_axes: [surge, sway, heave, yaw]}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults, navigation noise, one-step delay)
  - {name: ppo-moderate.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed0}
  - {name: ppo-moderate.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed1}
  - {name: ppo-moderate.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed2}
  - {name: ppo-moderate.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed3}
  - {name: ppo-moderate.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed4}
  # ppo_memory: recurrent PPO (sb3-contrib, LSTM; agents/configs/recurrent_ppo.yaml) on the moderate distribution
  - {name: ppo-memory.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed0}
  - {name: ppo-memory.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed1}
  - {name: ppo-memory.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed2}
  - {name: ppo-memory.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed3}
  - {name: ppo-memory.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_memory/DepthHeading-v3/seed4}
  # ppo_stack: PPO on the moderate distribution seeing its last 4 observations (VecFrameStack)
  - {name: ppo-stack.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed0}
  - {name: ppo-stack.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed1}
  - {name: ppo-stack.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed2}
  - {name: ppo-stack.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed3}
  - {name: ppo-stack.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_stack/DepthHeading-v3/seed4}
  # sac_moderate: SAC on the moderate level's distribution (the same as ppo_moderate's)
  - {name: sac-moderate.DepthHeading.s0, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed0}
  - {name: sac-moderate.DepthHeading.s1, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed1}
  - {name: sac-moderate.DepthHeading.s2, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed2}
  - {name: sac-moderate.DepthHeading.s3, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed3}
  - {name: sac-moderate.DepthHeading.s4, path: ../runs/mpc_vs_rl/sac_moderate/DepthHeading-v3/seed4}
envs:
  - auv_env/DepthHeading-v3
scenarios: []
sweeps:
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.5, 2.0, 3.0]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [moderate, hard, extreme]
compare:
  - [nmpc-offset-free-4dof, nmpc]
  - [nmpc, los-pid]
  - [nmpc-oracle, nmpc]
  - [ppo-moderate.DepthHeading.s0, nmpc]
  - [ppo-moderate.DepthHeading.s1, nmpc]
  - [ppo-moderate.DepthHeading.s2, nmpc]
  - [ppo-moderate.DepthHeading.s3, nmpc]
  - [ppo-moderate.DepthHeading.s4, nmpc]
  - [ppo-memory.DepthHeading.s0, ppo-moderate.DepthHeading.s0]
  - [ppo-memory.DepthHeading.s1, ppo-moderate.DepthHeading.s1]
  - [ppo-memory.DepthHeading.s2, ppo-moderate.DepthHeading.s2]
  - [ppo-memory.DepthHeading.s3, ppo-moderate.DepthHeading.s3]
  - [ppo-memory.DepthHeading.s4, ppo-moderate.DepthHeading.s4]
  - [ppo-stack.DepthHeading.s0, ppo-moderate.DepthHeading.s0]
  - [ppo-stack.DepthHeading.s1, ppo-moderate.DepthHeading.s1]
  - [ppo-stack.DepthHeading.s2, ppo-moderate.DepthHeading.s2]
  - [ppo-stack.DepthHeading.s3, ppo-moderate.DepthHeading.s3]
  - [ppo-stack.DepthHeading.s4, ppo-moderate.DepthHeading.s4]
  - [sac-moderate.DepthHeading.s0, ppo-moderate.DepthHeading.s0]
  - [sac-moderate.DepthHeading.s1, ppo-moderate.DepthHeading.s1]
  - [sac-moderate.DepthHeading.s2, ppo-moderate.DepthHeading.s2]
  - [sac-moderate.DepthHeading.s3, ppo-moderate.DepthHeading.s3]
  - [sac-moderate.DepthHeading.s4, ppo-moderate.DepthHeading.s4]
