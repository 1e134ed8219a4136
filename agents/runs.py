"""Reading training run folders: the env a run was trained on and its policy behind SB3's ``predict``.

This module holds no training code, so evaluation (``agents.evaluate``) and the study tools can load runs without
importing ``agents.training``; torch and SB3 are imported only when a model is loaded.
"""

from __future__ import annotations

import os
import pickle
from pathlib import Path
from typing import Any

import numpy as np
import yaml

ALGORITHMS = ("ppo", "sac", "td3", "recurrent_ppo")
ON_POLICY = ("ppo", "recurrent_ppo")


class ConfigError(ValueError):
    """A configuration or run-folder problem; the message names the file and key."""


def algorithm_class(algo: str) -> type:
    """The SB3 (or sb3-contrib) class of an algorithm name."""
    if algo not in ALGORITHMS:
        raise ConfigError(f"unknown algorithm {algo!r}; choose from {list(ALGORITHMS)}")
    if algo == "recurrent_ppo":
        from sb3_contrib import RecurrentPPO

        return RecurrentPPO
    import stable_baselines3 as sb3

    return {"ppo": sb3.PPO, "sac": sb3.SAC, "td3": sb3.TD3}[algo]


def read_run_config(run_dir: str | os.PathLike[str]) -> dict[str, Any]:
    """The resolved ``config.yaml`` of a run folder (or of the folder holding a model file)."""
    folder = Path(run_dir) if Path(run_dir).is_dir() else Path(run_dir).parent
    path = folder / "config.yaml"
    try:
        config = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"{folder} is not a run folder (no config.yaml)") from None
    except (yaml.YAMLError, UnicodeDecodeError, IsADirectoryError) as exc:
        raise ConfigError(f"{path}: unreadable run configuration: {exc}") from None
    if not isinstance(config, dict) or not {"algorithm", "env_id", "hyperparameters"} <= set(config):
        raise ConfigError(f"{path}: not a run configuration (needs algorithm, env_id, hyperparameters)")
    return config


def stage_env_kwargs(env_kwargs: dict[str, Any], stage: dict[str, Any] | None) -> dict[str, Any]:
    """The env keyword arguments of one curriculum stage: the run's, then the stage's level and env_kwargs."""
    kwargs = dict(env_kwargs)
    if stage:
        if "level" in stage:
            kwargs["scenario"] = stage["level"]
        kwargs.update(stage.get("env_kwargs") or {})
    return kwargs


def run_environment(run_dir: str | os.PathLike[str]) -> tuple[str, dict[str, Any]]:
    """The env id and keyword arguments a run (folder, or a model file inside it) is evaluated on.

    With a curriculum these are the last stage's (the level the run was trained towards).
    """
    config = read_run_config(run_dir)
    hyper = config["hyperparameters"]
    curriculum = hyper.get("curriculum") or [None]
    return config["env_id"], stage_env_kwargs(dict(hyper.get("env_kwargs") or {}), curriculum[-1])


class NormalizedPolicy:
    """An SB3 model behind SB3's ``predict``, with its normaliser, frame stack and recurrent state.

    Applied as in training: frozen VecNormalize observation statistics, frame stacking (``frame_stack`` > 1) and,
    for recurrent PPO, the LSTM state.

    Memory (the frame stack, the LSTM state) is kept here between calls, one slot per observation row, and cleared
    for the rows whose ``episode_start`` is true - pass ``episode_start`` as SB3's ``evaluate_policy`` and
    ``agents.evaluate.run_episodes`` do. A ``state`` given by the caller takes precedence over the kept LSTM state
    (the returned state is the new one, SB3's convention). A change in the number of rows starts fresh episodes.
    """

    def __init__(self, model: Any, normalizer: Any = None, frame_stack: int = 1) -> None:
        self.model = model
        self.normalizer = normalizer
        self.frame_stack = int(frame_stack)
        self.recurrent = type(model).__name__ == "RecurrentPPO"
        self.obs_dim = int(model.observation_space.shape[-1]) // self.frame_stack
        self._rows: int | None = None
        self._stack: Any = None
        self._state: Any = None

    def reset(self) -> None:
        """Forget the memory (the next call starts new episodes)."""
        self._rows, self._stack, self._state = None, None, None

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """Normalise the observation as in training, stack it, then ask the model."""
        obs = np.asarray(observation, dtype=np.float32)
        if obs.shape[-1:] != (self.obs_dim,) or obs.ndim > 2:
            raise ValueError(f"observation: expected shape ({self.obs_dim},) or (N, {self.obs_dim}), got {obs.shape}")
        single = obs.ndim == 1
        batch = obs.reshape(-1, self.obs_dim)
        rows = batch.shape[0]
        if rows != self._rows:
            self.reset()
            self._rows = rows
            starts = np.ones(rows, dtype=bool)
        elif episode_start is None:
            starts = np.zeros(rows, dtype=bool)
        else:
            starts = np.asarray(episode_start, dtype=bool).reshape(rows)
        if self.normalizer is not None:
            batch = self.normalizer.normalize_obs(batch)
        if self.frame_stack > 1:
            batch = self._stacked(batch, starts)
        model_obs = batch[0] if single else batch
        if not self.recurrent:
            action, _ = self.model.predict(model_obs, deterministic=deterministic)
            return action, None
        state = self._state if state is None else state
        action, self._state = self.model.predict(model_obs, state=state, episode_start=starts,
                                                 deterministic=deterministic)
        return action, self._state

    def _stacked(self, batch: np.ndarray, starts: np.ndarray) -> np.ndarray:
        """SB3's StackedObservations (what VecFrameStack uses): cleared rows get zeros, then the new frame."""
        if self._stack is None:
            import gymnasium as gym
            from stable_baselines3.common.vec_env.stacked_observations import StackedObservations

            space = gym.spaces.Box(-np.inf, np.inf, shape=(self.obs_dim,), dtype=np.float32)
            self._stack = StackedObservations(batch.shape[0], self.frame_stack, space)
        self._stack.stacked_obs[starts] = 0
        stacked, _ = self._stack.update(batch.astype(np.float32), np.zeros(len(batch), dtype=bool),
                                        [{} for _ in range(len(batch))])
        return np.array(stacked, copy=True)


def _algorithm_of_file(path: Path) -> str | None:
    name = path.name.lower()
    return next((a for a in ("recurrent_ppo", "ppo", "sac", "td3") if a in name), None)


def load_policy(path: str | os.PathLike[str], env: Any = None, which: str = "best") -> NormalizedPolicy:
    """A trained policy from a run folder (``which`` = best or final) or a ``.zip`` model.

    The normaliser statistics that belong to the model (``vecnormalize_best.pkl`` with the best model,
    ``vecnormalize.pkl`` otherwise) are loaded frozen, and the run's ``frame_stack`` is applied; a bare ``.zip``
    outside a run folder infers the stack from ``env``'s observation size.
    """
    if which not in ("best", "final"):
        raise ConfigError(f"which must be 'best' or 'final', got {which!r}")
    path = Path(path)
    if path.is_dir():
        config = read_run_config(path)
        algo = config["algorithm"]
        best = which == "best" and (path / "best_model.zip").exists()
        model_path = path / ("best_model.zip" if best else "model_final.zip")
        norm_path = path / ("vecnormalize_best.pkl" if best and (path / "vecnormalize_best.pkl").exists()
                            else "vecnormalize.pkl")
    else:
        if not path.exists():
            raise FileNotFoundError(f"no model at {path}")
        config = read_run_config(path) if (path.parent / "config.yaml").exists() else {}
        algo = config.get("algorithm", _algorithm_of_file(path))
        if algo is None:
            raise ConfigError(f"cannot tell the algorithm of {path}; keep it in its run folder")
        model_path, norm_path = path, path.parent / "vecnormalize.pkl"
    model = algorithm_class(algo).load(model_path, device="cpu")
    frame_stack = (config.get("hyperparameters") or {}).get("frame_stack")
    if frame_stack is None:
        frame_stack = 1
        if env is not None and getattr(env, "observation_space", None) is not None:
            frame_stack = max(int(model.observation_space.shape[-1]) // int(env.observation_space.shape[-1]), 1)
    normalizer = None
    if norm_path.exists():
        with norm_path.open("rb") as handle:
            normalizer = pickle.load(handle)
        normalizer.training = False
        normalizer.norm_reward = False
    return NormalizedPolicy(model, normalizer, frame_stack)
