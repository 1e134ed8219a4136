import contextlib
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

import agents
import auv_env
from agents.training import ConfigError, load_config, load_policy, parse_overrides, train
from tests.helpers import load_script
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
    # VecNormalize counts every observation it saw: 1e-4 + n_envs (first reset) + one per env step. The best
    # model's statistics must be those of the step of the best evaluation (first maximum), the final ones those
    # of the last step.
    folder = _train(tmp_path, "ppo", "auv_env/Waypoint-v1", 256)
    history = np.load(folder / "evaluations.npz")
    best_step = history["timesteps"][int(np.argmax(history["results"].mean(axis=1)))]
    best = load_policy(folder, which="best").normalizer.obs_rms.count
    final = load_policy(folder, which="final").normalizer.obs_rms.count
    assert best == pytest.approx(1e-4 + 2 + best_step)
    assert final == pytest.approx(1e-4 + 2 + 256)


def test_resume_continues_the_timestep_counter(tmp_path):
    folder = _train(tmp_path, "ppo", "auv_env/Waypoint-v1", 128)
    assert load_policy(folder, which="final").model.num_timesteps == 128
    train(resume=str(folder), timesteps=256, baselines=(), progress_bar=False)
    assert load_policy(folder, which="final").model.num_timesteps == 256
    assert json.loads((folder / "meta.json").read_text())["history"][0]["timesteps"] == 128


def test_off_policy_resume_restores_the_replay_buffer(tmp_path):
    folder = _train(tmp_path, "sac", "auv_env/Waypoint-v1", 64)
    assert (folder / "replay_buffer.pkl").exists()
    train(resume=str(folder), timesteps=96, baselines=(), progress_bar=False)
    from stable_baselines3 import SAC

    model = SAC.load(folder / "model_final.zip")
    model.load_replay_buffer(folder / "replay_buffer.pkl")
    assert model.num_timesteps == 96 and model.replay_buffer.size() == 96  # 64 before the resume + 32 after


def test_same_seed_same_first_rollout(tmp_path):
    a = _train(tmp_path / "a", "ppo", "auv_env/Waypoint-v1", 64)
    b = _train(tmp_path / "b", "ppo", "auv_env/Waypoint-v1", 64)
    pa, pb = load_policy(a, which="final").model.policy, load_policy(b, which="final").model.policy
    for (na, ta), (_, tb) in zip(pa.state_dict().items(), pb.state_dict().items()):
        assert np.array_equal(ta.numpy(), tb.numpy()), na


def test_config_resolution_is_deterministic_and_validated(tmp_path):
    shipped = yaml.safe_load((Path(agents.__file__).parent / "configs" / "ppo.yaml").read_text())
    c1 = load_config("ppo", "auv_env/DepthHeading-v3")
    assert c1 == {**shipped["default"], **shipped["auv_env/DepthHeading-v3"]}  # env entry over the default
    assert c1["gamma"] == 0.98 != shipped["default"]["gamma"]
    c1["policy_kwargs"]["net_arch"].append(7)  # resolving returns copies: the next call is unaffected
    assert load_config("ppo", "auv_env/DepthHeading-v3")["policy_kwargs"] == shipped["default"]["policy_kwargs"]
    assert load_config("ppo", "auv_env/Waypoint-v1", overrides={"learning_rate": "lin_1e-3"})["learning_rate"] == \
        "lin_1e-3"
    with pytest.raises(ConfigError, match=r"unknown key.*learning_rat\b"):
        load_config("ppo", "auv_env/Waypoint-v1", overrides={"learning_rat": 1e-3})
    with pytest.raises(ConfigError, match="n_timesteps"):
        load_config("sac", "auv_env/Waypoint-v1", overrides={"n_timesteps": -5})
    with pytest.raises(ConfigError, match="schedule"):
        load_config("ppo", "auv_env/Waypoint-v1", overrides={"learning_rate": "fast"})
    bad = tmp_path / "bad.yaml"
    bad.write_text("default: {n_timesteps: 10, n_envs: 1}\nauv_env/Waypoint-v1: {gama: 0.9}\n")
    with pytest.raises(ConfigError, match=r"bad\.yaml.*gama"):
        load_config("ppo", "auv_env/Waypoint-v1", bad)
    assert parse_overrides(["policy_kwargs={net_arch: [8, 8]}", "gamma=0.9"]) == {
        "policy_kwargs": {"net_arch": [8, 8]}, "gamma": 0.9}
    with pytest.raises(ConfigError, match="KEY=VALUE"):
        parse_overrides(["gamma"])


def test_train_cli_errors_are_clear(tmp_path, capsys):
    assert train_main(["--hp", "nonsense=1", "--run-dir", str(tmp_path / "x"), "--no-progress"]) == 2
    assert "nonsense" in capsys.readouterr().err


def test_run_records_environment_and_randomization(tmp_path):
    folder = _train(tmp_path, "ppo", "auv_env/Waypoint-v1", 64)
    config = yaml.safe_load((folder / "config.yaml").read_text())
    assert config["environment"]["randomization"]["coefficients"]["X_u"] == {"relative_uniform": 0.2}
    assert json.loads((folder / "randomization.json").read_text())["coefficients"]["N_rr"]


# -- NativeVecEnv --------------------------------------------------------------------------------------------
def _native_rollout(seed, steps=25, n=3, env_id="auv_env/Waypoint-v1"):
    from agents.training import NativeVecEnv

    venv = NativeVecEnv(env_id, n, seed, time_limit=7)
    actions = np.random.default_rng(1).uniform(-1, 1, (steps, n, 3)).astype(np.float32)
    out = [venv.reset()]
    infos = []
    for a in actions:
        venv.step_async(a)
        obs, reward, done, info = venv.step_wait()
        out.append((obs, reward, done))
        infos.append(info)
    return actions, out, infos


def test_native_vec_env_terminal_observation_is_the_final_observation():
    # Sub-env i seeded s + i equals a single env reset with seed s + i, across autoresets: the terminal
    # observation is the single env's last observation of the episode, the returned one its next reset's.
    seed, n = 11, 3
    actions, out, infos = _native_rollout(seed, n=n)
    for i in range(n):
        env = auv_env.make("auv_env/Waypoint-v1", time_limit=7)
        obs, _ = env.reset(seed=seed + i)
        np.testing.assert_array_equal(out[0][i], obs)
        ends = 0
        for t, a in enumerate(actions):
            obs, reward, terminated, truncated, _ = env.step(a[i])
            vec_obs, vec_reward, vec_done = out[t + 1]
            assert vec_reward[i] == pytest.approx(reward, rel=1e-6) and vec_done[i] == (terminated or truncated)
            if terminated or truncated:
                ends += 1
                np.testing.assert_array_equal(infos[t][i]["terminal_observation"], obs)
                assert infos[t][i]["TimeLimit.truncated"] == (truncated and not terminated)
                obs, _ = env.reset()
            else:
                assert "terminal_observation" not in infos[t][i]
            np.testing.assert_array_equal(vec_obs[i], obs)
        assert ends >= 3  # 25 steps with a 7-step limit cross several autoresets


def test_native_vec_env_seeding():
    _, a, _ = _native_rollout(5)
    _, b, _ = _native_rollout(5)
    _, c, _ = _native_rollout(6)
    np.testing.assert_array_equal(a[0], b[0])
    for (oa, ra, da), (ob, rb, db) in zip(a[1:], b[1:]):
        np.testing.assert_array_equal(oa, ob)
        np.testing.assert_array_equal(ra, rb)
        np.testing.assert_array_equal(da, db)
    assert not np.array_equal(a[0], c[0])


# -- memory: frame stacking, recurrent PPO --------------------------------------------------------------------
def test_frame_stack_is_saved_and_applied_at_evaluation(tmp_path):
    from stable_baselines3.common.vec_env import DummyVecEnv, VecFrameStack, VecNormalize

    folder = train("ppo", "auv_env/Waypoint-v1", overrides={**TINY, "frame_stack": 3}, timesteps=128, n_envs=2,
                   seed=3, run_dir=str(tmp_path / "fs"), baselines=(), eval_episodes=1, progress_bar=False,
                   env_overrides={"time_limit": 40})
    assert yaml.safe_load((folder / "config.yaml").read_text())["hyperparameters"]["frame_stack"] == 3
    policy = load_policy(folder, which="final")
    assert policy.frame_stack == 3 and policy.model.observation_space.shape == (45,)
    # reference: the training wrappers themselves (SB3 VecFrameStack over VecNormalize) feeding the bare model
    norm = VecNormalize(DummyVecEnv([lambda: auv_env.make("auv_env/Waypoint-v1", time_limit=40)]), training=False,
                        norm_reward=False)
    norm.obs_rms = policy.normalizer.obs_rms
    ref_env = VecFrameStack(norm, 3)
    ref_env.seed(4)
    stacked = ref_env.reset()
    single = auv_env.make("auv_env/Waypoint-v1", time_limit=40)
    obs, _ = single.reset(seed=4)
    start, ends = True, 0
    for _ in range(50):  # crosses an episode end: the stack restarts in both
        action, _ = policy.predict(obs, episode_start=np.array([start]))
        np.testing.assert_allclose(action, policy.model.predict(stacked, deterministic=True)[0][0], rtol=1e-6)
        stacked, _, done, _ = ref_env.step(action[None])
        obs, _, terminated, truncated, _ = single.step(action)
        start = terminated or truncated
        if start:
            ends += 1
            obs, _ = single.reset()
    assert ends >= 1


def test_recurrent_ppo_carries_and_resets_its_state(tmp_path):
    from agents.evaluate import run_episodes

    folder = train("recurrent_ppo", "auv_env/Waypoint-v1",
                   overrides={"n_steps": 32, "batch_size": 32, "n_epochs": 1, "eval_freq": 64,
                              "policy_kwargs": {"net_arch": [16], "lstm_hidden_size": 8}},
                   timesteps=64, n_envs=2, seed=3, run_dir=str(tmp_path / "lstm"), baselines=(), eval_episodes=1,
                   progress_bar=False, env_overrides={"time_limit": 20})
    policy = load_policy(folder)
    assert policy.recurrent
    env = auv_env.make("auv_env/Waypoint-v1", time_limit=20)
    obs, _ = env.reset(seed=0)
    a0, s0 = policy.predict(obs, episode_start=np.array([True]))
    a1, s1 = policy.predict(obs, episode_start=np.array([False]))
    assert not np.array_equal(s0[0], s1[0])  # the LSTM state moved on, kept between calls
    a2, _ = policy.predict(obs, episode_start=np.array([True]))
    np.testing.assert_array_equal(a0, a2)  # a new episode starts from the zero state
    # the model's own predict with the state carried by hand agrees
    _, s = policy.model.predict(policy.normalizer.normalize_obs(obs), state=None, episode_start=np.array([True]))
    ref, _ = policy.model.predict(policy.normalizer.normalize_obs(obs), state=s, episode_start=np.array([False]),
                                  deterministic=True)
    np.testing.assert_array_equal(a1, ref)
    rows = run_episodes(policy, env, 2, 0)["rows"]  # THE evaluation routine drives it
    assert [r["seed"] for r in rows] == [0, 1]


@pytest.mark.parametrize("algo, memory", [("recurrent_ppo", {"policy_kwargs": {"net_arch": [16],
                                                                               "lstm_hidden_size": 8}}),
                                          ("ppo", {"frame_stack": 3})])
def test_a_policy_with_memory_scores_the_same_batched_as_one_env_per_episode(tmp_path, algo, memory):
    # the study's batched path: one memory slot per sub-env, cleared at each round's start; the second round is
    # ragged (5 episodes on 3 sub-envs) and starts from the first round's memory, so a slot not cleared would show
    from agents.evaluate import make_vector_env, run_episodes

    kwargs = {"time_limit": 30}
    folder = train(algo, "auv_env/Waypoint-v1", overrides={**TINY, **memory}, timesteps=64, n_envs=2, seed=3,
                   run_dir=str(tmp_path / algo), baselines=(), eval_episodes=1, progress_bar=False,
                   env_overrides=kwargs)
    policy = load_policy(folder)
    assert policy.recurrent == (algo == "recurrent_ppo") and policy.frame_stack == memory.get("frame_stack", 1)
    single = run_episodes(policy, auv_env.make("auv_env/Waypoint-v1", **kwargs), 5, 7)["rows"]
    batched = run_episodes(policy, make_vector_env("auv_env/Waypoint-v1", 3, kwargs, None), 5, 7)["rows"]
    assert [r["seed"] for r in batched] == [r["seed"] for r in single] == list(range(7, 12))
    for got, ref in zip(batched, single, strict=True):
        assert got["steps"] == ref["steps"]
        assert got["return"] == pytest.approx(ref["return"], rel=1e-5, abs=1e-6)


# -- scenarios and curricula ----------------------------------------------------------------------------------
def _scenario_supported():
    import inspect

    import auv_env.env

    return "scenario" in inspect.signature(auv_env.env.AUVEnv.__init__).parameters


def test_scenario_option_reaches_the_env(tmp_path):
    if not _scenario_supported():
        pytest.skip("the env does not accept scenario= yet")
    run = train("ppo", "auv_env/Waypoint-v1", overrides=TINY, timesteps=64, n_envs=2, seed=3,
                run_dir=str(tmp_path / "moderate"), baselines=(), eval_episodes=1, progress_bar=False,
                env_overrides={"time_limit": 40, "scenario": "moderate"})
    config = yaml.safe_load((run / "config.yaml").read_text())
    assert config["hyperparameters"]["env_kwargs"]["scenario"] == "moderate"
    assert config["environment"]["scenario"]


def test_curriculum_trains_in_stages_and_carries_the_normalizer(tmp_path):
    curriculum = [{"env_kwargs": {"perturbation": 0.0}, "until": 128}, {"env_kwargs": {"perturbation": 0.3}}]
    folder = train("ppo", "auv_env/Waypoint-v1", overrides={**TINY, "curriculum": curriculum}, timesteps=256,
                   n_envs=2, seed=3, run_dir=str(tmp_path / "cur"), baselines=(), eval_episodes=1,
                   progress_bar=False, env_overrides={"time_limit": 40})
    meta = json.loads((folder / "meta.json").read_text())
    assert [(s["start"], s["end"], s.get("completed")) for s in meta["curriculum"]] == [(0, 128, True),
                                                                                        (128, 256, True)]
    # one normaliser throughout: it counted every observation of both stages (1e-4 + 2 per reset + 1 per step)
    count = load_policy(folder, which="final").normalizer.obs_rms.count
    assert count == pytest.approx(1e-4 + 2 + 128 + 2 + 128)
    from agents.runs import run_environment

    assert run_environment(folder)[1]["perturbation"] == 0.3  # evaluated on the last stage's env
    with pytest.raises(ConfigError, match="until"):
        load_config("ppo", "auv_env/Waypoint-v1", overrides={"curriculum": [{"level": "hard", "until": 0},
                                                                             {"level": "extreme"}]})
    with pytest.raises(ConfigError, match="last curriculum stage"):
        load_config("ppo", "auv_env/Waypoint-v1", overrides={"curriculum": [{"level": "hard", "until": 5}]})


def test_level_curriculum(tmp_path):
    if not _scenario_supported():
        pytest.skip("the env does not accept scenario= yet")
    from agents.runs import run_environment

    curriculum = [{"level": "nominal", "until": 64}, {"level": "moderate"}]
    folder = train("ppo", "auv_env/Waypoint-v1", overrides={**TINY, "curriculum": curriculum}, timesteps=128,
                   n_envs=2, seed=3, run_dir=str(tmp_path / "levels"), baselines=(), eval_episodes=1,
                   progress_bar=False, env_overrides={"time_limit": 40})
    meta = json.loads((folder / "meta.json").read_text())
    assert [s["level"] for s in meta["curriculum"]] == ["nominal", "moderate"]
    assert run_environment(folder)[1]["scenario"] == "moderate"
    with pytest.raises(ConfigError, match="conflicts with the curriculum"):
        load_config("ppo", "auv_env/Waypoint-v1", overrides={"curriculum": curriculum,
                                                             "env_kwargs": {"scenario": "hard"}})


def test_throughput_benchmark_runs_a_config():
    bench = load_script(Path(__file__).parents[1] / "benchmarks" / "ppo_throughput.py")
    config = load_config("ppo", bench.ENV_ID, overrides={**TINY, "n_envs": 2, "env_kwargs": {"time_limit": 20}})
    result = bench.train_once(config, seed=0, timesteps=64, episodes=1)
    assert result["steps"] == 64 and result["fps"] > 0 and 0 <= result["success"] <= 1
    assert load_config("ppo", bench.ENV_ID, overrides=bench.TODAY)["n_envs"] == 16


@pytest.mark.parametrize("algo", ["ppo", "recurrent_ppo", "sac", "td3"])
def test_adam_is_fused_and_otherwise_sb3s_own(algo):
    """``algorithm_kwargs`` asks for the fused Adam (one kernel for all parameters) and keeps every other setting of
    the Adam SB3 builds without it (on-policy eps 1e-5 included); a config's own optimizer_kwargs are left alone."""
    from agents.runs import algorithm_class
    from agents.training import algorithm_kwargs, make_training_env, wrap_env

    env_id = "auv_env/Waypoint-v1"
    config = load_config(algo, env_id, overrides=TINY if algo in ("ppo", "recurrent_ppo") else TINY_OFF)
    venv = wrap_env(make_training_env(algo, env_id, config["n_envs"], 0, config["env_kwargs"]), algo, config, True)
    ours = algorithm_kwargs(algo, config, 3)
    plain = algorithm_kwargs(algo, config, 3)
    del plain["policy_kwargs"]["optimizer_kwargs"]
    models = [algorithm_class(algo)(env=venv, device="cpu", **kwargs) for kwargs in (ours, plain)]

    def optimizers(model):
        return [model.actor.optimizer, model.critic.optimizer] if algo in ("sac", "td3") else [model.policy.optimizer]

    for fused, reference in zip(*map(optimizers, models)):
        assert type(fused) is type(reference)
        group, ref = fused.param_groups[0], reference.param_groups[0]
        assert group["fused"] is True and not ref["fused"]
        for key in ("lr", "betas", "eps", "weight_decay", "amsgrad", "maximize"):
            assert group[key] == ref[key], key
    own = algorithm_kwargs(algo, {**config, "policy_kwargs": {"optimizer_kwargs": {"eps": 1e-3}}}, 3)
    assert own["policy_kwargs"]["optimizer_kwargs"] == {"eps": 1e-3}


@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_training_without_distribution_checks_learns_the_same_weights(algo):
    """Learning inside without_distribution_checks gives the same weights bit for bit (the checks only validate),
    and the process-wide default comes back afterwards, also when the body raises."""
    import torch
    from torch.distributions import Distribution, Normal

    from agents.runs import algorithm_class
    from agents.training import algorithm_kwargs, make_training_env, without_distribution_checks, wrap_env

    env_id = "auv_env/Waypoint-v1"
    config = load_config(algo, env_id, overrides=TINY if algo == "ppo" else TINY_OFF)

    def weights(checks: bool) -> torch.Tensor:
        venv = wrap_env(make_training_env(algo, env_id, config["n_envs"], 3, config["env_kwargs"]), algo, config,
                        True)
        model = algorithm_class(algo)(env=venv, seed=3, device="cpu",
                                      **algorithm_kwargs(algo, config, venv.action_space.shape[0]))
        with contextlib.nullcontext() if checks else without_distribution_checks():
            model.learn(64 if algo == "ppo" else 48)
        return torch.cat([p.detach().flatten() for p in model.policy.parameters()])

    assert Distribution._validate_args
    assert torch.equal(weights(True), weights(False))
    assert Distribution._validate_args
    with pytest.raises(RuntimeError), without_distribution_checks():
        Normal(torch.tensor(0.0), torch.tensor(-1.0))  # a negative scale passes unchecked inside
        raise RuntimeError
    assert Distribution._validate_args
    with pytest.raises(ValueError):
        Normal(torch.tensor(0.0), torch.tensor(-1.0))


def test_train_runs_learn_without_distribution_checks(tmp_path, monkeypatch):
    """train() itself turns the checks off for learn (and back on for its final comparison)."""
    from stable_baselines3 import PPO
    from torch.distributions import Distribution

    seen = []
    original = PPO.learn

    def learn(self, *args, **kwargs):
        seen.append(Distribution._validate_args)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(PPO, "learn", learn)
    _train(tmp_path, "ppo", "auv_env/Waypoint-v1", 64)
    assert seen == [False] and Distribution._validate_args
