"""The RL Baselines3 Zoo trains every id unchanged (its own CLI, its own hyperparameter file, our package)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import auv_env

pytest.importorskip("rl_zoo3")

ZOO_CONFIG = """{env_id}:
  n_envs: 2
  n_timesteps: 512
  policy: MlpPolicy
  n_steps: 128
  batch_size: 128
  normalize: true
"""


@pytest.mark.slow
@pytest.mark.parametrize("env_id", list(auv_env.ENV_IDS))
def test_rl_zoo_trains_every_id(env_id: str, tmp_path: Path) -> None:
    config = tmp_path / "ppo.yml"
    config.write_text(ZOO_CONFIG.format(env_id=env_id))
    logs = tmp_path / "logs"
    result = subprocess.run(
        [sys.executable, "-m", "rl_zoo3.train", "--algo", "ppo", "--env", env_id, "--gym-packages", "auv_env",
         "--conf-file", str(config), "-f", str(logs), "--eval-freq", "-1", "--seed", "0", "--n-eval-envs", "1"],
        capture_output=True, text=True, timeout=240, cwd=tmp_path, env={**os.environ, "OMP_NUM_THREADS": "1"})
    assert result.returncode == 0, result.stderr[-3000:]
    run = logs / "ppo" / f"{env_id.replace('/', '-')}_1"
    assert (run / f"{env_id.replace('/', '-')}.zip").is_file(), sorted(p.name for p in run.iterdir())
    assert (run / env_id.replace("/", "-") / "vecnormalize.pkl").is_file()
