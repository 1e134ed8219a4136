"""Random stress run: the plant stays finite under the strongest settings the environments accept.

    python benchmarks/stress.py [--steps 1000000] [--num-envs 1024] [--perturbation 0.9]

All four ids, the native vector env, the largest perturbation asked for (default 0.9 of the accepted [0, 1)), the
strongest accepted current (a constant 1.0 m/s in a random direction) and sway disturbance (constant, up to
+/-40 N), and three action patterns per id in turn (uniform random, bang-bang held for 10 steps, constant
extremes). Counts non-finite observations/rewards, exceptions and episodes ended as "diverged"; exits 1 if any
non-finite value or exception occurred.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings

import gymnasium as gym
import numpy as np

import auv_env

STRESS = {"current": {"kind": "constant", "speed": [1.0, 1.0]},
          "disturbance": {"kind": "constant", "low": -40.0, "high": 40.0}}


def main(argv: list[str] | None = None) -> int:
    """Run the stress test and print one line per id."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=1_000_000, help="env-steps in total, over all ids")
    parser.add_argument("--num-envs", type=int, default=1024)
    parser.add_argument("--perturbation", type=float, default=0.9)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.steps < 1 or args.num_envs < 1:
        parser.error("--steps and --num-envs must be positive")
    per_id = max(args.steps // (len(auv_env.ENV_IDS) * args.num_envs), 3)
    rng = np.random.default_rng(args.seed)
    total = {"steps": 0, "non_finite": 0, "exceptions": 0, "diverged": 0}
    for env_id in auv_env.ENV_IDS:
        start = time.perf_counter()
        counts = dict.fromkeys(total, 0)
        try:
            venv = gym.make_vec(env_id, num_envs=args.num_envs, vectorization_mode="vector_entry_point",
                                perturbation=args.perturbation, **STRESS)
            venv.reset(seed=args.seed)
            held = rng.choice([-1.0, 1.0], size=(args.num_envs, 3))
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # divergence warnings are counted below
                for k in range(per_id):
                    pattern = (k // 100) % 3
                    if pattern == 0:
                        actions = rng.uniform(-1, 1, (args.num_envs, 3))
                    else:
                        if pattern == 1 and k % 10 == 0:
                            held = rng.choice([-1.0, 1.0], size=(args.num_envs, 3))
                        actions = held
                    obs, reward, _, _, info = venv.step(actions.astype(np.float32))
                    counts["steps"] += args.num_envs
                    counts["non_finite"] += int((~np.isfinite(obs)).any(axis=1).sum() + (~np.isfinite(reward)).sum())
                    if "failure" in info:
                        counts["diverged"] += int((info["_failure"] & (info["failure"] == "diverged")).sum())
        except Exception as exc:  # a crash under stress is exactly what this run looks for
            counts["exceptions"] += 1
            print(f"{env_id}: {type(exc).__name__}: {exc}", file=sys.stderr)
        for key in total:
            total[key] += counts[key]
        print(f"{env_id}: {counts['steps']:,} steps in {time.perf_counter() - start:.0f} s, "
              f"non-finite {counts['non_finite']}, exceptions {counts['exceptions']}, diverged episodes "
              f"{counts['diverged']}")
    print(f"total: {total['steps']:,} steps, non-finite {total['non_finite']}, exceptions {total['exceptions']}, "
          f"diverged episodes {total['diverged']}")
    return 1 if total["non_finite"] or total["exceptions"] else 0


if __name__ == "__main__":
    raise SystemExit(main())
