"""Trained-policy evaluation speed: a study's ``batch_episodes`` chunks through the native vector env vs one env per
episode, as the ratio of episodes/s measured in the same run.

Both sides are :func:`agents.evaluate.run_episodes` on the same seeds (a single env built as the study runner builds
it, and the task's native vector env with ``--batch`` sub-envs); the per-episode returns are checked to agree (the
batched float32 forward pass differs from one row at a time only in the last bits). Trials are interleaved, the
first of each side is a warm-up and dropped, and the medians are reported. ``--clock cpu`` times this process's CPU
time (for a machine shared with other jobs; the ratio is what to compare).

    python benchmarks/policy_batching.py RUN_DIR [--scenario hard] [--batch 25] [--trials 5] [--clock wall|cpu]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

CLOCKS = {"wall": time.perf_counter, "cpu": time.process_time}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", help="a run folder (evaluated on its env id)")
    parser.add_argument("--scenario", default="nominal", help="scenario level (default nominal)")
    parser.add_argument("--batch", type=int, default=25, help="episodes per chunk (default 25)")
    parser.add_argument("--trials", type=int, default=5, help="timed trials per side after one warm-up (default 5)")
    parser.add_argument("--clock", choices=sorted(CLOCKS), default="wall")
    args = parser.parse_args(argv)
    if args.batch < 2 or args.trials < 1:
        parser.exit(2, "error: --batch must be >= 2 and --trials >= 1\n")

    import torch

    from agents.evaluate import (
        UsageError,
        load_user_policy,
        make_env,
        make_vector_env,
        policy_environment,
        run_episodes,
    )

    torch.set_num_threads(1)
    try:
        found = policy_environment(args.run)
        if found is None:
            raise UsageError(f"{args.run!r}: not a run folder")
        env_id, kwargs = found
        kwargs = {**kwargs, "scenario": args.scenario} if args.scenario != "nominal" else kwargs
        env = make_env(env_id, kwargs)
        venv = make_vector_env(env_id, args.batch, kwargs)
        single, batched = load_user_policy(args.run, env), load_user_policy(args.run, venv)
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    clock = CLOCKS[args.clock]
    times: dict[str, list[float]] = {"single": [], "batched": []}
    returns: dict[str, list[float]] = {}
    for trial in range(args.trials + 1):
        for side, (controller, target) in (("single", (single, env)), ("batched", (batched, venv))):
            start = clock()
            rows = run_episodes(controller, target, args.batch, seed=0)["rows"]
            elapsed = clock() - start
            if trial:
                times[side].append(elapsed)
            returns[side] = [r["return"] for r in rows]
    error = float(np.max(np.abs(np.subtract(returns["single"], returns["batched"]))
                         / np.maximum(np.abs(returns["single"]), 1.0)))
    rates = {side: args.batch / statistics.median(t) for side, t in times.items()}
    print(json.dumps({"env_id": env_id, "scenario": args.scenario, "batch": args.batch, "clock": args.clock,
                      "episodes_per_s": {k: round(v, 2) for k, v in rates.items()},
                      "speedup": round(rates["batched"] / rates["single"], 2),
                      "max_relative_return_difference": error}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
