import gymnasium as gym
import numpy as np
import pytest

import auv_env
from tests.test_envs import RANDOM_KW

IDS = list(auv_env.ENV_IDS)


def _compare_with_single_envs(env_id, n, steps, max_steps, **kwargs):
    venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", max_episode_steps=max_steps,
                        **kwargs)
    singles = [auv_env.make(env_id, max_episode_steps=max_steps, **kwargs) for _ in range(n)]
    vobs, vinfo = venv.reset(seed=100)
    sobs = [e.reset(seed=100 + i)[0] for i, e in enumerate(singles)]
    np.testing.assert_array_equal(vobs, np.stack(sobs))
    assert list(vinfo["coefficients"]) == [e.unwrapped.coefficients for e in singles]
    rng = np.random.default_rng(0)
    done = np.zeros(n, dtype=bool)
    episodes_ended = 0
    for _ in range(steps):
        actions = rng.uniform(-1.2, 1.2, (n, *venv.single_action_space.shape))
        vobs, vrew, vterm, vtrunc, vinfo = venv.step(actions)
        for i, env in enumerate(singles):
            if done[i]:  # NextStep autoreset: this step resets sub-env i and ignores its action
                obs, info = env.reset()
                np.testing.assert_array_equal(vobs[i], obs)
                assert vrew[i] == 0.0 and not vterm[i] and not vtrunc[i]
                assert vinfo["_coefficients"][i] and vinfo["coefficients"][i] == info["coefficients"]
                done[i] = False
                continue
            obs, rew, term, trunc, info = env.step(actions[i])
            np.testing.assert_allclose(vobs[i], obs, rtol=1e-5, atol=1e-6)
            assert vrew[i] == pytest.approx(rew, rel=1e-9, abs=1e-9)
            assert (vterm[i], vtrunc[i]) == (term, trunc)
            if term or trunc:
                episodes_ended += 1
                assert vinfo["_episode_metrics"][i]
                for key, value in info["episode_metrics"].items():
                    np.testing.assert_allclose(vinfo["episode_metrics"][key][i], value, rtol=1e-9, atol=1e-9,
                                               err_msg=key)
                assert vinfo["is_success"][i] == info["is_success"]
                done[i] = True
    return episodes_ended


@pytest.mark.parametrize("env_id", IDS)
def test_vector_env_equals_single_envs_seeded_alike(env_id):
    ended = _compare_with_single_envs(env_id, n=4, steps=160, max_steps=60, **RANDOM_KW)
    assert ended >= 8  # the comparison crossed several autoresets


def test_vector_env_equals_single_envs_thrusters_mode_and_lawnmower():
    ended = _compare_with_single_envs("auv_env/PathFollowing-v1", n=3, steps=120, max_steps=50,
                                      action_mode="thrusters", path="lawnmower", disturbance="sinusoid",
                                      current="constant", thruster_lag=False)
    assert ended >= 6


def test_vector_noise_blocks_refill_identically():
    # Longer than one noise block (128 steps) without resets.
    ended = _compare_with_single_envs("auv_env/StationKeeping-v2", n=2, steps=300, max_steps=1000,
                                      disturbance={"kind": "ou", "std": 1.0})
    assert ended == 0


def test_same_step_autoreset():
    venv = gym.make_vec("auv_env/Waypoint-v1", num_envs=2, vectorization_mode="vector_entry_point",
                        max_episode_steps=5, autoreset_mode="SameStep")
    venv.reset(seed=0)
    for k in range(5):
        obs, rew, term, trunc, info = venv.step(np.zeros((2, 3)))
    assert trunc.all()
    assert info["_final_obs"].all() and info["final_obs"][0].shape == obs[0].shape
    assert not np.array_equal(info["final_obs"][0], obs[0])  # obs is already the reset one
    assert info["final_info"]["_episode_metrics"].all()
    obs2, rew2, term2, trunc2, _ = venv.step(np.zeros((2, 3)))
    assert not trunc2.any() and rew2[0] != 0.0  # a real step, no pause


def test_vector_bad_actions():
    venv = gym.make_vec("auv_env/Waypoint-v1", num_envs=2, vectorization_mode="vector_entry_point")
    venv.reset(seed=0)
    with pytest.raises(ValueError, match=r"non-finite.*\[1\]"):
        venv.step(np.array([[0.0, 0.0, 0.0], [np.inf, 0.0, 0.0]]))
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.zeros((3, 3)))


def test_vector_state_and_reference_attributes():
    venv = gym.make_vec("auv_env/DepthHeading-v3", num_envs=5, vectorization_mode="vector_entry_point")
    venv.reset(seed=0)
    assert venv.unwrapped.state.shape == (5, 8)
    assert len(venv.unwrapped.reference) == 5 and len(venv.unwrapped.coefficients) == 5


@pytest.mark.parametrize("env_id", IDS)
def test_vector_progress_equals_single_envs(env_id):
    venv = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point")
    singles = [auv_env.make(env_id) for _ in range(3)]
    venv.reset(seed=5)
    for i, e in enumerate(singles):
        e.reset(seed=5 + i)
    actions = np.random.default_rng(1).uniform(-1, 1, (4, 3, 3))
    for a in actions:
        venv.step(a)
        for e, a_i in zip(singles, a):
            e.step(a_i)
    progress = venv.unwrapped.progress
    assert set(progress) == set(singles[0].unwrapped.progress)
    assert bool(progress) == any(name in env_id for name in ("Waypoint", "PathFollowing"))  # the others carry none
    for k, v in progress.items():
        assert v.shape == (3,)
        np.testing.assert_array_equal(v, [e.unwrapped.progress[k] for e in singles])
