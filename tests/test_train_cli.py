"""train.py as a user meets it: mistakes, run folders, resume, interruption."""

import json
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from agents.training import ConfigError, create_run_folder, load_policy, train
from train import main as train_main

ROOT = Path(__file__).resolve().parents[1]
TINY = ["--hp", "n_steps=32", "--hp", "batch_size=64", "--hp", "n_epochs=1", "--hp", "eval_freq=64",
        "--hp", "policy_kwargs={net_arch: [16]}", "--n-envs", "2", "--eval-episodes", "1", "--baselines", "none",
        "--no-progress"]
TINY_HP = {"n_steps": 32, "batch_size": 64, "n_epochs": 1, "eval_freq": 64, "policy_kwargs": {"net_arch": [16]}}


def _tiny_run(folder, steps=128, **kw):
    return train("ppo", "auv_env/Waypoint-v1", overrides=TINY_HP, timesteps=steps, n_envs=2, seed=3,
                 run_dir=str(folder), baselines=(), eval_episodes=1, progress_bar=False,
                 env_overrides={"time_limit": 40}, **kw)


def _tree(folder):
    """Every file under folder with its bytes (to prove nothing changed)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(Path(folder).rglob("*")) if p.is_file()}


BAD = [
    (["--timesteps", "0"], "--timesteps"),
    (["--timesteps", "-5"], "--timesteps"),
    (["--timesteps", "ten"], "--timesteps"),
    (["--eval-episodes", "0"], "--eval-episodes"),
    (["--n-envs", "0"], "--n-envs"),
    (["--baselines", "mpc,lqr"], "lqr"),
    (["--hp", "gamma=2"], "gamma"),
    (["--hp", "learning_rate=-1"], "learning_rate"),
    (["--hp", "learning_rate=lin_-3"], "learning_rate"),
    (["--hp", "batch_size=0"], "batch_size"),
    (["--hp", "n_steps=2.5"], "n_steps"),
    (["--hp", "nonsense=1"], "nonsense"),
    (["--hp", "policy=LstmPolicy"], "policy"),
    (["--hp", "seed=4"], "seed"),
    (["--hp", "policy_kwargs={net_arc: [8]}"], "net_arc"),
    (["--hp", "gamma"], "KEY=VALUE"),
    (["--threads", "0"], "--threads"),
    (["--device", "bogus"], "--device"),
    (["--env", "auv_env/Nope-v1"], "Nope"),
    (["--env", "CartPole-v1"], "CartPole"),
    (["--algo", "dqn"], "dqn"),
    (["--seed", "-1"], "--seed"),
    (["--perturbation", "5"], "perturbation"),
    (["--disturbance", "{kind: ou, std: -1}"], "std"),
    (["--coefficients", "no_such_set"], "no_such_set"),
    (["--resume", "no/such/run"], "no/such/run"),
    (["--scenario", "bogus"], "scenario"),
]


@pytest.mark.parametrize(("args", "named"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_every_mistake_is_one_line_and_leaves_nothing(tmp_path, monkeypatch, capsys, args, named):
    monkeypatch.chdir(tmp_path)  # the default run folder would be ./runs/...
    assert train_main([*TINY, "--timesteps", "64", *args]) == 2  # the last --timesteps counts
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and named in err[0], err
    assert list(tmp_path.iterdir()) == []  # no run folder, no runs/


def test_malformed_config_files(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    cases = {"broken.yaml": "default: {n_envs: [1,\n", "list.yaml": "- 1\n- 2\n",
             "nodefault.yaml": "auv_env/Waypoint-v1: {}\n", "badentry.yaml": "default: {}\nauv_env/Waypoint-v1: 3\n",
             "binary.yaml": b"\xff\xfe\x00bad"}
    for name, text in cases.items():
        path = tmp_path.parent / f"{tmp_path.name}-{name}"
        path.write_bytes(text if isinstance(text, bytes) else text.encode())
        assert train_main(["--config", str(path), *TINY]) == 2, name
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("error: ") and str(path) in err[0], (name, err)
    assert train_main(["--config", str(tmp_path.parent / "missing.yaml"), *TINY]) == 2
    assert "missing.yaml" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_existing_run_folder_is_never_touched(tmp_path, capsys):
    folder = _tiny_run(tmp_path / "run", steps=64)
    before = _tree(folder)
    assert train_main(["--run-dir", str(folder), "--timesteps", "64", *TINY]) == 2
    err = capsys.readouterr().err
    assert str(folder) in err and "not an empty folder" in err
    assert _tree(folder) == before
    a_file = tmp_path / "file"
    a_file.write_text("mine")
    assert train_main(["--run-dir", str(a_file), "--timesteps", "64", *TINY]) == 2
    assert a_file.read_text() == "mine"
    empty = tmp_path / "empty"
    empty.mkdir()
    assert train_main(["--run-dir", str(empty), "--timesteps", "64", *TINY]) == 0  # an empty folder is taken
    assert (empty / "model_final.zip").exists()


def test_default_run_folders_are_unique_and_exclusive(tmp_path):
    a = create_run_folder(None, "ppo_Waypoint-v1_20260101-000000_s0", root=tmp_path)
    b = create_run_folder(None, "ppo_Waypoint-v1_20260101-000000_s0", root=tmp_path)  # same second
    assert a != b and a.is_dir() and b.is_dir() and b.name.endswith("-2")
    assert (a / "config.yaml").exists()  # the claim
    given = tmp_path / "given"
    given.mkdir()
    create_run_folder(given, "unused")
    with pytest.raises(ConfigError, match="not an empty folder"):
        create_run_folder(given, "unused")


def test_resume_refuses_what_would_change_the_run(tmp_path, capsys):
    folder = _tiny_run(tmp_path / "run", steps=128)
    before = _tree(folder)
    other = tmp_path / "other.yaml"
    other.write_text("default: {n_timesteps: 1000, n_envs: 2, n_steps: 16}\n")
    for args, named in [(["--algo", "sac"], "--algo"), (["--env", "auv_env/DepthHeading-v3"], "--env"),
                        (["--n-envs", "4"], "--n-envs"), (["--hp", "gamma=0.5"], "gamma"),
                        (["--eval-episodes", "3"], "--eval-episodes"), (["--perturbation", "0.3"], "perturbation"),
                        (["--seed", "9"], "--seed"), (["--config", str(other)], "--config"),
                        (["--run-dir", str(tmp_path / "x")], "--run-dir"), ([], "already has 128 steps"),
                        (["--timesteps", "100"], "already has 128 steps")]:
        assert train_main(["--resume", str(folder), "--no-progress", *args]) == 2, args
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("error: ") and named in err[0], (args, err)
    assert _tree(folder) == before and not (tmp_path / "x").exists()
    # a damaged model is one line too, and is left as it is
    (folder / "model_final.zip").write_bytes(b"not a zip")
    assert train_main(["--resume", str(folder), "--timesteps", "192", "--no-progress", "--baselines", "none"]) == 2
    assert "cannot load" in capsys.readouterr().err
    (folder / "model_final.zip").write_bytes(before["model_final.zip"])
    # options equal to the run's are honoured (no-ops), and the run goes on
    assert train_main(["--resume", str(folder), "--algo", "ppo", "--seed", "3", "--n-envs", "2",
                       "--eval-episodes", "1", "--hp", "n_steps=32", "--timesteps", "192", "--baselines", "none",
                       "--no-progress"]) == 0
    assert load_policy(folder, which="final").model.num_timesteps == 192


def test_resume_keeps_a_better_best_model_and_appends_the_history(tmp_path):
    folder = _tiny_run(tmp_path / "run", steps=128)
    history = dict(np.load(folder / "evaluations.npz"))
    # pretend the run's best evaluation was unbeatable: no later evaluation may replace best_model.zip
    results = history["results"].copy()
    results[0] = 1e9
    np.savez(folder / "evaluations.npz", **{**history, "results": results})
    best = (folder / "best_model.zip").read_bytes()
    train(resume=str(folder), timesteps=256, baselines=(), progress_bar=False)
    assert (folder / "best_model.zip").read_bytes() == best
    after = np.load(folder / "evaluations.npz")
    n = len(history["timesteps"])
    np.testing.assert_array_equal(after["timesteps"][:n], history["timesteps"])
    np.testing.assert_array_equal(after["results"][:n], results)
    assert list(after["timesteps"][n:]) == [192, 256]  # the original grid (every 64 steps), continued
    meta = json.loads((folder / "meta.json").read_text())
    assert meta["status"] == "complete" and meta["history"][0]["timesteps"] == 128


def test_resume_after_a_kill_starts_from_the_newest_checkpoint_and_its_normalizer(tmp_path):
    from agents.training import latest_snapshot

    folder = _tiny_run(tmp_path / "run", steps=128)
    assert latest_snapshot(folder, "ppo")[0].name == "model_final.zip"  # tie at 128 steps: the final model
    # a run killed without saving: model_final.zip is older than the newest checkpoint
    meta = json.loads((folder / "meta.json").read_text())
    (folder / "meta.json").write_text(json.dumps({**meta, "timesteps": 64, "status": "running"}))
    model_path, norm_path, steps = latest_snapshot(folder, "ppo")
    assert (model_path.name, norm_path.name, steps) == ("model_128_steps.zip", "model_vecnormalize_128_steps.pkl", 128)
    with norm_path.open("rb") as handle:
        count = pickle.load(handle).obs_rms.count
    train(resume=str(folder), timesteps=192, baselines=(), progress_bar=False)
    final = load_policy(folder, which="final")
    assert final.model.num_timesteps == 192
    assert final.normalizer.obs_rms.count == pytest.approx(count + 2 + 64)


def _wait_for(predicate, timeout, proc):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return True
        if proc.poll() is not None:
            return False
        time.sleep(0.2)
    return False


def test_ctrl_c_and_sigterm_become_a_stop_request():
    from agents.training import _StopRequest

    previous = signal.getsignal(signal.SIGINT)
    with _StopRequest() as stop:
        os.kill(os.getpid(), signal.SIGINT)  # no KeyboardInterrupt: training stops at the next step instead
        time.sleep(0.01)
        assert stop.signum == signal.SIGINT
        with pytest.raises(KeyboardInterrupt):  # a second one stops at once
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.01)
    assert signal.getsignal(signal.SIGINT) is previous


@pytest.mark.slow  # a subprocess (torch import, training until the first checkpoint): ~15-20 s
def test_sigterm_saves_the_run_and_resume_loses_nothing(tmp_path):
    signum = signal.SIGTERM
    folder = tmp_path / "run"
    cmd = [sys.executable, str(ROOT / "train.py"), "--run-dir", str(folder), "--timesteps", "1000000", *TINY,
           "--hp", "eval_freq=256", "--hp", "env_kwargs={time_limit: 40}"]
    env = {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(cmd, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        # wait until training is under way (a checkpoint exists), then stop it
        assert _wait_for(lambda: any((folder / "checkpoints").glob("model_*_steps.zip")), 120, proc), \
            proc.communicate()[1]
        proc.send_signal(signum)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 128 + signum, err
    assert "--resume" in err and "Traceback" not in err
    meta = json.loads((folder / "meta.json").read_text())
    assert meta["status"] == "interrupted" and meta["interrupted"] and 0 < meta["timesteps"] < 1_000_000
    stopped = meta["timesteps"]
    model = load_policy(folder, which="final")
    assert model.model.num_timesteps == stopped
    with (folder / "vecnormalize.pkl").open("rb") as handle:
        saved_count = pickle.load(handle).obs_rms.count
    assert saved_count == pytest.approx(1e-4 + 2 + stopped)  # the normaliser saw every step before the stop
    evaluations = len(np.load(folder / "evaluations.npz")["timesteps"])
    target = stopped + 300
    train(resume=str(folder), timesteps=target, baselines=(), progress_bar=False)
    meta = json.loads((folder / "meta.json").read_text())
    assert meta["status"] == "complete" and meta["history"][-1]["status"] == "interrupted"
    final = load_policy(folder, which="final")
    assert stopped + 300 <= final.model.num_timesteps < stopped + 300 + 64  # the counter ran on
    # the resumed normaliser started from the saved statistics: + one reset (2) + one per step
    assert final.normalizer.obs_rms.count == pytest.approx(saved_count + 2 + final.model.num_timesteps - stopped)
    assert len(np.load(folder / "evaluations.npz")["timesteps"]) >= evaluations + 1
    assert yaml.safe_load((folder / "config.yaml").read_text())["hyperparameters"]["n_timesteps"] == target
    assert not (folder / ".lock").exists()
