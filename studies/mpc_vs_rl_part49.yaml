# Part 49 of the MPC-vs-RL study (studies/mpc_vs_rl.yaml): StationKeeping-v2, part 48's recurrent PPO on the
# moderate level's distribution (5 training seeds, 500k steps) in Gauss-Markov currents of 0.9 and 1.0 m/s, from the
# nominal level, with the speed limited to 1.0 m/s as in part 41, which ran the model-based controllers, PPO nominal,
# +/-20 % randomised, on `moderate` and frame-stacked, and SAC on `moderate` on the same episodes (episode i of every
# cell uses seed i); 5 policies x 2 cells x 100 episodes = 1,000 episodes.
#
#   python studies/train_rl_variants.py --variants ppo_memory --envs StationKeeping --timesteps 500000
#   python -m agents.study studies/mpc_vs_rl_part49.yaml --out studies/results/mpc_vs_rl_part49 --workers 2
#   python -m agents.study report studies/results/mpc_vs_rl_part49
name: mpc_vs_rl_part49
description: >-
  StationKeeping-v2 at 100 episodes per cell in Gauss-Markov currents of 0.9 and 1.0 m/s (speed limited to 1.0 m/s,
  about the vehicle's top speed), from the nominal level: recurrent PPO (LSTM) trained on the moderate level's
  distribution (5 training seeds). Episode i of every cell uses seed i.
episodes: 100
seed: 0
batch_episodes: 25
controllers:
  # ppo_memory: recurrent PPO (sb3-contrib, LSTM; agents/configs/recurrent_ppo.yaml) on the moderate distribution
  - {name: ppo-memory.StationKeeping.s0, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed0}
  - {name: ppo-memory.StationKeeping.s1, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed1}
  - {name: ppo-memory.StationKeeping.s2, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed2}
  - {name: ppo-memory.StationKeeping.s3, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed3}
  - {name: ppo-memory.StationKeeping.s4, path: ../runs/mpc_vs_rl/ppo_memory/StationKeeping-v2/seed4}
envs:
  - auv_env/StationKeeping-v2
scenarios: []
sweeps:
  - name: current-speed     # Gauss-Markov current (random direction per episode), mean speed in m/s
    stressor: current.mean_speed
    values: [0.9, 1.0]
    base: {current: {kind: gauss_markov, speed_bounds: [0.0, 1.0]}}
