"""Score any controller - MPC, LOS/PID or an SB3 model - on fixed seeds with the env's episode metrics.

    python -m agents.evaluate --controller mpc|pid|PATH_TO_SB3_MODEL|RUN_DIR --env ID [--episodes N]
        [--perturbation P] [--scenario LEVEL] [--env-kwarg KEY=YAML ...] [--seed S] [--csv FILE] [--plot FILE]
        [--solver rti|gn|ipopt] [--horizon N]

Episode ``i`` is reset with seed ``S + i``, so every controller meets the same plants, starts, references and
disturbance realisations. Prints the success rate and each metric's mean +/- std, plus solve-time statistics
for the MPC; optionally writes the per-episode rows as CSV and a trajectory plot of the first episode.

A run folder (or a model zip inside one) is evaluated on the env it was trained on; ``--perturbation P`` then
replaces the run's randomisation (``0`` = the nominal plant). ``--scenario LEVEL`` passes the env keyword
``scenario``; ``--env-kwarg KEY=YAML`` sets any env keyword (a dotted key sets a nested entry:
``--env-kwarg current.speed=0.4``). A user mistake prints one ``error: ...`` line and exits with status 2; output
paths are checked before any episode runs.

:func:`run_episodes` is THE evaluation routine of this project (training's comparison and the study runner call
it); each row carries the episode metrics, the return, the wall time and, for controllers with ``stats`` (the
MPC), the episode's solve-time statistics and solver counters.
"""

from __future__ import annotations

import argparse
import copy
import csv
import math
import os
import sys
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml

import auv_env


class UsageError(ValueError):
    """A user mistake (bad argument, unreadable file); the CLIs print it as one ``error:`` line."""


def set_env_path(kwargs: dict[str, Any], key: str, value: Any) -> dict[str, Any]:
    """A copy of ``kwargs`` with ``key`` set to ``value``; a dotted key sets a nested entry.

    ``current.speed`` turns ``current="constant"`` into ``{"kind": "constant", "speed": value}`` and creates missing
    mappings, so a stressor can be swept inside a process spec.
    """
    parts = key.split(".")
    if not all(p.isidentifier() for p in parts):
        raise UsageError(f"env keyword {key!r}: expected NAME or NAME.FIELD[.FIELD...]")
    out = copy.deepcopy(dict(kwargs))
    node = out
    for i, part in enumerate(parts[:-1]):
        child = node.get(part)
        if child is None:
            child = {}
        elif isinstance(child, str):
            child = {"kind": child}
        elif isinstance(child, Mapping):
            child = dict(child)
        else:
            raise UsageError(f"env keyword {'.'.join(parts[:i + 1])!r} holds {child!r}; cannot set {key!r} inside it")
        node[part] = child
        node = child
    node[parts[-1]] = value
    return out


def make_controller(spec: str, env: Any, **options: Any) -> Any:
    """``"mpc"``, ``"pid"``, a saved SB3 model (``.zip``) or a training run folder -> an object with ``predict``."""
    if spec == "mpc":
        from agents.mpc import MPCController

        return MPCController(env, **options)
    if spec == "pid":
        from agents.los_pid import LOSPIDController

        return LOSPIDController(env, **options)
    if options:
        raise UsageError(f"controller {spec!r}: a trained policy takes no options, got {sorted(options)}")
    from agents.runs import load_policy

    return load_policy(spec, env)


def check_policy_path(spec: str) -> Path:
    """Check that ``spec`` names a run folder or a model zip (before anything is loaded); returns the path."""
    path = Path(spec)
    if not path.exists():
        raise UsageError(f"controller {spec!r}: not mpc or pid, and no such file or folder")
    if path.is_dir():
        if not (path / "config.yaml").is_file():
            raise UsageError(f"controller {spec!r}: a folder but not a training run (no config.yaml)")
        if not any((path / name).is_file() for name in ("best_model.zip", "model_final.zip")):
            raise UsageError(f"controller {spec!r}: run folder without best_model.zip or model_final.zip")
    elif path.suffix != ".zip":
        raise UsageError(f"controller {spec!r}: expected a .zip SB3 model or a run folder")
    return path


def load_user_policy(spec: str, env: Any) -> Any:
    """:func:`make_controller` for a run folder / model zip, with every file problem as one :class:`UsageError`."""
    import pickle
    import zipfile

    check_policy_path(spec)
    try:
        return make_controller(spec, env)
    except UsageError:
        raise
    except (OSError, EOFError, UnicodeDecodeError, zipfile.BadZipFile, pickle.UnpicklingError, yaml.YAMLError,
            KeyError, ValueError, TypeError, AttributeError) as exc:
        raise UsageError(f"controller {spec!r}: cannot load ({type(exc).__name__}: {exc})") from None


def policy_environment(spec: str) -> tuple[str, dict[str, Any]] | None:
    """The env id and keyword arguments a run folder (or a model zip inside one) was trained on; None otherwise."""
    path = Path(spec)
    folder = path if path.is_dir() else path.parent
    if spec in ("mpc", "pid") or not (folder / "config.yaml").is_file():
        return None
    from agents.runs import run_environment

    try:
        return run_environment(folder)
    except ValueError as exc:  # agents.runs.ConfigError names the file
        raise UsageError(str(exc)) from None
    except (OSError, KeyError, TypeError, AttributeError) as exc:
        raise UsageError(f"{folder / 'config.yaml'}: not a readable run config ({type(exc).__name__}: {exc})") \
            from None


def make_env(env_id: str, env_kwargs: Mapping[str, Any] | None = None, max_episode_steps: int | None = None) -> Any:
    """``auv_env.make`` with a bad id or env argument turned into one :class:`UsageError`."""
    kwargs = dict(env_kwargs or {})
    try:
        return auv_env.make(env_id, max_episode_steps=max_episode_steps, **kwargs)
    except gym.error.Error as exc:
        raise UsageError(f"env {env_id!r}: {exc}") from None
    except (ValueError, TypeError, KeyError, OSError) as exc:
        raise UsageError(f"env {env_id!r} with {kwargs}: {exc}") from None


def _solver_counters(controller: Any) -> dict[str, Any] | None:
    stats = getattr(controller, "stats", None)
    if not isinstance(stats, dict) or "solve_times" not in stats:
        return None
    counters = {k: v for k, v in stats.items() if isinstance(v, (int, np.integer)) and not isinstance(v, bool)}
    return {"n_times": len(stats["solve_times"]), **counters}


def make_vector_env(env_id: str, num_envs: int, env_kwargs: Mapping[str, Any] | None = None,
                    max_episode_steps: int | None = None) -> Any:
    """The task's native vector env (``num_envs`` sub-envs, as :func:`make_env` configures one), errors as one line."""
    kwargs = dict(env_kwargs or {})
    if max_episode_steps is not None:
        kwargs["max_episode_steps"] = max_episode_steps
    try:
        return gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", **kwargs)
    except gym.error.Error as exc:
        raise UsageError(f"env {env_id!r}: {exc}") from None
    except (ValueError, TypeError, KeyError, OSError) as exc:
        raise UsageError(f"env {env_id!r} with {kwargs}: {exc}") from None


def _episode_row(i: int, seed: int, total: float, steps: int, wall_time: float,
                 metrics: Mapping[str, Any]) -> dict[str, Any]:
    row = {"episode": i, "seed": seed, "return": total, "steps": steps, "wall_time": wall_time}
    row.update({k: float(v) for k, v in metrics.items()})
    return row


def run_episodes(controller: Any, env: Any, episodes: int, seed: int, record: bool = False) -> dict[str, Any]:
    """Run ``episodes`` episodes on seeds ``seed, seed + 1, ...``; returns per-episode metrics (and a trajectory).

    Returns ``{"rows": [...], "trajectory": (T, 8) array of episode 0 if record, "episode_solve_times": [...]}``:
    each row has ``episode, seed, return, steps, wall_time`` and every ``info["episode_metrics"]`` entry; for a
    controller with ``stats["solve_times"]`` (the MPC) also ``solve_count, solve_time_mean/median/p90/max`` (s) and the
    episode's increments of its integer counters (``solver_failures``, ``solver_late``, ...);
    ``episode_solve_times`` then holds each episode's raw solve times (one list per episode; empty otherwise).

    ``env`` may also be the task's native vector env (:func:`make_vector_env`, N sub-envs) with a controller that
    acts on ``(N, obs)`` batches (a trained policy): the episodes then run N at a time, sub-env ``j`` of a round
    reset with the next seed, which reproduces a single env's episode on that seed (the vector env's contract) up to
    the controller's batched float32 arithmetic. A round's ``wall_time`` is its wall time shared equally by the
    episodes it keeps (the cost per episode).
    """
    if isinstance(env.unwrapped, gym.vector.VectorEnv):
        return _run_vector_episodes(controller, env, episodes, seed, record)
    rows, trajectory, episode_times = [], [], []
    for i in range(episodes):
        before = _solver_counters(controller)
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
        row = _episode_row(i, seed + i, total, steps, time.perf_counter() - start, info["episode_metrics"])
        if before is not None:
            after = _solver_counters(controller)
            times = np.asarray(controller.stats["solve_times"][before["n_times"]:], dtype=float)
            episode_times.append(times.tolist())
            row["solve_count"] = int(times.size)
            for name, fn in (("mean", np.mean), ("median", np.median), ("max", np.max)):
                row[f"solve_time_{name}"] = float(fn(times)) if times.size else math.nan
            row["solve_time_p90"] = float(np.quantile(times, 0.9)) if times.size else math.nan
            row.update({f"solver_{k}": int(after[k] - before.get(k, 0)) for k in after if k != "n_times"})
        rows.append(row)
    return {"rows": rows, "trajectory": np.array(trajectory), "episode_solve_times": episode_times}


def _run_vector_episodes(controller: Any, venv: Any, episodes: int, seed: int, record: bool) -> dict[str, Any]:
    """:func:`run_episodes` on a native vector env: rounds of N episodes, each sub-env's first episode kept."""
    if _solver_counters(controller) is not None:
        raise UsageError("a vector env runs controllers that act on observation batches (trained policies); "
                         "run the MPC on a single env")
    n = venv.num_envs
    rows, trajectory = [], []
    for first in range(0, episodes, n):
        obs, _ = venv.reset(seed=[seed + first + j for j in range(n)])
        totals, steps = np.zeros(n), np.zeros(n, dtype=int)
        live, metrics = np.ones(n, dtype=bool), [None] * n
        starts = np.ones(n, dtype=bool)
        start = time.perf_counter()
        while live.any():  # a sub-env's later episodes (autoreset) are not kept
            action, _ = controller.predict(obs, episode_start=starts, deterministic=True)
            starts = np.zeros(n, dtype=bool)
            if record and first == 0 and live[0]:
                trajectory.append(np.array(venv.unwrapped.state[0]))
            obs, reward, terminated, truncated, info = venv.step(action)
            totals[live] += reward[live]
            steps[live] += 1
            ended = (terminated | truncated) & live
            for j in np.flatnonzero(ended):
                metrics[j] = {k: v[j] for k, v in info["episode_metrics"].items()}
            live &= ~ended
        kept = min(n, episodes - first)
        wall_time = (time.perf_counter() - start) / kept
        for j in range(kept):
            rows.append(_episode_row(first + j, seed + first + j, float(totals[j]), int(steps[j]), wall_time,
                                     metrics[j]))
    return {"rows": rows, "trajectory": np.array(trajectory), "episode_solve_times": []}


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
             record: bool = False, max_episode_steps: int | None = None) -> dict[str, Any]:
    """Build the env and the controller, run the episodes, summarise. Returns a dict for printing/saving.

    ``perturbation`` (when not None) replaces any randomisation in ``env_kwargs``: 0 is the nominal plant.
    """
    kwargs = dict(env_kwargs or {})
    if perturbation is not None:
        kwargs.pop("randomization", None)
        kwargs.pop("perturbation", None)
        if perturbation:
            kwargs["perturbation"] = perturbation
    env = make_env(env_id, kwargs, max_episode_steps)
    if controller_spec in ("mpc", "pid"):
        controller = make_controller(controller_spec, env, **(controller_options or {}))
    else:
        if controller_options:
            raise UsageError(f"controller {controller_spec!r}: a trained policy takes no options")
        controller = load_user_policy(controller_spec, env)
    result = run_episodes(controller, env, episodes, seed, record)
    result["env_kwargs"] = kwargs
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
    if "solver_stats" in result:
        st = result["solve_times"]
        lines.append(f"  solve time (ms)  median {st['median'] * 1e3:.2f}, p90 {st['p90'] * 1e3:.2f}, "
                     f"max {st['max'] * 1e3:.2f}; {result['solver_stats']}")
    return "\n".join(lines)


def check_output_path(path: str | os.PathLike[str], what: str) -> Path:
    """Refuse an output path that exists (never overwrite) or whose parent is not a folder; before any work."""
    path = Path(path)
    if path.is_dir():
        raise UsageError(f"{what} {str(path)!r} is a folder; give a file name")
    if path.exists() or path.is_symlink():
        raise UsageError(f"{what} {str(path)!r} exists; refusing to overwrite it")
    parent = path.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise UsageError(f"{what} {str(path)!r}: {str(parent)!r} is not a folder")
    if not os.access(parent, os.W_OK):
        raise UsageError(f"{what} {str(path)!r}: {str(parent)!r} is not writable")
    return path


def write_csv(rows: list[dict[str, Any]], path: str | os.PathLike[str]) -> None:
    """Per-episode rows as CSV (columns: the union over rows, in first-seen order)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fields = list(dict.fromkeys(k for row in rows for k in row))
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)


def plot_trajectory(trajectory: np.ndarray, path: str | os.PathLike[str], title: str) -> None:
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


def parse_env_kwargs(items: list[str], what: str = "--env-kwarg") -> list[tuple[str, Any]]:
    """``KEY=YAML`` strings -> (key, value) pairs (values parsed as YAML, never evaluated)."""
    out = []
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise UsageError(f"{what} {item!r}: expected KEY=VALUE (VALUE in YAML)")
        try:
            value = yaml.safe_load(text) if text else None
        except yaml.YAMLError as exc:
            raise UsageError(f"{what} {item!r}: value is not YAML ({exc})") from None
        out.append((key, value))
    return out


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, status 2 (argparse would print the usage too)
        raise UsageError(message)


def _int_at_least(minimum: int, name: str) -> Any:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{name} must be >= {minimum}, got {value}")
        return value
    return parse


def _perturbation(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--perturbation must be a number, got {text!r}") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"--perturbation must be finite and >= 0, got {text!r}")
    return value


def build_parser() -> argparse.ArgumentParser:
    """The CLI's argument parser."""
    parser = _Parser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir", nargs="?", help="a training run folder (same as --controller RUN_DIR)")
    parser.add_argument("--controller", help="mpc, pid, a .zip SB3 model or a run folder")
    parser.add_argument("--env", help="environment id (default: the run's, else auv_env/Waypoint-v1)")
    parser.add_argument("--episodes", type=_int_at_least(1, "--episodes"), default=20)
    parser.add_argument("--perturbation", type=_perturbation, default=None,
                        help="+/- relative randomisation of the plant; 0 = the nominal plant (overrides a run's)")
    parser.add_argument("--scenario", help="scenario level (env keyword scenario)")
    parser.add_argument("--env-kwarg", action="append", default=[], metavar="KEY=YAML",
                        help="any env keyword argument, value in YAML; dotted keys set nested entries")
    parser.add_argument("--max-episode-steps", type=_int_at_least(1, "--max-episode-steps"))
    parser.add_argument("--seed", type=_int_at_least(0, "--seed"), default=10_000)
    parser.add_argument("--solver", choices=("rti", "gn", "ipopt"), help="MPC solver route")
    parser.add_argument("--horizon", type=_int_at_least(1, "--horizon"), help="MPC horizon")
    parser.add_argument("--qp-solver", help="QP solver of the MPC's Gauss-Newton routes (hpipm, daqp, ...)")
    parser.add_argument("--oracle", action="store_true",
                        help="MPC/PID read the true state and plant coefficients (a marked oracle baseline)")
    parser.add_argument("--csv", help="write per-episode rows here (a new file)")
    parser.add_argument("--plot", help="write a trajectory plot of the first episode here (a new file)")
    return parser


def _run(argv: list[str] | None) -> int:
    args = build_parser().parse_args(argv)
    if args.controller and args.run_dir:
        raise UsageError("give either --controller or a RUN_DIR, not both")
    spec = args.controller or args.run_dir
    if spec is None:
        raise UsageError("give --controller mpc|pid|MODEL_ZIP|RUN_DIR or a RUN_DIR")
    if spec not in ("mpc", "pid"):
        check_policy_path(spec)
        if args.solver or args.horizon or args.qp_solver:
            raise UsageError("--solver, --horizon and --qp-solver apply to --controller mpc only")
    csv_path = check_output_path(args.csv, "--csv") if args.csv else None
    plot_path = check_output_path(args.plot, "--plot") if args.plot else None
    if csv_path is not None and plot_path is not None and csv_path.resolve() == plot_path.resolve():
        raise UsageError("--csv and --plot name the same file")
    env_kwargs: dict[str, Any] = {}
    trained = policy_environment(spec)
    if trained is not None and args.env in (None, trained[0]):
        env_id, env_kwargs = trained
    else:
        env_id = args.env or "auv_env/Waypoint-v1"
    if args.scenario is not None:
        env_kwargs["scenario"] = args.scenario
    for key, value in parse_env_kwargs(args.env_kwarg):
        env_kwargs = set_env_path(env_kwargs, key, value)
    options: dict[str, Any] = {}
    if spec == "mpc":
        options.update({k: v for k, v in (("solver", args.solver), ("horizon", args.horizon),
                                          ("qp_solver", args.qp_solver)) if v is not None})
    if args.oracle:
        if spec not in ("mpc", "pid"):
            raise UsageError("--oracle applies to the model-based controllers (mpc, pid) only")
        options["oracle"] = True
    if spec == "mpc":
        from agents.mpc import MPCConfig

        try:  # the MPC's own checks, before any episode runs
            MPCConfig(**options)
        except ValueError as exc:
            raise UsageError(f"--controller mpc: {exc}") from None
    result = evaluate(spec, env_id, args.episodes, args.seed, args.perturbation, env_kwargs, options,
                      record=plot_path is not None, max_episode_steps=args.max_episode_steps)
    label = f"{spec} on {env_id}"
    if args.perturbation is not None:
        label += f" (perturbation {args.perturbation:g})"
    if args.scenario is not None:
        label += f" (scenario {args.scenario})"
    print(format_result(label, result))
    if csv_path is not None:
        write_csv(result["rows"], csv_path)
    if plot_path is not None:
        plot_trajectory(result["trajectory"], plot_path, label)
    return 0


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point: a user mistake prints one ``error:`` line and returns 2."""
    try:
        return _run(argv)
    except UsageError as exc:
        print("error: " + " ".join(str(exc).split()), file=sys.stderr)  # one line
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
