"""studies/station_keeping_current.py: the angle to the current against closed forms and a known current; mistakes are
one line."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import auv_env
from agents.evaluate import make_controller, make_env, run_episodes
from tests.helpers import load_script

SCRIPT = Path(__file__).resolve().parents[1] / "studies" / "station_keeping_current.py"


def _script():
    return load_script(SCRIPT)


@pytest.mark.parametrize(("psi", "north", "east", "expected"), [
    (0.0, -0.5, 0.0, 0.0),            # heading north, water flowing south: nose into the current
    (0.0, 0.5, 0.0, 180.0),           # flowing north: stern into it
    (0.0, 0.0, 0.5, 90.0),            # flowing east, from the west: broadside
    (math.pi / 2, 0.0, -0.3, 0.0),    # heading east, flowing west
    # heading 3.0 rad, water from -3.0 rad: 6.0 rad apart one way, 2 pi - 6.0 the other (across +/-pi)
    (3.0, 0.4 * math.cos(math.pi - 3.0), 0.4 * math.sin(math.pi - 3.0), math.degrees(2 * math.pi - 6.0)),
])
def test_the_angle_to_upstream_matches_closed_forms(psi, north, east, expected):
    assert _script().angle_to_upstream(psi, north, east) == pytest.approx(expected, abs=1e-9)


def test_a_calm_current_has_no_angle():
    assert math.isnan(_script().angle_to_upstream(0.3, 0.01, -0.02))


def test_the_log_measures_against_the_configured_current_direction():
    direction = 0.7  # rad: where the water flows to
    env = auv_env.make("auv_env/StationKeeping-v2", current={"kind": "constant", "speed": (0.3, 0.3),
                                                             "direction": (direction, direction)})
    log = _script().CurrentLog(env)
    log.reset(seed=3)
    for _ in range(5):
        log.step(np.zeros(3, dtype=np.float32))
    psi = float(env.unwrapped.state[3])
    upstream = direction + math.pi
    want = abs(math.degrees((psi - upstream + math.pi) % (2 * math.pi) - math.pi))
    assert len(log.episodes) == 1 and len(log.episodes[0]) == 5
    assert log.episodes[0][-1] == pytest.approx(want, abs=1e-6)


def _study(tmp_path):
    data = {"name": "sk-current", "episodes": 2, "seed": 5, "max_episode_steps": 6,
            "envs": ["auv_env/StationKeeping-v2"], "scenarios": ["moderate"],
            "controllers": [{"name": "los-pid", "type": "pid"}, {"name": "pid-b", "type": "pid"}]}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_the_table_has_a_row_per_controller(tmp_path, capsys):
    assert _script().main(["--study", str(_study(tmp_path)), "--scenario", "moderate", "--episodes", "2"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines[1:-1]] == ["los-pid", "pid-b"]
    assert lines[1].split()[1:] == lines[2].split()[1:]  # the same controller on the same episodes
    env = make_env("auv_env/StationKeeping-v2", {"scenario": "moderate"}, 6)
    rows = run_episodes(make_controller("pid", env), env, 2, 5)["rows"]
    assert lines[1].split()[1] == f"{np.mean([r['success'] for r in rows]):.0%}"
    assert lines[-1].startswith("Spearman rank correlation: undefined over 2 controller(s)")


@pytest.mark.parametrize(("args", "message"), [
    (["--episodes", "0"], "error: --episodes must be at least 1, got 0"),
    (["--scenario", "nominal"], "has no StationKeeping cell at that level"),
    (["--controllers", "nmpc"], "error: --controllers: nmpc: not a controller of the study's StationKeeping cell"),
])
def test_mistakes_are_one_line_and_exit_2(tmp_path, capsys, args, message):
    argv = ["--study", str(_study(tmp_path)), "--scenario", "moderate", *args]
    assert _script().main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err
