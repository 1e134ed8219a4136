# Part 56 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): PPO trained on the nominal plant and PPO with +/-20 %
# coefficient randomisation on DepthHeading-v3, retrained (part 14's policies are lost), on every DepthHeading cell
# of the study's grid - the four levels, Gauss-Markov currents of 0.2-0.8 m/s, coefficient mismatch k = 1.25-3,
# unknown constant loads up to 5-30 % of each axis' authority, navigation noise `moderate`/`hard`/`extreme`, each from
# the nominal level - plus part 14's 15 % loads and 3-step actuation delay, against PPO on the moderate level's
# distribution (part 17's retraining of part 14's command, run in parts 17, 20, 34, 47 and 54; rerun here so that the
# three families pair within the part, its episodes repeating the earlier parts'). The model-based controllers ran
# every one of these cells in parts 14, 18, 34, 47 and 54 with the same episode seeds; they are not rerun.
# 15 controllers x 21 cells x 100 episodes = 31,500 episodes.
# Episode i of every cell uses seed i, as in the other parts.
#
#   python studies/train_rl_variants.py --variants ppo_nominal,ppo_rand --envs DepthHeading --timesteps 400000
#   python studies/train_rl_variants.py --variants ppo_moderate --envs DepthHeading --timesteps 400000
#   python -m agents.study studies/mpc_vs_rl_part56.yaml --out studies/results/mpc_vs_rl_part56 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part56
name: mpc_vs_rl_part56
description: >-
  DepthHeading-v3 at 100 episodes per cell: PPO trained on the nominal plant, with +/-20 % coefficient randomisation
  and on the moderate level's distribution (5 training seeds each) at every level, in Gauss-Markov currents of
  0.2-0.8 m/s, under coefficient mismatch k = 1.25-3, unknown constant loads of 5-30 % of the thrust authority,
  navigation noise moderate/hard/extreme and a 3-step actuation delay, each from the nominal level. Episode i of
  every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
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
  # ppo_moderate: PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults, navigation noise, one-step delay)
  - {name: ppo-moderate.DepthHeading.s0, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed0}
  - {name: ppo-moderate.DepthHeading.s1, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed1}
  - {name: ppo-moderate.DepthHeading.s2, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed2}
  - {name: ppo-moderate.DepthHeading.s3, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed3}
  - {name: ppo-moderate.DepthHeading.s4, path: ../runs/mpc_vs_rl/ppo_moderate/DepthHeading-v3/seed4}
envs:
  - auv_env/DepthHeading-v3
scenarios: [nominal, moderate, hard, extreme]
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.2, 0.4, 0.6, 0.8]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 0.9]}}
  - name: mismatch-k        # plant coefficients x log-uniform[1/k, k]; controllers keep the nominal set
    stressor: mismatch
    values: [1.25, 1.5, 2.0, 3.0]
  - name: unknown-load      # constant surge/heave/yaw loads up to this fraction of each axis' authority
    stressor: loads
    values: [0.05, 0.1, 0.15, 0.2, 0.3]
  - name: navigation-noise  # auv_env.sensing presets (perfect = the truth is observed)
    stressor: navigation
    values: [moderate, hard, extreme]
  - name: delay             # actuation delay in control steps (the first k apply zero thrust)
    stressor: delay
    values: [3]
compare:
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
  - [ppo-moderate.DepthHeading.s0, ppo-rand.DepthHeading.s0]
  - [ppo-moderate.DepthHeading.s1, ppo-rand.DepthHeading.s1]
  - [ppo-moderate.DepthHeading.s2, ppo-rand.DepthHeading.s2]
  - [ppo-moderate.DepthHeading.s3, ppo-rand.DepthHeading.s3]
  - [ppo-moderate.DepthHeading.s4, ppo-rand.DepthHeading.s4]
