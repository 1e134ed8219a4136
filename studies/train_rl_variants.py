"""Train every RL variant of the MPC-vs-RL study (``studies/mpc_vs_rl.yaml``) with train.py, resumably.

    python studies/train_rl_variants.py --dry-run              # the train.py commands, one per line
    python studies/train_rl_variants.py --jobs 2               # all 7 variants x 4 tasks x 5 seeds (days on 2 cores)
    python studies/train_rl_variants.py --variants ppo_nominal,sac --envs StationKeeping --seeds 0,1
    python studies/train_rl_variants.py --resume               # continue interrupted runs; finished ones are skipped
    python studies/train_rl_variants.py --print-study          # the study's controller and compare entries (YAML)
    python studies/train_rl_variants.py --summary --envs StationKeeping   # success per seed, steps/time to 90 %
    python studies/train_rl_variants.py --backend ray --ray-address auto   # one Ray task per run, on a cluster

Run folders: ``<root>/<variant>/<env>/seed<k>`` (root ``runs/mpc_vs_rl`` under the repository; the study file names
exactly these). Each run is one ``python train.py ...`` process with the shipped configs
(``agents/configs/<algo>.yaml``); this script only plans and launches them. A run whose ``meta.json`` says it
finished (``complete``/``trained``) with at least the requested steps is skipped; an unfinished one (interrupted,
failed, killed, or finished with fewer steps than now requested) is continued with ``train.py --resume`` only when
``--resume`` is given, and otherwise refused. Every run is checked with ``agents.training.plan_run`` before the first
one starts, so a mistake prints one line ``error: ...`` (exit status 2) and leaves nothing behind. Logs go to
``<root>/logs/``. Ctrl-C or SIGTERM stops the runs in flight (one SIGINT each: train.py saves the run);
``--resume`` continues.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")

REPO = Path(__file__).resolve().parents[1]
DEFAULT_ROOT = REPO / "runs" / "mpc_vs_rl"
SEEDS = (0, 1, 2, 3, 4)
FINISHED = ("complete", "trained")


@dataclass(frozen=True)
class Variant:
    """One RL variant: algorithm, the train.py environment options, budget and its name in the study file."""

    name: str
    algo: str
    env_args: tuple[str, ...]  # train.py options (what the run trains on)
    env_overrides: dict[str, Any]  # the same options as train.py turns them into env keywords (for plan_run)
    timesteps: int
    label: str  # controller-name prefix in studies/mpc_vs_rl.yaml
    description: str
    overrides: dict[str, Any] = field(default_factory=dict)  # the --hp hyperparameters of env_args (for plan_run)


_NOMINAL = {"randomization": None, "perturbation": None}  # train.py's --randomization null
VARIANTS: dict[str, Variant] = {v.name: v for v in (
    Variant("ppo_nominal", "ppo", ("--randomization", "null"), dict(_NOMINAL), 2_000_000, "ppo-nominal",
            "PPO on the nominal plant (no coefficient randomisation; the default OU sway disturbance)"),
    Variant("ppo_rand", "ppo", ("--perturbation", "0.2"), {"perturbation": 0.2}, 2_000_000, "ppo-rand",
            "PPO with +/-20 % randomisation of the 12 hydrodynamic coefficients (the shipped config)"),
    Variant("ppo_moderate", "ppo", ("--scenario", "moderate", "--randomization", "null"),
            {"scenario": "moderate", **_NOMINAL}, 2_000_000, "ppo-moderate",
            "PPO on the moderate level's distribution (current, mismatch x[1/1.25, 1.25], loads, faults, "
            "navigation noise, one-step delay)"),
    Variant("ppo_memory", "recurrent_ppo", ("--scenario", "moderate", "--randomization", "null"),
            {"scenario": "moderate", **_NOMINAL}, 2_000_000, "ppo-memory",
            "recurrent PPO (sb3-contrib, LSTM; agents/configs/recurrent_ppo.yaml) on the moderate distribution"),
    Variant("ppo_stack", "ppo", ("--scenario", "moderate", "--randomization", "null", "--hp", "frame_stack=4"),
            {"scenario": "moderate", **_NOMINAL}, 2_000_000, "ppo-stack",
            "PPO on the moderate distribution seeing its last 4 observations (VecFrameStack: frame stacking, "
            "the memory without recurrence)", {"frame_stack": 4}),
    Variant("sac", "sac", ("--perturbation", "0.2"), {"perturbation": 0.2}, 300_000, "sac",
            "SAC with +/-20 % coefficient randomisation (the shipped config)"),
    Variant("sac_moderate", "sac", ("--scenario", "moderate", "--randomization", "null"),
            {"scenario": "moderate", **_NOMINAL}, 300_000, "sac-moderate",
            "SAC on the moderate level's distribution (the same as ppo_moderate's)"),
)}
#: Follow-up variants: trained and scored by their own study parts, not part of the full study's grid
#: (``--variants`` names them; the default and ``--print-study``'s "all" are the study's seven).
_CURRICULUM = [{"env_kwargs": {"perturbation": 0.2}, "until": 50_000}, {"level": "moderate"}]
FOLLOW_UP_VARIANTS: dict[str, Variant] = {v.name: v for v in (
    Variant("sac_curriculum", "sac",
            ("--randomization", "null", "--hp", f"curriculum={json.dumps(_CURRICULUM)}"),  # JSON is YAML
            dict(_NOMINAL), 300_000, "sac-curriculum",
            "SAC on a two-stage curriculum: +/-20 % coefficient randomisation for the first 50k steps, then the "
            "moderate level's distribution (evaluated on moderate throughout)", {"curriculum": _CURRICULUM}),
)}
ALL_VARIANTS: dict[str, Variant] = {**VARIANTS, **FOLLOW_UP_VARIANTS}
#: Pairs for the study's probability of improvement (same task, same training seed); SAC against PPO on the same
#: training distribution (+/-20 % coefficients, or the moderate level) compares the algorithms, each at its own
#: budget (the variants' timesteps).
COMPARE = (("ppo_rand", "ppo_nominal"), ("ppo_moderate", "ppo_nominal"), ("ppo_memory", "ppo_moderate"),
           ("ppo_stack", "ppo_moderate"),
           ("sac", "ppo_rand"), ("sac_moderate", "ppo_moderate"))


class UsageError(ValueError):
    """A command-line mistake: one line ``error: ...``, exit status 2."""


def task_envs() -> dict[str, str]:
    """Task name (``Waypoint``) -> the newest registered version of its env id."""
    import auv_env

    newest: dict[str, tuple[int, str]] = {}
    for env_id in auv_env.ENV_IDS:
        match = re.fullmatch(r"auv_env/(\w+)-v(\d+)", env_id)
        if match and int(match.group(2)) >= newest.get(match.group(1), (-1, ""))[0]:
            newest[match.group(1)] = (int(match.group(2)), env_id)
    return {task: env_id for task, (_, env_id) in newest.items()}


def env_name(env_id: str) -> str:
    """``auv_env/Waypoint-v1`` -> ``Waypoint-v1`` (the run-folder level and the study's env name)."""
    return env_id.split("/")[-1]


def run_folder(root: Path, variant: str, env_id: str, seed: int) -> Path:
    """The run folder of one (variant, env, seed)."""
    return Path(root) / variant / env_name(env_id) / f"seed{seed}"


def controller_name(variant: str, env_id: str, seed: int) -> str:
    """The study's controller name of one run, e.g. ``ppo-rand.StationKeeping.s0``."""
    return f"{ALL_VARIANTS[variant].label}.{env_name(env_id).split('-v')[0]}.s{seed}"


# -- argument parsing -----------------------------------------------------------------------------------------
class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(message)


def build_parser() -> argparse.ArgumentParser:
    """The command-line options."""
    p = _Parser(prog="python studies/train_rl_variants.py", description=__doc__,
                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--variants", default=",".join(VARIANTS),
                   help=f"comma-separated, of {list(ALL_VARIANTS)} (default: the study's {len(VARIANTS)}; "
                   f"{', '.join(FOLLOW_UP_VARIANTS)} only when named)")
    p.add_argument("--envs", default="all", help="tasks (Waypoint, auv_env/Waypoint-v1, ...; default all)")
    p.add_argument("--seeds", default="0-4", help="training seeds: a list and/or ranges, e.g. 0,1 or 0-4 (default 0-4)")
    p.add_argument("--timesteps", help="training steps of every run (default: 2,000,000 PPO, 300,000 SAC)")
    p.add_argument("--root", default=str(DEFAULT_ROOT), help="folder of the run folders (default: runs/mpc_vs_rl)")
    p.add_argument("--resume", action="store_true", help="continue unfinished runs (train.py --resume)")
    p.add_argument("--dry-run", action="store_true", help="print the train.py commands, run nothing")
    p.add_argument("--jobs", default="1", help="training processes at once (default 1; one core each)")
    p.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="local processes, or one Ray task (1 CPU) per run; the repository and --root must be on a "
                   "filesystem every node shares, at the same path")
    p.add_argument("--ray-address", help="an existing Ray cluster (with --backend ray; default: a local Ray)")
    p.add_argument("--eval-episodes", help="train.py --eval-episodes (default: the config's)")
    p.add_argument("--baselines", default="none", help="train.py --baselines (default none: the study compares)")
    p.add_argument("--print-study", action="store_true", help="print the study file's controller and compare "
                   "entries for these runs (YAML) and exit")
    p.add_argument("--summary", action="store_true", help="print the training results of these runs (Markdown: "
                   "evaluation success per seed, steps and learning time to the first evaluation at >= 90 %%, the "
                   "spread across seeds) and exit")
    return p


def _positive(text: str | None, name: str) -> int | None:
    if text is None:
        return None
    try:
        value = int(text.replace("_", ""))
    except ValueError:
        raise UsageError(f"{name} must be a positive integer, got {text!r}") from None
    if value <= 0:
        raise UsageError(f"{name} must be a positive integer, got {text!r}")
    return value


def parse_seeds(text: str) -> tuple[int, ...]:
    """``0,2,5-7`` -> (0, 2, 5, 6, 7); non-negative, no repeats."""
    seeds: list[int] = []
    for part in text.split(","):
        match = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", part)
        if not match or (match.group(2) is not None and int(match.group(2)) < int(match.group(1))):
            raise UsageError(f"--seeds: expected non-negative integers or ranges like 0-4, got {part!r}")
        low = int(match.group(1))
        seeds += range(low, int(match.group(2) or low) + 1)
    if len(set(seeds)) != len(seeds):
        raise UsageError(f"--seeds: a seed repeats in {text!r}")
    if any(s >= 2**32 for s in seeds):
        raise UsageError(f"--seeds: seeds must be below 2**32, got {text!r}")
    return tuple(seeds)


def parse_variants(text: str) -> tuple[str, ...]:
    """Comma-separated variant names, each known."""
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise UsageError(f"--variants: empty; choose from {list(ALL_VARIANTS)}")
    for name in names:
        if name not in ALL_VARIANTS:
            raise UsageError(f"--variants: unknown variant {name!r}; choose from {list(ALL_VARIANTS)}")
    if len(set(names)) != len(names):
        raise UsageError(f"--variants: a variant repeats in {text!r}")
    return tuple(names)


def parse_envs(text: str) -> tuple[str, ...]:
    """Comma-separated tasks (``Waypoint``, ``Waypoint-v1`` or the id) -> env ids; ``all`` = every task."""
    known = task_envs()
    if text.strip() == "all":
        return tuple(known.values())
    ids = []
    for name in (n.strip() for n in text.split(",")):
        task = name.split("/")[-1].split("-v")[0]
        env_id = known.get(task)
        if env_id is None or name not in (task, env_name(env_id), env_id):
            raise UsageError(f"--envs: unknown task {name!r}; choose from {list(known)} (or all)")
        ids.append(env_id)
    if len(set(ids)) != len(ids):
        raise UsageError(f"--envs: a task repeats in {text!r}")
    return tuple(ids)


# -- planning -------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Run:
    """One planned training run: what to do with its folder and the train.py arguments that do it."""

    variant: str
    env_id: str
    seed: int
    folder: Path
    action: str  # new, resume, skip
    steps: int  # target timesteps
    done: int  # steps already trained (0 for a new run)
    args: tuple[str, ...]  # train.py arguments ('' for skip)


def _read_meta(folder: Path) -> dict[str, Any] | None:
    try:
        meta = json.loads((folder / "meta.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return meta if isinstance(meta, dict) else None


def _display(path: Path) -> str:
    """A path relative to the current folder when inside it (shorter commands), else absolute."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path.resolve())


def plan_runs(variants: tuple[str, ...], envs: tuple[str, ...], seeds: tuple[int, ...], root: Path,
              timesteps: int | None, resume: bool, passthrough: tuple[str, ...] = ()) -> list[Run]:
    """Every run with its action; checks each with ``agents.training.plan_run`` (raises UsageError, first problem)."""
    from agents.training import ConfigError, plan_run

    runs = []
    checked: set[Any] = set()
    for variant_name in variants:
        variant = ALL_VARIANTS[variant_name]
        steps = timesteps or variant.timesteps
        for env_id in envs:
            for seed in seeds:
                folder = run_folder(root, variant_name, env_id, seed)
                shown = _display(folder)
                if folder.exists() and not folder.is_dir():
                    raise UsageError(f"{shown}: exists and is not a folder")
                empty = not folder.exists() or not any(folder.iterdir())
                if empty:
                    action, done = "new", 0
                    args = ("--algo", variant.algo, "--env", env_id, *variant.env_args, "--seed", str(seed),
                            "--timesteps", str(steps), "--run-dir", shown)
                    check = {"algo": variant.algo, "env_id": env_id, "env_overrides": variant.env_overrides,
                             "overrides": variant.overrides, "seed": seed, "run_dir": str(folder)}
                else:
                    meta = _read_meta(folder)
                    if meta is None:
                        raise UsageError(f"{shown}: not empty and holds no readable meta.json (not a run of this "
                                         "script?); move it away to train it afresh")
                    done = int(meta.get("timesteps") or 0)
                    if meta.get("status") in FINISHED and done >= steps:
                        runs.append(Run(variant_name, env_id, seed, folder, "skip", steps, done, ()))
                        continue
                    if not resume:
                        raise UsageError(f"{shown}: an unfinished run ({meta.get('status')}, {done} of {steps} "
                                         "steps); continue it with --resume")
                    action = "resume"
                    args = ("--resume", shown, "--timesteps", str(steps))
                    check = {"resume": str(folder)}
                # a new run's check depends on the seed only through its range (parse_seeds): once per env
                key = (variant_name, env_id) if action == "new" else str(folder)
                if key not in checked:
                    try:
                        plan_run(**check, timesteps=steps, baselines=(), **_passthrough_kwargs(passthrough))
                    except ConfigError as exc:  # train.py's message, naming the folder once
                        text = str(exc)
                        raise UsageError(text if str(folder) in text else f"{shown}: {text}") from None
                    checked.add(key)
                runs.append(Run(variant_name, env_id, seed, folder, action, steps, done,
                                (*args, *passthrough, "--no-progress")))
    return runs


def _passthrough_kwargs(passthrough: tuple[str, ...]) -> dict[str, Any]:
    kwargs: dict[str, Any] = {}
    for flag, value in zip(passthrough[::2], passthrough[1::2]):
        if flag == "--eval-episodes":
            kwargs["eval_episodes"] = int(value)
    return kwargs


def command(run: Run) -> list[str]:
    """The train.py command line of a run, to run in the current folder (its paths are relative to it)."""
    return [sys.executable, str(REPO / "train.py"), *run.args]


def shown_command(run: Run) -> str:
    """The command as a user would type it."""
    return shlex.join(["python", _display(REPO / "train.py"), *run.args])


def study_entries(variants: tuple[str, ...], envs: tuple[str, ...], seeds: tuple[int, ...], root: Path,
                  study_dir: Path) -> str:
    """YAML lines of the study's policy controllers (one per run folder) and its compare pairs."""
    lines = ["controllers:"]
    for variant in variants:
        lines.append(f"  # {variant}: {ALL_VARIANTS[variant].description}")
        for env_id in envs:
            for seed in seeds:
                path = os.path.relpath(run_folder(root, variant, env_id, seed).resolve(), study_dir.resolve())
                lines.append(f"  - {{name: {controller_name(variant, env_id, seed)}, path: {path}}}")
    lines.append("compare:")
    for a, b in COMPARE:
        if a in variants and b in variants:
            for env_id in envs:
                for seed in seeds:
                    lines.append(f"  - [{controller_name(a, env_id, seed)}, {controller_name(b, env_id, seed)}]")
    return "\n".join(lines)


# -- results --------------------------------------------------------------------------------------------------
SOLVED = 0.9  # the bar: an evaluation success rate of at least 90 %


def run_result(folder: Path) -> dict[str, Any] | None:
    """One run's training record: status, steps, learning time and its evaluation history (None if not started).

    ``to_solved`` is the first evaluation step with success >= 90 % (None if never); its learning time is the
    run's learning time - ``learn_seconds`` of every segment, a resumed run's earlier ones in ``history`` included -
    scaled by that step's share of the steps (evaluations included, as they ran).
    """
    import numpy as np

    meta = _read_meta(folder)
    if meta is None:
        return None
    seconds = meta.get("learn_seconds")
    if seconds is not None:
        seconds += sum(float(h.get("learn_seconds") or 0.0) for h in meta.get("history") or [])
    result: dict[str, Any] = {"status": meta.get("status"), "steps": int(meta.get("timesteps") or 0),
                              "learn_seconds": seconds, "evaluations": 0, "final": None,
                              "best": None, "to_solved": None, "seconds_to_solved": None}
    try:
        with np.load(folder / "evaluations.npz") as data:
            steps, successes = data["timesteps"], data["successes"].mean(axis=1)
    except (OSError, KeyError, ValueError):
        return result
    if len(steps):
        result.update(evaluations=len(steps), final=float(successes[-1]), best=float(successes.max()))
        solved = np.flatnonzero(successes >= SOLVED)
        if len(solved):
            result["to_solved"] = int(steps[solved[0]])
            if result["learn_seconds"] and result["steps"]:
                result["seconds_to_solved"] = result["learn_seconds"] * result["to_solved"] / result["steps"]
    return result


def summary(variants: tuple[str, ...], envs: tuple[str, ...], seeds: tuple[int, ...], root: Path) -> str:
    """Markdown: one row per (variant, task) with the evaluation success of every seed and the spread."""
    import statistics

    def pct(x: float | None) -> str:
        return "-" if x is None else f"{100 * x:.0f} %"

    lines = ["| variant | env | seeds trained | final evaluation success per seed | median (min-max) | "
             "seeds at >= 90 % | steps to 90 % (median) | learning time to 90 % (median) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for variant in variants:
        for env_id in envs:
            results = {seed: run_result(run_folder(root, variant, env_id, seed)) for seed in seeds}
            done = {k: r for k, r in results.items() if r is not None and r["final"] is not None}
            if not done:
                continue
            finals = [r["final"] for r in done.values()]
            solved = [r for r in done.values() if r["to_solved"] is not None]
            budget = sorted({r["steps"] for r in done.values()})
            per_seed = ", ".join(f"s{k} {pct(r['final'])}" + ("" if r["status"] in FINISHED else f" ({r['status']})")
                                 for k, r in done.items())
            to_steps = statistics.median(r["to_solved"] for r in solved) if solved else None
            timed = [r["seconds_to_solved"] for r in solved if r["seconds_to_solved"] is not None]
            lines.append(
                f"| {variant} | {env_name(env_id)} | {len(done)} ({'/'.join(f'{b:,}' for b in budget)} steps) | "
                f"{per_seed} | {pct(statistics.median(finals))} ({pct(min(finals))}-{pct(max(finals))}) | "
                f"{len(solved)}/{len(done)} | {'-' if to_steps is None else f'{to_steps:,.0f}'} | "
                f"{'-' if not timed else f'{statistics.median(timed):.0f} s'} |")
    if len(lines) == 2:
        return "no trained runs among these (variants, envs, seeds)"
    return "\n".join(lines)


# -- running --------------------------------------------------------------------------------------------------
def _raise_interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def _stop_runs(active: list[tuple[Run, subprocess.Popen, Any, float]]) -> None:
    """One SIGINT to each run still going (train.py saves it and exits), then wait for them.

    The runs have sessions of their own, so a Ctrl-C or a SIGTERM reaches this process only and each run gets
    exactly one signal from here (a second one would stop it at once, unsaved); another Ctrl-C while waiting passes
    that second signal on. A run that has not exited after 120 s is killed.
    """
    for _, proc, _, _ in active:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
    deadline = time.time() + 120
    for _, proc, log, _ in active:
        while True:
            try:
                proc.wait(timeout=max(deadline - time.time(), 0.1))
                break
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
                break
            except KeyboardInterrupt:
                for _, other, _, _ in active:
                    if other.poll() is None:
                        other.send_signal(signal.SIGINT)
        log.close()


def _taken(run: Run) -> bool:
    """A run planned as new whose folder has filled since: another launcher or train.py is training it."""
    return run.action == "new" and run.folder.is_dir() and any(run.folder.iterdir())


def execute(runs: list[Run], jobs: int, log_dir: Path) -> int:
    """Run the planned train.py processes, ``jobs`` at a time; returns the exit status."""
    todo = [r for r in runs if r.action != "skip"]
    log_dir.mkdir(parents=True, exist_ok=True)
    active: list[tuple[Run, subprocess.Popen, Any, float]] = []
    failed: list[Run] = []
    interrupted = False
    print(f"{len(todo)} runs to train, {len(runs) - len(todo)} finished; logs in {_display(log_dir)}", flush=True)
    queue = list(todo)
    # SIGINT too: a launcher started in the background by a script inherits SIGINT ignored, as train.py's runs would
    previous = {signum: signal.signal(signum, _raise_interrupt) for signum in (signal.SIGINT, signal.SIGTERM)}
    try:
        while queue or active:
            while queue and len(active) < jobs:
                run = queue.pop(0)
                if _taken(run):
                    print(f"skip   {_display(run.folder)} (another process started it after this launcher planned "
                          "it; --resume continues it once that one stops)", flush=True)
                    continue
                log = (log_dir / f"{run.variant}_{env_name(run.env_id)}_seed{run.seed}.log").open("a")
                log.write(f"\n$ {shown_command(run)}\n")
                log.flush()
                print(f"start  {_display(run.folder)} ({run.action}, {run.done} -> {run.steps} steps)", flush=True)
                # paths relative to here; a session of its own: signals come from this process, once (_stop_runs)
                proc = subprocess.Popen(command(run), stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
                active.append((run, proc, log, time.time()))
            time.sleep(0.5)
            for item in list(active):
                run, proc, log, started = item
                if proc.poll() is None:
                    continue
                active.remove(item)
                log.close()
                status = "done  " if proc.returncode == 0 else f"FAILED (exit {proc.returncode})"
                print(f"{status} {_display(run.folder)} in {time.time() - started:.0f} s", flush=True)
                if proc.returncode != 0:
                    failed.append(run)
    except KeyboardInterrupt:  # Ctrl-C or SIGTERM: each run in flight saves itself, --resume continues
        interrupted = True
        _stop_runs(active)
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
    if interrupted:
        print("error: interrupted; continue with: python studies/train_rl_variants.py --resume (same options)",
              file=sys.stderr)
        return 130
    if failed:
        print(f"error: {len(failed)} run(s) failed (see their logs); rerun with --resume to continue them",
              file=sys.stderr)
        return 1
    return 0


def execute_ray(runs: list[Run], jobs: int, log_dir: Path, address: str | None) -> int:
    """The same runs as Ray tasks of one CPU each (the local Ray gets ``jobs`` CPUs); returns the exit status."""
    try:
        import ray
    except ImportError:
        print('error: --backend ray needs Ray: pip install -e ".[ray]"', file=sys.stderr)
        return 2
    todo = [r for r in runs if r.action != "skip"]
    log_dir.mkdir(parents=True, exist_ok=True)
    if address:
        ray.init(address=address, log_to_driver=False)
    else:
        ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False)
    def train_one(argv: list[str], cwd: str, log: str) -> int:  # nested: Ray ships it by value
        with open(log, "a", encoding="utf-8") as handle:
            return subprocess.run(argv, cwd=cwd, stdout=handle, stderr=subprocess.STDOUT, check=False).returncode

    remote = ray.remote(num_cpus=1, max_retries=0)(train_one)
    print(f"{len(todo)} runs to train on Ray, {len(runs) - len(todo)} finished; logs in {_display(log_dir)}",
          flush=True)
    refs = {}
    for run in todo:
        log = log_dir / f"{run.variant}_{env_name(run.env_id)}_seed{run.seed}.log"
        with log.open("a", encoding="utf-8") as handle:
            handle.write(f"\n$ {shown_command(run)}\n")
        refs[remote.remote(command(run), str(Path.cwd()), str(log.resolve()))] = run
    failed = 0
    try:
        pending = list(refs)
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            run, code = refs[done[0]], ray.get(done[0])
            failed += code != 0
            print(f"{'done  ' if code == 0 else f'FAILED (exit {code})'} {_display(run.folder)}", flush=True)
    except KeyboardInterrupt:  # SIGINT to each train.py (it saves the run); --resume continues
        for ref in refs:
            ray.cancel(ref)
        print("error: interrupted; continue with: python studies/train_rl_variants.py --resume (same options)",
              file=sys.stderr)
        return 130
    finally:
        ray.shutdown()
    if failed:
        print(f"error: {failed} run(s) failed (see their logs); rerun with --resume to continue them", file=sys.stderr)
        return 1
    return 0


def main(argv: list[str] | None = None) -> int:
    """Parse, plan (checking every run), then print or run the train.py commands; returns the exit status."""
    try:
        args = build_parser().parse_args(argv)
        variants = parse_variants(args.variants)
        envs = parse_envs(args.envs)
        seeds = parse_seeds(args.seeds)
        timesteps = _positive(args.timesteps, "--timesteps")
        jobs = _positive(args.jobs, "--jobs")
        eval_episodes = _positive(args.eval_episodes, "--eval-episodes")
        baselines = args.baselines.strip()
        if baselines not in ("none", ""):
            unknown = [b for b in baselines.split(",") if b.strip() not in ("mpc", "pid")]
            if unknown:
                raise UsageError(f"--baselines: unknown {unknown}; choose from mpc, pid or none")
        if args.ray_address and args.backend != "ray":
            raise UsageError("--ray-address needs --backend ray")
        root = Path(args.root).expanduser()
        if root.exists() and not root.is_dir():
            raise UsageError(f"--root {root}: exists and is not a folder")
        if args.print_study:
            print(study_entries(variants, envs, seeds, root, REPO / "studies"))
            return 0
        if args.summary:
            print(summary(variants, envs, seeds, root))
            return 0
        passthrough = ("--baselines", baselines or "none")
        if eval_episodes is not None:
            passthrough += ("--eval-episodes", str(eval_episodes))
        runs = plan_runs(variants, envs, seeds, root, timesteps, args.resume, passthrough)
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.dry_run:
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # `--dry-run | head` ends quietly
        for run in runs:
            if run.action == "skip":
                print(f"# finished ({run.done} steps): {_display(run.folder)}")
            else:
                print(shown_command(run))
        return 0
    if args.backend == "ray":
        return execute_ray(runs, jobs or 1, root / "logs", args.ray_address)
    return execute(runs, jobs or 1, root / "logs")


if __name__ == "__main__":
    sys.path.insert(0, str(REPO))  # train.py's library (agents) when run from elsewhere without an install
    raise SystemExit(main())
