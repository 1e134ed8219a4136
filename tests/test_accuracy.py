"""The plant's integrator: one control step agrees with a high-accuracy integration, and nothing diverges.

References are scipy's DOP853 at rtol 1e-11 with the inputs the env reports for the step (``tau`` is the mean
thrust over the step, held constant, exactly as the env integrates it).
"""

import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import auv_env  # noqa: F401
import coefficients
from auv_env.core import DIVERGED_PENALTY
from auv_env.ops import FLOAT_OPS
from auv_env.physics import dynamics

IDS = ("auv_env/Waypoint-v1", "auv_env/PathFollowing-v1", "auv_env/DepthHeading-v2", "auv_env/StationKeeping-v2")
#: The strongest settings the environments accept that the accuracy claim covers (constant inputs over a step).
STRESS = {"perturbation": 0.5, "current": {"kind": "constant", "speed": [0.7, 1.0]},
          "disturbance": {"kind": "constant", "low": -40.0, "high": 40.0}}


def _reference(state, tau, coeffs, dt, d, current):
    sol = solve_ivp(lambda _, y: dynamics.state_derivative(tuple(y), tau, coeffs, d, current), (0.0, dt),
                    np.asarray(state, dtype=float), method="DOP853", rtol=1e-11, atol=1e-13)
    return sol.y[:, -1]


def _velocity_error(step, reference):
    """Largest body-velocity deviation relative to the reference's largest velocity (floor 0.01)."""
    return np.max(np.abs(np.asarray(step)[4:] - reference[4:])) / max(np.max(np.abs(reference[4:])), 0.01)


def test_issue_reproduction_no_divergence():
    """perturbation 0.5, seed 28, constant [1, 0, 1]: the yaw rate ran away to 1e55 and NaN left the env."""
    env = gym.make("auv_env/DepthHeading-v2", perturbation=0.5)
    env.reset(seed=28)
    for _ in range(600):
        obs, reward, terminated, truncated, info = env.step(np.array([1.0, 0.0, 1.0], dtype=np.float32))
        assert np.isfinite(obs).all() and math.isfinite(reward)
        assert abs(env.unwrapped.state[7]) < 3.0  # steady yaw rate under full yaw moment is ~1 rad/s
        assert info.get("failure") != "diverged"
        if terminated or truncated:
            break
    assert truncated and not terminated


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("policy", ["random", "constant"])
def test_single_env_step_matches_reference(env_id, policy):
    rng = np.random.default_rng(7)
    env = gym.make(env_id, **STRESS)
    worst = 0.0
    for episode in range(3):
        env.reset(seed=100 + episode)
        constant = rng.choice([-1.0, 1.0], size=3)
        for k in range(60):
            u = env.unwrapped
            before = u.state
            action = rng.uniform(-1, 1, 3) if policy == "random" else constant
            _, _, terminated, truncated, _ = env.step(action.astype(np.float32))
            if k % 6 == 0:
                ref = _reference(before, u.tau, u.coefficients, u.simulation.dt, u.sway_disturbance_value,
                                 u.current_value)
                worst = max(worst, _velocity_error(u.state, ref))
            if terminated or truncated:
                break
    assert worst < dynamics.RK4_TOLERANCE


def test_random_extreme_states_match_reference():
    """Any state the thrusters can reach (and beyond), any accepted plant, input and current."""
    rng = np.random.default_rng(3)
    nominal = coefficients.load("hong2022")
    from auv_env.scenarios.randomization import Randomization

    randomization = Randomization.from_config(0.5)
    worst = 0.0
    for trial in range(300):
        c = randomization.sample(nominal, rng) if trial % 2 else nominal
        s = [0.0, 0.0, 10.0, rng.uniform(-3, 3), rng.uniform(-1.3, 1.3), rng.uniform(-0.8, 0.8),
             rng.uniform(-0.8, 0.8), rng.uniform(-2.0, 2.0)]
        tau = [rng.uniform(-40, 40), rng.uniform(-40, 40), rng.uniform(-6.4, 6.4)]
        d = rng.uniform(-40, 40)
        heading = rng.uniform(0, 2 * math.pi)
        current = None if trial % 3 else (math.cos(heading), math.sin(heading), rng.uniform(-0.2, 0.2))
        out = dynamics.integrate_components(FLOAT_OPS, s, tau, dynamics.model_parameters(c), 0.2, d, current)
        worst = max(worst, _velocity_error(out, _reference(s, tau, c, 0.2, d, current)))
    assert worst < dynamics.RK4_TOLERANCE


def test_fixed_single_step_is_what_failed():
    """The check above can fail: one RK4 step per period (the old default) misses the bound on the same draws."""
    rng = np.random.default_rng(3)
    c = coefficients.load("hong2022")
    worst = 0.0
    for _ in range(100):
        s = [0.0, 0.0, 10.0, 0.0, rng.uniform(0, 1.0), 0.0, 0.0, rng.uniform(-1.0, 1.0)]
        tau = [rng.uniform(-40, 40), 0.0, rng.uniform(-6.4, 6.4)]
        worst = max(worst, _velocity_error(dynamics.rk4_step(s, tau, c, 0.2), _reference(s, tau, c, 0.2, 0.0, None)))
    assert worst > 10 * dynamics.RK4_TOLERANCE


@pytest.mark.parametrize("env_id", IDS)
def test_vector_env_under_stress_is_finite_and_equals_single_envs(env_id):
    n, seed = 8, 11
    venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **STRESS)
    singles = [gym.make(env_id, **STRESS) for _ in range(n)]
    vobs, _ = venv.reset(seed=seed)
    for i, env in enumerate(singles):
        obs, _ = env.reset(seed=seed + i)
        np.testing.assert_allclose(vobs[i], obs, rtol=1e-6, atol=1e-6)
    rng = np.random.default_rng(0)
    for _ in range(80):
        actions = rng.uniform(-1, 1, (n, 3)).astype(np.float32)
        vobs, vrew, vterm, vtrunc, _ = venv.step(actions)
        assert np.isfinite(vobs).all() and np.isfinite(vrew).all()
        for i, env in enumerate(singles):
            if vterm[i] or vtrunc[i]:
                singles[i] = None
            if singles[i] is None:
                continue
            obs, rew, term, trunc, _ = env.step(actions[i])
            np.testing.assert_allclose(venv.unwrapped.state[i], env.unwrapped.state, rtol=1e-9, atol=1e-9)
            assert (term, trunc) == (bool(vterm[i]), bool(vtrunc[i]))


def test_substeps_is_the_minimum():
    env = gym.make("auv_env/Waypoint-v1", substeps=8, disturbance=None)
    env.reset(seed=0)
    before = env.unwrapped.state
    env.step(np.array([1.0, 0.0, 0.5], dtype=np.float32))
    u = env.unwrapped
    fixed = dynamics.rk4_step(before, u.tau, u.coefficients, 0.2, 0.0, None, substeps=8)
    rate = dynamics.stiffness_bound(FLOAT_OPS, before, dynamics.model_parameters(u.coefficients), None)
    adaptive_minimum = dynamics.substeps_for(rate, 0.2, 8)
    assert adaptive_minimum >= 8
    if adaptive_minimum == 8:
        np.testing.assert_allclose(u.state, fixed, rtol=1e-12, atol=1e-12)


def _force_divergence(monkeypatch):
    """Make the integrator take a single RK4 step whatever the stiffness (the behaviour that diverged)."""
    monkeypatch.setattr(dynamics, "substeps_for", lambda rate, dt, minimum=1: minimum)
    monkeypatch.setattr(dynamics, "substeps_array", lambda rate, dt, minimum=1: np.full(np.shape(rate), minimum))


def test_divergence_guard_single_env(monkeypatch):
    _force_divergence(monkeypatch)
    env = gym.make("auv_env/DepthHeading-v2", perturbation=0.5)
    env.reset(seed=28)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for _ in range(50):
            obs, reward, terminated, truncated, info = env.step(np.array([1.0, 0.0, 1.0], dtype=np.float32))
            assert np.isfinite(obs).all() and math.isfinite(reward)
            if terminated or truncated:
                break
    assert terminated and info["failure"] == "diverged" and reward == DIVERGED_PENALTY
    assert any("diverged" in str(w.message) for w in caught)
    assert np.isfinite(env.unwrapped.state).all()
    assert not info["is_success"] and info["episode_metrics"]["failed"]
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(3, dtype=np.float32))


def test_divergence_guard_vector_env(monkeypatch):
    _force_divergence(monkeypatch)
    n = 4
    venv = gym.make_vec("auv_env/DepthHeading-v2", num_envs=n, vectorization_mode="vector_entry_point",
                        perturbation=0.5)
    venv.reset(seed=28)
    diverged = np.zeros(n, dtype=bool)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for _ in range(50):
            obs, reward, terminated, _, info = venv.step(np.tile([1.0, 0.0, 1.0], (n, 1)).astype(np.float32))
            assert np.isfinite(obs).all() and np.isfinite(reward).all()
            if "failure" in info:
                hit = info["_failure"] & (info["failure"] == "diverged")
                assert (reward[hit] == DIVERGED_PENALTY).all() and terminated[hit].all()
                diverged |= hit
    assert diverged[0]  # sub-env 0 is the single env of the reproduction
    assert np.isfinite(venv.unwrapped.state).all()


def test_failure_reason_broaching():
    env = gym.make("auv_env/Waypoint-v1", disturbance=None)
    env.reset(seed=0)
    for _ in range(300):
        _, _, terminated, truncated, info = env.step(np.array([0.0, -1.0, 0.0], dtype=np.float32))
        if terminated or truncated:
            break
    assert terminated and info["failure"] == "broached"


def test_prediction_substeps_meet_the_bound_in_closed_loop():
    """Model-based controllers predict with Simulation.prediction_substeps RK4 steps: over LOS/PID episodes on every
    task the one-step prediction (with the plant's inputs) stays within RK4_TOLERANCE of the accurate plant."""
    from agents.los_pid import LOSPIDController

    worst = 0.0
    for env_id in IDS:
        env = gym.make(env_id)
        n = env.unwrapped.simulation.prediction_substeps
        assert 1 < n < dynamics.MAX_SUBSTEPS
        controller = LOSPIDController(env)
        obs, _ = env.reset(seed=0)
        for _ in range(300):
            u = env.unwrapped
            before = u.state
            obs, _, terminated, truncated, _ = env.step(controller.predict(obs)[0])
            predicted = dynamics.rk4_step(before, u.tau, u.coefficients, 0.2, u.sway_disturbance_value,
                                          u.current_value, substeps=n)
            worst = max(worst, _velocity_error(predicted, u.state))
            if terminated or truncated:
                break
    assert worst < dynamics.RK4_TOLERANCE


def test_v0_ids_keep_the_legacy_fixed_step_integrator():
    """v0 stays registered (published results) with one RK4 step per period; v1 is the accurate default."""
    legacy = gym.make("auv_env/Waypoint-v0", disturbance=None)
    current = gym.make("auv_env/Waypoint-v1", disturbance=None)
    assert legacy.unwrapped.simulation.integrator == "fixed" and current.unwrapped.simulation.integrator == "adaptive"
    for env in (legacy, current):
        env.reset(seed=5)
    before = legacy.unwrapped.state
    np.testing.assert_array_equal(before, current.unwrapped.state)  # same episode draws
    action = np.array([1.0, 0.3, 1.0], dtype=np.float32)
    legacy.step(action)
    current.step(action)
    u = legacy.unwrapped
    np.testing.assert_allclose(u.state, dynamics.rk4_step(before, u.tau, u.coefficients, 0.2), rtol=1e-12, atol=1e-12)
    ref = _reference(before, u.tau, u.coefficients, 0.2, 0.0, None)
    assert _velocity_error(current.unwrapped.state, ref) < dynamics.RK4_TOLERANCE < _velocity_error(u.state, ref)


def assert_vector_steps_like_single_envs(env_id: str, n: int, seed: int, steps: int, action_seed: int,
                                         **kwargs) -> tuple[gym.vector.VectorEnv, int]:
    """Step a native vector env of ``n`` and ``n`` single envs (seeds ``seed + i``) with the same random actions and
    check every vehicle's state after every step (1e-9); a single env stops being compared once its episode ends.

    Returns the vector env and the number of episodes that ended.
    """
    venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kwargs)
    singles = [gym.make(env_id, **kwargs) for _ in range(n)]
    venv.reset(seed=seed)
    for i, env in enumerate(singles):
        env.reset(seed=seed + i)
    rng = np.random.default_rng(action_seed)
    ended = 0
    for _ in range(steps):
        actions = rng.uniform(-1, 1, (n, 3)).astype(np.float32)
        venv.step(actions)
        for i, env in enumerate(singles):
            if env is None:
                continue
            _, _, term, trunc, _ = env.step(actions[i])
            np.testing.assert_allclose(venv.unwrapped.state[i], env.unwrapped.state, rtol=1e-9, atol=1e-9)
            if term or trunc:
                singles[i], ended = None, ended + 1
    return venv, ended


@pytest.mark.parametrize("stress", [STRESS, {"scenario": "hard"}], ids=["strongest", "hard-with-waves"])
def test_large_vector_batch_equals_single_envs(stress):
    """More vehicles than the float tail (16): the array path that drops finished rows, with and without waves."""
    _, ended = assert_vector_steps_like_single_envs("auv_env/DepthHeading-v2", 40, 21, 15, 1, **stress)
    assert ended == 0
