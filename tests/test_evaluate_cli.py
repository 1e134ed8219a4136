"""`python -m agents.evaluate`: --perturbation 0 is the nominal plant; every user mistake is one error line."""

import csv
import subprocess
import sys

import pytest
import yaml

import agents.evaluate as ev
from agents.evaluate import evaluate, main, set_env_path

ENV = "auv_env/Waypoint-v1"
STEPS = ["--max-episode-steps", "15", "--episodes", "2", "--seed", "3"]


def make_run_folder(folder, env_id=ENV):
    """A run folder laid out as train.py writes it (untrained PPO, trained with +/-20 % randomisation)."""
    from stable_baselines3 import PPO

    import auv_env

    folder.mkdir()
    PPO("MlpPolicy", auv_env.make(env_id), n_steps=64, batch_size=64, seed=0, device="cpu").save(
        folder / "model_final.zip")
    config = {"algorithm": "ppo", "env_id": env_id, "seed": 0,
              "hyperparameters": {"env_kwargs": {"perturbation": 0.2}}}
    (folder / "config.yaml").write_text(yaml.safe_dump(config))
    return folder


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    return make_run_folder(tmp_path_factory.mktemp("runs") / "ppo_run")


def _csv_rows(path):
    with open(path, newline="") as handle:
        return [{k: v for k, v in row.items() if k != "wall_time"} for row in csv.DictReader(handle)]


def _rows(result):
    return [{k: str(v) for k, v in row.items() if k != "wall_time"} for row in result["rows"]]


def test_perturbation_zero_is_the_nominal_plant(run_dir, tmp_path):
    out = tmp_path / "p0.csv"
    assert main([str(run_dir), "--perturbation", "0", "--csv", str(out), *STEPS]) == 0
    nominal = evaluate(str(run_dir), ENV, 2, 3, env_kwargs={}, max_episode_steps=15)
    randomised = evaluate(str(run_dir), ENV, 2, 3, env_kwargs={"perturbation": 0.2}, max_episode_steps=15)
    assert "perturbation" not in nominal["env_kwargs"]
    assert _csv_rows(out) == _rows(nominal)
    assert _csv_rows(out) != _rows(randomised)  # the run's +/-20 % would give other plants
    out2 = tmp_path / "run.csv"
    assert main([str(run_dir), "--csv", str(out2), *STEPS]) == 0  # no option: the run's own randomisation
    assert _csv_rows(out2) == _rows(randomised)


def test_env_kwarg_and_dotted_paths(tmp_path):
    assert set_env_path({"current": "constant"}, "current.speed", 0.3) == {"current": {"kind": "constant",
                                                                                       "speed": 0.3}}
    assert set_env_path({}, "a.b.c", 1) == {"a": {"b": {"c": 1}}}
    out = tmp_path / "pid.csv"
    assert main(["--controller", "pid", "--env-kwarg", "perturbation=0.3", "--env-kwarg", "disturbance=none",
                 "--csv", str(out), *STEPS]) == 0
    direct = evaluate("pid", ENV, 2, 3, env_kwargs={"perturbation": 0.3, "disturbance": "none"},
                      max_episode_steps=15)
    assert _csv_rows(out) == _rows(direct)


def _corrupt_zip(tmp_path):
    folder = tmp_path / "corrupt"
    folder.mkdir()
    (folder / "config.yaml").write_text(yaml.safe_dump({"algorithm": "ppo", "env_id": ENV, "hyperparameters": {}}))
    (folder / "model_final.zip").write_bytes(b"not a zip")
    return [str(folder / "model_final.zip")]


def _non_utf8_run(tmp_path):
    folder = tmp_path / "latin"
    folder.mkdir()
    (folder / "config.yaml").write_bytes(b"algorithm: ppo\nenv_id: \xff\xfe\n")
    (folder / "model_final.zip").write_bytes(b"PK")
    return [str(folder)]


def _existing_csv(tmp_path):
    (tmp_path / "old.csv").write_text("precious\n")
    return ["--controller", "pid", "--csv", str(tmp_path / "old.csv")]


CASES = {
    "bad env id": lambda p: ["--controller", "pid", "--env", "auv_env/Nope-v1"],
    "env without namespace": lambda p: ["--controller", "pid", "--env", "Waypoint"],
    "missing model": lambda p: ["--controller", str(p / "missing.zip")],
    "corrupt zip": _corrupt_zip,
    "folder that is no run": lambda p: ["--controller", str(p)],
    "folder named like a zip": lambda p: (p / "m.zip").mkdir() or ["--controller", str(p / "m.zip")],
    "non-utf8 run config": _non_utf8_run,
    "episodes 0": lambda p: ["--controller", "pid", "--episodes", "0"],
    "episodes text": lambda p: ["--controller", "pid", "--episodes", "many"],
    "negative seed": lambda p: ["--controller", "pid", "--seed", "-1"],
    "perturbation nan": lambda p: ["--controller", "pid", "--perturbation", "nan"],
    "perturbation too large": lambda p: ["--controller", "pid", "--perturbation", "5"],
    "csv is a folder": lambda p: ["--controller", "pid", "--csv", str(p)],
    "csv exists": _existing_csv,
    "csv under a file": lambda p: (p / "f").write_text("x") and ["--controller", "pid", "--csv",
                                                                 str(p / "f" / "a.csv")],
    "plot is a folder": lambda p: ["--controller", "pid", "--plot", str(p)],
    "env-kwarg without =": lambda p: ["--controller", "pid", "--env-kwarg", "perturbation"],
    "env-kwarg unknown": lambda p: ["--controller", "pid", "--env-kwarg", "bogus=1"],
    "env-kwarg bad yaml": lambda p: ["--controller", "pid", "--env-kwarg", "current={kind: [}"],
    "unknown scenario": lambda p: ["--controller", "pid", "--scenario", "no-such-level"],
    "no controller": lambda p: [],
    "solver for a policy": lambda p: ["--controller", str(p), "--solver", "gn"],
    "unknown option": lambda p: ["--controller", "pid", "--bogus"],
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_user_mistakes_print_one_line_and_exit_2(case, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(ev, "run_episodes", lambda *a, **k: pytest.fail("episodes ran before the check"))
    args = CASES[case](tmp_path)
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    if case == "csv exists":
        assert (tmp_path / "old.csv").read_text() == "precious\n"


def test_cli_process_exit_status_and_no_traceback(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "agents.evaluate", "--controller", "pid", "--csv", str(tmp_path)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.startswith("error: ") and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_mpc_options_and_oracle_on_the_cli(capsys):
    from agents.evaluate import main

    assert main(["--controller", "mpc", "--env", "auv_env/Waypoint-v1", "--episodes", "1", "--qp-solver", "bogus"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "qp_solver" in err[0]
    assert main(["--controller", "pid", "--env", "auv_env/Waypoint-v1", "--episodes", "1", "--oracle",
                 "--max-episode-steps", "5", "--env-kwarg", "navigation=hard"]) == 0


def test_los_pid_oracle_reads_the_truth_and_the_fair_one_does_not():
    import gymnasium as gym
    import numpy as np

    from agents.los_pid import LOSPIDController

    env = gym.make("auv_env/Waypoint-v1", navigation="hard")
    env.reset(seed=3)
    oracle, fair = LOSPIDController(env, oracle=True), LOSPIDController(env)
    env.step(np.zeros(3, dtype=np.float32))
    truth = env.unwrapped.state
    np.testing.assert_array_equal(oracle.views[0].state(), truth)
    assert oracle.oracle and not fair.oracle
    assert not np.array_equal(fair.views[0].state(), truth)
