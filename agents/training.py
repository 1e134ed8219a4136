"""Stable-Baselines3 training: configs, environments, callbacks, run folders, reloading, comparison.

``train.py`` is a thin command line over :func:`train`. A run folder holds::

    config.yaml            resolved configuration (algorithm, env id, hyperparameters, env kwargs, seed)
    meta.json              seed, git revision, command line, timings, versions
    coefficients.toml      the nominal coefficient set the env was built on
    randomization.json     the randomisation spec actually used (or null)
    model_final.zip        last model;  best_model.zip: best on the fixed evaluation seeds
    vecnormalize.pkl       VecNormalize statistics of the last model (when normalisation is on)
    vecnormalize_best.pkl  ... and those in force when the best model was evaluated (they belong together)
    checkpoints/           periodic model (+ normaliser) checkpoints, for --resume
    tensorboard/           TensorBoard logs
    evaluations.npz        EvalCallback history;  learning_curve.png
    evaluation.csv/.json   the final comparison of the policy with the MPC and LOS/PID baselines
"""

from __future__ import annotations

import inspect
import json
import math
import os
import re
import subprocess
import sys
import time
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

import auv_env
from agents.runs import (  # noqa: F401  (re-exported: the run-folder API lived here)
    ALGORITHMS,
    ConfigError,
    NormalizedPolicy,
    load_policy,
    run_environment,
)
from agents.runs import algorithm_class as _algorithm_class

META_KEYS = {"n_timesteps", "n_envs", "normalize", "env_kwargs", "eval_freq", "eval_episodes"}
EVAL_SEED = 10_000


def _parse_value(text: str) -> Any:
    """A --hp value: YAML scalars/lists/dicts (safe_load), never eval."""
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"cannot parse hyperparameter value {text!r}: {exc}") from None


def parse_overrides(items: Sequence[str]) -> dict[str, Any]:
    """``["learning_rate=3e-4", "policy_kwargs={net_arch: [32, 32]}"]`` -> dict."""
    out = {}
    for item in items:
        if "=" not in item:
            raise ConfigError(f"--hp expects KEY=VALUE, got {item!r}")
        key, value = item.split("=", 1)
        out[key.strip()] = _parse_value(value)
    return out


def load_config(algo: str, env_id: str, config_file: str | os.PathLike[str] | None = None,
                overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """Resolve the hyperparameters: file's ``default`` entry, then its ``env_id`` entry, then overrides.

    Raises:
        ConfigError: a malformed file, an unknown key (named) or an invalid value.
    """
    path = Path(config_file) if config_file else Path(str(resources.files("agents") / "configs" / f"{algo}.yaml"))
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    except FileNotFoundError:
        raise ConfigError(f"config file {path} does not exist") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: malformed YAML: {exc}") from None
    if not isinstance(data, dict) or "default" not in data:
        raise ConfigError(f"{path}: expected a mapping with a 'default' entry keyed like the env ids")
    import copy

    config = copy.deepcopy(dict(data["default"] or {}))
    config.update(copy.deepcopy(data.get(env_id) or {}))
    config.update(copy.deepcopy(overrides or {}))
    allowed = set(inspect.signature(_algorithm_class(algo).__init__).parameters) - {"self", "env"} | META_KEYS
    unknown = sorted(set(config) - allowed)
    if unknown:
        raise ConfigError(f"{path} ({env_id}): unknown key(s) {unknown} for {algo}")
    for key in ("n_timesteps", "n_envs"):
        if not (isinstance(config.get(key), int) and config[key] > 0):
            raise ConfigError(f"{path} ({env_id}): {key} must be a positive integer, got {config.get(key)!r}")
    if not isinstance(config.get("env_kwargs", {}), dict):
        raise ConfigError(f"{path} ({env_id}): env_kwargs must be a mapping")
    schedule_keys = [k for k in ("learning_rate", "clip_range") if isinstance(config.get(k), str)]
    for key in schedule_keys:
        if not re.fullmatch(r"lin_[0-9.eE+-]+", config[key]):
            raise ConfigError(f"{path} ({env_id}): {key} schedule must look like 'lin_3e-4', got {config[key]!r}")
    config.setdefault("policy", "MlpPolicy")
    return config


def _schedule(value: Any) -> Any:
    if isinstance(value, str) and value.startswith("lin_"):
        start = float(value[4:])
        return lambda progress_remaining: progress_remaining * start
    return value


def algorithm_kwargs(algo: str, config: dict[str, Any], action_dim: int) -> dict[str, Any]:
    """The SB3 constructor arguments of a resolved config (schedules and action noise built)."""
    import copy

    kwargs = copy.deepcopy({k: v for k, v in config.items() if k not in META_KEYS})  # SB3 mutates policy_kwargs
    for key in ("learning_rate", "clip_range"):
        if key in kwargs:
            kwargs[key] = _schedule(kwargs[key])
    noise = kwargs.pop("action_noise", None)
    if noise is not None:
        from stable_baselines3.common.noise import NormalActionNoise

        if not (isinstance(noise, dict) and noise.get("kind") == "normal" and "sigma" in noise):
            raise ConfigError(f"action_noise must be {{kind: normal, sigma: S}}, got {noise!r}")
        kwargs["action_noise"] = NormalActionNoise(np.zeros(action_dim), float(noise["sigma"]) * np.ones(action_dim))
    return kwargs


# -- environments ------------------------------------------------------------------------------------------
def _native_vec_env_class() -> type:
    """Build NativeVecEnv on first use, so that importing this module does not load torch/SB3."""
    from stable_baselines3.common.vec_env import VecEnv

    class NativeVecEnv(VecEnv):
        """SB3 ``VecEnv`` over this package's native vector env (same-step autoreset, as SB3 expects)."""

        def __init__(self, env_id: str, num_envs: int, seed: int, **env_kwargs: Any) -> None:
            import gymnasium as gym

            self.venv = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point",
                                     autoreset_mode="SameStep", **env_kwargs).unwrapped
            super().__init__(num_envs, self.venv.single_observation_space, self.venv.single_action_space)
            self._seed = seed
            self._actions: np.ndarray | None = None

        def reset(self) -> np.ndarray:
            """Reset all sub-environments (the first reset uses the seed)."""
            seed, self._seed = self._seed, None
            obs, _ = self.venv.reset(seed=seed)
            return obs

        def step_async(self, actions: np.ndarray) -> None:
            """Store the actions."""
            self._actions = np.asarray(actions)

        def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict]]:
            """Step; ended sub-environments are reset at once, their last observation in ``terminal_observation``."""
            obs, reward, terminated, truncated, info = self.venv.step(self._actions)
            dones = terminated | truncated
            infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
            for i in np.flatnonzero(dones):
                infos[i]["terminal_observation"] = info["final_obs"][i]
                infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
                infos[i]["is_success"] = bool(info["is_success"][i])
                infos[i]["episode_metrics"] = {k: float(v[i]) for k, v in info["episode_metrics"].items()}
            return obs, reward.astype(np.float32), dones, infos

        def close(self) -> None:
            """Nothing to release."""

        def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
            """Attribute of the (shared) vector env, once per index."""
            return [getattr(self.venv, attr_name)] * len(self._get_indices(indices))

        def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
            """Set an attribute of the vector env."""
            setattr(self.venv, attr_name, value)

        def env_method(self, method_name: str, *args: Any, indices: Any = None, **kwargs: Any) -> list[Any]:
            """Call a method of the vector env."""
            return [getattr(self.venv, method_name)(*args, **kwargs)] * len(self._get_indices(indices))

        def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
            """Not wrapped by Gymnasium wrappers."""
            return [False] * len(self._get_indices(indices))

    NativeVecEnv.__qualname__ = "NativeVecEnv"  # picklable by name through the module __getattr__
    return NativeVecEnv


def __getattr__(name: str) -> Any:
    if name == "NativeVecEnv":  # PEP 562: created lazily, then cached as a module attribute
        cls = globals()["NativeVecEnv"] = _native_vec_env_class()
        return cls
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def make_training_env(algo: str, env_id: str, n_envs: int, seed: int, env_kwargs: dict[str, Any]) -> Any:
    """On-policy algorithms use the native vector env; off-policy ones a DummyVecEnv of single envs."""
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor

    if algo == "ppo":
        return VecMonitor(__getattr__("NativeVecEnv")(env_id, n_envs, seed, **env_kwargs))
    venv = DummyVecEnv([lambda: auv_env.make(env_id, **env_kwargs) for _ in range(n_envs)])
    venv.seed(seed)
    return VecMonitor(venv)


def make_eval_env(env_id: str, env_kwargs: dict[str, Any]) -> Any:
    """One single env in a DummyVecEnv (episodes on fixed seeds are set by the callers)."""
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor

    return VecMonitor(DummyVecEnv([lambda: auv_env.make(env_id, **env_kwargs)]))


# -- run folder --------------------------------------------------------------------------------------------
def git_revision() -> str | None:
    """The current commit of the working tree, with '-dirty' if it has changes; None outside git."""
    root = Path(__file__).resolve().parents[1]
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True,
                             timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain"], cwd=root, capture_output=True, text=True,
                               timeout=10).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return None


def _normalizer_saver(folder: Path) -> Any:
    """An EvalCallback ``callback_on_new_best`` that saves the normaliser statistics with the best model."""
    from stable_baselines3.common.callbacks import BaseCallback

    class SaveBestNormalizer(BaseCallback):
        def _on_step(self) -> bool:
            normalizer = self.model.get_vec_normalize_env()
            if normalizer is not None:
                normalizer.save(str(folder / "vecnormalize_best.pkl"))
            return True

    return SaveBestNormalizer()


def plot_learning_curve(run_dir: Path) -> Path | None:
    """learning_curve.png from evaluations.npz (mean evaluation return and success rate vs timesteps)."""
    data_path = run_dir / "evaluations.npz"
    if not data_path.exists():
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = np.load(data_path)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(data["timesteps"], data["results"].mean(axis=1), "o-", label="mean evaluation return")
    ax.set(xlabel="environment steps", ylabel="return", title=run_dir.name)
    if "successes" in data and data["successes"].size:
        ax2 = ax.twinx()
        ax2.plot(data["timesteps"], data["successes"].mean(axis=1), "s--", color="tab:green", label="success rate")
        ax2.set(ylabel="success rate", ylim=(0, 1.05))
    fig.tight_layout()
    out = run_dir / "learning_curve.png"
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def compare(run_dir: Path, env_id: str, env_kwargs: dict[str, Any], episodes: int,
            baselines: Sequence[str], perturbation: float | None = None) -> list[dict[str, Any]]:
    """The trained policy beside the baselines on the same fixed evaluation seeds; rows for the table."""
    from agents.evaluate import make_controller, run_episodes, summarize

    kwargs = dict(env_kwargs)
    if perturbation is not None:
        kwargs["perturbation"] = perturbation
    rows = []
    for name in ("policy", *baselines):
        env = auv_env.make(env_id, **kwargs)
        controller = load_policy(run_dir, env) if name == "policy" else make_controller(name, env)
        result = run_episodes(controller, env, episodes, EVAL_SEED)
        summary = summarize(result["rows"])
        row = {"controller": name, "episodes": episodes,
               "success_rate": float(np.mean([r["success"] for r in result["rows"]]))}
        row.update({k: mean for k, (mean, _) in summary.items()})
        rows.append(row)
    return rows


def format_table(rows: list[dict[str, Any]]) -> str:
    """A compact text table of the comparison."""
    keys = ["controller", "success_rate", "return"] + [k for k in rows[0] if k.startswith("rms_")] + [
        "time_to_goal", "control_energy"]
    lines = ["  ".join(f"{k:>14s}" for k in keys)]
    for row in rows:
        cells = []
        for k in keys:
            v = row.get(k, math.nan)
            cells.append(f"{v:>14s}" if isinstance(v, str) else f"{v:14.4g}")
        lines.append("  ".join(cells))
    return "\n".join(lines)


# -- training ----------------------------------------------------------------------------------------------
def train(algo: str = "ppo", env_id: str = "auv_env/Waypoint-v0", *, config_file: str | None = None,
          overrides: dict[str, Any] | None = None, env_overrides: dict[str, Any] | None = None,
          timesteps: int | None = None, n_envs: int | None = None, seed: int = 0, run_dir: str | None = None,
          resume: str | None = None, device: str = "cpu", threads: int = 1, baselines: Sequence[str] = ("mpc", "pid"),
          eval_episodes: int | None = None, progress_bar: bool = True, command: Sequence[str] | None = None,
          verbose: int = 0) -> Path:
    """Train (or resume), save every artefact, evaluate against the baselines; returns the run folder."""
    import torch
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.utils import set_random_seed
    from stable_baselines3.common.vec_env import VecNormalize

    torch.set_num_threads(threads)
    started = time.time()
    if resume:
        folder = Path(resume)
        saved = yaml.safe_load((folder / "config.yaml").read_text())
        algo, env_id, seed = saved["algorithm"], saved["env_id"], saved["seed"]
        config = saved["hyperparameters"]
        if timesteps is not None:
            config["n_timesteps"] = timesteps
    else:
        config = load_config(algo, env_id, config_file, overrides)
        env_kwargs = dict(config.get("env_kwargs", {}))
        env_kwargs.update(env_overrides or {})
        config["env_kwargs"] = env_kwargs
        if timesteps is not None:
            config["n_timesteps"] = timesteps
        if n_envs is not None:
            config["n_envs"] = n_envs
        if eval_episodes is not None:
            config["eval_episodes"] = eval_episodes
        stamp = time.strftime("%Y%m%d-%H%M%S")
        folder = Path(run_dir) if run_dir else Path("runs") / f"{algo}_{env_id.split('/')[-1]}_{stamp}_s{seed}"
        folder.mkdir(parents=True, exist_ok=True)
    env_kwargs = config["env_kwargs"]
    set_random_seed(seed)
    probe = auv_env.make(env_id, **env_kwargs).unwrapped  # validates the env arguments before training
    sim = probe.simulation
    resolved = {"algorithm": algo, "env_id": env_id, "seed": seed, "hyperparameters": config,
                "environment": sim.describe()}
    (folder / "config.yaml").write_text(yaml.safe_dump(resolved, sort_keys=False))
    sim.nominal.to_toml(folder / "coefficients.toml")
    (folder / "randomization.json").write_text(json.dumps(
        None if sim.randomization is None else sim.randomization.describe(), indent=2))

    venv = make_training_env(algo, env_id, config["n_envs"], seed, env_kwargs)
    eval_env = make_eval_env(env_id, env_kwargs)
    if config.get("normalize"):
        norm_path = folder / "vecnormalize.pkl"
        if resume and norm_path.exists():
            venv = VecNormalize.load(str(norm_path), venv)
        else:
            venv = VecNormalize(venv, norm_obs=True, norm_reward=algo == "ppo", clip_obs=10.0,
                                gamma=config.get("gamma", 0.99))
        eval_env = VecNormalize(eval_env, norm_obs=True, norm_reward=False, training=False)
    cls = _algorithm_class(algo)
    if resume:
        checkpoints = sorted((folder / "checkpoints").glob("model_*_steps.zip"),
                             key=lambda p: int(re.findall(r"(\d+)_steps", p.name)[0]))
        source = checkpoints[-1] if checkpoints else folder / "model_final.zip"
        model = cls.load(source, env=venv, device=device, tensorboard_log=str(folder / "tensorboard"))
    else:
        model = cls(env=venv, seed=seed, device=device, verbose=verbose, tensorboard_log=str(folder / "tensorboard"),
                    **algorithm_kwargs(algo, config, venv.action_space.shape[0]))
    eval_env.seed(EVAL_SEED)
    n = config["n_envs"]
    every = min(config.get("eval_freq", 10_000), config["n_timesteps"])  # at least one evaluation per run
    eval_cb = EvalCallback(eval_env, n_eval_episodes=config.get("eval_episodes", 10),
                           eval_freq=max(every // n, 1), best_model_save_path=str(folder),
                           log_path=str(folder), deterministic=True, verbose=0,
                           callback_on_new_best=_normalizer_saver(folder))
    checkpoint_cb = CheckpointCallback(save_freq=max(every // n, 1),
                                       save_path=str(folder / "checkpoints"), name_prefix="model",
                                       save_vecnormalize=bool(config.get("normalize")))
    learn_start, start_steps = time.time(), model.num_timesteps
    remaining = config["n_timesteps"] - (model.num_timesteps if resume else 0)
    model.learn(total_timesteps=max(remaining, 1), callback=CallbackList([eval_cb, checkpoint_cb]),
                reset_num_timesteps=not resume, progress_bar=progress_bar, tb_log_name=algo)
    learn_time = time.time() - learn_start
    model.save(folder / "model_final.zip")
    if config.get("normalize"):
        venv.save(str(folder / "vecnormalize.pkl"))
    if not (folder / "best_model.zip").exists():
        model.save(folder / "best_model.zip")
        if config.get("normalize"):
            venv.save(str(folder / "vecnormalize_best.pkl"))
    plot_learning_curve(folder)
    rows = compare(folder, env_id, env_kwargs, config.get("eval_episodes", 10), baselines)
    (folder / "evaluation.json").write_text(json.dumps(rows, indent=2))
    with (folder / "evaluation.csv").open("w") as handle:
        handle.write(",".join(rows[0]) + "\n")
        for row in rows:
            handle.write(",".join(str(v) for v in row.values()) + "\n")
    import gymnasium
    import stable_baselines3

    meta = {"seed": seed, "git_revision": git_revision(), "command": list(command or sys.argv),
            "timesteps": int(model.num_timesteps), "learn_seconds": learn_time,
            "fps": (model.num_timesteps - start_steps) / max(learn_time, 1e-9),
            "total_seconds": time.time() - started, "resumed_from": resume,
            "versions": {"python": sys.version.split()[0], "torch": torch.__version__,
                         "stable_baselines3": stable_baselines3.__version__, "gymnasium": gymnasium.__version__,
                         "numpy": np.__version__}}
    previous = json.loads((folder / "meta.json").read_text()) if resume and (folder / "meta.json").exists() else None
    if previous:
        meta["history"] = [*previous.get("history", []), {k: previous[k] for k in ("timesteps", "command")}]
    (folder / "meta.json").write_text(json.dumps(meta, indent=2))
    print(f"\nrun folder: {folder}\ntrained {model.num_timesteps} steps in {learn_time:.0f} s "
          f"({meta['fps']:.0f} steps/s)\n\nevaluation on {rows[0]['episodes']} fixed seeds ({env_id}):\n"
          + format_table(rows))
    return folder
