import math

import numpy as np
import pytest

import coefficients
from auv_env.ops import FLOAT_OPS, ArrayOps
from auv_env.physics.dynamics import rk4_step, steady_speed
from auv_env.physics.thrusters import Thruster, ThrusterLayout, ThrusterModel, layout_from_config


def test_default_allocation_matrix():
    layout = ThrusterLayout.default(lateral_offset=0.16)
    np.testing.assert_allclose(layout.allocation_matrix, [[1, 1, 0, 0], [0, 0, 1, 1], [0.16, -0.16, 0, 0]])
    np.testing.assert_allclose(layout.allocation_matrix @ layout.pseudo_inverse, np.eye(3), atol=1e-12)


def test_wrench_limits_from_lp():
    pos, neg = ThrusterLayout.default(lateral_offset=0.16, max_force=20.0).wrench_limits
    np.testing.assert_allclose(pos, [40.0, 40.0, 6.4], rtol=1e-9)
    np.testing.assert_allclose(neg, [40.0, 40.0, 6.4], rtol=1e-9)


def test_allocation_round_trip_and_saturation():
    layout = ThrusterLayout.default()
    tau = np.array([10.0, -5.0, 1.0])
    np.testing.assert_allclose(layout.wrench(layout.allocate(tau)), tau, atol=1e-12)
    f = layout.allocate(np.array([100.0, 0.0, 0.0]))
    np.testing.assert_allclose(f, [20.0, 20.0, 0.0, 0.0])
    batch = layout.allocate(np.tile(tau, (5, 1)))
    assert batch.shape == (5, 4)


def test_default_top_speed_is_two_knots():
    c = coefficients.load("hong2022").with_values(buoyancy=162.0)
    layout = ThrusterLayout.default()
    model = ThrusterModel(layout, "thrusters", lag=False)
    tau = np.array(model.wrench(FLOAT_OPS, model.commanded_forces(FLOAT_OPS, [1.0, 1.0, 0.0, 0.0])[0]))
    assert tau[0] == pytest.approx(40.0) and abs(tau[1]) < 1e-12 and abs(tau[2]) < 1e-12
    # Straight-line motion is directionally unstable (Munk moment, (m11 - m22) u v with m11 < m22), so a
    # 1e-16 yaw moment from rounding would grow: feed the pure surge force.
    state = (0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for _ in range(1000):
        state = rk4_step(state, (float(tau[0]), 0.0, 0.0), c, 0.1)
    knots = state[4] / (1852.0 / 3600.0)
    assert knots == pytest.approx(2.0, abs=0.05)
    assert state[4] == pytest.approx(steady_speed(c.X_u, c.X_uu, 40.0), rel=1e-9)


def test_lag_is_exact_first_order():
    layout = ThrusterLayout.default(time_constant=0.2)
    model = ThrusterModel(layout, "thrusters", dt=0.2)
    cmd = [10.0] * 4
    mean, after = model.respond(FLOAT_OPS, [0.0] * 4, cmd)
    np.testing.assert_allclose(after, 10.0 * (1 - math.exp(-1.0)))
    # the mean thrust over the step is the integral of the exponential response, 10 (1 - T/dt (1 - e^-1))
    np.testing.assert_allclose(mean, 10.0 * (1.0 - (1.0 - math.exp(-1.0))), rtol=1e-12)
    t = np.linspace(0.0, 0.2, 20001)
    np.testing.assert_allclose(mean[0], np.trapezoid(10.0 * (1 - np.exp(-t / 0.2)), t) / 0.2, rtol=1e-8)
    # two half steps end where one full step does (exact discretisation)
    half = ThrusterModel(layout, "thrusters", dt=0.1)
    _, g = half.respond(FLOAT_OPS, half.respond(FLOAT_OPS, [0.0] * 4, cmd)[1], cmd)
    np.testing.assert_allclose(g, after, rtol=1e-12)
    instant = ThrusterModel(ThrusterLayout.default(time_constant=0.0), "thrusters", dt=0.1)
    np.testing.assert_allclose(instant.respond(FLOAT_OPS, [0.0] * 4, cmd)[1], cmd)
    off = ThrusterModel(layout, "thrusters", dt=0.2, lag=False)
    assert off.respond(FLOAT_OPS, [0.0] * 4, cmd) == (cmd, cmd)


def test_asymmetric_limits_in_commands():
    t = [Thruster("a", (0, -0.2, 0), (1, 0, 0), 20.0, -10.0), Thruster("b", (0, 0.2, 0), (1, 0, 0), 20.0, -10.0),
         Thruster("c", (0, 0, 0), (0, 0, 1), 20.0, -10.0)]
    layout = ThrusterLayout(tuple(t))
    model = ThrusterModel(layout, "thrusters")
    forces, saturated = model.commanded_forces(FLOAT_OPS, [1.0, -1.0, 0.5])
    np.testing.assert_allclose(forces, [20.0, -10.0, 10.0])
    assert saturated
    pos, neg = layout.wrench_limits
    assert pos[0] == pytest.approx(40.0) and neg[0] == pytest.approx(20.0)


@pytest.mark.parametrize("mode", ["wrench", "thrusters"])
def test_model_float_array_and_round_trip(mode):
    """The one model: floats and arrays agree; the action requesting a feasible wrench delivers it."""
    t = [Thruster("a", (-0.2, -0.15, 0), (1, 0, 0), 20.0, -12.0),
         Thruster("b", (-0.2, 0.18, 0), (1, 0, 0), 25.0, -10.0),
         Thruster("c", (0.1, 0, 0), (0, 0, 1), 15.0, -15.0), Thruster("d", (-0.3, 0, 0), (0, 0, 1), 15.0, -8.0)]
    model = ThrusterModel(ThrusterLayout(tuple(t)), mode, dt=0.2, lag=False)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (50, model.action_dim))
    batch, sat_batch = model.commanded_forces(ArrayOps(50), [actions[:, j] for j in range(model.action_dim)])
    for i in range(50):
        forces, sat = model.commanded_forces(FLOAT_OPS, actions[i].tolist())
        np.testing.assert_allclose([f[i] for f in batch], forces, rtol=1e-12)
        assert bool(sat_batch[i]) == bool(sat)
    tau = np.array([5.0, -3.0, 0.4])  # small enough for every thruster to deliver unsaturated
    action = model.action_from_wrench(tau)
    forces, saturated = model.commanded_forces(FLOAT_OPS, action.tolist())
    assert not saturated
    np.testing.assert_allclose(model.wrench(FLOAT_OPS, forces), tau, atol=1e-9)


def test_asymmetric_layout_env_and_controller():
    """An asymmetric layout runs in the env and LOS/PID still reaches waypoints through it."""
    import gymnasium as gym

    import auv_env  # noqa: F401
    from agents.los_pid import LOSPIDController

    layout = [{"name": "port", "position": (-0.25, -0.12, 0.0), "direction": (1, 0, 0), "max_force": 20.0,
               "min_force": -12.0},
              {"name": "starboard", "position": (-0.25, 0.2, 0.0), "direction": (1, 0, 0), "max_force": 24.0,
               "min_force": -10.0},
              {"name": "vertical", "position": (0.0, 0.0, 0.0), "direction": (0, 0, 1), "max_force": 30.0}]
    env = gym.make("auv_env/Waypoint-v1", thrusters=layout, disturbance=None)
    controller = LOSPIDController(env)
    reached = 0
    for seed in range(3):
        obs, _ = env.reset(seed=seed)
        while True:
            obs, _, terminated, truncated, info = env.step(controller.predict(obs)[0])
            if terminated or truncated:
                break
        reached += info["is_success"]
    assert reached == 3


@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [
        ({"direction": (0, 1, 0)}, "sway"),
        ({"direction": (0, 0, 0)}, "non-zero"),
        ({"max_force": -1.0}, "max_force"),
        ({"min_force": 1.0}, "min_force"),
        ({"time_constant": -0.1}, "time_constant"),
    ],
)
def test_invalid_thruster(kwargs, pattern):
    base = {"name": "t", "position": (0, 0, 0), "direction": (1, 0, 0)}
    with pytest.raises(ValueError, match=pattern):
        Thruster(**{**base, **kwargs})


def test_rank_deficient_layout_rejected():
    with pytest.raises(ValueError, match="rank"):
        layout_from_config([{"name": "a", "position": (0, 0, 0), "direction": (1, 0, 0)},
                            {"name": "b", "position": (0, 0, 0), "direction": (0, 0, 1)}])
