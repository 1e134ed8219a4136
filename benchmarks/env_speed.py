"""Environment throughput, as ratios against references measured in the same run.

* single env through ``gymnasium.make`` (default wrappers) vs ``Pendulum-v1``: steps/s ratio (goal >= 0.7);
* native vector env at 1024 sub-environments: env-steps/s (goal >= 1e6) and the ratio against
  ``SyncVectorEnv`` over the same id (goal >= 30);
* the same vector env with ``scenario=LEVEL`` (default ``hard``: every stressor on) against the nominal one,
  interleaved (goal >= 0.5).

Trials are interleaved and the median is reported; the first trial of each is a warm-up and dropped. ``--clock cpu``
times with the process's CPU time instead of the wall clock: on a machine shared with other jobs it measures this
process's own work (the ratios are what to compare; absolute rates need a quiet machine either way).

``--integrator adaptive|relative`` runs the scenario comparison (both sides) with that integrator (default: each id's
own; DepthHeading-v3 integrates the relative velocity, the other ids use the adaptive flow form).

    python benchmarks/env_speed.py [--ids auv_env/Waypoint-v1 ...] [--num-envs 1024] [--trials 7]
        [--scenario hard] [--scenario-only] [--clock wall|cpu] [--integrator adaptive|relative]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import gymnasium as gym
import numpy as np

import auv_env

#: The timer of every measurement (``--clock``): wall clock by default, or this process's CPU time.
CLOCKS = {"wall": time.perf_counter, "cpu": time.process_time}
clock = CLOCKS["wall"]


def single_rate(env_id: str, steps: int, seed: int = 0) -> float:
    """Steps per second of one env (random actions drawn beforehand)."""
    env = gym.make(env_id)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1, 1, (steps, *env.action_space.shape)).astype(np.float32)
    start = clock()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    rate = steps / (clock() - start)
    env.close()
    return rate


def vector_rate(env_id: str, num_envs: int, steps: int, mode: str, seed: int = 0, **kwargs: object) -> float:
    """Env-steps per second of a vector env (``mode``: vector_entry_point or sync; ``kwargs``: env keywords)."""
    env = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode=mode, **kwargs)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1, 1, (steps, *env.action_space.shape)).astype(np.float32)
    env.step(actions[0])
    start = clock()
    for a in actions:
        env.step(a)
    rate = steps * num_envs / (clock() - start)
    env.close()
    return rate


def main() -> None:
    """Run the benchmark and print a table (and JSON with --json)."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--ids", nargs="+", default=list(auv_env.ENV_IDS))
    parser.add_argument("--num-envs", type=int, default=1024)
    parser.add_argument("--trials", type=int, default=7)
    parser.add_argument("--single-steps", type=int, default=20000)
    parser.add_argument("--vector-steps", type=int, default=300)
    parser.add_argument("--sync-steps", type=int, default=10)
    parser.add_argument("--json", help="also write the results here")
    parser.add_argument("--scenario", default="hard", help="level compared with nominal in the vector env")
    parser.add_argument("--scenario-only", action="store_true", help="only the scenario-vs-nominal comparison")
    parser.add_argument("--integrator", choices=["adaptive", "relative"], default=None,
                        help="integrator of both sides of the scenario comparison (default: the ids' own)")
    parser.add_argument("--clock", choices=sorted(CLOCKS), default="wall",
                        help="wall clock (default) or this process's CPU time (a machine shared with other jobs)")
    args = parser.parse_args()
    global clock
    clock = CLOCKS[args.clock]
    results = {}
    options = {} if args.integrator is None else {"integrator": args.integrator}
    for env_id in args.ids:
        nominal, stressed = [], []
        for trial in range(max(3, args.trials // 2)):
            v = vector_rate(env_id, args.num_envs, args.vector_steps, "vector_entry_point", trial, **options)
            h = vector_rate(env_id, args.num_envs, args.vector_steps, "vector_entry_point", trial,
                            scenario=args.scenario, **options)
            if trial:
                nominal.append(v)
                stressed.append(h)
        ratio = statistics.median(h / v for v, h in zip(nominal, stressed))
        results[env_id] = {f"vector_{args.scenario}_env_steps_per_s": statistics.median(stressed),
                           f"vector_{args.scenario}_vs_nominal": ratio}
        label = "" if args.integrator is None else f" integrator={args.integrator}"
        print(f"{env_id:28s} vector[{args.num_envs}]{label} scenario={args.scenario}: "
              f"{statistics.median(stressed):10.0f}/s = {ratio:.2f}x nominal ({statistics.median(nominal):.0f}/s)",
              flush=True)
        if args.scenario_only:
            continue
        ratios, pend, ours = [], [], []
        for trial in range(args.trials):
            p = single_rate("Pendulum-v1", args.single_steps, trial)
            a = single_rate(env_id, args.single_steps, trial)
            if trial:
                pend.append(p)
                ours.append(a)
                ratios.append(a / p)
        vec, sync = [], []
        for trial in range(max(3, args.trials // 2)):
            v = vector_rate(env_id, args.num_envs, args.vector_steps, "vector_entry_point", trial)
            s = vector_rate(env_id, args.num_envs, args.sync_steps, "sync", trial)
            if trial:
                vec.append(v)
                sync.append(s)
        results[env_id] |= {
            "single_steps_per_s": statistics.median(ours),
            "pendulum_steps_per_s": statistics.median(pend),
            "single_vs_pendulum": statistics.median(ratios),
            "vector_env_steps_per_s": statistics.median(vec),
            "sync_env_steps_per_s": statistics.median(sync),
            "vector_vs_sync": statistics.median(v / s for v, s in zip(vec, sync)),
        }
        r = results[env_id]
        print(f"{env_id:28s} single {r['single_steps_per_s']:8.0f}/s = {r['single_vs_pendulum']:.2f}x Pendulum-v1 "
              f"({r['pendulum_steps_per_s']:.0f}/s) | vector[{args.num_envs}] {r['vector_env_steps_per_s']:10.0f}/s "
              f"= {r['vector_vs_sync']:.1f}x SyncVectorEnv ({r['sync_env_steps_per_s']:.0f}/s)", flush=True)
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(results, handle, indent=2)


if __name__ == "__main__":
    main()
