# Part 54 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): DepthHeading-v3's remaining intermediate sweep points of
# the study's grid - coefficient mismatch k = 1.25 and unknown constant loads up to 5, 10 and 20 % of each axis'
# authority, each from the nominal level (k = 1.5 and the `moderate` navigation noise ran in parts 34 and 39) - for
# part 47's controllers: the NMPC with the nominal model, the offset-free NMPC with the four-axis disturbance estimate,
# the oracle NMPC with the true plant, LOS/PID, the four policy families trained on the moderate level's distribution
# (memoryless, recurrent and frame-stacked PPO of part 17, SAC of part 20) and part 39's SAC with +/-20 % coefficient
# randomisation (5 training seeds each); 29 controllers x 4 cells x 100 episodes = 11,600 episodes. Episode i of every
# cell uses seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --variants ppo_moderate,ppo_memory,ppo_stack --envs DepthHeading --timesteps 400000
#   python studies/train_rl_variants.py --variants sac_moderate --envs DepthHeading --timesteps 100000
#   python studies/train_rl_variants.py --variants sac --envs DepthHeading --timesteps 60000
#   python -m agents.study studies/mpc_vs_rl_part54.yaml --out studies/results/mpc_vs_rl_part54 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part54
name: mpc_vs_rl_part54
description: >-
  DepthHeading-v3 at 100 episodes per cell under plant coefficient mismatch k = 1.25 and unknown constant loads up to
  5, 10 and 20 % of each axis' thrust authority, each from the nominal level: NMPC (nominal model, offset-free with a
  four-axis disturbance estimate, oracle with the true plant), LOS/PID, PPO trained on the moderate level's
  distribution (memoryless, recurrent, frame-stacked), SAC on the moderate level's distribution and SAC with +/-20 %
  coefficient randomisation (5 training seeds each). Episode i of every cell uses seed i.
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
  # sac: SAC with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped SAC config)
  - {name: sac.DepthHeading.s0, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed0}
  - {name: sac.DepthHeading.s1, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed1}
  - {name: sac.DepthHeading.s2, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed2}
  - {name: sac.DepthHeading.s3, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed3}
  - {name: sac.DepthHeading.s4, path: ../runs/mpc_vs_rl/sac/DepthHeading-v3/seed4}
envs:
  - auv_env/DepthHeading-v3
scenarios: []
sweeps:
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.25]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.05, 0.1, 0.2]
compare:
  - [nmpc-offset-free-4dof, nmpc]
  - [nmpc, los-pid]
  - [nmpc-oracle, nmpc]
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
  - [sac.DepthHeading.s0, sac-moderate.DepthHeading.s0]
  - [sac.DepthHeading.s1, sac-moderate.DepthHeading.s1]
  - [sac.DepthHeading.s2, sac-moderate.DepthHeading.s2]
  - [sac.DepthHeading.s3, sac-moderate.DepthHeading.s3]
  - [sac.DepthHeading.s4, sac-moderate.DepthHeading.s4]
