# Part 3 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): DepthHeading-v3, the autopilot task with the reference
# preview (v3) that gives a policy the look-ahead the NMPC has. The four model-based controllers and PPO nominal /
# PPO on the moderate level x 5 training seeds, the four levels, the mismatch and the navigation-noise sweeps;
# 20 episodes per cell.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_moderate --envs DepthHeading --timesteps 400000
#   python -m agents.study studies/mpc_vs_rl_part3.yaml --out studies/results/mpc_vs_rl_part3 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part3
name: mpc_vs_rl_part3
description: >-
  DepthHeading-v3: NMPC (nominal model, offset-free, oracle with the true plant), LOS/PID, PPO trained on the
  nominal plant and PPO trained on the moderate level's distribution (5 training seeds each), at every level, over
  the plant mismatch and over the navigation noise. Episode i of every cell uses seed i.
episodes: 20
seed: 0
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free, type: mpc, options: {offset_free: true}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
  - {name: ppo-nominal.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed0}
  - {name: ppo-nominal.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed1}
  - {name: ppo-nominal.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed2}
  - {name: ppo-nominal.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed3}
  - {name: ppo-nominal.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed4}
  - {name: ppo-moderate.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed0}
  - {name: ppo-moderate.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed1}
  - {name: ppo-moderate.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed2}
  - {name: ppo-moderate.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed3}
  - {name: ppo-moderate.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed4}
envs:
  - auv_env/DepthHeading-v3
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.0, 1.5, 2.0, 3.0]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [perfect, moderate, hard, extreme]
compare:
  - [nmpc-offset-free, nmpc]
  - [nmpc, los-pid]
  - [ppo-moderate.DepthHeading.s0, ppo-nominal.DepthHeading.s0]
  - [ppo-moderate.DepthHeading.s1, ppo-nominal.DepthHeading.s1]
  - [ppo-moderate.DepthHeading.s2, ppo-nominal.DepthHeading.s2]
  - [ppo-moderate.DepthHeading.s3, ppo-nominal.DepthHeading.s3]
  - [ppo-moderate.DepthHeading.s4, ppo-nominal.DepthHeading.s4]
  - [ppo-nominal.DepthHeading.s0, nmpc]
  - [ppo-nominal.DepthHeading.s1, nmpc]
  - [ppo-nominal.DepthHeading.s2, nmpc]
  - [ppo-nominal.DepthHeading.s3, nmpc]
  - [ppo-nominal.DepthHeading.s4, nmpc]
