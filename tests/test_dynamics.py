import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import coefficients
from auv_env.physics import dynamics
from auv_env.physics.dynamics import kinetic_energy, rk4_step, state_derivative, steady_speed, terminal_heave_speed
from tests.strategies import coefficient_sets

SETS = [coefficients.load(n) for n in coefficients.available()]


def _random_inputs(rng, n):
    state = np.column_stack([
        rng.uniform(-50, 50, n), rng.uniform(-50, 50, n), rng.uniform(0, 40, n), rng.uniform(-np.pi, np.pi, n),
        rng.uniform(-1.5, 1.5, n), rng.uniform(-0.5, 0.5, n), rng.uniform(-0.5, 0.5, n), rng.uniform(-1, 1, n),
    ])
    tau = rng.uniform(-40, 40, (n, 3))
    dist = rng.normal(0, 5, n)
    current = rng.uniform(-0.5, 0.5, (n, 3))
    return state, tau, dist, current


def _casadi_functions(coeffs, with_current):
    x = ca.SX.sym("x", 8)
    t = ca.SX.sym("t", 3)
    d = ca.SX.sym("d")
    c = ca.SX.sym("c", 3)
    cur = c if with_current else None
    f = ca.Function("f", [x, t, d, c], [state_derivative(x, t, coeffs, d, cur)])
    step = ca.Function("step", [x, t, d, c], [rk4_step(x, t, coeffs, 0.1, d, cur, substeps=2)])
    return f, step


@pytest.mark.parametrize("coeffs", SETS, ids=lambda c: c.name)
@pytest.mark.parametrize("with_current", [False, True])
def test_backends_agree(coeffs, with_current):
    rng = np.random.default_rng(0)
    state, tau, dist, current = _random_inputs(rng, 64)
    cur_b = current if with_current else None
    batched = state_derivative(state, tau, coeffs, dist, cur_b)
    batched_step = rk4_step(state, tau, coeffs, 0.1, dist, cur_b, substeps=2)
    f, step = _casadi_functions(coeffs, with_current)
    assert batched.shape == (64, 8)
    for i in range(64):
        cur_i = tuple(current[i]) if with_current else None
        scalar = state_derivative(tuple(state[i]), tuple(tau[i]), coeffs, float(dist[i]), cur_i)
        scalar_arr = state_derivative(state[i], tau[i], coeffs, float(dist[i]), None if cur_i is None else current[i])
        assert isinstance(scalar, tuple) and isinstance(scalar_arr, np.ndarray)
        sym = np.asarray(f(state[i], tau[i], dist[i], current[i])).ravel()
        np.testing.assert_allclose(scalar, batched[i], rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(scalar_arr, batched[i], rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(sym, batched[i], rtol=1e-10, atol=1e-10)
        scalar_step = rk4_step(tuple(state[i]), tuple(tau[i]), coeffs, 0.1, float(dist[i]), cur_i, substeps=2)
        sym_step = np.asarray(step(state[i], tau[i], dist[i], current[i])).ravel()
        np.testing.assert_allclose(scalar_step, batched_step[i], rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(sym_step, batched_step[i], rtol=1e-10, atol=1e-10)


def test_batched_coefficients_match_per_row_sets():
    rng = np.random.default_rng(1)
    base = coefficients.load("hong2022")
    sets = [base.with_values(X_u=base.X_u * (1 + 0.3 * rng.standard_normal()), Y_vdot=base.Y_vdot * 1.5 ** k)
            for k in range(5)]
    batch = coefficients.CoefficientBatch(sets)
    state, tau, dist, _ = _random_inputs(rng, 5)
    out = rk4_step(state, tau, batch, 0.1, dist)
    for i, s in enumerate(sets):
        np.testing.assert_allclose(rk4_step(tuple(state[i]), tuple(tau[i]), s, 0.1, float(dist[i])), out[i], rtol=1e-12)


def test_equations_match_eq3_by_hand():
    c = coefficients.load("hong2022")
    x, y, z, psi, u, v, w, r = 1.0, 2.0, 3.0, 0.3, 0.8, -0.1, 0.05, 0.2
    tau = (10.0, -2.0, 0.5)
    d = 1.5
    out = state_derivative((x, y, z, psi, u, v, w, r), tau, c, d)
    m11, m22, m33, m44 = 16.5 + 6.48, 16.5 + 19.27, 16.5 + 26.39, 0.60 + 0.48
    expected = (
        u * math.cos(psi) - v * math.sin(psi), u * math.sin(psi) + v * math.cos(psi), w, r,
        (m22 * v * r - 20.40 * u - 18.20 * abs(u) * u + tau[0]) / m11,
        (-m11 * u * r - 13.51 * v - 34.25 * abs(v) * v + d) / m22,
        ((162.0 - 165.0) - 42.88 * w - 87.33 * abs(w) * w + tau[1]) / m33,
        ((m11 - m22) * u * v - 1.55 * r - 8.24 * abs(r) * r + tau[2]) / m44,
    )
    np.testing.assert_allclose(out, expected, rtol=1e-13)


def test_inputs_are_not_mutated_and_types_are_preserved():
    c = coefficients.load("hong2022")
    state = np.array([0, 0, 5, 0.1, 0.5, 0.0, 0.0, 0.1])
    before = state.copy()
    nxt = rk4_step(state, np.array([10.0, 0.0, 1.0]), c, 0.1)
    np.testing.assert_array_equal(state, before)
    assert nxt.shape == (8,) and nxt is not state
    assert isinstance(rk4_step(list(before), [10.0, 0.0, 1.0], c, 0.1), tuple)


def test_bad_shapes_raise():
    c = coefficients.load("hong2022")
    with pytest.raises(ValueError, match="state"):
        state_derivative((0.0,) * 7, (0.0, 0.0, 0.0), c)
    with pytest.raises(ValueError, match="tau"):
        state_derivative((0.0,) * 8, (0.0, 0.0), c)
    with pytest.raises(ValueError, match="state"):
        state_derivative(np.zeros((4, 6)), np.zeros((4, 3)), c)
    with pytest.raises(ValueError, match="smooth_abs"):
        state_derivative((0.0,) * 8, (0.0, 0.0, 0.0), c, smooth_abs=-1.0)


@pytest.mark.parametrize("coeffs", SETS, ids=lambda c: c.name)
@pytest.mark.parametrize("tau_x", [5.0, 20.0, 40.0])
def test_steady_surge_speed_is_positive_root(coeffs, tau_x):
    neutral = coeffs.with_values(buoyancy=coeffs.weight)
    state = (0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for _ in range(1500):  # 150 s: many time constants
        state = rk4_step(state, (tau_x, 0.0, 0.0), neutral, 0.1)
    a, b = -coeffs.X_uu, -coeffs.X_u
    root = (-b + math.sqrt(b * b + 4 * a * tau_x)) / (2 * a) if a else tau_x / b
    assert state[4] == pytest.approx(root, rel=1e-9)
    assert steady_speed(coeffs.X_u, coeffs.X_uu, tau_x) == pytest.approx(root, rel=1e-12)
    assert abs(state[5]) < 1e-12 and abs(state[7]) < 1e-12  # no sway or yaw from pure surge


def test_hong2022_rises_at_terminal_heave_speed():
    c = coefficients.load("hong2022")
    assert c.weight < c.buoyancy
    state = (0.0, 0.0, 20.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for _ in range(600):
        state = rk4_step(state, (0.0, 0.0, 0.0), c, 0.1)
    # -(W - B) = Z_w w + Z_ww |w| w with w < 0 (upwards): 3 = 42.88 s + 87.33 s^2, s = -w
    s = (-42.88 + math.sqrt(42.88 ** 2 + 4 * 87.33 * 3.0)) / (2 * 87.33)
    assert state[6] == pytest.approx(-s, rel=1e-9)
    assert terminal_heave_speed(c) == pytest.approx(-s, rel=1e-12)
    assert state[2] < 20.0  # it rose


@settings(max_examples=60, deadline=None)
@given(coeffs=coefficient_sets(neutral=True), seed=st.integers(0, 2 ** 31 - 1))
def test_kinetic_energy_never_increases_without_thrust(coeffs, seed):
    rng = np.random.default_rng(seed)
    state = (0.0, 0.0, 10.0, rng.uniform(-3, 3), *rng.uniform(-2, 2, 3), rng.uniform(-2, 2))
    m = np.array([coeffs.m11, coeffs.m22, coeffs.m33, coeffs.m44])
    energy = kinetic_energy(state, coeffs)
    # Energy bounds every velocity and rate: |nu_i| <= sqrt(2 E / m_i). A step with (rate x dt) <= 0.02 keeps
    # RK4's local truncation error, ~(rate dt)^5 / 120, below 1e-10 relative, hence the 1e-9 tolerance.
    fastest = math.sqrt(2.0 * energy / m.min()) + 1e-9
    dt = min(0.01, 0.02 / fastest)
    for _ in range(300):
        # Continuous time, exactly: dE/dt = nu^T M nu' = damping power <= 0 (Coriolis terms cancel).
        deriv = np.asarray(state_derivative(state, (0.0, 0.0, 0.0), coeffs))
        power = float(np.dot(m * np.asarray(state[4:]), deriv[4:]))
        assert power <= 1e-12 * max(1.0, energy)
        state = rk4_step(state, (0.0, 0.0, 0.0), coeffs, dt)
        new_energy = kinetic_energy(state, coeffs)
        assert new_energy <= energy * (1 + 1e-9) + 1e-12
        energy = new_energy


def test_coriolis_terms_conserve_energy_exactly():
    c = coefficients.load("hong2022")
    undamped = c.with_values(X_u=0.0, Y_v=0.0, Z_w=0.0, N_r=0.0, X_uu=0.0, Y_vv=0.0, Z_ww=0.0, N_rr=0.0,
                             buoyancy=c.weight)
    state = np.array([0, 0, 10, 0.2, 0.9, -0.3, 0.1, 0.4])
    deriv = state_derivative(state, (0.0, 0.0, 0.0), undamped)
    m = np.array([undamped.m11, undamped.m22, undamped.m33, undamped.m44])
    assert float(np.dot(m * state[4:], deriv[4:])) == pytest.approx(0.0, abs=1e-12)


def test_current_drifts_a_passive_vehicle_with_the_water():
    c = coefficients.load("hong2022").with_values(buoyancy=162.0)
    current = (0.3, -0.2, 0.0)
    # A vehicle moving with the water (nu = nu_c) feels no hydrodynamic force and keeps drifting.
    psi = 0.7
    u_c = 0.3 * math.cos(psi) - 0.2 * math.sin(psi)
    v_c = -0.3 * math.sin(psi) - 0.2 * math.cos(psi)
    state = (0.0, 0.0, 5.0, psi, u_c, v_c, 0.0, 0.0)
    for _ in range(100):
        state = rk4_step(state, (0.0, 0.0, 0.0), c, 0.1, 0.0, current)
    assert state[0] == pytest.approx(3.0, rel=1e-9) and state[1] == pytest.approx(-2.0, rel=1e-9)
    # From rest, the current accelerates it to the water speed (over ground, in NED; it may turn).
    state = (0.0, 0.0, 5.0, psi, 0.0, 0.0, 0.0, 0.0)
    for _ in range(3000):
        state = rk4_step(state, (0.0, 0.0, 0.0), c, 0.1, 0.0, current)
    north_east = state_derivative(state, (0.0, 0.0, 0.0), c, 0.0, current)[:2]
    np.testing.assert_allclose(north_east, current[:2], atol=1e-3)


def test_zero_current_is_exactly_eq3():
    c = coefficients.load("hong2022")
    s = (1.0, 2.0, 3.0, 0.4, 0.7, 0.1, -0.05, 0.3)
    assert state_derivative(s, (3.0, 1.0, 0.2), c, 2.0, (0.0, 0.0, 0.0)) == pytest.approx(
        state_derivative(s, (3.0, 1.0, 0.2), c, 2.0, None), abs=1e-15)


def test_smooth_abs_is_close_and_differentiable():
    c = coefficients.load("hong2022")
    s = np.array([0, 0, 5, 0.0, 0.4, -0.2, 0.1, 0.3])
    exact = state_derivative(s, (5.0, 0.0, 0.0), c)
    smooth = state_derivative(s, (5.0, 0.0, 0.0), c, smooth_abs=1e-4)
    np.testing.assert_allclose(smooth, exact, atol=1e-5)
    x = ca.SX.sym("x", 8)
    jac = ca.Function("j", [x], [ca.jacobian(state_derivative(x, [0, 0, 0], c, smooth_abs=1e-3), x)])
    assert np.all(np.isfinite(np.asarray(jac(np.zeros(8)))))


def test_symbolic_coefficients_are_parameters():
    # The same function accepts symbolic coefficients (e.g. for identification or adaptive MPC).
    c = coefficients.load("hong2022")
    p = {n: ca.SX.sym(n) for n in coefficients.NUMERIC_NAMES}

    class Sym:
        pass

    sym = Sym()
    for n, v in p.items():
        setattr(sym, n, v)
    x = ca.SX.sym("x", 8)
    f = ca.Function("f", [x, *p.values()], [state_derivative(x, [1.0, 2.0, 0.1], sym, 0.5)])
    s = np.array([0, 0, 5, 0.3, 0.4, -0.2, 0.1, 0.3])
    out = np.asarray(f(s, *[getattr(c, n) for n in p])).ravel()
    np.testing.assert_allclose(out, state_derivative(s, [1.0, 2.0, 0.1], c, 0.5), rtol=1e-12)


def test_state_layout_constants():
    assert dynamics.STATE_NAMES == ("x", "y", "z", "psi", "u", "v", "w", "r")
    assert (dynamics.IU, dynamics.IR) == (4, 7)
