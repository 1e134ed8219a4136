"""studies/station_keeping_navigation.py: the RMS decomposition against closed forms, the log against the env's own
estimate, the table against run_episodes; mistakes are one line."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import auv_env
from agents.evaluate import make_controller, make_env, run_episodes
from tests.helpers import load_script

SCRIPT = Path(__file__).resolve().parents[1] / "studies" / "station_keeping_navigation.py"


def _script():
    return load_script(SCRIPT)


def test_the_errors_are_second_half_rms_values():
    # four steps: the first half is ignored; the second half has the truth 3 and 0 m east of a target at (1, 2) and
    # the estimate 4 m north of the truth in both, at speeds 0.1 and 0.3 m/s
    record = [(99.0, 99.0, -99.0, -99.0, 9.0)] * 2 + [(1.0, 5.0, 5.0, 5.0, 0.1), (1.0, 2.0, 5.0, 2.0, 0.3)]
    errors = _script().episode_errors(record, (1.0, 2.0))
    assert errors["true"] == pytest.approx(math.sqrt((9.0 + 0.0) / 2))
    assert errors["estimated"] == pytest.approx(math.sqrt((25.0 + 16.0) / 2))
    assert errors["error"] == pytest.approx(4.0)
    assert errors["speed"] == pytest.approx(math.sqrt((0.01 + 0.09) / 2))


def test_an_empty_episode_has_no_errors():
    assert all(math.isnan(v) for v in _script().episode_errors([], (0.0, 0.0)).values())


@pytest.mark.parametrize("navigation", [None, "extreme"])
def test_a_policy_is_logged_with_the_onboard_solution_before_each_step(navigation):
    env = auv_env.make("auv_env/StationKeeping-v2", navigation=navigation)
    script = _script()
    policy = object()  # anything but a model-based controller acts on the env's onboard solution
    log = script.NavigationLog(env, script.acting_view(policy, env))
    assert script.acts_on(policy, env) == ("truth" if navigation is None else "onboard")
    log.reset(seed=4)
    ref = env.unwrapped.reference
    assert log.targets == [(ref["target_x"], ref["target_y"])]
    for _ in range(6):
        state, estimate = env.unwrapped.state.copy(), env.unwrapped.navigation_estimate
        log.step(np.full(3, 0.3, dtype=np.float32))
        assert log.episodes[-1][-1] == pytest.approx((state[0], state[1], estimate[0], estimate[1],
                                                      math.hypot(state[4], state[5])))
    errors = script.episode_errors(log.episodes[0], log.targets[0])
    if navigation is None:  # perfect navigation: the estimate is the truth
        assert errors["error"] == 0.0 and errors["estimated"] == errors["true"]
    else:  # a 3 m launch fix: the estimate starts off the truth
        assert errors["error"] > 0.1


def test_a_model_based_controller_is_logged_with_its_own_filter():
    env = make_env("auv_env/StationKeeping-v2", {"navigation": "extreme"}, 20)
    controller = make_controller("pid", env)
    script = _script()
    assert script.acts_on(controller, env) == "EKF"
    log = script.NavigationLog(env, script.acting_view(controller, env))
    obs, _ = log.reset(seed=2)
    differs = False
    for _ in range(10):
        action, _ = controller.predict(obs)
        ekf, onboard = controller.views[0].filter.estimate.copy(), env.unwrapped.navigation_estimate
        obs, *_ = log.step(action)
        assert log.episodes[-1][-1][2:4] == pytest.approx((ekf[0], ekf[1]))
        differs |= abs(ekf[0] - onboard[0]) > 1e-6
    assert differs  # the EKF is not the onboard solution
    oracle = make_controller("pid", env, oracle=True)
    assert script.acts_on(oracle, env) == "oracle"
    assert script.acting_view(oracle, env).state() == pytest.approx(env.unwrapped.state)


def _study(tmp_path):
    data = {"name": "sk-navigation", "episodes": 2, "seed": 5, "max_episode_steps": 6,
            "envs": ["auv_env/StationKeeping-v2"], "scenarios": [],
            "sweeps": [{"stressor": "navigation", "values": ["hard", "extreme"]}],
            "controllers": [{"name": "los-pid", "type": "pid"}, {"name": "pid-b", "type": "pid"}]}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_the_table_has_a_row_per_controller(tmp_path, capsys):
    study = str(_study(tmp_path))
    # the same study twice: a controller is run once, from the first file that has it
    assert _script().main(["--study", study, "--study", study, "--episodes", "2"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[:3:2] for line in lines[2:-1]] == [["los-pid", "EKF"], ["pid-b", "EKF"]]
    assert lines[2].split()[1:] == lines[3].split()[1:]  # the same controller on the same episodes
    env = make_env("auv_env/StationKeeping-v2", {"navigation": "extreme"}, 6)
    rows = run_episodes(make_controller("pid", env), env, 2, 5)["rows"]
    assert lines[2].split()[1] == f"{np.mean([r['success'] for r in rows]):.0%}"
    assert lines[-1].startswith("Spearman rank correlation of the estimate's error over 4 episodes acting on an "
                                "estimate: with the true")


@pytest.mark.parametrize(("args", "message"), [
    (["--episodes", "0"], "error: --episodes must be at least 1, got 0"),
    (["--navigation", "moderate"], "error: --navigation 'moderate': no StationKeeping cell of the studies"),
    (["--controllers", "nmpc"], "error: --controllers: nmpc: not a controller of the studies' StationKeeping cell"),
])
def test_mistakes_are_one_line_and_exit_2(tmp_path, capsys, args, message):
    assert _script().main(["--study", str(_study(tmp_path)), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err


def test_a_sensor_override_changes_one_value_of_the_preset():
    from auv_env.sensing.navigation import PRESETS

    sheet = _script().sensor_sheet("extreme", ["heading_std_deg=0", "usbl_rate_hz = 1"])
    assert sheet == {**PRESETS["extreme"], "heading_std_deg": 0.0, "usbl_rate_hz": 1.0}
    assert _script().sensor_sheet("extreme", []) == "extreme"


@pytest.mark.parametrize(("overrides", "message"), [
    (["heading_std_deg"], "expected KEY=NUMBER"),
    (["heading_std_deg=abc"], "expected KEY=NUMBER"),
    (["bogus=1"], "unknown data-sheet key; known: dvl_std"),
    (["dvl_std=-1"], "dvl_std must lie in [0, 1], got -1"),
])
def test_a_bad_sensor_override_is_one_line(tmp_path, capsys, overrides, message):
    argv = ["--study", str(_study(tmp_path))] + [a for o in overrides for a in ("--sensor", o)]
    assert _script().main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: --sensor") and message in err and "\n" not in err


def test_an_override_reaches_the_env(tmp_path, capsys):
    # with no USBL, launch-fix, heading or DVL error the EKF's estimate stays within millimetres of the truth
    # (depth and gyro noise remain)
    argv = ["--study", str(_study(tmp_path)), "--episodes", "1", "--controllers", "los-pid",
            "--sensor", "usbl_std=0", "--sensor", "position_init_std=0", "--sensor", "heading_std_deg=0",
            "--sensor", "heading_bias_deg=0", "--sensor", "dvl_std=0", "--sensor", "dvl_scale=0",
            "--sensor", "dvl_dropout=0"]
    assert _script().main(argv) == 0
    row = capsys.readouterr().out.splitlines()[2].split()
    assert row[:3:2] == ["los-pid", "EKF"] and float(row[5]) == 0.0
