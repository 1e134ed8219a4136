"""PPO training throughput of the shipped Waypoint config against today's (issue 12), at equal timesteps.

    python benchmarks/ppo_throughput.py [--timesteps 200000] [--trials 3] [--eval-episodes 50]
        [--candidate KEY=VALUE ...] [--quick]

Each trial trains both configs with the same seed and budget, alternately (A B, then B A, ...) so that a change
in machine load hits both: ``today`` is the config before issue 12 (16 native-vector envs, n_steps 256,
batch 512, 10 epochs, SB3's per-tensor Adam, torch.distributions' argument checks on) and ``candidate`` the
shipped ``agents/configs/ppo.yaml`` Waypoint entry (with the fused Adam ``agents.training.algorithm_kwargs`` asks
for, and the checks off as train.py has them) with the ``--candidate`` overrides. Throughput
is environment steps per second of ``model.learn`` (collection and updates; no periodic evaluation); sample
efficiency is the success rate of the final policy on the same fixed evaluation seeds, scored by
``agents.evaluate.run_episodes``. Prints per-trial rows, then medians, the steps/s ratio and the success rates.
Run it on a quiet machine (2 cores: ``taskset -c 0,1``); ``--quick`` only checks that it works.
"""

from __future__ import annotations

import argparse
import copy
import os
import statistics
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

ENV_ID = "auv_env/Waypoint-v1"
TODAY = {"n_envs": 16, "n_steps": 256, "batch_size": 512, "n_epochs": 10}
GOAL = 10_000


def train_once(config: dict, seed: int, timesteps: int, episodes: int, checks: bool = False) -> dict:
    """Train one config for ``timesteps`` (rounded up to whole rollouts), time it, score the final policy.

    ``checks``: keep torch.distributions' argument checks on (as before issue 12); train.py turns them off.
    """
    import contextlib

    from stable_baselines3 import PPO

    import auv_env
    from agents.evaluate import run_episodes
    from agents.runs import NormalizedPolicy
    from agents.training import EVAL_SEED, algorithm_kwargs, make_training_env, without_distribution_checks, wrap_env

    venv = wrap_env(make_training_env("ppo", ENV_ID, config["n_envs"], seed, config["env_kwargs"]), "ppo", config,
                    True)
    model = PPO(env=venv, seed=seed, device="cpu", **algorithm_kwargs("ppo", config, venv.action_space.shape[0]))
    with contextlib.nullcontext() if checks else without_distribution_checks():
        start = time.perf_counter()
        model.learn(total_timesteps=timesteps, progress_bar=False)
        seconds = time.perf_counter() - start
    normalizer = copy.deepcopy(model.get_vec_normalize_env())
    if normalizer is not None:
        normalizer.training, normalizer.norm_reward = False, False
    policy = NormalizedPolicy(model, normalizer, config.get("frame_stack") or 1)
    rows = run_episodes(policy, auv_env.make(ENV_ID, **config["env_kwargs"]), episodes, EVAL_SEED)["rows"]
    return {"steps": int(model.num_timesteps), "seconds": seconds, "fps": model.num_timesteps / seconds,
            "success": sum(r["success"] for r in rows) / len(rows)}


def main(argv: list[str] | None = None) -> int:
    """Run the interleaved trials and print the comparison."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--timesteps", type=int, default=200_000)
    parser.add_argument("--trials", type=int, default=3, help="training seeds 0..trials-1, both configs each")
    parser.add_argument("--eval-episodes", type=int, default=50)
    parser.add_argument("--candidate", action="append", default=[], metavar="KEY=VALUE",
                        help="override of the shipped config (YAML value), e.g. n_envs=128")
    parser.add_argument("--quick", action="store_true", help="20,000 steps, 1 trial, 5 episodes: a smoke run")
    args = parser.parse_args(argv)
    if args.quick:
        args.timesteps, args.trials, args.eval_episodes = 20_000, 1, 5
    import torch

    from agents.training import ON_POLICY_ADAM_EPS, ConfigError, load_config, parse_overrides

    torch.set_num_threads(1)
    try:
        configs = {"today": load_config("ppo", ENV_ID, overrides=TODAY),
                   "candidate": load_config("ppo", ENV_ID, overrides=parse_overrides(args.candidate))}
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    # today's optimizer: SB3's own Adam (a loop over the tensors), which explicit optimizer_kwargs keep
    configs["today"]["policy_kwargs"] = {**configs["today"]["policy_kwargs"],
                                         "optimizer_kwargs": {"eps": ON_POLICY_ADAM_EPS}}
    for name, config in configs.items():
        shown = {k: config[k] for k in ("n_envs", "n_steps", "batch_size", "n_epochs", "learning_rate")}
        shown["optimizer_kwargs"] = config["policy_kwargs"].get("optimizer_kwargs", "fused (the default)")
        print(f"{name}: {shown}")
    print(f"\n{ENV_ID}, {args.timesteps} steps per run, success on {args.eval_episodes} fixed seeds, "
          f"torch threads 1, {os.cpu_count()} CPUs visible\n")
    print("| trial | config | steps | seconds | steps/s | success |\n| --- | --- | --- | --- | --- | --- |")
    results: dict[str, list[dict]] = {name: [] for name in configs}
    for trial in range(args.trials):
        order = list(configs) if trial % 2 == 0 else list(configs)[::-1]
        for name in order:
            r = train_once(configs[name], trial, args.timesteps, args.eval_episodes, checks=name == "today")
            results[name].append(r)
            print(f"| {trial} | {name} | {r['steps']} | {r['seconds']:.1f} | {r['fps']:,.0f} | {r['success']:.0%} |",
                  flush=True)
    fps = {name: statistics.median(r["fps"] for r in rs) for name, rs in results.items()}
    success = {name: statistics.mean(r["success"] for r in rs) for name, rs in results.items()}
    print(f"\nmedian steps/s: today {fps['today']:,.0f}, candidate {fps['candidate']:,.0f} "
          f"(ratio {fps['candidate'] / fps['today']:.2f}x; goal >= {GOAL:,} steps/s on 2 cores)")
    print(f"mean success at {args.timesteps} steps: today {success['today']:.0%}, "
          f"candidate {success['candidate']:.0%} ({args.trials} seeds x {args.eval_episodes} episodes)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
