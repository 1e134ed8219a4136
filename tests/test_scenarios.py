"""Scenario levels and stressors in the environments: nominal unchanged, determinism, vector = single, delay."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import auv_env
from auv_env.scenarios import LEVELS, level_table
from tests.test_vector import _compare_with_single_envs

IDS = list(auv_env.ENV_IDS)
#: Every stressor on at once (waves too, which the levels use on DepthHeading only).
EVERYTHING = {"scenario": "extreme", "waves": {"height": 1.5, "period": 7.0, "spectrum": "jonswap", "components": 4},
              "mismatch": {"k": 2.0, "mass": True, "I_z": True, "thrust_gain": True},
              "current": {"kind": "gauss_markov", "mean_speed": 0.4, "speed_bounds": (0.0, 0.7),
                          "step_time": (2.0, 6.0), "step_speed": 0.1, "step_angle": 0.5, "vertical_std": 0.02},
              "thruster_faults": {"gain_spread": 0.1, "weak_loss": 0.2, "lag_factor": 2.0, "deadband": 0.05,
                                  "failure": 0.2, "failure_time": (2.0, 8.0)}}


def _episode(env, seed, steps, actions=None):
    obs, info = env.reset(seed=seed)
    out = [obs]
    rng = np.random.default_rng(seed)
    for k in range(steps):
        a = rng.uniform(-1, 1, env.action_space.shape) if actions is None else actions[k]
        obs, reward, term, trunc, info = env.step(a)
        out.append(np.append(obs, reward))
        if term or trunc:
            break
    return out, info


@pytest.mark.parametrize("env_id", IDS)
def test_nominal_scenario_is_the_default_env(env_id):
    a, _ = _episode(gym.make(env_id), 3, 150)
    b, _ = _episode(gym.make(env_id, scenario="nominal"), 3, 150)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))


@pytest.mark.parametrize("env_id", IDS)
def test_every_stressor_on_is_deterministic_per_seed(env_id):
    a, info_a = _episode(gym.make(env_id, **EVERYTHING), 11, 200)
    b, info_b = _episode(gym.make(env_id, **EVERYTHING), 11, 200)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))
    c, _ = _episode(gym.make(env_id, **EVERYTHING), 12, 200)
    assert not np.array_equal(a[1], c[1])
    assert all(np.all(np.isfinite(x)) for x in a)


@pytest.mark.parametrize("env_id", IDS)
def test_vector_env_equals_single_envs_with_every_stressor(env_id):
    # 135 steps cross the noise-block refill (128) in episodes that last, autoresets in those that fail early.
    _compare_with_single_envs(env_id, n=2, steps=135, max_steps=130, **EVERYTHING)


@pytest.mark.parametrize("level", LEVELS)
@pytest.mark.parametrize("env_id", IDS)
def test_check_env_at_every_level(env_id, level):
    check_env(gym.make(env_id, scenario=level).unwrapped, skip_render_check=True)


@pytest.mark.parametrize("k", [1, 2, 3])
@pytest.mark.parametrize("action_mode", ["wrench", "thrusters"])
def test_a_delayed_action_arrives_exactly_k_steps_late(k, action_mode):
    env = gym.make("auv_env/Waypoint-v1", delay=k, action_mode=action_mode, thruster_lag=False,
                   disturbance=None).unwrapped
    env.reset(seed=0)
    dim = env.action_space.shape[0]
    impulse = np.full(dim, 0.5)
    assert env.pending_actions.shape == (k, dim) and not env.pending_actions.any()
    taus = []
    for step in range(k + 3):
        env.step(impulse if step == 0 else np.zeros(dim))
        taus.append(np.abs(env.tau).sum())
        if step < k:  # the impulse waits in the FIFO, oldest first
            np.testing.assert_array_equal(env.pending_actions[k - 1 - step], impulse)
    expected = np.zeros(k + 3)
    expected[k] = 1.0
    np.testing.assert_array_equal(np.array(taus) > 0, expected > 0)


def test_explicit_keywords_override_the_level_and_are_recorded():
    env = gym.make("auv_env/StationKeeping-v2", scenario="hard", delay=0, success_radius=3.0).unwrapped
    _, info = env.reset(seed=0)
    table = level_table("station_keeping", "hard")
    desc = env.simulation.describe()
    assert info["scenario"] == desc["scenario"] and desc["scenario"]["level"] == "hard"
    assert desc["scenario"]["delay"] == 0 and env.simulation.delay == 0
    assert desc["scenario"]["mismatch"]["k"] == table["mismatch"]
    assert desc["task"]["success_radius"] == 3.0 and desc["task"]["hold_time"] == table["hold_time"]
    assert desc["scenario"]["current"]["mean_speed"] == table["current"]["mean_speed"]
    with pytest.raises(ValueError, match="scenario"):
        gym.make("auv_env/Waypoint-v1", scenario="brutal")


@pytest.mark.parametrize("kwargs, match", [
    ({"delay": True}, "delay"), ({"delay": 4}, "delay"), ({"delay": 1.5}, "delay"),
    ({"loads": 0.9}, "loads"), ({"mismatch": 0.5}, "mismatch"), ({"thruster_faults": {"deadband": 0.5}}, "deadband"),
    ({"waves": {"height": 1.0, "period": 6.0, "water_depth": 20.0}}, "water_depth"),
    ({"navigation": {"dvl_std": -1.0}}, "dvl_std"),
])
def test_bad_stressor_arguments_name_the_argument(kwargs, match):
    with pytest.raises(ValueError, match=match):
        gym.make("auv_env/Waypoint-v1", **kwargs)


def test_numpy_scalars_are_accepted():
    env = gym.make("auv_env/Waypoint-v1", delay=np.int64(2), loads=np.float32(0.1), mismatch=np.float64(1.5))
    env.reset(seed=0)
    assert env.unwrapped.pending_actions.shape == (2, 3)


def test_observation_comes_from_the_navigation_estimate_not_the_truth():
    env = gym.make("auv_env/DepthHeading-v3", navigation={"depth_std": 2.0, "dvl_std": 0.2}, disturbance=None)
    obs, _ = env.reset(seed=0)
    u = env.unwrapped
    max_depth = u.simulation.max_depth
    for _ in range(20):
        obs, *_ = env.step(np.zeros(3))
        est, truth = u.navigation_estimate, u.state
        assert obs[4] == pytest.approx(2.0 * est[2] / max_depth - 1.0, abs=1e-6)  # the depth channel
        assert obs[0] == pytest.approx(est[4], abs=1e-6)
        assert u.measurements["depth"] == pytest.approx(est[2])
    assert abs(est[2] - truth[2]) > 1e-3  # it is not the truth
    # the reward and the metrics use the truth: same as with perfect navigation under the same actions
    a, _ = _episode(gym.make("auv_env/DepthHeading-v3", disturbance=None), 4, 50, [np.zeros(3)] * 50)
    b, _ = _episode(gym.make("auv_env/DepthHeading-v3", disturbance=None, navigation="hard"), 4, 50,
                    [np.zeros(3)] * 50)
    np.testing.assert_allclose([x[-1] for x in a[1:]], [x[-1] for x in b[1:]], rtol=0, atol=0)


def test_thruster_failure_happens_in_the_window_and_loads_stay_in_range():
    env = gym.make("auv_env/StationKeeping-v2", loads={"surge": 0.2, "heave": 0.1, "yaw": 0.3},
                   thruster_faults={"failure": 0.0, "failure_time": (4.0, 6.0)}).unwrapped
    authority = np.array(env.simulation.thruster_model.tau_pos)
    for seed in range(5):
        env.reset(seed=seed)
        assert np.all(np.abs(env.loads) <= np.array([0.2, 0.1, 0.3]) * authority)
        drop = None
        for k in range(40):
            before = env.thruster_gains
            env.step(np.zeros(3))
            if drop is None and (env.thruster_gains < before).any():
                drop = env.time
                assert sorted(env.thruster_gains.tolist())[:1] == [0.0]
        assert drop is not None and 4.0 <= drop <= 6.0 + 0.2 + 1e-9


def test_waves_move_a_passive_vehicle_with_the_orbital_velocity():
    # A neutrally buoyant vehicle without thrust, in a regular wave, moves with the water (up to damping lag).
    waves = {"height": 1.0, "period": 8.0, "direction": 0.0, "spectrum": "regular"}
    env = gym.make("auv_env/DepthHeading-v3", waves=waves, disturbance=None, thruster_lag=False,
                   coefficients=auv_env.core.coefficient_sets.resolve("hong2022").with_values(buoyancy=162.0))
    env.reset(seed=0)
    u = env.unwrapped
    w = 2 * math.pi / 8.0
    k = w * w / 9.81
    z0 = u.state[2]
    heave = []
    for _ in range(200):
        env.step(np.zeros(3))
        heave.append(u.state[2])
    amplitude = 0.5 * (max(heave[80:]) - min(heave[80:]))
    # the orbit's vertical semi-axis at depth z is a exp(-k z) (a = H / 2)
    assert amplitude == pytest.approx(0.5 * math.exp(-k * z0), rel=0.1)


def test_waves_evaluated_twice_per_step_stay_close_to_every_stage():
    # One control step of the default (Hermite interpolant of the step's ends) against the exact flow at every RK4
    # stage, from the same states along a trajectory (a trajectory comparison would measure the vehicle's
    # directional instability, not the flow).
    import copy

    waves = {"height": 2.0, "period": 4.5, "direction": 0.3, "spectrum": "regular"}
    exact = gym.make("auv_env/DepthHeading-v3", waves={**waves, "evaluation": "stage"}, disturbance=None,
                     depth_range=(3.0, 3.0)).unwrapped
    fast = gym.make("auv_env/DepthHeading-v3", waves=waves, disturbance=None, depth_range=(3.0, 3.0)).unwrapped
    exact.reset(seed=1)
    fast.reset(seed=1)
    k = (2 * math.pi / 4.5) ** 2 / 9.81
    orbital = 1.0 * (2 * math.pi / 4.5) * math.exp(-k * 3.0)  # orbital speed at the start depth, ~0.77 m/s
    worst = 0.0
    rng = np.random.default_rng(0)
    for _ in range(100):
        fast._sim_state = copy.deepcopy(exact._sim_state)
        action = rng.uniform(-1, 1, 3)
        exact.step(action)
        fast.step(action)
        worst = max(worst, float(np.max(np.abs(exact.state[4:] - fast.state[4:]))))
    assert worst < 0.01 * orbital


def test_copies_continue_identically_with_every_stressor():
    import copy
    import pickle

    env = gym.make("auv_env/StationKeeping-v2", **EVERYTHING)
    env.reset(seed=3)
    for _ in range(130):  # past the first refill of both noise blocks
        env.step(np.zeros(3))
    twins = [copy.deepcopy(env), pickle.loads(pickle.dumps(env))]
    actions = np.random.default_rng(1).uniform(-1, 1, (40, 3))
    runs = []
    for e in [env, *twins]:
        out = []
        for a in actions:
            obs, reward, term, trunc, _ = e.step(a)
            out.append(np.append(obs, reward))
            if term or trunc:
                break
        runs.append(np.array(out))
    np.testing.assert_array_equal(runs[0], runs[1])
    np.testing.assert_array_equal(runs[0], runs[2])
