"""Calibrate the scenario levels: NMPC and LOS/PID at every level of every task, on the same seeds.

    python benchmarks/calibrate_levels.py [--episodes 10] [--controllers pid,mpc] [--tasks waypoint,...]
        [--levels nominal,moderate,hard,extreme] [--seed 0] [--json FILE]

Every cell is scored by :func:`agents.evaluate.run_episodes` (episode i on seed ``seed + i``; the same seeds at
every level, so the start poses and references are the same). Prints, per task and controller, the success rate
and the task error at each level - Waypoint: time to goal (s; an episode that does not reach the goal counts the
time limit, 60 s: the RMS distance falls when a vehicle circles a goal it cannot hit), PathFollowing: RMS
cross-track error (m; an episode that fails counts the nominal tube radius, 15 m: the RMS of an episode cut short
by a tighter tube is smaller), DepthHeading: RMS depth error (m), StationKeeping: RMS distance (m) - then checks
the issue's two criteria:

* ordered: for each controller, success never rises and the task error never falls from one level to the next
  (within the sampling noise of a success rate: one episode);
* bites: at ``extreme`` the nominal-model NMPC has success <= 80 % or a task error >= 3x its nominal value.

The MPC is the default controller (nominal coefficients, navigation filter when the level has navigation).

``--ablation LEVEL`` instead runs each of the level's entries alone on the nominal env (one stressor, or the task
tightness options together), to show which stressors bite and by how much.
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time

import numpy as np

import auv_env
from agents.evaluate import make_controller, run_episodes
from auv_env.scenarios import LEVELS, STRESSOR_KEYS, level_table

TASK_IDS = {"waypoint": "auv_env/Waypoint-v1", "path_following": "auv_env/PathFollowing-v1",
            "depth_heading": "auv_env/DepthHeading-v3", "station_keeping": "auv_env/StationKeeping-v2"}
TASK_ERROR = {"waypoint": "time_to_goal", "path_following": "rms_cross_track", "depth_heading": "rms_depth",
              "station_keeping": "rms_distance"}


#: Task error of a PathFollowing episode that failed (m): the nominal ``lost_distance``.
LOST_PATH_ERROR = 15.0


def task_error(task: str, row: dict, time_limit_s: float) -> float:
    """The task's error of one episode (see the module docstring)."""
    if task == "waypoint":
        reached = row["success"] and np.isfinite(row["time_to_goal"])
        return float(row["time_to_goal"]) if reached else time_limit_s
    if task == "path_following" and row["failed"]:
        return LOST_PATH_ERROR
    return float(row[TASK_ERROR[task]])


def run_cell(controller: str, task: str, level: str, episodes: int, seed: int, **kwargs: object) -> dict:
    """Success rate, mean task error and failures of one (controller, task, level) cell (``kwargs``: env keywords)."""
    env = auv_env.make(TASK_IDS[task], scenario=level, **kwargs)
    ctrl = make_controller(controller, env)
    start = time.perf_counter()
    rows = run_episodes(ctrl, env, episodes, seed)["rows"]
    limit_s = env.unwrapped.time_limit * env.unwrapped.simulation.dt
    env.close()
    errors = np.array([task_error(task, r, limit_s) for r in rows])
    return {"controller": controller, "task": task, "level": level, "episodes": episodes, "rows": rows,
            "success": float(np.mean([r["success"] for r in rows])), "error": float(np.mean(errors)),
            "error_std": float(np.std(errors)), "failed": float(np.mean([r["failed"] for r in rows])),
            "wall_s": time.perf_counter() - start}


def check(cells: list[dict], episodes: int) -> list[str]:
    """The issue's ordering and biting criteria; returns the violations (empty: all met)."""
    problems = []
    slack = 1.0 / episodes + 1e-9
    by_key = {(c["controller"], c["task"], c["level"]): c for c in cells}
    for (ctrl, task) in sorted({(c["controller"], c["task"]) for c in cells}):
        levels = [lv for lv in LEVELS if (ctrl, task, lv) in by_key]
        for a, b in itertools.pairwise(levels):
            ca, cb = by_key[(ctrl, task, a)], by_key[(ctrl, task, b)]
            if cb["success"] > ca["success"] + slack:
                problems.append(f"{ctrl} {task}: success rises {a} -> {b} ({ca['success']:.0%} -> {cb['success']:.0%})")
            if cb["error"] < ca["error"] * 0.95:
                problems.append(f"{ctrl} {task}: error falls {a} -> {b} ({ca['error']:.3g} -> {cb['error']:.3g})")
        if ctrl == "mpc" and "nominal" in levels and "extreme" in levels:
            nom, ext = by_key[(ctrl, task, "nominal")], by_key[(ctrl, task, "extreme")]
            if not (ext["success"] <= 0.8 or ext["error"] >= 3.0 * nom["error"]):
                problems.append(f"mpc {task}: extreme does not bite (success {ext['success']:.0%}, error "
                                f"{ext['error']:.3g} vs nominal {nom['error']:.3g})")
    return problems


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--controllers", default="pid,mpc")
    parser.add_argument("--tasks", default=",".join(TASK_IDS))
    parser.add_argument("--levels", default=",".join(LEVELS))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", help="write the cells to this JSON file")
    parser.add_argument("--ablation", choices=LEVELS[1:], help="each entry of this level alone (see above)")
    args = parser.parse_args(argv)
    tasks, levels = args.tasks.split(","), args.levels.split(",")
    bad = [t for t in tasks if t not in TASK_IDS] + [lv for lv in levels if lv not in LEVELS]
    if bad or args.episodes < 1:
        print(f"error: unknown task/level {bad} or --episodes < 1", file=sys.stderr)
        return 2
    if args.ablation:
        return ablation(args)
    cells = []
    print("| task | controller | " + " | ".join(levels) + " |")
    print("| --- | --- |" + " --- |" * len(levels))
    for task in tasks:
        for ctrl in args.controllers.split(","):
            row = [run_cell(ctrl, task, level, args.episodes, args.seed) for level in levels]
            cells += row
            text = " | ".join(f"{c['success']:.0%} / {c['error']:.2f}" for c in row)
            print(f"| {task} | {ctrl} | {text} |", flush=True)
    print(f"\ncells: success / mean {', '.join(f'{t}: {e}' for t, e in TASK_ERROR.items() if t in tasks)}; "
          f"{args.episodes} episodes each, seeds {args.seed}..{args.seed + args.episodes - 1}")
    problems = check(cells, args.episodes)
    print("criteria: " + ("all met" if not problems else "; ".join(problems)))
    if args.json:
        with open(args.json, "x") as fh:
            json.dump({"cells": cells, "problems": problems}, fh, indent=1)
    return 0


def ablation(args: argparse.Namespace) -> int:
    """Each stressor of the level alone, then the task options alone, against nominal (same seeds)."""
    tasks = args.tasks.split(",")
    print("| task | controller | nominal | " + " | ".join(STRESSOR_KEYS) + " | tightness |")
    print("| --- | --- |" + " --- |" * (len(STRESSOR_KEYS) + 2))
    for task in tasks:
        table = level_table(task, args.ablation)
        nominal = level_table(task, "nominal")
        tight = {k: v for k, v in table.items() if k not in STRESSOR_KEYS}
        for ctrl in args.controllers.split(","):
            row = [run_cell(ctrl, task, "nominal", args.episodes, args.seed)]
            for key in STRESSOR_KEYS:
                if table[key] == nominal[key]:
                    row.append(None)
                    continue
                row.append(run_cell(ctrl, task, "nominal", args.episodes, args.seed, **{key: table[key]}))
            row.append(run_cell(ctrl, task, "nominal", args.episodes, args.seed, **tight) if tight else None)
            text = " | ".join("-" if c is None else f"{c['success']:.0%} / {c['error']:.2f}" for c in row)
            print(f"| {task} | {ctrl} | {text} |", flush=True)
    print(f"\ncells: success / task error with one entry of level {args.ablation!r} on; {args.episodes} episodes each")
    return 0


if __name__ == "__main__":
    sys.exit(main())
