"""How each StationKeeping controller of a study sits in the current (study part 11): the hull's angle to the flow.

    python studies/station_keeping_current.py [--study studies/mpc_vs_rl_part11.yaml] [--scenario hard]
        [--episodes 20] [--controllers nmpc,ppo-moderate.StationKeeping.s1,...]

The vehicle cannot push sideways, so how it sits in a current decides what its thrusters can oppose: broadside,
the current's whole force acts on the unactuated sway. For every
controller of the study on its StationKeeping cell at ``--scenario`` (a level; the run folders of learned
controllers come from ``studies/train_rl_variants.py``), this runs the study's episodes (seeds ``seed, seed + 1,
...``) through ``agents.evaluate.run_episodes`` and records each step the angle between the heading and the direction
the water comes from (truth: the plant's ``current_value``, for analysis only). Per controller it prints the success
rate, the quartiles over the episodes of each episode's median angle over its second half (0 deg: nose into the
current, 180 deg: stern into it, 90 deg: broadside), and the share of second-half steps with the flow within 45 deg
of the body axis either way. Last, across the controllers, Spearman's rank correlation (scipy) of the success rate
with the median angle and with that share.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
ALONG = 45.0  # deg: "the flow along the body axis" within this of the axis, either way
CALM = 0.05  # m/s: slower currents have no direction worth measuring


def angle_to_upstream(psi: float, current_north: float, current_east: float) -> float:
    """The angle (deg, 0-180) between the heading ``psi`` and where a current (V_N, V_E) comes from; NaN if calm."""
    if math.hypot(current_north, current_east) < CALM:
        return math.nan
    upstream = math.atan2(-current_east, -current_north)
    return abs(math.degrees((psi - upstream + math.pi) % (2.0 * math.pi) - math.pi))


class CurrentLog(gym.Wrapper):
    """Records, after each step, the angle between the plant's heading and the direction the current comes from."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.episodes: list[list[float]] = []

    def reset(self, **kwargs: Any) -> Any:
        """Start a new episode's record, then reset the env."""
        self.episodes.append([])
        return self.env.reset(**kwargs)

    def step(self, action: Any) -> Any:
        """Step, then record the angle from the true heading and current."""
        out = self.env.step(action)
        plant = self.env.unwrapped
        current = plant.current_value
        self.episodes[-1].append(angle_to_upstream(float(plant.state[3]), float(current[0]), float(current[1])))
        return out


def summarize(episodes: list[list[float]], rows: list[dict[str, Any]]) -> dict[str, float]:
    """Success rate, quartiles of the episodes' median second-half angle, and the share of steps along the axis."""
    halves = [np.asarray(angles[len(angles) // 2:], dtype=float) for angles in episodes]
    halves = [h[np.isfinite(h)] for h in halves]
    medians = [float(np.median(h)) for h in halves if h.size]
    steps = np.concatenate(halves) if halves else np.empty(0)
    along = np.minimum(steps, 180.0 - steps) <= ALONG
    quartiles = np.percentile(medians, [25, 50, 75]) if medians else [math.nan] * 3
    return {"success": float(np.mean([r["success"] for r in rows])),
            "q1": float(quartiles[0]), "median": float(quartiles[1]), "q3": float(quartiles[2]),
            "along": float(along.mean()) if steps.size else math.nan}


def main(argv: list[str] | None = None) -> int:
    """Run the episodes and print the table and the rank correlation."""
    from scipy import stats

    from agents.evaluate import UsageError, run_episodes
    from agents.study.runner import build_task, select_controllers
    from agents.study.spec import StudyError, load_study

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--study", default=str(ROOT / "studies" / "mpc_vs_rl_part11.yaml"))
    parser.add_argument("--scenario", default="hard", help="the level whose cell to run (default hard)")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--controllers", default=None, help="comma-separated study controller names (default: all)")
    args = parser.parse_args(argv)
    try:
        if args.episodes < 1:
            raise UsageError(f"--episodes must be at least 1, got {args.episodes}")
        study = load_study(args.study)
        tasks = [t for t in study.tasks() if t["episode"] == 0 and t["key"][2] == args.scenario and t["key"][3] == ""
                 and t["env_id"].split("/")[-1].startswith("StationKeeping")]
        if not tasks:
            raise UsageError(f"--scenario {args.scenario!r}: {args.study} has no StationKeeping cell at that level")
        tasks = select_controllers(tasks, args.controllers, "the study's StationKeeping cell")
        # every env and controller is built before the first episode, so a bad run folder stops the script at once
        runs = []
        for task in tasks:
            env, controller = build_task(task)
            runs.append((task, CurrentLog(env), controller))
    except (UsageError, StudyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2

    print(f"{'controller':32s} success  angle to upstream, deg (quartiles of episode medians)  flow within "
          f"{ALONG:g} deg of the axis")
    results = {}
    for task, env, controller in runs:
        rows = run_episodes(controller, env, args.episodes, task["seed"])["rows"]
        result = results[task["controller"]["name"]] = summarize(env.episodes, rows)
        quartiles = " ".join(f"{result[k]:5.0f}" for k in ("q1", "median", "q3"))
        print(f"{task['controller']['name']:32s} {result['success']:6.0%}   {quartiles}{'':38s}{result['along']:6.0%}")
    usable = [r for r in results.values() if np.isfinite(r["along"])]
    success = np.array([r["success"] for r in usable])
    if len(usable) < 3 or np.ptp(success) == 0.0:
        print(f"Spearman rank correlation: undefined over {len(usable)} controller(s) (3 needed, with differing "
              "success rates)")
        return 0
    parts = []
    for key, label in (("median", "median angle to upstream"), ("along", "flow along the axis")):
        values = np.array([r[key] for r in usable])
        rho = stats.spearmanr(values, success) if np.ptp(values) > 0.0 else None
        parts.append(f"{label} {rho.statistic:.2f} (p = {rho.pvalue:.1g})" if rho else f"{label} undefined")
    print(f"Spearman rank correlation with success over {len(usable)} controllers: {'; '.join(parts)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
