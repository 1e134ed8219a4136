"""studies/waypoint_loads.py: the recorded distance agrees with the env's own metric; mistakes are one line."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest
import yaml

import auv_env
from agents.evaluate import load_user_policy, run_episodes
from tests.test_evaluate_cli import make_run_folder

SCRIPT = Path(__file__).resolve().parents[1] / "studies" / "waypoint_loads.py"


def _script():
    spec = importlib.util.spec_from_file_location("waypoint_loads", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _study(tmp_path, runs):
    data = {"name": "loads", "episodes": 3, "seed": 7, "max_episode_steps": 1, "envs": ["auv_env/Waypoint-v1"],
            "scenarios": ["nominal"], "controllers": [{"name": name, "path": str(path)} for name, path in runs.items()],
            "sweeps": [{"name": "unknown-load", "stressor": "loads", "values": [0.3]}]}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_one_step_misses_end_at_the_envs_rms_distance(tmp_path, capsys):
    run = make_run_folder(tmp_path / "ppo")
    study = _study(tmp_path, {"ppo-a": run, "ppo-b": run, "ppo-c": run})
    assert _script().main(["--study", str(study), "--episodes", "3"]) == 0
    lines = capsys.readouterr().out.splitlines()
    rows = [line.split() for line in lines[1:-1]]
    assert [(r[0], r[1]) for r in rows] == [(n, c) for n in ("ppo-a", "ppo-b", "ppo-c") for c in ("nominal", "load")]
    assert lines[-1].startswith("Spearman rank correlation: undefined, the 3 controllers do not all come within 3 m")
    # after one step nothing reaches a goal 10-30 m away: every episode misses, at its one-step distance, which is
    # the env's RMS distance of that episode
    for kwargs, row in (({}, rows[0]), ({"loads": 0.3}, rows[1])):
        env = auv_env.make("auv_env/Waypoint-v1", max_episode_steps=1, **kwargs)
        reference = run_episodes(load_user_policy(str(run), env), env, 3, 7)["rows"]
        assert row[2 if row[1] == "nominal" else 3] == "0%"
        assert float(row[-2]) == np.round(np.median([r["rms_distance"] for r in reference]), 2)
        assert 0.0 <= float(row[-1]) <= 1.0 or row[-1] == "nan"


def test_mistakes_are_one_line_with_status_2(tmp_path, capsys):
    run = make_run_folder(tmp_path / "ppo")
    study = _study(tmp_path, {"ppo-a": run})
    script = _script()
    assert script.main(["--study", str(study), "--controllers", "nope"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "nope not a learned Waypoint controller" in err and "ppo-a" in err
    assert script.main(["--study", str(study), "--episodes", "0"]) == 2
    assert "--episodes must be at least 1" in capsys.readouterr().err
    assert script.main(["--study", str(study), "--gain", "nan"]) == 2
    assert "--gain must be a positive number" in capsys.readouterr().err
    assert script.main(["--study", str(tmp_path / "missing.yaml")]) == 2
    assert capsys.readouterr().err.startswith("error: ")


def test_gain_scales_and_clips_the_command_the_env_gets():
    log = _script()._GoalLog
    for gain, expected in ((1.0, 0.6), (1.5, 0.9), (2.0, 1.0)):
        env = log(auv_env.make("auv_env/Waypoint-v1"), gain)
        env.reset(seed=0)
        env.step(np.array([0.3, -0.6, 0.1], dtype=np.float32))
        assert env.episodes[-1][1] == [pytest.approx(expected)]
