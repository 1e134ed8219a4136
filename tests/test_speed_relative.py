"""The opt-in relative-velocity integrator (``integrator="relative"``): as accurate as the default, left alone.

In a flow uniform in space the velocity relative to the water obeys Eq. 3 in still water and the flow enters the
kinematics alone, so a step is the still-water step of the relative state plus the water's displacement
(``dynamics.integrate_components(..., relative=True)``). References are scipy's DOP853 at rtol 1e-11 on the default
flow form of the same ODE, as in tests/test_accuracy.py: a uniform steady current and the waves' step interpolant.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import auv_env
import coefficients
from auv_env.ops import FLOAT_OPS, ArrayOps
from auv_env.physics import dynamics
from auv_env.physics.waves import StepFlow
from auv_env.scenarios.randomization import Randomization
from tests.test_accuracy import assert_vector_steps_like_single_envs


def _velocity_error(step, reference):
    """Largest body-velocity deviation relative to the reference's largest velocity (floor 0.01), as test_accuracy."""
    return np.max(np.abs(np.asarray(step)[4:] - reference[4:])) / max(np.max(np.abs(reference[4:])), 0.01)


def _reference(s, tau, p, d, current, flow):
    """DOP853 on the default flow form (a steady current, or a flow uniform in space from t = 7 s)."""
    if flow is None:
        def rhs(_, y):
            return dynamics.derivative_components(FLOAT_OPS, y.tolist(), tau, p, d, current, abs)
    else:
        def rhs(t, y):
            return dynamics._flow_derivative(FLOAT_OPS, t, *y.tolist(), tau, p, d, flow, abs)
    t0 = 0.0 if flow is None else 7.0
    return solve_ivp(rhs, (t0, t0 + 0.2), np.asarray(s), method="DOP853", rtol=1e-11, atol=1e-13).y[:, -1]


def _draws(n, seed=3):
    """Random plants (+-50 %), states, inputs, steady currents up to 1 m/s and step flows (the hard level's waves)."""
    rng = np.random.default_rng(seed)
    nominal = coefficients.load("hong2022")
    randomization = Randomization.from_config(0.5)
    for trial in range(n):
        c = randomization.sample(nominal, rng) if trial % 2 else nominal
        s = [0.0, 0.0, 10.0, rng.uniform(-3, 3), rng.uniform(-1.3, 1.3), rng.uniform(-0.8, 0.8),
             rng.uniform(-0.8, 0.8), rng.uniform(-2.0, 2.0)]
        tau = [rng.uniform(-40, 40), rng.uniform(-40, 40), rng.uniform(-6.4, 6.4)]
        heading = rng.uniform(0, 2 * math.pi)
        current = (math.cos(heading), math.sin(heading), rng.uniform(-0.2, 0.2))
        v0, a0 = rng.normal(0, 0.3, 3), rng.normal(0, 0.3, 3)
        flow = StepFlow((*v0, *a0), (*(v0 + rng.normal(0, 0.06, 3)), *(a0 + rng.normal(0, 0.1, 3))), 7.0, 0.2)
        yield c, s, tau, rng.uniform(-40, 40), current, flow


def test_relative_steps_match_dop853_in_a_current_and_in_the_wave_interpolant():
    worst = {"current": [0.0, 0.0], "waves": [0.0, 0.0]}  # [default, relative]
    for c, s, tau, d, current, flow in _draws(150):
        p = dynamics.model_parameters(c)
        ref = _reference(s, tau, p, d, current, None)
        ref_w = _reference(s, tau, p, d, None, flow)
        for k, relative in enumerate((False, True)):
            out = dynamics.integrate_components(FLOAT_OPS, s, tau, p, 0.2, d, current, relative=relative)
            worst["current"][k] = max(worst["current"][k], _velocity_error(out, ref))
            assert np.max(np.abs(np.asarray(out[:4]) - ref[:4])) < 1e-4  # positions and heading too
            out = dynamics.integrate_components(FLOAT_OPS, s, tau, p, 0.2, d, None, flow=flow, time=7.0,
                                                relative=relative)
            worst["waves"][k] = max(worst["waves"][k], _velocity_error(out, ref_w))
            assert np.max(np.abs(np.asarray(out[:4]) - ref_w[:4])) < 1e-4
    # as accurate as the default flow form (measured: 3.5e-5 both in the current; 5.1e-5 vs 4.3e-5 in the waves)
    assert max(worst["current"][1], worst["waves"][1]) < dynamics.RK4_TOLERANCE / 10
    assert worst["current"][1] < 1.5 * worst["current"][0] and worst["waves"][1] < 1.5 * worst["waves"][0]


def test_relative_is_not_the_default_and_differs_only_at_truncation_level():
    """Same sub-step counts, other round-off and truncation: not bit-identical, but within the accuracy bound."""
    for c, s, tau, d, current, flow in _draws(40, seed=5):
        p = dynamics.model_parameters(c)
        a = dynamics.integrate_components(FLOAT_OPS, s, tau, p, 0.2, d, current)
        b = dynamics.integrate_components(FLOAT_OPS, s, tau, p, 0.2, d, current, relative=True)
        assert _velocity_error(b, np.asarray(a)) < dynamics.RK4_TOLERANCE
        # still water: relative=True is the default exactly
        assert dynamics.integrate_components(FLOAT_OPS, s, tau, p, 0.2, d, None, relative=True) == \
            dynamics.integrate_components(FLOAT_OPS, s, tau, p, 0.2, d, None)


def test_step_flow_velocity_and_displacement():
    """velocity() is at()'s velocity bit for bit; displacement() is the interpolant's integral (vs quadrature)."""
    rng = np.random.default_rng(1)
    n = 30
    start, end = tuple(rng.normal(size=(6, n)) * 0.3), tuple(rng.normal(size=(6, n)) * 0.3)
    t0 = rng.uniform(0, 50, n)
    batch = StepFlow(start, end, t0, 0.2)
    t = t0 + rng.uniform(0, 0.2, n)
    assert all(np.array_equal(a, b) for a, b in zip(batch.velocity(None, t), batch.at(None, t)[0]))
    j = 4
    single = StepFlow(tuple(float(v[j]) for v in start), tuple(float(v[j]) for v in end), float(t0[j]), 0.2)
    assert single.velocity(FLOAT_OPS, float(t[j])) == single.at(FLOAT_OPS, float(t[j]))[0]
    nodes, weights = np.polynomial.legendre.leggauss(4)  # exact for the cubic interpolant
    span = float(t[j] - t0[j])
    exact = [sum(0.5 * span * wk * single.velocity(FLOAT_OPS, float(t0[j]) + 0.5 * span * (xk + 1.0))[axis]
                 for xk, wk in zip(nodes, weights)) for axis in range(3)]
    np.testing.assert_allclose(single.displacement(FLOAT_OPS, float(t[j])), exact, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose([c[j] for c in batch.displacement(None, t)], exact, rtol=1e-12, atol=1e-15)


DEPTH_HEADING = next(i for i in auv_env.ENV_IDS if "DepthHeading" in i)  # the current version (waves at hard)


@pytest.mark.parametrize("env_id", [DEPTH_HEADING, "auv_env/PathFollowing-v1"])
def test_relative_vector_env_equals_single_envs_at_hard(env_id):
    """The batch path (sorted rows, float tail) with integrator="relative" gives each vehicle its single-env step."""
    venv, _ = assert_vector_steps_like_single_envs(env_id, 24, 31, 12, 2, scenario="hard", integrator="relative")
    assert venv.unwrapped.simulation.describe()["integrator"] == "relative"


def test_relative_option_leaves_the_registered_ids_alone():
    """Default ids keep the flow form; the option changes the numbers (a current at hard), not the episode draws."""
    env_id = "auv_env/Waypoint-v1"
    default = gym.make_vec(env_id, num_envs=4, vectorization_mode="vector_entry_point", scenario="hard")
    relative = gym.make_vec(env_id, num_envs=4, vectorization_mode="vector_entry_point", scenario="hard",
                            integrator="relative")
    assert default.unwrapped.simulation.integrator == "adaptive"
    default.reset(seed=2)
    relative.reset(seed=2)
    np.testing.assert_array_equal(default.unwrapped.state, relative.unwrapped.state)
    actions = np.random.default_rng(0).uniform(-1, 1, (4, 3)).astype(np.float32)
    default.step(actions)
    relative.step(actions)
    a, b = default.unwrapped.state, relative.unwrapped.state
    assert not np.array_equal(a, b)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-4)
    with pytest.raises(ValueError, match="integrator"):
        gym.make(env_id, integrator="relativ")


def test_relative_batch_integrator_equals_each_vehicle():
    """integrate_components on (N,) arrays, steady current and step flow: each row is the float path's step."""
    n = 40
    draws = list(_draws(n, seed=9))
    p = dynamics.ModelParameters(*(np.array(col) for col in zip(*(dynamics.model_parameters(x[0]) for x in draws))))
    state, tau, current = ([np.array(col) for col in zip(*(x[k] for x in draws))] for k in (1, 2, 4))
    d = np.array([x[3] for x in draws])
    rng = np.random.default_rng(4)
    start, end = rng.normal(size=(6, n)) * 0.3, rng.normal(size=(6, n)) * 0.3
    flow = StepFlow(tuple(start), tuple(end), np.full(n, 7.0), 0.2)
    ops = ArrayOps(n)
    for cur, kwargs in ((current, {}), (None, {"flow": flow, "time": np.full(n, 7.0)})):
        out = dynamics.integrate_components(ops, state, tau, p, 0.2, d, cur, relative=True, **kwargs)
        for j, (c, s, t, dj, cj, _) in enumerate(draws):
            pj = dynamics.model_parameters(c)
            if cur is not None:
                one = dynamics.integrate_components(FLOAT_OPS, s, t, pj, 0.2, dj, cj, relative=True)
            else:
                fj = StepFlow(tuple(start[:, j].tolist()), tuple(end[:, j].tolist()), 7.0, 0.2)
                one = dynamics.integrate_components(FLOAT_OPS, s, t, pj, 0.2, dj, None, flow=fj, time=7.0,
                                                    relative=True)
            np.testing.assert_allclose([x[j] for x in out], one, rtol=1e-12, atol=1e-12)
