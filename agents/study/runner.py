"""Running a study: episodes in parallel (a local process pool or Ray), results into the store as they arrive.

Each task is one episode; a worker runs a *unit*: one episode, or, for a trained policy in a study with
``batch_episodes`` > 1, a fixed chunk of a cell's episodes together through the task's native vector env (the
policy acts on the batch: one forward pass for all of them). The worker builds (once per worker process, cached by
controller spec + env config + batch size) the env and the controller, calls :func:`agents.evaluate.run_episodes`
for the unit's seeds, and returns the rows. Only the main process writes the store, one committed row per episode,
so a kill at any moment loses at most the units in flight, and ``--resume`` runs exactly the episodes that are not
stored (a chunk with any missing episode reruns whole, so that its batch, and its arithmetic, are the same).
"""

from __future__ import annotations

import collections
import json
import math
import os
import socket
import sys
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from multiprocessing import get_context
from pathlib import Path
from typing import Any

import numpy as np

from agents.evaluate import UsageError, load_user_policy, make_controller, make_env, make_vector_env, run_episodes
from agents.study.spec import SCHEMA_VERSION, Study, StudyError
from agents.study.store import DB_NAME, Store, check_study_db

CACHE_SIZE = 32  # (env, controller) pairs kept per worker; a study cycles through its cells in order
_CACHE: collections.OrderedDict[str, tuple[Any, Any]] = collections.OrderedDict()


def _cache_key(task: dict[str, Any], num_envs: int = 1) -> str:
    return json.dumps([task["controller"], task["env_id"], task["env_kwargs"], task["max_episode_steps"], num_envs],
                      sort_keys=True)


def build_task(task: dict[str, Any], num_envs: int = 1) -> tuple[Any, Any]:
    """A new env and controller for a task (``task`` from :meth:`Study.tasks`), as the study's workers run it.

    ``num_envs`` > 1 (trained policies only): the task's native vector env with that many sub-envs.
    """
    spec = task["controller"]
    if num_envs > 1:
        if spec["kind"] != "policy":
            raise UsageError(f"controller {spec['name']!r}: only trained policies run batched episodes")
        env = make_vector_env(task["env_id"], num_envs, task["env_kwargs"], task["max_episode_steps"])
    else:
        env = make_env(task["env_id"], task["env_kwargs"], task["max_episode_steps"])
    if spec["kind"] == "policy":
        return env, load_user_policy(spec["path"], env)
    return env, make_controller(spec["kind"], env, **spec["options"])


def select_controllers(tasks: list[dict[str, Any]], wanted: str | None, where: str) -> list[dict[str, Any]]:
    """The tasks of the comma-separated controller names ``wanted`` (all for None): a script's ``--controllers``.

    Raises:
        UsageError: a name that no task has, or none given; the message lists ``where``'s controllers.
    """
    if wanted is None:
        return tasks
    names = list(dict.fromkeys(t["controller"]["name"] for t in tasks))
    picked = [n for n in wanted.split(",") if n]
    unknown = [n for n in picked if n not in names]
    if unknown or not picked:
        raise UsageError(f"--controllers: {', '.join(unknown) or 'none given'}: not a controller of {where} (it has "
                         f"{', '.join(names) or 'none'})")
    return [t for t in tasks if t["controller"]["name"] in picked]


def _build(task: dict[str, Any], num_envs: int = 1) -> tuple[Any, Any]:
    """The env and controller of a unit, built once per worker process and reused across episodes."""
    key = _cache_key(task, num_envs)
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    env, controller = build_task(task, num_envs)
    _CACHE[key] = (env, controller)
    while len(_CACHE) > CACHE_SIZE:
        _, (old_env, _) = _CACHE.popitem(last=False)
        old_env.close()
    return env, controller


def run_unit(unit: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Run a unit of tasks (consecutive episodes of one cell, from :func:`work_units`); one result per task.

    A result holds the task's key, its row and the MPC's solve times.
    """
    first = unit[0]
    env, controller = _build(first, len(unit))
    result = run_episodes(controller, env, len(unit), first["seed"])
    dt = float(env.unwrapped.simulation.dt)
    worker = f"{socket.gethostname()}:{os.getpid()}"
    out = []
    for i, (task, row) in enumerate(zip(unit, result["rows"])):
        row["episode"] = task["episode"]
        row["dt"] = dt
        solve_times = result["episode_solve_times"][i] if result["episode_solve_times"] else None
        out.append({"key": task["key"], "env_id": task["env_id"], "row": row, "solve_times": solve_times,
                    "worker": worker})
    return out


def run_task(task: dict[str, Any]) -> dict[str, Any]:
    """Run one episode (``task`` from :meth:`Study.tasks`); returns the key, the row and the solve times."""
    return run_unit([task])[0]


def work_units(tasks: list[dict[str, Any]], done: set[tuple[Any, ...]], batch_episodes: int = 1) \
        -> list[list[dict[str, Any]]]:
    """The units to run for the episodes not in ``done``: one task each, or a policy cell's chunk.

    A trained policy's cell splits into fixed chunks of ``batch_episodes`` episodes (episode ``i`` in chunk
    ``i // batch_episodes``, whatever is stored), and a chunk with any missing episode runs whole: a resumed study
    batches every episode exactly as an uninterrupted one (the caller skips the rows already stored).
    """
    units: list[list[dict[str, Any]]] = []
    chunks: dict[tuple[Any, ...], list[dict[str, Any]]] = {}
    for task in tasks:
        if batch_episodes > 1 and task["controller"]["kind"] == "policy":
            chunk_key = (*task["key"][:5], task["episode"] // batch_episodes)
            if chunk_key not in chunks:
                chunks[chunk_key] = []
                units.append(chunks[chunk_key])
            chunks[chunk_key].append(task)
        elif tuple(task["key"]) not in done:
            units.append([task])
    for unit in units:  # a cell's episodes are consecutive seeds (run_episodes seeds a unit from its first)
        if any(t["seed"] != unit[0]["seed"] + j for j, t in enumerate(unit)):
            raise AssertionError(f"unit {unit[0]['key']} does not hold consecutive seeds")
    return [u for u in units if any(tuple(t["key"]) not in done for t in u)]


# -- preflight ------------------------------------------------------------------------------------------------
def preflight(study: Study) -> None:
    """Build every env config once and load every trained policy once: bad input fails before any episode."""
    seen: set[str] = set()
    policies: dict[str, Any] = {}
    for cell in study.cells():
        key = json.dumps([cell.env.id, cell.env_kwargs, cell.env.max_episode_steps], sort_keys=True)
        if key in seen:
            continue
        seen.add(key)
        try:
            env = make_env(cell.env.id, cell.env_kwargs, cell.env.max_episode_steps)
        except UsageError as exc:
            raise StudyError(f"{cell.label}: {exc}") from None
        ctrl = cell.controller
        if ctrl.kind == "policy" and (ctrl.name, cell.env.name) not in policies:
            policy = policies.get(ctrl.name) or load_user_policy(ctrl.path, env)
            policies[ctrl.name] = policies[(ctrl.name, cell.env.name)] = policy
            try:  # the observation layout must fit: fail now, not in a worker mid-study
                policy.predict(env.reset(seed=0)[0], episode_start=np.array([True]), deterministic=True)
            except ValueError as exc:
                raise StudyError(f"{cell.label}: the policy cannot act on this env ({exc})") from None
        env.close()


# -- the output folder ----------------------------------------------------------------------------------------
def open_study_folder(study: Study, out: str | Path, resume: bool) -> Store:
    """Check the folder (refusing another study, a non-study folder, or a rerun without --resume), then open it."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {str(out)!r} is a file; give a folder")
    db = out / DB_NAME
    if db.exists():
        check_study_db(db)
        store = Store(out)
        info = store.study_info()
        if info.get("hash") != study.hash:
            store.close()
            raise UsageError(f"--out {str(out)!r} holds another study ({info.get('name', '?')!r}, hash "
                             f"{info.get('hash', '?')}; this one is {study.hash}); choose a new folder")
        if not resume:
            store.close()
            raise UsageError(f"--out {str(out)!r} already holds this study; add --resume to continue it")
        return store
    if out.exists() and any(out.iterdir()):
        raise UsageError(f"--out {str(out)!r} exists and is not a study folder; refusing to write into it")
    if resume:
        print(f"note: {out} holds no study yet; starting it", file=sys.stderr)
    out.mkdir(parents=True, exist_ok=True)
    store = Store(out)
    store.set_study(study.canonical(), study.hash, SCHEMA_VERSION, total=len(study.tasks()))
    return store


# -- backends -------------------------------------------------------------------------------------------------
def _watch_parent(parent: int) -> None:
    """Pool-worker initializer: exit when the runner is gone (a ``kill -9`` of it must not leave workers behind)."""

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True, name="parent-watch").start()


def _local_results(units: list[list[dict[str, Any]]], workers: int) -> Iterator[dict[str, Any]]:
    """Results as they finish on a spawned process pool, at most 2 x workers units in flight (1: in-process)."""
    if workers == 1:
        for unit in units:
            yield from run_unit(unit)
        return
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"), initializer=_watch_parent,
                             initargs=(os.getpid(),)) as pool:
        pending = iter(units)
        running = set()
        try:
            for unit in pending:
                running.add(pool.submit(run_unit, unit))
                if len(running) >= 2 * workers:
                    break
            while running:
                done, running = wait(running, return_when=FIRST_COMPLETED)
                for future in done:
                    yield from future.result()
                    unit = next(pending, None)
                    if unit is not None:
                        running.add(pool.submit(run_unit, unit))
        finally:
            for future in running:
                future.cancel()


def _ray_results(units: list[list[dict[str, Any]]], workers: int, address: str | None) \
        -> Iterator[dict[str, Any]]:
    """The same units as Ray remote functions (``ray.init()`` locally, or the cluster at ``address``)."""
    try:
        import ray
    except ImportError:
        raise UsageError("--backend ray needs Ray: pip install -e \".[ray]\"") from None
    started = not ray.is_initialized()
    if started:
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    remote = ray.remote(num_cpus=1)(run_unit)
    limit = 2 * max(workers, int(ray.cluster_resources().get("CPU", workers)))
    try:
        pending = iter(units)
        running = [remote.remote(u) for _, u in zip(range(limit), pending)]
        while running:
            done, running = ray.wait(running, num_returns=1)
            for ref in done:
                yield from ray.get(ref)
                unit = next(pending, None)
                if unit is not None:
                    running.append(remote.remote(unit))
    finally:
        if started:
            ray.shutdown()


# -- the study ------------------------------------------------------------------------------------------------
def _cell_summary(label: str, rows: list[dict[str, Any]]) -> str:
    n = len(rows)
    successes = int(sum(r["success"] >= 0.5 for r in rows))
    parts = [f"{label}: success {successes}/{n}"]
    for name in sorted(rows[0]):
        if name.startswith("rms_"):
            values = np.array([r[name] for r in rows], dtype=float)
            values = values[np.isfinite(values)]
            if values.size:
                parts.append(f"{name} median {np.median(values):.3g}")
    parts.append(f"{np.mean([r['wall_time'] for r in rows]):.2f} s/episode")
    return ", ".join(parts)


def run_study(study: Study, out: str | Path, backend: str = "local", workers: int | None = None,
              ray_address: str | None = None, resume: bool = False, progress: bool = True,
              log: Callable[[str], None] | None = None) -> dict[str, int]:
    """Run every episode of ``study`` not yet stored in ``out``.

    Returns counts: ``total``, ``stored_before``, ``ran`` and ``seconds`` (wall time of the episodes' part,
    from starting the workers to the last row stored).
    """
    if backend not in ("local", "ray"):
        raise UsageError(f"--backend must be local or ray, got {backend!r}")
    workers = workers or os.cpu_count() or 1
    if workers < 1:
        raise UsageError(f"--workers must be >= 1, got {workers}")
    if ray_address and backend != "ray":
        raise UsageError("--ray-address needs --backend ray")
    if (Path(out) / DB_NAME).exists():
        open_study_folder(study, out, resume).close()  # refuse another study before the (slower) preflight
    preflight(study)
    store = open_study_folder(study, out, resume)
    tasks = study.tasks()
    done = store.done_keys()
    todo = [t for t in tasks if tuple(t["key"]) not in done]
    counts: dict[str, Any] = {"total": len(tasks), "stored_before": len(tasks) - len(todo), "ran": 0, "seconds": 0.0}
    from tqdm import tqdm

    write = log or tqdm.write
    if not todo:
        write(f"nothing to do: all {len(tasks)} episodes of study {study.name!r} are stored in {out}")
        store.close()
        return counts
    remaining = collections.Counter(tuple(t["key"][:5]) for t in todo)
    units = work_units(tasks, done, study.batch_episodes)
    start = time.perf_counter()
    results = _ray_results(units, workers, ray_address) if backend == "ray" else _local_results(units, workers)
    bar = tqdm(total=len(tasks), initial=counts["stored_before"], unit="ep", disable=not progress,
               desc=study.name, dynamic_ncols=True, smoothing=0.05)
    try:
        for result in results:
            key = tuple(result["key"])
            if key in done:  # a rerun chunk's episode that was stored before
                continue
            store.add(key, result["env_id"], result["row"], result["solve_times"], result["worker"])
            counts["ran"] += 1
            bar.update(1)
            cell = key[:5]
            remaining[cell] -= 1
            if remaining[cell] == 0:
                stored = store.rows(cell)
                label = " | ".join(c for c in cell[:3]) + (f" {cell[3]}={cell[4]}" if cell[3] else "")
                write(_cell_summary(label, stored))
    finally:
        counts["seconds"] = time.perf_counter() - start
        bar.close()
        store.close()
    return counts


def describe_counts(counts: dict[str, Any]) -> str:
    """One line for the end of a run (with the episode rate, what the scaling measurement reads)."""
    share = counts["ran"] / counts["total"] if counts["total"] else math.nan
    rate = counts["ran"] / counts["seconds"] if counts.get("seconds") else math.nan
    speed = f" = {rate:.2f} episodes/s" if counts["ran"] and math.isfinite(rate) else ""
    return (f"{counts['ran']} episodes run ({share:.0%} of {counts['total']}) in {counts.get('seconds', 0):.1f} s"
            f"{speed}; {counts['stored_before']} were already stored")
