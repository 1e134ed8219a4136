"""Stable-Baselines3 training: configs, environments, callbacks, run folders, resume, comparison.

``train.py`` is a thin command line over :func:`train`. Every argument is checked - and the environments and
the model are built in memory - before the run folder is created (atomically and exclusively), so a mistake
leaves nothing behind. A run folder holds::

    config.yaml            resolved configuration (algorithm, env id, hyperparameters, env kwargs, seed)
    meta.json              status (running / interrupted / failed / trained / complete), seed, git revision,
                           command line, timings, versions, curriculum stages, resume history
    coefficients.toml      the nominal coefficient set the env was built on
    randomization.json     the randomisation spec actually used (or null)
    model_final.zip        last model;  best_model.zip: best on the fixed evaluation seeds
    vecnormalize.pkl       VecNormalize statistics of the last model (when normalisation is on)
    vecnormalize_best.pkl  ... and those in force when the best model was evaluated (they belong together)
    replay_buffer.pkl      off-policy algorithms: the replay buffer of the last model (for --resume)
    checkpoints/           periodic model (+ normaliser) checkpoints, for --resume
    tensorboard/           TensorBoard logs
    evaluations.npz        EvalCallback history (appended across resumes);  learning_curve.png
    evaluation.csv/.json   the final comparison of the policy with the MPC and LOS/PID baselines

Ctrl-C or SIGTERM during training stops at the next environment step and saves the last model, its normaliser
(and replay buffer) and ``meta.json`` with status ``interrupted``; ``--resume`` continues with nothing lost.
"""

from __future__ import annotations

import contextlib
import copy
import inspect
import json
import math
import os
import pickle
import re
import signal
import subprocess
import sys
import threading
import time
import zipfile
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

import auv_env
from agents.runs import (  # noqa: F401  (re-exported: the run-folder API lived here)
    ALGORITHMS,
    ON_POLICY,
    ConfigError,
    NormalizedPolicy,
    load_policy,
    read_run_config,
    run_environment,
    stage_env_kwargs,
)
from agents.runs import algorithm_class as _algorithm_class

META_KEYS = {"n_timesteps", "n_envs", "normalize", "env_kwargs", "eval_freq", "eval_episodes", "frame_stack",
             "curriculum"}
#: Constructor arguments that train() sets itself (from --seed, --device, the run folder).
RESERVED_KEYS = {"env", "seed", "device", "verbose", "tensorboard_log", "_init_setup_model"}
BASELINES = ("mpc", "pid")
EVAL_SEED = 10_000


class TrainingInterrupted(KeyboardInterrupt):
    """Training stopped by SIGINT/SIGTERM after everything was saved; ``--resume folder`` continues it."""

    def __init__(self, folder: Path, signum: int, timesteps: int) -> None:
        super().__init__(f"interrupted by {signal.Signals(signum).name} at {timesteps} steps; saved in {folder}")
        self.folder, self.signum, self.timesteps = folder, signum, timesteps


# -- configuration -----------------------------------------------------------------------------------------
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
        if "=" not in item or not item.split("=", 1)[0].strip():
            raise ConfigError(f"--hp expects KEY=VALUE, got {item!r}")
        key, value = item.split("=", 1)
        out[key.strip()] = _parse_value(value)
    return out


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _schedule_start(value: Any) -> Any:
    """The initial value of a ``lin_X`` schedule, else the value."""
    if isinstance(value, str) and re.fullmatch(r"lin_[0-9.eE+-]+", value):
        try:
            return float(value[4:])
        except ValueError:
            return value
    return value


_RANGES: dict[str, tuple[str, Any]] = {
    "gamma": ("in (0, 1]", lambda v: 0 < v <= 1),
    "gae_lambda": ("in [0, 1]", lambda v: 0 <= v <= 1),
    "tau": ("in (0, 1]", lambda v: 0 < v <= 1),
    "learning_rate": ("> 0", lambda v: v > 0),
    "clip_range": ("> 0", lambda v: v > 0),
    "vf_coef": (">= 0", lambda v: v >= 0),
    "max_grad_norm": ("> 0", lambda v: v > 0),
    "target_policy_noise": (">= 0", lambda v: v >= 0),
    "target_noise_clip": (">= 0", lambda v: v >= 0),
}
_OPTIONAL_POSITIVE = ("clip_range_vf", "target_kl")
_POSITIVE_INTS = ("n_steps", "batch_size", "n_epochs", "buffer_size", "policy_delay", "n_timesteps", "n_envs",
                  "eval_freq", "eval_episodes", "frame_stack", "target_update_interval")


def check_hyperparameters(algo: str, config: dict[str, Any], where: str) -> None:
    """Value ranges of the known keys (the constructor, run in memory before training, checks the rest).

    Raises:
        ConfigError: naming ``where`` (file and env id, or --hp), the key and the value.
    """
    def bad(key: str, need: str) -> ConfigError:
        return ConfigError(f"{where}: {key} must be {need}, got {config[key]!r}")

    cls = _algorithm_class(algo)
    reserved = sorted(set(config) & RESERVED_KEYS)
    if reserved:
        raise ConfigError(f"{where}: {reserved} are set by train() (use --seed / --device), not in a config")
    for key, (need, ok) in _RANGES.items():
        if key in config:
            value = _schedule_start(config[key])
            if not (_is_number(value) and ok(value)):
                raise bad(key, need + (" (or a schedule 'lin_X')" if key in ("learning_rate", "clip_range") else ""))
    for key in _OPTIONAL_POSITIVE:
        if config.get(key) is not None and not (_is_number(config[key]) and config[key] > 0):
            raise bad(key, "> 0 or null")
    for key in _POSITIVE_INTS:
        if key in config and not (_is_int(config[key]) and config[key] > 0):
            raise bad(key, "a positive integer")
    if "learning_starts" in config and not (_is_int(config["learning_starts"]) and config["learning_starts"] >= 0):
        raise bad("learning_starts", "an integer >= 0")
    if algo in ON_POLICY and "batch_size" in config and config["batch_size"] < 2:
        raise bad("batch_size", "at least 2 for PPO")
    if "gradient_steps" in config and not (_is_int(config["gradient_steps"])
                                           and (config["gradient_steps"] > 0 or config["gradient_steps"] == -1)):
        raise bad("gradient_steps", "a positive integer or -1")
    if "train_freq" in config:
        tf = config["train_freq"]
        ok = (_is_int(tf) and tf > 0) or (isinstance(tf, list) and len(tf) == 2 and _is_int(tf[0]) and tf[0] > 0
                                          and tf[1] in ("step", "episode"))
        if not ok:
            raise bad("train_freq", "a positive integer or [N, step|episode]")
    if "ent_coef" in config:
        ent = config["ent_coef"]
        auto = algo == "sac" and isinstance(ent, str) and re.fullmatch(r"auto(_[0-9.eE+-]+)?", ent)
        if not (auto or (_is_number(ent) and ent >= 0)):
            raise bad("ent_coef", ">= 0" + (" or 'auto'" if algo == "sac" else ""))
    if "normalize" in config and not isinstance(config["normalize"], bool):
        raise bad("normalize", "true or false")
    if not (isinstance(config.get("policy"), str) and config["policy"] in cls.policy_aliases):
        raise bad("policy", f"one of {sorted(cls.policy_aliases)}")
    if not isinstance(config.get("policy_kwargs", {}), dict):
        raise bad("policy_kwargs", "a mapping")
    if not isinstance(config.get("env_kwargs", {}), dict):
        raise bad("env_kwargs", "a mapping")
    check_curriculum(config, where)


def check_curriculum(config: dict[str, Any], where: str) -> None:
    """``curriculum: [{level: L, until: STEPS}, ..., {level: L}]``: stages in order, the last one open-ended.

    A stage may give ``env_kwargs`` (merged over the run's) instead of, or besides, a ``level`` (the env's
    ``scenario`` keyword). ``until`` must increase and stay below ``n_timesteps``.
    """
    stages = config.get("curriculum")
    if stages is None:
        return
    if not (isinstance(stages, list) and stages and all(isinstance(s, dict) for s in stages)):
        raise ConfigError(f"{where}: curriculum must be a non-empty list of mappings, got {stages!r}")
    previous = 0
    for i, stage in enumerate(stages):
        unknown = sorted(set(stage) - {"level", "until", "env_kwargs"})
        if unknown:
            raise ConfigError(f"{where}: curriculum stage {i}: unknown key(s) {unknown} (level, until, env_kwargs)")
        if "level" not in stage and "env_kwargs" not in stage:
            raise ConfigError(f"{where}: curriculum stage {i} needs a level or env_kwargs")
        if "level" in stage and not isinstance(stage["level"], str):
            raise ConfigError(f"{where}: curriculum stage {i}: level must be a name, got {stage['level']!r}")
        if not isinstance(stage.get("env_kwargs", {}), dict):
            raise ConfigError(f"{where}: curriculum stage {i}: env_kwargs must be a mapping")
        last = i == len(stages) - 1
        if last:
            if "until" in stage:
                raise ConfigError(f"{where}: the last curriculum stage runs to n_timesteps; drop its 'until'")
            continue
        until = stage.get("until")
        if not (_is_int(until) and previous < until):
            raise ConfigError(f"{where}: curriculum stage {i}: until must be an integer above {previous}, "
                              f"got {until!r}")
        previous = until
    if "scenario" in (config.get("env_kwargs") or {}) and any("level" in s for s in stages):
        raise ConfigError(f"{where}: env_kwargs.scenario conflicts with the curriculum's levels")


def curriculum_stages(config: dict[str, Any]) -> list[tuple[dict[str, Any] | None, int]]:
    """``[(stage or None, end step), ...]``; one open stage without a curriculum."""
    stages = config.get("curriculum") or [None]
    ends = [s["until"] for s in stages[:-1]] + [config["n_timesteps"]]
    return list(zip(stages, ends))


def load_config(algo: str, env_id: str, config_file: str | os.PathLike[str] | None = None,
                overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """Resolve the hyperparameters: file's ``default`` entry, then its ``env_id`` entry, then overrides.

    Raises:
        ConfigError: a malformed file, an unknown key (named) or an invalid value.
    """
    cls = _algorithm_class(algo)
    path = Path(config_file) if config_file else Path(str(resources.files("agents") / "configs" / f"{algo}.yaml"))
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    except FileNotFoundError:
        raise ConfigError(f"config file {path} does not exist") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as exc:
        raise ConfigError(f"config file {path}: cannot read it ({type(exc).__name__})") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: malformed YAML: {' '.join(str(exc).split())}") from None
    if not isinstance(data, dict) or not isinstance(data.get("default"), (dict, type(None))) or "default" not in data:
        raise ConfigError(f"{path}: expected a mapping with a 'default' entry keyed like the env ids")
    if not isinstance(data.get(env_id) or {}, dict):
        raise ConfigError(f"{path}: the {env_id!r} entry must be a mapping")
    config = copy.deepcopy(dict(data["default"] or {}))
    config.update(copy.deepcopy(data.get(env_id) or {}))
    config.update(copy.deepcopy(overrides or {}))
    allowed = set(inspect.signature(cls.__init__).parameters) - {"self"} | META_KEYS
    unknown = sorted(set(config) - allowed)
    if unknown:
        raise ConfigError(f"{path} ({env_id}): unknown key(s) {unknown} for {algo}")
    for key in ("n_timesteps", "n_envs"):
        if not (_is_int(config.get(key)) and config[key] > 0):
            raise ConfigError(f"{path} ({env_id}): {key} must be a positive integer, got {config.get(key)!r}")
    for key in ("learning_rate", "clip_range"):
        if isinstance(config.get(key), str) and not re.fullmatch(r"lin_[0-9.eE+-]+", config[key]):
            raise ConfigError(f"{path} ({env_id}): {key} schedule must look like 'lin_3e-4', got {config[key]!r}")
    config.setdefault("policy", "MlpLstmPolicy" if algo == "recurrent_ppo" else "MlpPolicy")
    config.setdefault("env_kwargs", {})
    check_hyperparameters(algo, config, f"{path} ({env_id})" if not overrides else f"{path} ({env_id}) with --hp")
    return config


def _schedule(value: Any) -> Any:
    if isinstance(value, str) and value.startswith("lin_"):
        start = float(value[4:])
        return lambda progress_remaining: progress_remaining * start
    return value


#: SB3's Adam epsilon for the on-policy policies (``ActorCriticPolicy``), which it sets only when a config passes no
#: ``optimizer_kwargs``; :func:`algorithm_kwargs` passes some (``fused``), so it restates it (tested against SB3).
ON_POLICY_ADAM_EPS = 1e-5


def algorithm_kwargs(algo: str, config: dict[str, Any], action_dim: int) -> dict[str, Any]:
    """The SB3 constructor arguments of a resolved config (schedules and action noise built)."""
    kwargs = copy.deepcopy({k: v for k, v in config.items() if k not in META_KEYS})  # SB3 mutates policy_kwargs
    for key in ("learning_rate", "clip_range"):
        if key in kwargs:
            kwargs[key] = _schedule(kwargs[key])
    noise = kwargs.pop("action_noise", None)
    if noise is not None:
        from stable_baselines3.common.noise import NormalActionNoise

        if not (isinstance(noise, dict) and noise.get("kind") == "normal" and _is_number(noise.get("sigma"))
                and noise["sigma"] >= 0):
            raise ConfigError(f"action_noise must be {{kind: normal, sigma: S >= 0}}, got {noise!r}")
        kwargs["action_noise"] = NormalActionNoise(np.zeros(action_dim), float(noise["sigma"]) * np.ones(action_dim))
    policy_kwargs = kwargs.setdefault("policy_kwargs", {})
    if "optimizer_class" not in policy_kwargs and "optimizer_kwargs" not in policy_kwargs:
        # The same Adam, one fused kernel for all parameters instead of a loop over tensors: PyTorch's CPU default is
        # the loop, and on these small MLPs it was ~8 % of PPO's training time. SB3 gives
        # on-policy Adam eps = 1e-5 only when no optimizer_kwargs are passed, so that default is kept here.
        eps = {"eps": ON_POLICY_ADAM_EPS} if algo in ON_POLICY else {}
        policy_kwargs["optimizer_kwargs"] = {"fused": True, **eps}
    return kwargs


@contextlib.contextmanager
def without_distribution_checks() -> Iterator[None]:
    """torch.distributions' argument checks off while training (restored after).

    Their default is ``__debug__``: every Normal that SB3 builds - each rollout step and each minibatch - checks
    that its mean and scale are finite and the scale positive, ~5 % of PPO's training time on the small MLPs here
    (``benchmarks/ppo_throughput.py``). The checks change no number (a test trains the same weights with and without
    them); a policy whose outputs turn NaN still stops, at the next rollout step, since the environments reject
    non-finite actions. The RL Zoo's own training (``rl_zoo3.train``) keeps torch's default.
    """
    from torch.distributions import Distribution

    previous = Distribution._validate_args  # no public getter
    Distribution.set_default_validate_args(False)
    try:
        yield
    finally:
        Distribution.set_default_validate_args(previous)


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

    if algo in ON_POLICY:
        return VecMonitor(__getattr__("NativeVecEnv")(env_id, n_envs, seed, **env_kwargs))
    venv = DummyVecEnv([lambda: auv_env.make(env_id, **env_kwargs) for _ in range(n_envs)])
    venv.seed(seed)
    return VecMonitor(venv)


def make_eval_env(env_id: str, env_kwargs: dict[str, Any]) -> Any:
    """One single env in a DummyVecEnv (episodes on fixed seeds are set by the callers)."""
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor

    return VecMonitor(DummyVecEnv([lambda: auv_env.make(env_id, **env_kwargs)]))


def wrap_env(venv: Any, algo: str, config: dict[str, Any], training: bool, normalizer: str | Path | None = None,
             statistics: Any = None) -> Any:
    """VecNormalize (fresh, loaded from ``normalizer``, or with ``statistics`` copied over), then VecFrameStack.

    The order is the RL Zoo's: frames of normalised observations are stacked, so the same normaliser serves
    the single observation at evaluation (``agents.runs.NormalizedPolicy``).
    """
    from stable_baselines3.common.vec_env import VecFrameStack, VecNormalize

    if config.get("normalize"):
        if not training:
            venv = VecNormalize(venv, norm_obs=True, norm_reward=False, training=False)
        elif normalizer is not None:
            venv = VecNormalize.load(str(normalizer), venv)
        else:
            venv = VecNormalize(venv, norm_obs=True, norm_reward=algo in ON_POLICY, clip_obs=10.0,
                                gamma=config.get("gamma", 0.99))
            if statistics is not None:
                venv.obs_rms, venv.ret_rms = copy.deepcopy(statistics.obs_rms), copy.deepcopy(statistics.ret_rms)
    if (config.get("frame_stack") or 1) > 1:
        venv = VecFrameStack(venv, config["frame_stack"])
    return venv


# -- callbacks ---------------------------------------------------------------------------------------------
def _callback_classes() -> tuple[type, type, type]:
    from stable_baselines3.common.callbacks import BaseCallback, EvalCallback

    class SaveBestNormalizer(BaseCallback):
        """``callback_on_new_best``: the normaliser statistics saved with the best model."""

        def __init__(self, folder: Path) -> None:
            super().__init__()
            self.folder = folder

        def _on_step(self) -> bool:
            normalizer = self.model.get_vec_normalize_env()
            if normalizer is not None:
                normalizer.save(str(self.folder / "vecnormalize_best.pkl"))
            return True

    class ResumableEvalCallback(EvalCallback):
        """EvalCallback on fixed seeds that continues a run's history and best score.

        Every evaluation resets the evaluation env with the same seed (SB3 seeds only the first), so scores are
        comparable across evaluations and resumes; ``history`` (evaluations.npz contents) is prepended and its
        best mean return is the score a new best must beat.
        """

        def __init__(self, *args: Any, eval_seed: int, history: dict[str, np.ndarray] | None = None,
                     **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)
            self.eval_seed = eval_seed
            if history:
                self.evaluations_timesteps = [int(t) for t in history["timesteps"]]
                self.evaluations_results = [list(r) for r in history["results"]]
                self.evaluations_length = [list(n) for n in history["ep_lengths"]]
                if "successes" in history:
                    self.evaluations_successes = [list(s) for s in history["successes"]]
                self.best_mean_reward = float(history["best_mean_reward"])

        def _on_step(self) -> bool:
            if self.eval_freq > 0 and self.n_calls % self.eval_freq == 0:
                self.eval_env.seed(self.eval_seed)
            return super()._on_step()

    class StopOnSignal(BaseCallback):
        """Ends learn() at the next environment step once a stop was requested (SIGINT/SIGTERM)."""

        def __init__(self, stop: _StopRequest) -> None:
            super().__init__()
            self.stop = stop

        def _on_step(self) -> bool:
            return self.stop.signum is None

    return SaveBestNormalizer, ResumableEvalCallback, StopOnSignal


class _StopRequest:
    """Turns SIGINT/SIGTERM into a stop request during training (a second signal stops at once)."""

    def __init__(self) -> None:
        self.signum: int | None = None
        self._previous: dict[int, Any] = {}

    def _handler(self, signum: int, frame: Any) -> None:
        if self.signum is not None:
            raise KeyboardInterrupt
        self.signum = signum
        print(f"\n{signal.Signals(signum).name}: stopping at the next step and saving the run "
              "(send it again to stop at once)", file=sys.stderr)

    def __enter__(self) -> _StopRequest:
        if threading.current_thread() is threading.main_thread():
            for signum in (signal.SIGINT, signal.SIGTERM):
                self._previous[signum] = signal.signal(signum, self._handler)
        return self

    def __exit__(self, *exc: Any) -> None:
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)
        self._previous.clear()


def read_history(folder: Path, upto: int) -> dict[str, np.ndarray] | None:
    """evaluations.npz entries at or before step ``upto`` plus the best mean return of all entries."""
    path = folder / "evaluations.npz"
    if not path.exists():
        return None
    with np.load(path) as data:
        data = {k: data[k] for k in data.files}
    if not len(data.get("timesteps", ())):
        return None
    keep = data["timesteps"] <= upto
    history = {k: v[keep] for k, v in data.items() if k in ("timesteps", "results", "ep_lengths", "successes")
               and len(v) == len(keep)}
    history["best_mean_reward"] = np.asarray(data["results"].mean(axis=1).max())  # best_model.zip's score
    return history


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


def _write_atomic(path: Path, text: str) -> None:
    """Write via a temporary file and rename, so a reader (or a crash) never sees half a file."""
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def check_new_run_dir(run_dir: str | os.PathLike[str]) -> Path:
    """A --run-dir must not exist or be an empty folder (checked before any work; claimed later)."""
    folder = Path(run_dir)
    if folder.exists() and (not folder.is_dir() or any(folder.iterdir())):
        raise ConfigError(f"--run-dir {folder}: exists and is not an empty folder; choose a new one "
                          "(or continue that run with --resume)")
    return folder


def create_run_folder(run_dir: str | os.PathLike[str] | None, default_name: str, root: str | Path = "runs") -> Path:
    """Create and claim a run folder exclusively; returns it.

    A given folder may exist only if empty. The default ``root/default_name`` gets a ``-2``, ``-3``, ... suffix when
    taken (two runs started in the same second). The claim is ``config.yaml`` created with O_EXCL (left empty for
    the caller to fill), so two processes can never share a folder.
    """
    if run_dir is not None:
        folder = check_new_run_dir(run_dir)
        try:
            folder.parent.mkdir(parents=True, exist_ok=True)
            folder.mkdir(exist_ok=True)
        except OSError as exc:
            raise ConfigError(f"--run-dir {folder}: cannot create it ({exc.strerror})") from None
        candidates = [folder]
    else:
        base = Path(root) / default_name
        base.parent.mkdir(parents=True, exist_ok=True)
        candidates = (base if k == 1 else base.with_name(f"{base.name}-{k}") for k in range(1, 10_000))
    for folder in candidates:
        if run_dir is None:
            try:
                os.mkdir(folder)
            except FileExistsError:
                continue
        try:
            with open(folder / "config.yaml", "x", encoding="utf-8"):
                pass
            return folder
        except FileExistsError:
            if run_dir is not None:
                raise ConfigError(f"--run-dir {folder}: taken by another run") from None
    raise ConfigError(f"no free run folder name under {root}/{default_name}")


class _RunLock:
    """``.lock`` (holding the pid) in a run folder while a process trains in it; stale locks are taken over."""

    def __init__(self, folder: Path) -> None:
        self.path = folder / ".lock"

    def check(self) -> None:
        """Raise if a live process holds the folder."""
        try:
            pid = int(self.path.read_text().strip() or 0)
        except (FileNotFoundError, ValueError):
            return
        if pid and pid != os.getpid():
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                return
            except PermissionError:
                pass
            raise ConfigError(f"--resume {self.path.parent}: the run is in use by process {pid}")

    def acquire(self) -> None:
        """Take the lock."""
        self.check()
        self.path.unlink(missing_ok=True)
        try:
            fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            raise ConfigError(f"--resume {self.path.parent}: the run is in use by another process") from None
        with os.fdopen(fd, "w") as handle:
            handle.write(str(os.getpid()))

    def release(self) -> None:
        """Drop the lock."""
        self.path.unlink(missing_ok=True)


def latest_snapshot(folder: Path, algo: str) -> tuple[Path, Path | None, int]:
    """The newest saved model of a run: (model zip, its normaliser or None, its step count).

    Candidates are the checkpoints (``model_<n>_steps.zip`` + ``model_vecnormalize_<n>_steps.pkl``) and
    ``model_final.zip`` + ``vecnormalize.pkl`` at the step count meta.json records; on a tie the final model wins.
    """
    candidates: list[tuple[int, int, Path, Path | None]] = []
    for zip_path in (folder / "checkpoints").glob("model_*_steps.zip"):
        match = re.fullmatch(r"model_(\d+)_steps\.zip", zip_path.name)
        if match:
            n = int(match.group(1))
            norm = folder / "checkpoints" / f"model_vecnormalize_{n}_steps.pkl"
            candidates.append((n, 0, zip_path, norm if norm.exists() else None))
    final = folder / "model_final.zip"
    if final.exists():
        try:
            steps = int(json.loads((folder / "meta.json").read_text())["timesteps"])
        except (OSError, ValueError, KeyError, TypeError):
            steps = -1
        norm = folder / "vecnormalize.pkl"
        candidates.append((steps, 1, final, norm if norm.exists() else None))
    if not candidates:
        raise ConfigError(f"--resume {folder}: no model or checkpoint to resume from")
    steps, _, model_path, norm_path = max(candidates, key=lambda c: (c[0], c[1]))
    if steps < 0:  # model_final without a readable meta.json: its own counter
        steps = int(_algorithm_class(algo).load(model_path, device="cpu").num_timesteps)
    return model_path, norm_path, steps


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


def compare(run_dir: Path, episodes: int, baselines: Sequence[str], seed: int = EVAL_SEED) -> list[dict[str, Any]]:
    """The trained policy beside the baselines on the same seeds, through THE evaluation routine.

    ``agents.evaluate.make_controller`` builds each controller (the run folder for the policy) and
    ``agents.evaluate.run_episodes`` runs it on seeds ``seed + i`` of the run's evaluation env.
    """
    from agents.evaluate import make_controller, run_episodes, summarize

    env_id, env_kwargs = run_environment(run_dir)
    rows = []
    for name in ("policy", *baselines):
        env = auv_env.make(env_id, **env_kwargs)
        controller = make_controller(str(run_dir) if name == "policy" else name, env)
        result = run_episodes(controller, env, episodes, seed)
        row = {"controller": name, "episodes": episodes,
               "success_rate": float(np.mean([r["success"] for r in result["rows"]]))}
        row.update({k: mean for k, (mean, _) in summarize(result["rows"]).items()})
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
@dataclass
class _Plan:
    """Everything train() needs, checked and built in memory before anything is written."""

    algo: str
    env_id: str
    seed: int
    config: dict[str, Any]
    folder: Path | None  # the run folder: given/default (new run, created later) or the resumed one
    default_name: str = ""
    resume: bool = False
    source: tuple[Path, Path | None, int] | None = None  # resume: model, normaliser, steps
    stage_kwargs: list[dict[str, Any]] = field(default_factory=list)


_MISSING = object()


def _check_options(timesteps: Any, n_envs: Any, eval_episodes: Any, seed: Any, threads: Any, device: Any,
                   baselines: Sequence[str]) -> None:
    for name, value in (("--timesteps", timesteps), ("--n-envs", n_envs), ("--eval-episodes", eval_episodes)):
        if value is not None and not (_is_int(value) and value > 0):
            raise ConfigError(f"{name} must be a positive integer, got {value!r}")
    if seed is not None and not (_is_int(seed) and 0 <= seed < 2**32):
        raise ConfigError(f"--seed must be an integer in [0, 2**32), got {seed!r}")
    if not (_is_int(threads) and threads > 0):
        raise ConfigError(f"--threads must be a positive integer, got {threads!r}")
    unknown = [b for b in baselines if b not in BASELINES]
    if unknown:
        raise ConfigError(f"--baselines: unknown {unknown}; choose from {list(BASELINES)} or none")
    import torch

    if device != "auto":
        try:
            dev = torch.device(device)
        except (RuntimeError, TypeError) as exc:
            raise ConfigError(f"--device {device!r}: not a torch device ({' '.join(str(exc).split())})") from None
        if dev.type == "cuda" and not torch.cuda.is_available():
            raise ConfigError(f"--device {device!r}: CUDA is not available on this machine")


def _check_env_id(algo: str, env_id: Any) -> None:
    import gymnasium as gym

    if not isinstance(env_id, str) or env_id not in gym.registry:
        raise ConfigError(f"--env {env_id!r}: not a registered environment; this package's are {list(auv_env.ENV_IDS)}")
    if algo in ON_POLICY and gym.registry[env_id].vector_entry_point is None:
        raise ConfigError(f"--env {env_id!r}: {algo} trains on a native vector env, which this id does not have")


def _probe_env(env_id: str, kwargs: dict[str, Any], where: str) -> Any:
    import gymnasium as gym

    try:
        return auv_env.make(env_id, **kwargs)
    except (gym.error.Error, ValueError, TypeError, KeyError, LookupError, OSError, AssertionError) as exc:
        raise ConfigError(f"{where}env {env_id} rejects {kwargs}: {' '.join(str(exc).split())}") from None


def _resume_conflicts(folder: Path, saved: dict[str, Any], *, algo: Any, env_id: Any, config_file: Any,
                      overrides: dict[str, Any], env_overrides: dict[str, Any], n_envs: Any, eval_episodes: Any,
                      seed: Any, run_dir: Any) -> list[str]:
    """The options that would change a resumed run (they are refused, not silently ignored)."""
    hyper = saved["hyperparameters"]
    problems = []
    for name, given, have in (("--algo", algo, saved["algorithm"]), ("--env", env_id, saved["env_id"]),
                              ("--seed", seed, saved["seed"]), ("--n-envs", n_envs, hyper.get("n_envs")),
                              ("--eval-episodes", eval_episodes, hyper.get("eval_episodes", 10))):
        if given is not None and given != have:
            problems.append(f"{name} {given} (the run has {have})")
    for key, value in overrides.items():
        if hyper.get(key, _MISSING) != value:
            problems.append(f"--hp {key}={value!r} (the run has {hyper.get(key, 'no ' + key)!r})")
    env_kwargs = hyper.get("env_kwargs") or {}
    for key, value in env_overrides.items():
        if env_kwargs.get(key, _MISSING) != value:
            problems.append(f"env option {key}={value!r} (the run has {env_kwargs.get(key, 'the default')!r})")
    if config_file is not None:
        fresh = load_config(saved["algorithm"], saved["env_id"], config_file, overrides)
        fresh["env_kwargs"] = {**fresh.get("env_kwargs", {}), **env_overrides}
        differ = sorted(k for k in set(fresh) | set(hyper) if k != "n_timesteps"
                        and fresh.get(k, _MISSING) != hyper.get(k, _MISSING))
        if differ:
            problems.append(f"--config {config_file} (differs from the run in {differ})")
    if run_dir is not None and Path(run_dir).resolve() != folder.resolve():
        problems.append(f"--run-dir {run_dir} (the run is {folder})")
    return problems


def plan_run(algo: str | None = None, env_id: str | None = None, *, config_file: str | None = None,
             overrides: dict[str, Any] | None = None, env_overrides: dict[str, Any] | None = None,
             timesteps: int | None = None, n_envs: int | None = None, seed: int | None = None,
             run_dir: str | None = None, resume: str | None = None, device: str = "cpu", threads: int = 1,
             baselines: Sequence[str] = BASELINES, eval_episodes: int | None = None) -> _Plan:
    """Check every argument of :func:`train` without side effects; raises ConfigError (one line) on the first."""
    overrides, env_overrides = dict(overrides or {}), dict(env_overrides or {})
    _check_options(timesteps, n_envs, eval_episodes, seed, threads, device, baselines)
    if algo is not None and algo not in ALGORITHMS:
        raise ConfigError(f"--algo {algo!r}: choose from {list(ALGORITHMS)}")
    if resume is not None:
        folder = Path(resume)
        if not folder.is_dir():
            raise ConfigError(f"--resume {folder}: no such run folder")
        saved = read_run_config(folder)
        problems = _resume_conflicts(folder, saved, algo=algo, env_id=env_id, config_file=config_file,
                                     overrides=overrides, env_overrides=env_overrides, n_envs=n_envs,
                                     eval_episodes=eval_episodes, seed=seed, run_dir=run_dir)
        if problems:
            raise ConfigError(f"--resume {folder}: cannot change the run's " + "; ".join(problems))
        _RunLock(folder).check()
        config = copy.deepcopy(saved["hyperparameters"])
        algo, env_id, seed = saved["algorithm"], saved["env_id"], int(saved["seed"])
        source = latest_snapshot(folder, algo)
        if timesteps is not None:
            config["n_timesteps"] = timesteps
        if config["n_timesteps"] <= source[2]:
            raise ConfigError(f"--resume {folder}: the run already has {source[2]} steps (target "
                              f"{config['n_timesteps']}); give --timesteps above {source[2]} to train on")
        plan = _Plan(algo, env_id, seed, config, folder, resume=True, source=source)
    else:
        algo = algo or "ppo"
        env_id = env_id or "auv_env/Waypoint-v1"
        seed = 0 if seed is None else seed
        _check_env_id(algo, env_id)
        config = load_config(algo, env_id, config_file, overrides)
        config["env_kwargs"] = {**config.get("env_kwargs", {}), **env_overrides}
        for key, value in (("n_timesteps", timesteps), ("n_envs", n_envs), ("eval_episodes", eval_episodes)):
            if value is not None:
                config[key] = value
        check_hyperparameters(algo, config, "the resolved configuration")
        curriculum = config.get("curriculum") or []
        if len(curriculum) > 1 and curriculum[-2]["until"] >= config["n_timesteps"]:
            raise ConfigError(f"curriculum: the last 'until' ({curriculum[-2]['until']}) must be below "
                              f"n_timesteps ({config['n_timesteps']})")
        folder = check_new_run_dir(run_dir) if run_dir is not None else None
        name = f"{algo}_{env_id.split('/')[-1]}_{time.strftime('%Y%m%d-%H%M%S')}_s{seed}"
        plan = _Plan(algo, env_id, seed, config, folder, default_name=name)
    plan.stage_kwargs = [stage_env_kwargs(plan.config["env_kwargs"], stage) for stage, _ in
                         curriculum_stages(plan.config)]
    for i, kwargs in enumerate(plan.stage_kwargs):
        _probe_env(plan.env_id, kwargs, f"curriculum stage {i}: " if plan.config.get("curriculum") else "")
    return plan


def _derived_seed(seed: int, steps: int) -> int:
    """The env seed of a segment starting at ``steps`` (resume, curriculum stage): fresh episodes, reproducible."""
    return seed if steps == 0 else int(np.random.SeedSequence([seed, steps]).generate_state(1)[0])


def _build(plan: _Plan, device: str, verbose: int, log_dir: Path) -> tuple[Any, Any, Any, int]:
    """Training env, evaluation env and model (new or loaded), in memory; returns them and the current stage."""
    from stable_baselines3.common.utils import set_random_seed

    config, algo = plan.config, plan.algo
    steps = plan.source[2] if plan.source else 0
    stage = next(i for i, (_, end) in enumerate(curriculum_stages(config)) if end > steps)
    env_seed = _derived_seed(plan.seed, steps)
    set_random_seed(env_seed)
    try:
        venv = make_training_env(algo, plan.env_id, config["n_envs"], env_seed, plan.stage_kwargs[stage])
        venv = wrap_env(venv, algo, config, True, normalizer=plan.source[1] if plan.source else None)
        eval_env = wrap_env(make_eval_env(plan.env_id, plan.stage_kwargs[-1]), algo, config, False)
        cls = _algorithm_class(algo)
        if plan.source:
            try:
                model = cls.load(plan.source[0], env=venv, device=device, tensorboard_log=str(log_dir))
            except (ValueError, KeyError, OSError, EOFError, zipfile.BadZipFile, pickle.UnpicklingError) as exc:
                raise ConfigError(f"--resume {plan.folder}: cannot load {plan.source[0]} "
                                  f"({type(exc).__name__}: {' '.join(str(exc).split())})") from None
            model.set_random_seed(env_seed)
            buffer = plan.source[0].parent / "replay_buffer.pkl"
            if algo not in ON_POLICY and plan.source[0].name == "model_final.zip" and buffer.exists():
                model.load_replay_buffer(buffer)  # saved with the last model (checkpoints carry none: size)
        else:
            model = cls(env=venv, seed=plan.seed, device=device, verbose=verbose, tensorboard_log=str(log_dir),
                        **algorithm_kwargs(algo, config, venv.action_space.shape[0]))
    except ConfigError:
        raise
    except (ValueError, TypeError, KeyError, AssertionError) as exc:
        raise ConfigError(f"{algo} rejects the configuration: {type(exc).__name__}: {' '.join(str(exc).split())}") \
            from None
    except (OSError, EOFError, pickle.UnpicklingError) as exc:  # resume: a damaged normaliser or buffer
        raise ConfigError(f"--resume {plan.folder}: cannot load its saved state ({type(exc).__name__}: {exc})") \
            from None
    return venv, eval_env, model, stage


def _write_meta(folder: Path, meta: dict[str, Any]) -> None:
    _write_atomic(folder / "meta.json", json.dumps(meta, indent=2))


def _save_last(model: Any, folder: Path, algo: str) -> None:
    """model_final.zip, its normaliser and (off-policy) replay buffer."""
    model.save(folder / "model_final.zip")
    normalizer = model.get_vec_normalize_env()
    if normalizer is not None:
        normalizer.save(str(folder / "vecnormalize.pkl"))
    if algo not in ON_POLICY and hasattr(model, "save_replay_buffer"):
        model.save_replay_buffer(folder / "replay_buffer.pkl")


def train(algo: str | None = None, env_id: str | None = None, *, config_file: str | None = None,
          overrides: dict[str, Any] | None = None, env_overrides: dict[str, Any] | None = None,
          timesteps: int | None = None, n_envs: int | None = None, seed: int | None = None,
          run_dir: str | None = None, resume: str | None = None, device: str = "cpu", threads: int = 1,
          baselines: Sequence[str] = BASELINES, eval_episodes: int | None = None, progress_bar: bool = True,
          command: Sequence[str] | None = None, verbose: int = 0) -> Path:
    """Train (or resume), save every artefact, evaluate against the baselines; returns the run folder.

    Defaults: ``algo="ppo"``, ``env_id="auv_env/Waypoint-v1"``, ``seed=0`` (a resumed run keeps its own).

    Raises:
        ConfigError: any bad argument, before anything is written.
        TrainingInterrupted: SIGINT/SIGTERM during training, after the run was saved.
    """
    import torch

    started = time.time()
    plan = plan_run(algo, env_id, config_file=config_file, overrides=overrides, env_overrides=env_overrides,
                    timesteps=timesteps, n_envs=n_envs, seed=seed, run_dir=run_dir, resume=resume, device=device,
                    threads=threads, baselines=baselines, eval_episodes=eval_episodes)
    torch.set_num_threads(threads)
    # build in memory first (a constructor's complaint is one line, and no folder exists yet)
    log_dir = (plan.folder or Path("runs") / plan.default_name) / "tensorboard"
    venv, eval_env, model, stage = _build(plan, device, verbose, log_dir)
    if plan.resume:
        folder = plan.folder
        lock = _RunLock(folder)
        lock.acquire()
    else:
        folder = create_run_folder(plan.folder, plan.default_name)
        lock = _RunLock(folder)
        lock.acquire()
        model.tensorboard_log = str(folder / "tensorboard")
    try:
        return _train_in(folder, plan, venv, eval_env, model, stage, started, baselines, progress_bar, command)
    finally:
        lock.release()


def _train_in(folder: Path, plan: _Plan, venv: Any, eval_env: Any, model: Any, stage: int, started: float,
              baselines: Sequence[str], progress_bar: bool, command: Sequence[str] | None) -> Path:
    """The training of :func:`train` once the folder is claimed: write, learn (stages), save, compare."""
    import gymnasium
    import stable_baselines3
    import torch
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback

    algo, env_id, seed, config = plan.algo, plan.env_id, plan.seed, plan.config
    previous = None
    if plan.resume:
        try:
            previous = json.loads((folder / "meta.json").read_text())
        except (OSError, ValueError):
            previous = None
    probe = auv_env.make(env_id, **plan.stage_kwargs[-1]).unwrapped
    sim = probe.simulation
    resolved = {"algorithm": algo, "env_id": env_id, "seed": seed, "hyperparameters": config,
                "environment": sim.describe()}
    _write_atomic(folder / "config.yaml", yaml.safe_dump(resolved, sort_keys=False))
    if not plan.resume:
        sim.nominal.to_toml(folder / "coefficients.toml")
        (folder / "randomization.json").write_text(json.dumps(
            None if sim.randomization is None else sim.randomization.describe(), indent=2))
    start_steps = int(model.num_timesteps)
    stages = curriculum_stages(config)
    meta: dict[str, Any] = {
        "status": "running", "interrupted": False, "seed": seed, "git_revision": git_revision(),
        "command": list(command or sys.argv), "timesteps": start_steps, "target_timesteps": config["n_timesteps"],
        "resumed_from": str(folder) if plan.resume else None, "pid": os.getpid(),
        "versions": {"python": sys.version.split()[0], "torch": torch.__version__,
                     "stable_baselines3": stable_baselines3.__version__, "gymnasium": gymnasium.__version__,
                     "numpy": np.__version__}}
    if config.get("curriculum"):
        meta["curriculum"] = [{"stage": i, **(s or {}), "start": stages[i - 1][1] if i else 0, "end": end}
                              for i, (s, end) in enumerate(stages)]
    if previous:
        meta["history"] = [*previous.get("history", []),
                           {k: previous.get(k) for k in ("status", "timesteps", "command", "learn_seconds")}]
    _write_meta(folder, meta)

    save_best, eval_cls, stop_cls = _callback_classes()
    n = config["n_envs"]
    every = max(min(config.get("eval_freq", 10_000), config["n_timesteps"]) // n, 1)  # >= 1 evaluation per run
    history = read_history(folder, start_steps) if plan.resume else None
    eval_env.seed(EVAL_SEED)
    eval_cb = eval_cls(eval_env, n_eval_episodes=config.get("eval_episodes", 10), eval_freq=every,
                       best_model_save_path=str(folder), log_path=str(folder), deterministic=True, verbose=0,
                       callback_on_new_best=save_best(folder), eval_seed=EVAL_SEED, history=history)
    checkpoint_cb = CheckpointCallback(save_freq=every, save_path=str(folder / "checkpoints"), name_prefix="model",
                                       save_vecnormalize=bool(config.get("normalize")))
    for cb in (eval_cb, checkpoint_cb):  # keep the evaluation/checkpoint grid of the original run
        cb.n_calls = start_steps // n
    stop = _StopRequest()
    callbacks = CallbackList([eval_cb, checkpoint_cb, stop_cls(stop)])
    learn_start = time.time()
    try:
        with stop, without_distribution_checks():
            for i in range(stage, len(stages)):
                if i > stage:  # next curriculum stage: a new env, the normaliser statistics carried over
                    steps = int(model.num_timesteps)
                    venv = make_training_env(algo, env_id, n, _derived_seed(seed, steps), plan.stage_kwargs[i])
                    venv = wrap_env(venv, algo, config, True, statistics=model.get_vec_normalize_env())
                    model.set_env(venv)
                remaining = stages[i][1] - int(model.num_timesteps)
                if remaining > 0:
                    model.learn(total_timesteps=remaining, callback=callbacks, reset_num_timesteps=False,
                                progress_bar=progress_bar, tb_log_name=algo)
                if stop.signum is not None:
                    break
                if config.get("curriculum"):
                    meta["curriculum"][i]["completed"] = True
    except BaseException as exc:
        meta.update(status="failed", error=f"{type(exc).__name__}: {exc}")
        _save_last(model, folder, algo)
        meta.update(timesteps=int(model.num_timesteps), learn_seconds=time.time() - learn_start)
        _write_meta(folder, meta)
        raise
    learn_time = time.time() - learn_start
    _save_last(model, folder, algo)
    if not (folder / "best_model.zip").exists():
        model.save(folder / "best_model.zip")
        if model.get_vec_normalize_env() is not None:
            model.get_vec_normalize_env().save(str(folder / "vecnormalize_best.pkl"))
    plot_learning_curve(folder)
    steps = int(model.num_timesteps)
    meta.update(timesteps=steps, learn_seconds=learn_time, fps=(steps - start_steps) / max(learn_time, 1e-9),
                total_seconds=time.time() - started)
    if stop.signum is not None:
        meta.update(status="interrupted" if steps < config["n_timesteps"] else "trained", interrupted=True,
                    signal=signal.Signals(stop.signum).name)
        _write_meta(folder, meta)
        raise TrainingInterrupted(folder, stop.signum, steps)
    meta["status"] = "trained"
    _write_meta(folder, meta)

    rows = compare(folder, config.get("eval_episodes", 10), baselines)
    (folder / "evaluation.json").write_text(json.dumps(rows, indent=2))
    with (folder / "evaluation.csv").open("w") as handle:
        handle.write(",".join(rows[0]) + "\n")
        for row in rows:
            handle.write(",".join(str(v) for v in row.values()) + "\n")
    meta.update(status="complete", total_seconds=time.time() - started)
    _write_meta(folder, meta)
    print(f"\nrun folder: {folder}\ntrained {steps} steps in {learn_time:.0f} s "
          f"({meta['fps']:.0f} steps/s)\n\nevaluation on {rows[0]['episodes']} fixed seeds ({env_id}):\n"
          + format_table(rows))
    return folder

