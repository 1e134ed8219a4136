import math

import numpy as np
import pytest

import coefficients
from auv_env.physics.dynamics import rk4_step, steady_speed
from auv_env.physics.thrusters import Thruster, ThrusterLayout, layout_from_config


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
    assert layout.saturated(f).tolist() == [True, True, False, False]
    batch = layout.allocate(np.tile(tau, (5, 1)))
    assert batch.shape == (5, 4)


def test_default_top_speed_is_two_knots():
    c = coefficients.load("hong2022").with_values(buoyancy=162.0)
    layout = ThrusterLayout.default()
    tau = layout.wrench(layout.forces_from_commands(np.array([1.0, 1.0, 0.0, 0.0])))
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
    f = np.zeros(4)
    cmd = np.full(4, 10.0)
    f = layout.lag(f, cmd, 0.2)
    np.testing.assert_allclose(f, 10.0 * (1 - math.exp(-1.0)))
    # two half steps equal one full step (exact discretisation)
    g = layout.lag(layout.lag(np.zeros(4), cmd, 0.1), cmd, 0.1)
    np.testing.assert_allclose(g, f, rtol=1e-12)
    instant = ThrusterLayout.default(time_constant=0.0)
    np.testing.assert_allclose(instant.lag(np.zeros(4), cmd, 0.1), cmd)


def test_asymmetric_limits_in_commands():
    t = [Thruster("a", (0, -0.2, 0), (1, 0, 0), 20.0, -10.0), Thruster("b", (0, 0.2, 0), (1, 0, 0), 20.0, -10.0),
         Thruster("c", (0, 0, 0), (0, 0, 1), 20.0, -10.0)]
    layout = ThrusterLayout(tuple(t))
    np.testing.assert_allclose(layout.forces_from_commands(np.array([1.0, -1.0, 0.5])), [20.0, -10.0, 10.0])
    pos, neg = layout.wrench_limits
    assert pos[0] == pytest.approx(40.0) and neg[0] == pytest.approx(20.0)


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
