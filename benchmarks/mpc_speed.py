"""NMPC solve-time distribution per solver route against plain IPOPT, at several horizons, same closed loops.

For each horizon N and route, the controller runs the same seeded episodes (Waypoint, DepthHeading limited to
300 steps); reported: median / p90 / max solve time, success rate, and the closed-loop cost (the MPC's own
stage cost summed over the realised trajectory), all measured in this run. The first build of each problem
compiles the model (cached on disk); build time is not counted.

    python benchmarks/mpc_speed.py [--horizons 10 20 40] [--solvers rti ipopt] [--episodes 6] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

import auv_env
from agents.mpc import MPCController

TASKS = {"auv_env/Waypoint-v0": 300, "auv_env/DepthHeading-v0": 300}


def closed_loop(env_id: str, steps: int, horizon: int, solver: str, episodes: int) -> dict:
    """Run the episodes; return timing, success and closed-loop cost."""
    env = auv_env.make(env_id, max_episode_steps=steps)
    mpc = MPCController(env, solver=solver, horizon=horizon)
    stage_cost = mpc.nmpc.stage_cost_function()
    costs, successes = [], []
    for seed in range(episodes):
        obs, _ = env.reset(seed=1000 + seed)
        total, start = 0.0, True
        while True:
            state = env.unwrapped.state
            action, _ = mpc.predict(obs, episode_start=np.array([start]))
            start = False
            refs = mpc.stage_references(0, mpc.views[0], state)
            u = mpc._memory[0]["u_prev"]
            total += float(stage_cost(mpc._augmented_state(mpc.views[0], state), u, refs[0]))
            obs, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                break
        costs.append(total)
        successes.append(bool(info["episode_metrics"]["success"]))
    times = mpc.solve_time_summary()
    return {"median_ms": times["median"] * 1e3, "p90_ms": times["p90"] * 1e3, "max_ms": times["max"] * 1e3,
            "success": float(np.mean(successes)), "cost": float(np.mean(costs)),
            "failures": mpc.stats["failures"], "solves": mpc.stats["solves"]}


def main() -> None:
    """Run and print the table."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--horizons", type=int, nargs="+", default=[10, 20, 40])
    parser.add_argument("--solvers", nargs="+", default=["rti", "ipopt"])
    parser.add_argument("--episodes", type=int, default=6)
    parser.add_argument("--json")
    args = parser.parse_args()
    results: dict = {}
    print("| task | N | solver | median ms | p90 ms | max ms | success | closed-loop cost | vs IPOPT time "
          "| vs IPOPT cost |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for env_id, steps in TASKS.items():
        for horizon in args.horizons:
            row = {s: closed_loop(env_id, steps, horizon, s, args.episodes) for s in args.solvers}
            results[f"{env_id} N={horizon}"] = row
            ref = row.get("ipopt")
            for solver, r in row.items():
                speed = f"{ref['median_ms'] / r['median_ms']:.1f}x faster" if ref else "-"
                cost = f"{(r['cost'] / ref['cost'] - 1) * 100:+.1f} %" if ref else "-"
                print(f"| {env_id.split('/')[1]} | {horizon} | {solver} | {r['median_ms']:.2f} | {r['p90_ms']:.2f} | "
                      f"{r['max_ms']:.1f} | {r['success']:.0%} | {r['cost']:.0f} | {speed} | {cost} |", flush=True)
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(results, handle, indent=2)


if __name__ == "__main__":
    main()
