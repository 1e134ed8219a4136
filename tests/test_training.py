import json

import numpy as np
import pytest
import yaml

import auv_env
from agents.training import ConfigError, load_config, load_policy, parse_overrides, train
from train import main as train_main

IDS = list(auv_env.ENV_IDS)
TINY = {"n_steps": 32, "batch_size": 64, "n_epochs": 1, "eval_freq": 64, "policy_kwargs": {"net_arch": [16]}}
TINY_OFF = {"learning_starts": 16, "batch_size": 16, "buffer_size": 1000, "eval_freq": 64,
            "policy_kwargs": {"net_arch": [16]}}
ARTEFACTS = ["config.yaml", "meta.json", "coefficients.toml", "randomization.json", "model_final.zip",
             "best_model.zip", "evaluations.npz", "learning_curve.png", "evaluation.csv", "evaluation.json"]


def _train(tmp_path, algo, env_id, steps, **kw):
    overrides = dict(TINY if algo == "ppo" else TINY_OFF)
    n_envs = 2 if algo == "ppo" else 1
    return train(algo, env_id, overrides=overrides, timesteps=steps, n_envs=n_envs, seed=3,
                 run_dir=str(tmp_path / f"{algo}_{env_id.split('/')[-1]}"), baselines=("pid",), eval_episodes=1,
                 progress_bar=False, env_overrides={"time_limit": 40}, **kw)


@pytest.mark.parametrize("env_id", IDS)
def test_ppo_smoke_every_env(tmp_path, env_id):
    folder = _train(tmp_path, "ppo", env_id, 128)
    for name in [*ARTEFACTS, "vecnormalize.pkl", "vecnormalize_best.pkl"]:
        assert (folder / name).exists(), name
    meta = json.loads((folder / "meta.json").read_text())
    assert meta["seed"] == 3 and meta["timesteps"] >= 128 and "git_revision" in meta
    rows = json.loads((folder / "evaluation.json").read_text())
    assert [r["controller"] for r in rows] == ["policy", "pid"]
    policy = load_policy(folder)
    env = auv_env.make(env_id)
    obs, _ = env.reset(seed=0)
    action, _ = policy.predict(obs)
    assert env.action_space.contains(action.astype(np.float32))


@pytest.mark.parametrize("algo", ["sac", "td3"])
@pytest.mark.parametrize("env_id", IDS)
def test_off_policy_smoke_every_env(tmp_path, algo, env_id):
    folder = _train(tmp_path, algo, env_id, 96)
    for name in ARTEFACTS:
        assert (folder / name).exists(), name
    assert load_policy(folder / "model_final.zip").model.num_timesteps >= 96


def test_best_model_is_paired_with_its_normalizer(tmp_path):
    import pickle

    folder = _train(tmp_path, "ppo", "auv_env/Waypoint-v0", 256)
    with (folder / "vecnormalize_best.pkl").open("rb") as handle:
        best = pickle.load(handle)
    policy = load_policy(folder, which="best")
    np.testing.assert_array_equal(policy.normalizer.obs_rms.mean, best.obs_rms.mean)
    final = load_policy(folder, which="final")
    assert not np.array_equal(final.normalizer.obs_rms.mean, best.obs_rms.mean)  # stats moved on after the best


def test_resume_continues_the_timestep_counter(tmp_path):
    folder = _train(tmp_path, "ppo", "auv_env/Waypoint-v0", 128)
    assert load_policy(folder, which="final").model.num_timesteps == 128
    train(resume=str(folder), timesteps=256, baselines=(), progress_bar=False)
    assert load_policy(folder, which="final").model.num_timesteps == 256
    assert json.loads((folder / "meta.json").read_text())["history"][0]["timesteps"] == 128


def test_same_seed_same_first_rollout(tmp_path):
    a = _train(tmp_path / "a", "ppo", "auv_env/Waypoint-v0", 64)
    b = _train(tmp_path / "b", "ppo", "auv_env/Waypoint-v0", 64)
    pa, pb = load_policy(a, which="final").model.policy, load_policy(b, which="final").model.policy
    for (na, ta), (_, tb) in zip(pa.state_dict().items(), pb.state_dict().items()):
        assert np.array_equal(ta.numpy(), tb.numpy()), na


def test_config_resolution_is_deterministic_and_validated(tmp_path):
    c1 = load_config("ppo", "auv_env/DepthHeading-v0")
    c2 = load_config("ppo", "auv_env/DepthHeading-v0")
    assert c1 == c2 and c1["gamma"] == 0.98 and c1["n_envs"] == 16  # env entry over the default
    assert load_config("ppo", "auv_env/Waypoint-v0", overrides={"learning_rate": "lin_1e-3"})["learning_rate"] == \
        "lin_1e-3"
    with pytest.raises(ConfigError, match=r"unknown key.*learning_rat\b"):
        load_config("ppo", "auv_env/Waypoint-v0", overrides={"learning_rat": 1e-3})
    with pytest.raises(ConfigError, match="n_timesteps"):
        load_config("sac", "auv_env/Waypoint-v0", overrides={"n_timesteps": -5})
    with pytest.raises(ConfigError, match="schedule"):
        load_config("ppo", "auv_env/Waypoint-v0", overrides={"learning_rate": "fast"})
    bad = tmp_path / "bad.yaml"
    bad.write_text("default: {n_timesteps: 10, n_envs: 1}\nauv_env/Waypoint-v0: {gama: 0.9}\n")
    with pytest.raises(ConfigError, match=r"bad\.yaml.*gama"):
        load_config("ppo", "auv_env/Waypoint-v0", bad)
    assert parse_overrides(["policy_kwargs={net_arch: [8, 8]}", "gamma=0.9"]) == {
        "policy_kwargs": {"net_arch": [8, 8]}, "gamma": 0.9}
    with pytest.raises(ConfigError, match="KEY=VALUE"):
        parse_overrides(["gamma"])


def test_train_cli_errors_are_clear(tmp_path, capsys):
    assert train_main(["--hp", "nonsense=1", "--run-dir", str(tmp_path / "x"), "--no-progress"]) == 2
    assert "nonsense" in capsys.readouterr().err


def test_run_records_environment_and_randomization(tmp_path):
    folder = _train(tmp_path, "ppo", "auv_env/Waypoint-v0", 64)
    config = yaml.safe_load((folder / "config.yaml").read_text())
    assert config["environment"]["randomization"]["coefficients"]["X_u"] == {"relative_uniform": 0.2}
    assert json.loads((folder / "randomization.json").read_text())["coefficients"]["N_rr"]
