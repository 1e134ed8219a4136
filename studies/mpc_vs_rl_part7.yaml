# Part 7 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): DepthHeading-v3, does coefficient randomisation help?
# PPO trained on the nominal plant against PPO trained with +/-20 % coefficient randomisation (5 training seeds
# each) at every level and over the plant mismatch, beside the model-based controllers; 20 episodes per cell.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand --envs DepthHeading --timesteps 400000
#   python -m agents.study studies/mpc_vs_rl_part7.yaml --out studies/results/mpc_vs_rl_part7 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part7
name: mpc_vs_rl_part7
description: >-
  DepthHeading-v3: NMPC (nominal model, offset-free, oracle with the true plant), LOS/PID, PPO trained on the
  nominal plant and PPO trained with +/-20 % coefficient randomisation (5 training seeds each), at every level and
  over the plant mismatch. Episode i of every cell uses seed i.
episodes: 20
seed: 0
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
envs:
  - auv_env/DepthHeading-v3
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.0, 2.0, 3.0]
compare:
  - [nmpc-offset-free, nmpc]
  - [nmpc, los-pid]
  - [ppo-rand.DepthHeading.s0, ppo-nominal.DepthHeading.s0]
  - [ppo-rand.DepthHeading.s1, ppo-nominal.DepthHeading.s1]
  - [ppo-rand.DepthHeading.s2, ppo-nominal.DepthHeading.s2]
  - [ppo-rand.DepthHeading.s3, ppo-nominal.DepthHeading.s3]
  - [ppo-rand.DepthHeading.s4, ppo-nominal.DepthHeading.s4]
  - [ppo-nominal.DepthHeading.s0, nmpc]
  - [ppo-nominal.DepthHeading.s1, nmpc]
  - [ppo-nominal.DepthHeading.s2, nmpc]
  - [ppo-nominal.DepthHeading.s3, nmpc]
  - [ppo-nominal.DepthHeading.s4, nmpc]
