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

ALGORITHMS = ("ppo", "sac", "td3")


class ConfigError(ValueError):
    """A configuration or run-folder problem; the message names the file and key."""


def algorithm_class(algo: str) -> type:
    """The SB3 class of an algorithm name."""
    if algo not in ALGORITHMS:
        raise ConfigError(f"unknown algorithm {algo!r}; choose from {list(ALGORITHMS)}")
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
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: unreadable run configuration: {exc}") from None
    if not isinstance(config, dict) or not {"algorithm", "env_id", "hyperparameters"} <= set(config):
        raise ConfigError(f"{path}: not a run configuration (needs algorithm, env_id, hyperparameters)")
    return config


def run_environment(run_dir: str | os.PathLike[str]) -> tuple[str, dict[str, Any]]:
    """The env id and keyword arguments a run (folder, or a model file inside it) was trained on."""
    config = read_run_config(run_dir)
    return config["env_id"], dict(config["hyperparameters"].get("env_kwargs", {}))


class NormalizedPolicy:
    """An SB3 model plus frozen VecNormalize observation statistics, behind SB3's ``predict``."""

    def __init__(self, model: Any, normalizer: Any = None) -> None:
        self.model = model
        self.normalizer = normalizer

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """Normalise the observation as in training, then ask the model."""
        obs = np.asarray(observation, dtype=np.float32)
        if self.normalizer is not None:
            obs = self.normalizer.normalize_obs(obs)
        return self.model.predict(obs, state=state, episode_start=episode_start, deterministic=deterministic)


def load_policy(path: str | os.PathLike[str], env: Any = None, which: str = "best") -> NormalizedPolicy:
    """A trained policy from a run folder (``which`` = best or final) or a ``.zip`` model.

    A ``vecnormalize.pkl`` in the folder (or beside the model) is loaded, frozen, and applied to observations.
    """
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
        algo = next((a for a in ALGORITHMS if a in path.name.lower()), None)
        config = read_run_config(path) if (path.parent / "config.yaml").exists() else {}
        algo = config.get("algorithm", algo)
        if algo is None:
            raise ConfigError(f"cannot tell the algorithm of {path}; keep it in its run folder")
        model_path, norm_path = path, path.parent / "vecnormalize.pkl"
    model = algorithm_class(algo).load(model_path, device="cpu")
    normalizer = None
    if norm_path.exists():
        with norm_path.open("rb") as handle:
            normalizer = pickle.load(handle)
        normalizer.training = False
        normalizer.norm_reward = False
    return NormalizedPolicy(model, normalizer)
