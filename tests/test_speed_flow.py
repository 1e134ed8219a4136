"""The fast paths of the wave-flow integrator compute what the plain definitions compute, and stay fast.

The batch integrator and the flows take shortcuts for speed (``benchmarks/env_speed.py``): a flow uniform in space
evaluated at two stage times per RK4 sub-step, the step's two flow evaluations as one (2, N) evaluation, per-vehicle
inputs in one row-contiguous table, StepFlow coefficients as (3, N) arrays. Each is checked here against the plain
form (per vehicle on floats, or the scalar RK4), bit for bit where the arithmetic is the same.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import auv_env  # noqa: F401
import coefficients
from auv_env.ops import FLOAT_OPS, ArrayOps
from auv_env.physics import dynamics
from auv_env.physics.waves import StepFlow, Waves

N = 40  # more vehicles than the batch integrator's float tail (16)


def _batch(seed: int = 0, n: int = N):
    """Random states, inputs, plants and a JONSWAP sea state for n vehicles (arrays) - the hard level's ranges."""
    rng = np.random.default_rng(seed)
    nominal = coefficients.load("hong2022")
    from auv_env.scenarios.randomization import Randomization

    plants = [Randomization.from_config(0.5).sample(nominal, rng) for _ in range(n)]
    params = dynamics.ModelParameters(*(np.array(col) for col in zip(*(dynamics.model_parameters(c) for c in plants))))
    state = [np.zeros(n), np.zeros(n), rng.uniform(1.0, 15.0, n), rng.uniform(-3, 3, n), rng.uniform(-1.0, 1.0, n),
             rng.uniform(-0.5, 0.5, n), rng.uniform(-0.5, 0.5, n), rng.uniform(-1.5, 1.5, n)]
    tau = [rng.uniform(-40, 40, n), rng.uniform(-40, 40, n), rng.uniform(-6.4, 6.4, n)]
    waves = Waves(height=1.0, period=6.0, spectrum="jonswap", components=8)
    wave_state = tuple(np.array(col) for col in zip(*(waves.reset(rng) for _ in range(n))))
    return state, tau, params, rng.uniform(-5, 5, n), waves, wave_state, rng.uniform(0.0, 50.0, n)


def _row(values, j):
    return [float(v[j]) if isinstance(v, np.ndarray) else float(v) for v in values]


def test_step_flow_on_arrays_equals_each_vehicle_on_floats():
    rng = np.random.default_rng(1)
    start, end = tuple(rng.normal(size=(6, N))), tuple(rng.normal(size=(6, N)))
    start = (*start[:2], 0.0, *start[3:])  # a shared scalar component (still water vertically) broadcasts
    t0 = rng.uniform(0, 50, N)
    batch = StepFlow(start, end, t0, 0.2)
    assert batch.coefficients[0].shape == (3, N)
    t = t0 + rng.uniform(0, 0.2, N)
    velocity, rate = batch.at(None, t)
    for j in range(N):
        single = StepFlow(tuple(_row(start, j)), tuple(_row(end, j)), float(t0[j]), 0.2)
        v, a = single.at(FLOAT_OPS, float(t[j]))
        assert [float(c[j]) for c in velocity] == list(v) and [float(c[j]) for c in rate] == list(a)
    # values / with_values round trip, as the batch integrator's table uses them (a block of rows, or floats)
    block = np.array(batch.values)
    again = batch.with_values(block).at(None, t)
    assert all(np.array_equal(a, b) for a, b in zip((*velocity, *rate), (*again[0], *again[1])))
    one = batch.with_values(block[:, 3].tolist()).at(FLOAT_OPS, float(t[3]))
    assert list(one[0]) == [float(c[3]) for c in velocity]


def test_uniform_flow_is_evaluated_twice_per_substep_and_carries_across_calls():
    """k2 and k3 share the middle time, k1 takes the previous end: 2 n + 1 evaluations for n sub-steps; n one-step
    calls that carry the flow give exactly the n-step call (what the batch integrator does)."""
    state, tau, params, d, waves, _, _ = _batch()
    j = 5
    s, t, p = _row(state, j), _row(tau, j), dynamics.ModelParameters(*_row(params, j))
    flow = StepFlow(tuple(np.random.default_rng(2).normal(size=6) * 0.1), (0.1, 0.0, 0.02, 0.05, -0.1, 0.0), 3.0, 0.2)
    calls = []
    original = flow.at

    class Counting:
        def at(self, ops, time):
            calls.append(time)
            return original(ops, time)

    n = 6
    whole = dynamics.rk4_components(FLOAT_OPS, s, t, p, 0.2, float(d[j]), Counting(), abs, n, 3.0)
    assert len(calls) == 2 * n + 1
    carry, clock, out, h = [None], 3.0, s, 0.2 / n
    for _ in range(n):
        out = dynamics.rk4_components(FLOAT_OPS, out, t, p, h, float(d[j]), flow, abs, 1, clock, carry)
        clock = clock + h
    assert list(out) == list(whole)


def test_both_ends_of_the_step_flow_at_once_equal_two_evaluations():
    """core.Simulation._step_flow on a batch evaluates both ends on (2, N) arrays: bit for bit the two evaluations
    on (N,) arrays, and each vehicle's own on floats (to round-off: numpy's exp is not libm's)."""
    venv = gym.make_vec("auv_env/DepthHeading-v2", num_envs=N, vectorization_mode="vector_entry_point",
                        scenario="hard")
    venv.reset(seed=4)
    for _ in range(3):
        venv.step(np.random.default_rng(0).uniform(-1, 1, (N, 3)).astype(np.float32))
    u = venv.unwrapped
    sim, st, ops = u.simulation, u._sim, u._ops
    cur = sim.current.value(ops, st.current, st.t)
    batch = sim._step_flow(ops, st.state, cur, st.stress["waves"], st.t)
    s, flow, dt = st.state, sim._flow(cur, st.stress["waves"]), sim.dt
    c, sn = np.cos(s[3]), np.sin(s[3])
    xdot, ydot, zdot = s[4] * c - s[5] * sn, s[4] * sn + s[5] * c, s[6]
    start = flow.flow(ops, st.t, s[0], s[1], s[2], xdot, ydot, zdot)
    end = flow.flow(ops, st.t + dt, s[0] + dt * xdot, s[1] + dt * ydot, s[2] + dt * zdot, xdot, ydot, zdot)
    two = StepFlow(start, end, st.t, dt)
    assert all(np.array_equal(a, b) for a, b in zip(batch.values, two.values))
    for j in (0, 17, N - 1):
        single = sim._step_flow(FLOAT_OPS, _row(s, j), _row(cur, j), _row(st.stress["waves"], j), float(st.t[j]))
        np.testing.assert_allclose(single.values, [np.broadcast_to(v, (N,))[j] for v in batch.values], rtol=1e-13,
                                   atol=1e-15)


@pytest.mark.parametrize("evaluation", ["step", "stage"])
def test_batch_integrator_in_waves_equals_each_vehicle(evaluation):
    """The compacting batch integrator (sorted rows, one input table, float tail) in a wave flow - the step's
    interpolant or the exact flow at every stage - gives every vehicle the step it gets alone."""
    state, tau, params, d, waves, wave_state, t = _batch(seed=3)
    flow_b = waves.bind(wave_state)
    if evaluation == "step":
        ops = ArrayOps(N)
        c, sn = np.cos(state[3]), np.sin(state[3])
        xdot, ydot = state[4] * c - state[5] * sn, state[4] * sn + state[5] * c
        ends = [flow_b.flow(ops, t + k * 0.2, state[0] + k * 0.2 * xdot, state[1] + k * 0.2 * ydot,
                            state[2] + k * 0.2 * state[6], xdot, ydot, state[6]) for k in (0, 1)]
        flow_b = StepFlow(*ends, t, 0.2)
    out = dynamics.integrate_components(ArrayOps(N), state, tau, params, 0.2, d, None, flow=flow_b, time=t)
    for j in range(N):
        flow_j = flow_b.with_values(_row(flow_b.values, j))
        single = dynamics.integrate_components(FLOAT_OPS, _row(state, j), _row(tau, j),
                                               dynamics.ModelParameters(*_row(params, j)), 0.2, float(d[j]), None,
                                               flow=flow_j, time=float(t[j]))
        np.testing.assert_allclose([c[j] for c in out], single, rtol=1e-12, atol=1e-12)


def test_batch_integrator_works_on_contiguous_rows(monkeypatch):
    """Every per-vehicle array that reaches Eq. 3 in the batch integrator has unit stride (a column-major input
    table once made every operation strided and the waves' path 2-3x slower)."""
    state, tau, params, d, waves, wave_state, t = _batch(seed=5, n=300)
    ops = ArrayOps(300)
    strided = []
    original = dynamics._equations_of_motion

    def checking(ops_, psi, u, v, w, r, t_, p, d_, current, absf, acceleration=None, trig=None):
        for a in (psi, u, v, w, r, *t_, *p, d_, *(current or ()), *(acceleration or ())):
            if isinstance(a, np.ndarray) and a.ndim and a.strides[-1] != a.itemsize:
                strided.append(a.strides)
        return original(ops_, psi, u, v, w, r, t_, p, d_, current, absf, acceleration, trig)

    monkeypatch.setattr(dynamics, "_equations_of_motion", checking)
    rng = np.random.default_rng(0)
    flow = StepFlow(tuple(rng.normal(size=(6, 300)) * 0.1), tuple(rng.normal(size=(6, 300)) * 0.1), t, 0.2)
    dynamics.integrate_components(ops, state, tau, params, 0.2, d, None, flow=flow, time=t)
    dynamics.integrate_components(ops, state, tau, params, 0.2, d, (0.2, -0.1, 0.0))
    assert not strided


class _ShearFlow:
    """A flow that varies in time and depth with arithmetic only (no exp, unlike the waves): numpy and floats agree
    bit for bit, so the non-uniform path of the batch integrator can be checked exactly."""

    def __init__(self, values):
        self.values = tuple(values)

    def with_values(self, values):
        return _ShearFlow(values)

    def flow(self, ops, t, x, y, z, xdot=None, ydot=None, zdot=None):
        base, shear = self.values
        rate = 0.0 if zdot is None else shear * zdot  # along the path: d/dt + zdot d/dz
        return (base + shear * z + 0.01 * t, 0.5 * base - shear * z, 0.0, 0.01 + rate, -rate, 0.0)


@pytest.mark.parametrize("water", ["still", "current", "step flow", "shear flow"])
def test_batch_integrator_rows_equal_each_vehicle_bit_for_bit(water, monkeypatch):
    """Without transcendental flow terms every row of the compacting batch integrator is the float path's step
    exactly - also the stiff rows that take their first sub-steps on arrays and finish in the float tail (their
    sub-step length and sub-step times are carried over, never recomputed as ``(h n) / n`` or ``(t + k h) + i h``,
    which are not always the same floats)."""
    state, tau, params, d, _, _, t = _batch(seed=3)
    rng = np.random.default_rng(7)
    flows = {"step flow": StepFlow(tuple(rng.normal(size=(6, N)) * 0.2), tuple(rng.normal(size=(6, N)) * 0.2), t, 0.2),
             "shear flow": _ShearFlow((rng.normal(size=N) * 0.3, rng.normal(size=N) * 0.05))}
    current = (0.5, 0.5, 0.0) if water == "current" else None
    kwargs = {"flow": flows[water], "time": t} if water in flows else {}
    # the float tail must be reached part-way with a sub-step length that (h n) / n would not give back
    recomputed = []
    for name, at in (("rk4_components", 8), ("rk4_flow_components", 9)):
        original = getattr(dynamics, name)

        def spy(*args, _original=original, _at=at, **kw):
            h = kw.get("h")
            if isinstance(h, float) and args[4] / args[_at] != h:
                recomputed.append(h)
            return _original(*args, **kw)

        monkeypatch.setattr(dynamics, name, spy)
    out = dynamics.integrate_components(ArrayOps(N), state, tau, params, 0.2, d, current, **kwargs)
    monkeypatch.undo()
    assert recomputed
    for j in range(N):
        kj = {"flow": kwargs["flow"].with_values(_row(kwargs["flow"].values, j)), "time": float(t[j])} if kwargs else {}
        single = dynamics.integrate_components(FLOAT_OPS, _row(state, j), _row(tau, j),
                                               dynamics.ModelParameters(*_row(params, j)), 0.2, float(d[j]), current,
                                               **kj)
        assert [c[j] for c in out] == list(single), j
