"""Score any controller - MPC, LOS/PID or an SB3 model - on fixed seeds with the env's episode metrics.

    python -m agents.evaluate --controller mpc|pid|PATH_TO_SB3_MODEL|RUN_DIR --env ID [--episodes N]
        [--perturbation P] [--seed S] [--csv FILE] [--plot FILE] [--solver rti|gn|ipopt]

Episode ``i`` is reset with seed ``S + i``, so every controller meets the same plants, starts, references and
disturbance realisations. Prints the success rate and each metric's mean +/- std, plus solve-time statistics
for the MPC; optionally writes the per-episode rows as CSV and a trajectory plot of the first episode.
"""

from __future__ import annotations

import argparse
import csv
import math
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import auv_env


def make_controller(spec: str, env: Any, **options: Any) -> Any:
    """``"mpc"``, ``"pid"``, a saved SB3 model (``.zip``) or a training run folder -> an object with ``predict``."""
    if spec == "mpc":
        from agents.mpc import MPCController

        return MPCController(env, **options)
    if spec == "pid":
        from agents.los_pid import LOSPIDController

        return LOSPIDController(env, **options)
    from agents.runs import load_policy

    return load_policy(spec, env)


def run_episodes(controller: Any, env: gym.Env, episodes: int, seed: int, record: bool = False) -> dict[str, Any]:
    """Run ``episodes`` episodes on seeds ``seed, seed + 1, ...``; returns per-episode metrics (and a trajectory)."""
    rows, trajectory = [], []
    for i in range(episodes):
        obs, _ = env.reset(seed=seed + i)
        total, start, steps = 0.0, time.perf_counter(), 0
        episode_start = True
        while True:
            action, _ = controller.predict(obs, episode_start=np.array([episode_start]), deterministic=True)
            episode_start = False
            if record and i == 0:
                trajectory.append(env.unwrapped.state)
            obs, reward, terminated, truncated, info = env.step(action)
            total += float(reward)
            steps += 1
            if terminated or truncated:
                break
        row = {"episode": i, "seed": seed + i, "return": total, "steps": steps,
               "wall_time": time.perf_counter() - start}
        row.update({k: float(v) for k, v in info["episode_metrics"].items()})
        rows.append(row)
    return {"rows": rows, "trajectory": np.array(trajectory)}


def summarize(rows: list[dict[str, Any]]) -> dict[str, tuple[float, float]]:
    """Mean and std of every numeric column (NaN-aware: time_to_goal is NaN when not reached)."""
    keys = [k for k in rows[0] if k not in ("episode", "seed")]
    out = {}
    for k in keys:
        values = np.array([r[k] for r in rows], dtype=float)
        finite = values[np.isfinite(values)]
        out[k] = (float(finite.mean()) if finite.size else math.nan, float(finite.std()) if finite.size else math.nan)
    return out


def evaluate(controller_spec: str, env_id: str, episodes: int = 20, seed: int = 0, perturbation: float | None = None,
             env_kwargs: dict[str, Any] | None = None, controller_options: dict[str, Any] | None = None,
             record: bool = False) -> dict[str, Any]:
    """Build the env and the controller, run the episodes, summarise. Returns a dict for printing/saving."""
    kwargs = dict(env_kwargs or {})
    if perturbation:
        kwargs["perturbation"] = perturbation
    env = auv_env.make(env_id, **kwargs)
    controller = make_controller(controller_spec, env, **(controller_options or {}))
    result = run_episodes(controller, env, episodes, seed, record)
    result["summary"] = summarize(result["rows"])
    result["success_rate"] = float(np.mean([r["success"] for r in result["rows"]]))
    if hasattr(controller, "solve_time_summary"):
        result["solve_times"] = controller.solve_time_summary()
        result["solver_stats"] = {k: v for k, v in controller.stats.items() if k != "solve_times"}
    return result


def format_result(name: str, result: dict[str, Any]) -> str:
    """Human-readable summary."""
    lines = [f"{name}: success {result['success_rate']:.0%} over {len(result['rows'])} episodes"]
    for k, (mean, std) in result["summary"].items():
        lines.append(f"  {k:16s} {mean:12.4g} +/- {std:.3g}")
    if "solve_times" in result:
        st = result["solve_times"]
        lines.append(f"  solve time (ms)  median {st['median'] * 1e3:.2f}, p90 {st['p90'] * 1e3:.2f}, "
                     f"max {st['max'] * 1e3:.2f}; {result['solver_stats']}")
    return "\n".join(lines)


def write_csv(rows: list[dict[str, Any]], path: str | Path) -> None:
    """Per-episode rows as CSV."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def plot_trajectory(trajectory: np.ndarray, path: str | Path, title: str) -> None:
    """Top view and depth of a recorded trajectory."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(trajectory[:, 1], trajectory[:, 0])
    ax[0].set(xlabel="east (m)", ylabel="north (m)", aspect="equal", title="track")
    ax[1].plot(trajectory[:, 2])
    ax[1].invert_yaxis()
    ax[1].set(xlabel="step", ylabel="depth (m)", title="depth")
    fig.suptitle(title)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir", nargs="?", help="a training run folder (same as --controller RUN_DIR)")
    parser.add_argument("--controller", help="mpc, pid, a .zip SB3 model or a run folder")
    parser.add_argument("--env", help="environment id (default: the run's, else auv_env/Waypoint-v0)")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--perturbation", type=float, default=None, help="+/- relative randomisation of the plant")
    parser.add_argument("--seed", type=int, default=10_000)
    parser.add_argument("--solver", choices=("rti", "gn", "ipopt"), help="MPC solver route")
    parser.add_argument("--horizon", type=int, help="MPC horizon")
    parser.add_argument("--csv", help="write per-episode rows here")
    parser.add_argument("--plot", help="write a trajectory plot of the first episode here")
    args = parser.parse_args(argv)
    spec = args.controller or args.run_dir
    if spec is None:
        parser.error("give --controller or a RUN_DIR")
    env_id = args.env
    env_kwargs: dict[str, Any] = {}
    if env_id is None and Path(spec).is_dir():
        from agents.runs import run_environment

        env_id, env_kwargs = run_environment(spec)
    env_id = env_id or "auv_env/Waypoint-v0"
    options: dict[str, Any] = {}
    if spec == "mpc":
        options.update({k: v for k, v in (("solver", args.solver), ("horizon", args.horizon)) if v is not None})
    result = evaluate(spec, env_id, args.episodes, args.seed, args.perturbation, env_kwargs, options,
                      record=bool(args.plot))
    print(format_result(f"{spec} on {env_id}" + (f" (perturbation {args.perturbation})" if args.perturbation else ""),
                        result))
    if args.csv:
        write_csv(result["rows"], args.csv)
    if args.plot:
        plot_trajectory(result["trajectory"], args.plot, f"{spec} on {env_id}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
