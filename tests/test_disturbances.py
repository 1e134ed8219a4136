"""The sway-disturbance process's statistics do not depend on the control period (exact OU discretisation)."""

import math

import numpy as np
import pytest

from auv_env.ops import ArrayOps
from auv_env.physics.disturbances import make_sway_disturbance

STD, TAU, LAG = 2.0, 5.0, 2.0  # N, s, s


def _paths(dt, n=20_000, seed=0):
    """Value at t = 0 and at t = LAG of n independent stationary paths stepped with period dt."""
    process = make_sway_disturbance({"kind": "ou", "std": STD, "correlation_time": TAU})
    rng = np.random.default_rng(seed)
    ops = ArrayOps(n)
    state = (STD * rng.standard_normal(n),)  # the stationary start the env draws
    start = process.value(ops, state, 0.0).copy()
    for k in range(round(LAG / dt)):
        state = process.step(ops, state, k * dt, dt, [rng.standard_normal(n)])
    return start, process.value(ops, state, LAG)


@pytest.mark.parametrize("dt", [0.05, 0.2, 1.0])
def test_ou_statistics_are_independent_of_dt(dt):
    n = 20_000
    start, end = _paths(dt, n)
    # standard error of a sample std is std / sqrt(2 n); of a correlation about (1 - rho^2) / sqrt(n)
    assert end.std() == pytest.approx(STD, abs=4 * STD / math.sqrt(2 * n))
    rho = math.exp(-LAG / TAU)
    assert np.corrcoef(start, end)[0, 1] == pytest.approx(rho, abs=4 * (1 - rho**2) / math.sqrt(n))


def test_the_check_can_fail():
    """An Euler-Maruyama step of the same SDE at dt = 1 s would give a visibly wrong correlation: the bound bites."""
    n, dt = 20_000, 1.0
    rng = np.random.default_rng(0)
    x0 = STD * rng.standard_normal(n)
    x = x0.copy()
    for _ in range(round(LAG / dt)):
        x = x - x / TAU * dt + STD * math.sqrt(2 * dt / TAU) * rng.standard_normal(n)
    rho = math.exp(-LAG / TAU)
    assert abs(np.corrcoef(x0, x)[0, 1] - rho) > 4 * (1 - rho**2) / math.sqrt(n)
