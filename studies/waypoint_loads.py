"""Why PPO misses Waypoint goals under unknown loads where SAC does not (study part 10): the command near the goal.

    python studies/waypoint_loads.py [--study studies/mpc_vs_rl_part10.yaml] [--episodes 40]
        [--controllers ppo-nominal.Waypoint.s0,sac.Waypoint.s0,...] [--gain G]

For each learned Waypoint controller of the study (its run folders under ``runs/``, trained with
``studies/train_rl_variants.py``) on the study's ``nominal`` cell and its unknown-load cell, this runs the study's
episodes (seeds ``seed, seed + 1, ...``) through ``agents.evaluate.run_episodes`` and records, step by step, the
distance to the goal (the task's own, ``env.progress["distance"]``) and the largest normalised command
``max |a_i|``. Per controller and cell it prints the share of episodes that reach the goal, how many of those that
do not ran out of time (rather than failing), the median final distance of the misses, and the mean largest
command over the steps within 3 m of the goal (how hard the policy pushes near the goal). Last, across the
controllers, Spearman's rank correlation (scipy) between that command in the ``nominal`` cell - the policy's own
push, before any load can stall it - and the success under the load.

A memoryless policy has no integral action: near the goal its command shrinks with the distance, and under a
constant load the vehicle stops where the two balance. Whether that point lies inside the success radius depends on
how hard the policy pushes there; this measures it. ``--gain G`` tests it: every command is multiplied by ``G``
(then clipped to [-1, 1]) before it reaches the env, a stiffer version of the same policy.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
NEAR = 3.0  # m: "near the goal"


class GoalLog(gym.Wrapper):
    """Scales the command by ``gain`` (clipped) and records the distance to the goal and ``max |a_i|`` each step."""

    def __init__(self, env: gym.Env, gain: float = 1.0) -> None:
        super().__init__(env)
        self.gain = gain
        self.episodes: list[tuple[list[float], list[float]]] = []  # (distances, commands) per episode

    def reset(self, **kwargs: Any) -> Any:
        """Start a new episode's record, then reset the env."""
        self.episodes.append(([], []))
        return self.env.reset(**kwargs)

    def step(self, action: Any) -> Any:
        """Step with the scaled command and record it with the distance to the goal after the step."""
        if self.gain != 1.0:
            action = np.clip(self.gain * np.asarray(action), -1.0, 1.0)
        out = self.env.step(action)
        self.episodes[-1][0].append(float(self.env.unwrapped.progress["distance"]))
        self.episodes[-1][1].append(float(np.max(np.abs(action))))
        return out


def summarize(episodes: Sequence[tuple[Sequence[float], Sequence[float]]],
              rows: Sequence[dict[str, Any]]) -> dict[str, float]:
    """Success rate, misses that ran out of time, median final distance of the misses and the near-goal command.

    ``episodes``: a :class:`GoalLog`'s record; ``rows``: ``run_episodes``' rows of the same episodes. A miss that did
    not fail (``failed`` 0: not lost, not broached) ended by the time limit.
    """
    success = np.array([r["success"] for r in rows], dtype=float)
    missed = [i for i, ok in enumerate(success) if not ok]
    near = [a for d, c in episodes for a, x in zip(c, d) if x < NEAR]
    return {"success": float(success.mean()), "misses": len(missed),
            "timeouts": sum(1 for i in missed if not rows[i]["failed"]),
            "miss_distance": float(np.median([episodes[i][0][-1] for i in missed])) if missed else float("nan"),
            "push": float(np.mean(near)) if near else float("nan")}


def main(argv: list[str] | None = None) -> int:
    """Run the episodes and print the table and the rank correlation."""
    from scipy import stats

    from agents.evaluate import UsageError, load_user_policy, make_env, run_episodes
    from agents.study.runner import select_controllers
    from agents.study.spec import StudyError, load_study

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--study", default=str(ROOT / "studies" / "mpc_vs_rl_part10.yaml"))
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--controllers", default=None, help="comma-separated study controller names (default: "
                        "every learned Waypoint controller of the study)")
    parser.add_argument("--gain", type=float, default=1.0, help="multiply every command by this (then clip)")
    args = parser.parse_args(argv)
    try:
        if args.episodes < 1:
            raise UsageError(f"--episodes must be at least 1, got {args.episodes}")
        if not args.gain > 0.0 or not np.isfinite(args.gain):
            raise UsageError(f"--gain must be a positive number, got {args.gain}")
        study = load_study(args.study)
        tasks = [t for t in study.tasks() if t["controller"]["kind"] == "policy" and t["episode"] == 0
                 and t["env_id"].split("/")[-1].startswith("Waypoint")
                 and ((t["key"][2] == "nominal" and t["key"][3] == "") or t["key"][3] == "loads")]
        tasks = select_controllers(tasks, args.controllers, "the study's learned Waypoint controllers")
        load_cells: dict[str, int] = {}
        for t in tasks:
            if t["key"][3] == "loads":
                load_cells[t["controller"]["name"]] = load_cells.get(t["controller"]["name"], 0) + 1
        if not load_cells:
            raise UsageError(f"{args.study}: no unknown-load cell for a learned Waypoint controller")
        if max(load_cells.values()) > 1:
            raise UsageError(f"{args.study}: {max(load_cells.values())} unknown-load cells per controller; this "
                             "script compares one")
        tasks.sort(key=lambda t: (t["controller"]["name"], t["key"][3]))
        # every env and policy is built before the first episode, so a bad file stops the script at once
        runs = []
        for task in tasks:
            env = GoalLog(make_env(task["env_id"], task["env_kwargs"], task["max_episode_steps"]), args.gain)
            runs.append((task, env, load_user_policy(task["controller"]["path"], env)))
    except (UsageError, StudyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2

    print(f"{'controller':28s} {'cell':10s} success  misses at the time limit  final distance of misses (m)  "
          f"mean max|a| within {NEAR:g} m")
    push: dict[str, float] = {}
    success_under_load: dict[str, float] = {}
    for task, env, policy in runs:
        rows = run_episodes(policy, env, args.episodes, task["seed"])["rows"]
        result = summarize(env.episodes, rows)
        name, loaded = task["controller"]["name"], task["key"][3] == "loads"
        cell = "load " + task["key"][4] if loaded else "nominal"
        distance = f"{result['miss_distance']:.2f}" if result["misses"] else "-"
        print(f"{name:28s} {cell:10s} {result['success']:6.0%}   {result['timeouts']:>10d} of {result['misses']:<12d}"
              f" {distance:>28s}  {result['push']:.2f}")
        if loaded:
            success_under_load[name] = result["success"]
        else:
            push[name] = result["push"]
        env.close()
    pairs = [(push[n], success_under_load[n]) for n in success_under_load if n in push]
    if len(pairs) < 3:
        print(f"Spearman rank correlation: not computed, {len(pairs)} controller(s) with both cells (3 needed)")
        return 0
    x, y = np.array(pairs).T
    if not np.isfinite(x).all() or np.ptp(x) == 0.0 or np.ptp(y) == 0.0:
        print(f"Spearman rank correlation: undefined, the {len(pairs)} controllers do not all come within {NEAR:g} m "
              "at nominal, or share one command or success rate")
        return 0
    rho = stats.spearmanr(x, y)
    print(f"Spearman rank correlation, command near the goal at nominal vs success under the load, over "
          f"{len(pairs)} controllers: {rho.statistic:.2f} (p = {rho.pvalue:.1g})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
