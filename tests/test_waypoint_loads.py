"""studies/waypoint_loads.py: the recorded distance agrees with the env's own metric; mistakes are one line."""

from pathlib import Path

import numpy as np
import pytest
import yaml

import auv_env
from agents.evaluate import load_user_policy, run_episodes
from tests.helpers import load_script
from tests.test_evaluate_cli import make_run_folder

SCRIPT = Path(__file__).resolve().parents[1] / "studies" / "waypoint_loads.py"


def _script():
    return load_script(SCRIPT)


def _study(tmp_path, runs):
    data = {"name": "loads", "episodes": 3, "seed": 7, "max_episode_steps": 1, "envs": ["auv_env/Waypoint-v1"],
            "scenarios": ["nominal"], "controllers": [{"name": name, "path": str(path)} for name, path in runs.items()],
            "sweeps": [{"name": "unknown-load", "stressor": "loads", "values": [0.3]}]}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_one_step_misses_time_out_at_the_envs_rms_distance(tmp_path, capsys):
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
        cells = row[2:] if row[1] == "nominal" else row[3:]
        assert cells[:4] == ["0%", "3", "of", "3"]  # all three ran out of time
        assert float(cells[4]) == np.round(np.median([r["rms_distance"] for r in reference]), 2)
        assert cells[5] == "nan"  # never within 3 m of the goal


def test_summary_of_logged_episodes():
    summarize = _script().summarize
    episodes = [([5.0, 2.5, 0.9], [1.0, 0.4, 0.2]), ([6.0, 4.0, 2.0], [0.9, 0.5, 0.3]), ([7.0, 30.0], [1.0, 1.0])]
    rows = [{"success": 1.0, "failed": 0.0}, {"success": 0.0, "failed": 0.0}, {"success": 0.0, "failed": 1.0}]
    result = summarize(episodes, rows)
    assert result == {"success": pytest.approx(1 / 3), "misses": 2, "timeouts": 1, "miss_distance": 16.0,
                      "push": pytest.approx(0.3)}  # (0.4 + 0.2 + 0.3) / 3: the steps closer than 3 m


def test_mistakes_are_one_line_with_status_2(tmp_path, capsys):
    run = make_run_folder(tmp_path / "ppo")
    study = _study(tmp_path, {"ppo-a": run})
    script = _script()
    assert script.main(["--study", str(study), "--controllers", "nope"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "ppo-a" in err
    assert "--controllers: nope: not a controller of the study's learned Waypoint controllers" in err
    assert script.main(["--study", str(study), "--episodes", "0"]) == 2
    assert "--episodes must be at least 1" in capsys.readouterr().err
    assert script.main(["--study", str(study), "--controllers", ","]) == 2
    assert "none given" in capsys.readouterr().err
    assert script.main(["--study", str(study), "--gain", "nan"]) == 2
    assert "--gain must be a positive number" in capsys.readouterr().err
    assert script.main(["--study", str(tmp_path / "missing.yaml")]) == 2
    assert capsys.readouterr().err.startswith("error: ")


def test_gain_scales_and_clips_the_command_the_env_gets():
    log = _script().GoalLog
    for gain, expected in ((1.0, 0.6), (1.5, 0.9), (2.0, 1.0)):
        env = log(auv_env.make("auv_env/Waypoint-v1"), gain)
        env.reset(seed=0)
        env.step(np.array([0.3, -0.6, 0.1], dtype=np.float32))
        assert env.episodes[-1][1] == [pytest.approx(expected)]
