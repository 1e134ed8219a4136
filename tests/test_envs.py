import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from gymnasium.vector import AutoresetMode

import auv_env
import coefficients
from auv_env.env import WaypointEnv
from tests.helpers import goal_seeking_action, rollout

IDS = list(auv_env.ENV_IDS)
RANDOM_KW = {"perturbation": 0.3, "disturbance": {"kind": "ou", "std": 3.0, "correlation_time": 4.0},
             "current": {"kind": "gauss_markov", "mean_speed": 0.2}}


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("mode", ["wrench", "thrusters"])
def test_gymnasium_check_env(env_id, mode):
    env = gym.make(env_id, action_mode=mode)
    gym_check_env(env.unwrapped, skip_render_check=True)
    assert env.action_space.shape == ((3,) if mode == "wrench" else (4,))
    assert env.observation_space.dtype == np.float32
    assert np.all(np.isfinite(env.observation_space.low)) and np.all(np.isfinite(env.observation_space.high))


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("mode", ["wrench", "thrusters"])
def test_sb3_check_env(env_id, mode):
    from stable_baselines3.common.env_checker import check_env

    check_env(gym.make(env_id, action_mode=mode).unwrapped, warn=True)


@pytest.mark.parametrize("env_id", IDS)
def test_observations_stay_in_space_under_random_actions(env_id):
    env = gym.make(env_id, **RANDOM_KW)
    obs, _ = env.reset(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(400):
        assert env.observation_space.contains(obs), obs
        obs, r, te, tr, info = env.step(rng.uniform(-1.5, 1.5, env.action_space.shape))
        assert math.isfinite(r)
        if te or tr:
            assert "episode_metrics" in info
            obs, _ = env.reset()


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_trajectory(env_id):
    def run(seed):
        env = gym.make(env_id, **RANDOM_KW)
        obs, info = env.reset(seed=seed)
        out = [obs]
        rng = np.random.default_rng(5)
        coeffs = [info["coefficients"]]
        for _ in range(250):
            obs, r, te, tr, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
            out.append(np.append(obs, [r, te, tr]))
            if te or tr:
                obs, info = env.reset()
                coeffs.append(info["coefficients"])
        return np.concatenate([np.ravel(o) for o in out]), coeffs

    a, ca = run(11)
    b, cb = run(11)
    c, _ = run(12)
    np.testing.assert_array_equal(a, b)
    assert ca == cb
    assert not np.array_equal(a, c)


def test_randomization_valid_reproducible_and_varies_plant():
    env = gym.make("auv_env/Waypoint-v1", perturbation=0.4)
    sets = []
    env.reset(seed=0)
    for _ in range(20):
        _, info = env.reset()
        sets.append(info["coefficients"])
    nominal = coefficients.load("hong2022")
    for s in sets:
        assert isinstance(s, coefficients.CoefficientSet)  # validated on construction
        for name in coefficients.HYDRODYNAMIC_NAMES:
            assert abs(getattr(s, name) / getattr(nominal, name) - 1) <= 0.4 + 1e-12
    assert len({s.X_u for s in sets}) == 20
    # the plant really changes: same start, same actions, different coefficients -> different motion
    env2 = gym.make("auv_env/Waypoint-v1", disturbance=None)
    finals = []
    for s in sets[:2]:
        env2.reset(seed=1, options={"coefficients": s})
        for _ in range(30):
            env2.step(np.array([1.0, 0.0, 0.2]))
        finals.append(env2.unwrapped.state)
    assert np.abs(finals[0] - finals[1]).max() > 1e-3
    env.reset(seed=0)
    again = [env.reset()[1]["coefficients"] for _ in range(20)]
    assert again == sets


def test_invalid_samples_are_redrawn_not_passed():
    # +/-150 % makes many draws invalid (damping changes sign); every returned set must still be valid
    from auv_env.scenarios.randomization import Randomization

    spec = Randomization.from_config({"coefficients": {"all": {"relative_uniform": 1.5}}, "max_tries": 1000})
    rng = np.random.default_rng(0)
    nominal = coefficients.load("hong2022")
    for _ in range(50):
        s = spec.sample(nominal, rng)
        assert all(getattr(s, n) <= 0 for n in coefficients.DAMPING_NAMES)
    with pytest.raises(RuntimeError, match="no valid coefficient set"):
        Randomization.from_config({"coefficients": {"X_u": {"range": [1.0, 2.0]}}, "max_tries": 5}).sample(
            nominal, rng)


def test_covariance_randomization_uses_set_uncertainty():
    from auv_env.scenarios.randomization import Randomization

    base = coefficients.load("hong2022")
    unc = coefficients.Uncertainty.from_std({"X_u": 1.0, "Y_v": 0.5})
    c = coefficients.CoefficientSet(**base.values(), name="u", source="test", uncertainty=unc)
    spec = Randomization.from_config({"covariance": {"scale": 1.0}})
    rng = np.random.default_rng(0)
    draws = np.array([[s.X_u, s.Y_v, s.Z_w] for s in (spec.sample(c, rng) for _ in range(2000))])
    assert draws[:, 0].std() == pytest.approx(1.0, rel=0.1)
    assert draws[:, 1].std() == pytest.approx(0.5, rel=0.1)
    assert np.all(draws[:, 2] == base.Z_w)
    with pytest.raises(ValueError, match="no uncertainty"):
        spec.sample(base, rng)


def test_scripted_controller_reaches_goal_and_driving_away_fails():
    for seed in range(5):
        env = gym.make("auv_env/Waypoint-v1")
        _, _, terminated, _, info = rollout(env, goal_seeking_action, seed)
        m = info["episode_metrics"]
        assert terminated and m["success"] and info["is_success"]
        assert m["time_to_goal"] == pytest.approx(m["duration"])
        assert m["path_length"] > 9.0  # goals lie 10-30 m away, success radius 1 m: the track is at least that long
        env = gym.make("auv_env/Waypoint-v1")
        _, rewards, terminated, truncated, info = rollout(env, lambda e: goal_seeking_action(e, away=True), seed)
        assert not info["episode_metrics"]["success"] and not info["is_success"]
        assert math.isnan(info["episode_metrics"]["time_to_goal"])
        assert rewards.sum() < 0


def test_nan_action_raises_and_out_of_range_is_clipped():
    env = gym.make("auv_env/Waypoint-v1", disturbance=None)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="non-finite"):
        env.step(np.array([np.nan, 0.0, 0.0]))
    with pytest.raises(ValueError, match="3 components"):
        env.step(np.zeros(4))
    a, b = gym.make("auv_env/Waypoint-v1", disturbance=None), gym.make("auv_env/Waypoint-v1", disturbance=None)
    a.reset(seed=0)
    b.reset(seed=0)
    oa = a.step(np.array([5.0, -3.0, 2.0]))[0]
    ob = b.step(np.array([1.0, -1.0, 1.0]))[0]
    np.testing.assert_array_equal(oa, ob)


@pytest.mark.parametrize(
    ("kwargs", "error", "pattern"),
    [
        ({"not_an_arg": 1}, TypeError, "not_an_arg"),
        ({"action_mode": "torques"}, ValueError, "action_mode"),
        ({"dt": -0.1}, ValueError, "dt"),
        ({"disturbance": {"kind": "ou", "sigma": 1.0}}, ValueError, "sigma"),
        ({"disturbance": "storm"}, ValueError, "storm"),
        ({"current": {"kind": "gauss_markov", "mean_speed": 2.0}}, ValueError, "speed_bounds"),
        ({"randomization": {"perturb": 0.1}}, ValueError, "perturb"),
        ({"randomization": {"coefficients": {"X_q": {"range": [0, 1]}}}}, ValueError, "X_q"),
        ({"perturbation": 0.2, "randomization": 0.1}, ValueError, "not both"),
        ({"coefficients": "nope"}, coefficients.CoefficientError, "nope"),
        ({"success_radius": -1.0}, ValueError, "success_radius"),
        ({"thruster_lag": "yes"}, ValueError, "thruster_lag"),
    ],
)
def test_bad_arguments_raise_at_construction(kwargs, error, pattern):
    with pytest.raises(error, match=pattern):
        gym.make("auv_env/Waypoint-v1", **kwargs)


def test_coefficients_by_name_path_or_set(tmp_path):
    c = coefficients.load("bluerov2_heavy")
    c.to_toml(tmp_path / "b.toml")
    for spec in ("bluerov2_heavy", str(tmp_path / "b.toml"), c):
        env = gym.make("auv_env/Waypoint-v1", coefficients=spec)
        _, info = env.reset(seed=0)
        assert info["coefficients"] == c and env.unwrapped.coefficients == c


def test_documented_attributes_and_info():
    env = gym.make("auv_env/PathFollowing-v1", path="lawnmower")
    _, info = env.reset(seed=0)
    u = env.unwrapped
    assert u.state.shape == (8,) and u.state.dtype == np.float64
    assert set(u.reference) >= {"wx", "wy", "wz"} and len(u.reference["wx"]) == 4
    assert u.coefficients is info["coefficients"] and u.nominal_coefficients.name == "hong2022"
    s0 = u.state
    s0[0] = 1e6  # a copy: the env is unaffected
    assert u.state[0] != 1e6
    _, _, _, _, info = env.step(env.action_space.sample())
    assert info["coefficients"] is u.coefficients
    assert len(u.tau) == 3


def test_progress_is_the_tasks_from_the_true_state():
    env = auv_env.make("auv_env/Waypoint-v1", navigation="hard")  # the observation comes from an estimate
    env.reset(seed=3)
    u = env.unwrapped
    assert u.progress == {"distance": pytest.approx(u.reference["initial_distance"])}
    for _ in range(5):
        env.step(np.array([1.0, 0.2, -0.3]))
    s, ref = u.state, u.reference
    goal = np.array([ref["goal_x"], ref["goal_y"], ref["goal_z"]])
    assert u.progress["distance"] == pytest.approx(np.linalg.norm(goal - s[:3]), rel=1e-12)
    u.progress["distance"] = -1.0  # a copy: the env is unaffected
    assert u.progress["distance"] > 0.0


@pytest.mark.parametrize("env_id", IDS)
def test_episode_metrics_at_truncation(env_id):
    env = auv_env.make(env_id, max_episode_steps=20)
    env.reset(seed=0)
    for k in range(20):
        _, _, te, tr, info = env.step(np.zeros(env.action_space.shape))
        if te:
            break
    assert te or tr
    m = info["episode_metrics"]
    expected = {"success", "failed", "time_to_goal", "duration", "path_length", "control_energy",
                "thruster_energy", "saturated_time"}
    assert expected <= set(m)
    task = env.unwrapped.simulation.task
    assert {f"rms_{n}" for n in task.error_names} <= set(m)
    assert task.comparison_metric_name() in m  # what a study compares controllers on
    assert m["duration"] == pytest.approx(0.2 * (k + 1))
    assert m["control_energy"] >= 0 and m["saturated_time"] == 0.0


def test_control_energy_and_saturation_metrics():
    env = auv_env.make("auv_env/Waypoint-v1", max_episode_steps=10, thruster_lag=False, disturbance=None)
    env.reset(seed=0)
    for _ in range(10):
        _, _, te, tr, info = env.step(np.array([1.0, 0.0, 0.0]))
    m = info["episode_metrics"]
    assert m["control_energy"] == pytest.approx(40.0 ** 2 * 0.2 * 10, rel=1e-9)
    assert m["thruster_energy"] == pytest.approx(2 * 20.0 ** 2 * 0.2 * 10, rel=1e-9)
    assert m["saturated_time"] == pytest.approx(2.0)


def test_thruster_lag_delays_response():
    env = gym.make("auv_env/Waypoint-v1", disturbance=None)
    env.reset(seed=0)
    env.step(np.array([1.0, 0.0, 0.0]))
    tau_lag = env.unwrapped.tau[0]
    env2 = gym.make("auv_env/Waypoint-v1", disturbance=None, thruster_lag=False)
    env2.reset(seed=0)
    env2.step(np.array([1.0, 0.0, 0.0]))
    assert env2.unwrapped.tau[0] == pytest.approx(40.0)
    # mean of 1 - exp(-t/T) over one step of 0.2 s with T = 0.15 s
    T, dt = 0.15, 0.2
    assert tau_lag == pytest.approx(40.0 * (1 - T / dt * (1 - math.exp(-dt / T))), rel=1e-9)


def test_observe_disturbance_option():
    env = gym.make("auv_env/StationKeeping-v2", observe_disturbance=True,
                   disturbance={"kind": "constant", "low": 4.0, "high": 4.0})
    obs, _ = env.reset(seed=0)
    base = gym.make("auv_env/StationKeeping-v2").observation_space.shape[0]
    assert obs.shape == (base + 3,)
    assert obs[-3] == pytest.approx(0.4)


@pytest.mark.parametrize("env_id", IDS)
def test_render_rgb_array(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(5):
        env.step(env.action_space.sample())
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.shape == (480, 960, 3)
    assert frame.std() > 0


def test_sway_disturbance_pushes_sideways_only_through_sway():
    # A constant sway force with no thrust produces sway motion; without it, none.
    kw = {"coefficients": coefficients.load("hong2022").with_values(buoyancy=162.0), "thruster_lag": False}
    env = WaypointEnv(disturbance={"kind": "constant", "low": 5.0, "high": 5.0}, **kw)
    env.reset(seed=0, options=None)
    for _ in range(20):
        env.step(np.zeros(3))
    assert env.state[5] > 0.05
    calm = WaypointEnv(disturbance=None, initial_speed=(0.0, 0.0), **kw)
    calm.reset(seed=0)
    for _ in range(20):
        calm.step(np.zeros(3))
    assert abs(calm.state[5]) < 1e-12


def test_vector_registration_and_spaces():
    for env_id in IDS:
        venv = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point")
        single = gym.make(env_id)
        assert venv.single_observation_space == single.observation_space
        assert venv.single_action_space == single.action_space
        assert venv.max_episode_steps == gym.spec(env_id).max_episode_steps
        assert venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP


def test_registered_limits_match_class_defaults():
    for env_id, (single, _, steps) in auv_env.ENV_IDS.items():
        assert gym.spec(env_id).max_episode_steps == steps
        env = gym.make(env_id)
        assert env.unwrapped.time_limit == steps == env.spec.max_episode_steps
