"""Why PPO misses Waypoint goals under unknown loads where SAC does not (study part 10): the command near the goal.

    python studies/waypoint_loads.py [--study studies/mpc_vs_rl_part10.yaml] [--episodes 40]
        [--controllers ppo-nominal.Waypoint.s0,sac.Waypoint.s0,...] [--gain G]

For each learned controller of the study (its run folders under ``runs/``, trained with
``studies/train_rl_variants.py``) on the study's ``nominal`` cell and its unknown-load cell, this runs the study's
episodes (seeds ``seed, seed + 1, ...``) through ``agents.evaluate.run_episodes`` and records, step by step, the
distance to the goal and the largest normalised command ``max |a_i|``. Per controller and cell it prints the share
of episodes that reach the goal, the median final distance of those that do not (an episode that ends by its time
limit some metres off the goal has stalled there), and the mean largest command over the steps within 3 m of the
goal (how hard the policy pushes near the goal). Last, across the controllers, Spearman's rank correlation between
that command under the load and the success under it (scipy).

A memoryless policy has no integral action: near the goal its command shrinks with the distance, and under a
constant load the vehicle stops where the two balance. Whether that point lies inside the success radius depends on
how hard the policy pushes there; this measures it. ``--gain G`` tests it: every command is multiplied by ``G``
(then clipped to [-1, 1]) before it reaches the env, a stiffer version of the same policy.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
NEAR = 3.0  # m: "near the goal"


class _GoalLog(gym.Wrapper):
    """Records the distance to the goal and the largest normalised command at every step (Waypoint tasks)."""

    def __init__(self, env: gym.Env, gain: float = 1.0) -> None:
        super().__init__(env)
        self.gain = gain
        self.episodes: list[tuple[list[float], list[float]]] = []  # (distances, commands)

    def reset(self, **kwargs: Any) -> Any:
        self.episodes.append(([], []))
        return self.env.reset(**kwargs)

    def step(self, action: Any) -> Any:
        if self.gain != 1.0:
            action = np.clip(self.gain * np.asarray(action), -1.0, 1.0)
        out = self.env.step(action)
        ref, s = self.env.unwrapped.reference, self.env.unwrapped.state
        distance = np.sqrt((ref["goal_x"] - s[0]) ** 2 + (ref["goal_y"] - s[1]) ** 2 + (ref["goal_z"] - s[2]) ** 2)
        self.episodes[-1][0].append(float(distance))
        self.episodes[-1][1].append(float(np.max(np.abs(action))))
        return out


def main(argv: list[str] | None = None) -> int:
    """Run the episodes and print the table and the rank correlation."""
    from scipy import stats

    from agents.evaluate import UsageError, load_user_policy, make_env, run_episodes
    from agents.study.spec import StudyError, load_study

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--study", default=str(ROOT / "studies" / "mpc_vs_rl_part10.yaml"))
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--controllers", default=None, help="comma-separated study controller names (default: "
                        "every learned controller of the study)")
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
        names = sorted({t["controller"]["name"] for t in tasks})
        if args.controllers:
            wanted = args.controllers.split(",")
            unknown = sorted(set(wanted) - set(names))
            if unknown:
                raise UsageError(f"--controllers: {', '.join(unknown)} not a learned Waypoint controller of the "
                                 f"study (it has {', '.join(names) or 'none'})")
            tasks = [t for t in tasks if t["controller"]["name"] in wanted]
        tasks.sort(key=lambda t: (t["controller"]["name"], t["key"][3]))
        if not any(t["key"][3] == "loads" for t in tasks):
            raise UsageError(f"{args.study}: no unknown-load cell for a learned Waypoint controller")
    except (UsageError, StudyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2

    print(f"{'controller':28s} {'cell':10s} success  final distance of misses (m)  mean max|a| within {NEAR:g} m")
    under_load: list[tuple[float, float]] = []
    for task in tasks:
        env = _GoalLog(make_env(task["env_id"], task["env_kwargs"], task["max_episode_steps"]), args.gain)
        policy = load_user_policy(task["controller"]["path"], env)
        rows = run_episodes(policy, env, args.episodes, task["seed"])["rows"]
        success = np.array([r["success"] for r in rows], dtype=float)
        finals = [d[-1] for (d, _), ok in zip(env.episodes, success) if not ok]
        near = np.concatenate([np.asarray(a)[np.asarray(d) < NEAR] for d, a in env.episodes])
        push = float(near.mean()) if near.size else float("nan")
        cell = "load " + task["key"][4] if task["key"][3] == "loads" else "nominal"
        miss = f"{np.median(finals):.2f}" if finals else "-"
        print(f"{task['controller']['name']:28s} {cell:10s} {success.mean():6.0%}   {miss:>28s}  {push:.2f}")
        if task["key"][3] == "loads":
            under_load.append((push, float(success.mean())))
        env.close()
    if len(under_load) >= 3:
        push, success = np.array(under_load).T
        if not np.isfinite(push).all() or np.ptp(push) == 0.0 or np.ptp(success) == 0.0:
            print(f"Spearman rank correlation: undefined, the {len(under_load)} controllers do not all come within "
                  f"{NEAR:g} m or share one success rate or command")
        else:
            rho = stats.spearmanr(push, success)
            print(f"Spearman rank correlation, command near the goal vs success under the load, over "
                  f"{len(under_load)} controllers: {rho.statistic:.2f} (p = {rho.pvalue:.1g})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
