# Part 14 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): DepthHeading-v3 at the full study's 100 episodes per
# cell - the four levels, where parts 3 and 7 (20 episodes) separated the controllers at `moderate` and `hard`, and
# two one-stressor sweeps from `nominal` that ask what the levels combine: unknown constant loads (what offset-free
# estimation is for) and a 3-step actuation delay (which a memoryless policy cannot see) -, with PPO trained on the
# nominal plant, with +/-20 % coefficient randomisation and on the moderate level's distribution (5 training seeds
# each); 19 controllers x 7 cells x 100 episodes = 13,300 episodes. The policies' episodes run in chunks of 25
# through the native vector env (batch_episodes).
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand,ppo_moderate --envs DepthHeading \
#       --timesteps 400000                                  # 2-5 min per run on one core
#   python -m agents.study studies/mpc_vs_rl_part14.yaml --out studies/results/mpc_vs_rl_part14 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part14
name: mpc_vs_rl_part14
description: >-
  DepthHeading-v3 at 100 episodes per cell: NMPC (nominal model, offset-free, oracle with the true plant), LOS/PID
  and PPO trained on the nominal plant, with +/-20 % coefficient randomisation and on the moderate level's
  distribution (5 training seeds each), at every level, under unknown constant loads of 15 and 30 % of the thrust
  authority and under a 3-step actuation delay. Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  - {name: nmpc, type: mpc}
  - {name: nmpc-offset-free, type: mpc, options: {offset_free: true}}
  - {name: nmpc-oracle, type: mpc, options: {oracle: true}}
  - {name: los-pid, type: pid}
  # ppo_nominal: PPO on the nominal plant (no coefficient randomisation; the default OU sway disturbance)
  - {name: ppo-nominal.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed0}
  - {name: ppo-nominal.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed1}
  - {name: ppo-nominal.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed2}
  - {name: ppo-nominal.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed3}
  - {name: ppo-nominal.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_nominal/DepthHeading-v3/seed4}
  # ppo_rand: PPO with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped config)
  - {name: ppo-rand.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed0}
  - {name: ppo-rand.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed1}
  - {name: ppo-rand.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed2}
  - {name: ppo-rand.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed3}
  - {name: ppo-rand.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_rand/DepthHeading-v3/seed4}
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults,
  # navigation noise, one-step delay)
  - {name: ppo-moderate.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed0}
  - {name: ppo-moderate.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed1}
  - {name: ppo-moderate.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed2}
  - {name: ppo-moderate.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed3}
  - {name: ppo-moderate.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed4}
envs:
  - auv_env/DepthHeading-v3
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: loads             # unknown constant loads (surge, W - B, yaw), +/- this fraction of the thrust authority
    stressor: loads
    values: [0.15, 0.3]
  - name: delay             # actuation delay in control steps (the first k apply zero thrust)
    stressor: delay
    values: [3]
compare:
  - [nmpc-offset-free, nmpc]
  - [nmpc, los-pid]
  - [ppo-rand.DepthHeading.s0, ppo-nominal.DepthHeading.s0]
  - [ppo-rand.DepthHeading.s1, ppo-nominal.DepthHeading.s1]
  - [ppo-rand.DepthHeading.s2, ppo-nominal.DepthHeading.s2]
  - [ppo-rand.DepthHeading.s3, ppo-nominal.DepthHeading.s3]
  - [ppo-rand.DepthHeading.s4, ppo-nominal.DepthHeading.s4]
  - [ppo-moderate.DepthHeading.s0, ppo-nominal.DepthHeading.s0]
  - [ppo-moderate.DepthHeading.s1, ppo-nominal.DepthHeading.s1]
  - [ppo-moderate.DepthHeading.s2, ppo-nominal.DepthHeading.s2]
  - [ppo-moderate.DepthHeading.s3, ppo-nominal.DepthHeading.s3]
  - [ppo-moderate.DepthHeading.s4, ppo-nominal.DepthHeading.s4]
  # learned against model-based: the nominal-model NMPC and LOS/PID as the anchors
  - [ppo-nominal.DepthHeading.s0, nmpc]
  - [ppo-nominal.DepthHeading.s1, nmpc]
  - [ppo-nominal.DepthHeading.s2, nmpc]
  - [ppo-nominal.DepthHeading.s3, nmpc]
  - [ppo-nominal.DepthHeading.s4, nmpc]
  - [ppo-rand.DepthHeading.s0, nmpc]
  - [ppo-rand.DepthHeading.s1, nmpc]
  - [ppo-rand.DepthHeading.s2, nmpc]
  - [ppo-rand.DepthHeading.s3, nmpc]
  - [ppo-rand.DepthHeading.s4, nmpc]
  - [ppo-moderate.DepthHeading.s0, nmpc]
  - [ppo-moderate.DepthHeading.s1, nmpc]
  - [ppo-moderate.DepthHeading.s2, nmpc]
  - [ppo-moderate.DepthHeading.s3, nmpc]
  - [ppo-moderate.DepthHeading.s4, nmpc]
  - [ppo-moderate.DepthHeading.s0, los-pid]
  - [ppo-moderate.DepthHeading.s1, los-pid]
  - [ppo-moderate.DepthHeading.s2, los-pid]
  - [ppo-moderate.DepthHeading.s3, los-pid]
  - [ppo-moderate.DepthHeading.s4, los-pid]
oracle: nmpc-oracle
