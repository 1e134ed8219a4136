"""Stressor processes and specs: statistics from long samples against their definitions and closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import optimize, stats

import coefficients
from auv_env.ops import FLOAT_OPS, ArrayOps
from auv_env.physics.disturbances import FlowSum, UniformFlow, make_current, make_sway_disturbance
from auv_env.physics.thrusters import ThrusterLayout
from auv_env.physics.waves import GRAVITY, Waves, jonswap, make_waves, wave_number
from auv_env.scenarios import LEVELS, level_table, make_loads, make_mismatch, make_thruster_faults
from auv_env.scenarios.faults import thruster_group
from auv_env.scenarios.levels import TASK_NAMES

# -- current -----------------------------------------------------------------------------------------------------


def _run_current(spec, n=4000, steps=400, dt=0.5, seed=0):
    process = make_current(spec)
    rng = np.random.default_rng(seed)
    states = [process.reset(rng) for _ in range(n)]
    state = tuple(np.array(col) for col in zip(*states))
    ops = ArrayOps(n)
    values = []
    for k in range(steps):
        values.append(process.value(ops, state, k * dt))
        noise = rng.standard_normal((process.n_noise, n))
        state = process.step(ops, state, k * dt, dt, list(noise))
    return process, np.array([[np.broadcast_to(c, (n,)) for c in v] for v in values]), state


def test_gauss_markov_current_speed_and_correlation():
    spec = {"kind": "gauss_markov", "mean_speed": 0.4, "speed_std": 0.05, "speed_time_constant": 20.0,
            "speed_bounds": (0.0, 0.7), "direction_std": 0.3, "direction_time_constant": 30.0}
    _, values, _ = _run_current(spec, steps=200, dt=0.5)
    speed = np.hypot(values[:, 0], values[:, 1])  # (steps, n)
    assert speed.mean() == pytest.approx(0.4, abs=0.003)
    assert speed.std() == pytest.approx(0.05, rel=0.05)
    lag = 40  # 20 s = one speed time constant
    dev = speed - 0.4
    rho = np.mean(dev[:-lag] * dev[lag:]) / np.mean(dev * dev)
    assert rho == pytest.approx(math.exp(-1.0), abs=0.03)
    # direction drifts about the per-episode mean with direction_std
    direction = np.arctan2(values[:, 1], values[:, 0])
    drift = (direction - direction[0] + math.pi) % (2 * math.pi) - math.pi
    # the difference of two stationary OU samples 99.5 s apart: var = 2 s^2 (1 - exp(-99.5 / 30))
    expected = 0.3 * math.sqrt(2 * (1 - math.exp(-(199 * 0.5) / 30.0)))
    assert drift[-1].std() == pytest.approx(expected, rel=0.05)
    assert np.abs(np.mean(np.exp(1j * direction[0]))) < 0.05  # mean direction uniform per episode


def test_gauss_markov_current_step_change_and_vertical_component():
    spec = {"kind": "gauss_markov", "mean_speed": 0.5, "speed_std": 0.01, "speed_bounds": (0.0, 0.7),
            "direction_std": 0.01, "step_time": (10.0, 20.0), "step_speed": 0.1, "step_angle": math.pi / 3,
            "vertical_std": 0.05, "vertical_time_constant": 30.0}
    process, values, state = _run_current(spec, n=2000, steps=100, dt=0.5)
    assert process.state_dim == 6 and process.n_noise == 3
    step_times = state[3]
    assert stats.kstest((step_times - 10.0) / 10.0, "uniform").pvalue > 1e-3
    t = np.arange(100)[:, None] * 0.5
    speed = np.hypot(values[:, 0], values[:, 1])
    before, after = speed[t < step_times - 1.0], speed[t > step_times + 1.0]
    assert before.mean() == pytest.approx(0.5, abs=0.005) and after.mean() == pytest.approx(0.6, abs=0.005)
    direction = np.unwrap(np.arctan2(values[:, 1], values[:, 0]), axis=0)
    turn = direction[-1] - direction[0]
    assert np.all(np.abs(np.abs(turn) - math.pi / 3) < 0.1)
    assert np.mean(turn > 0) == pytest.approx(0.5, abs=0.05)  # clockwise or anticlockwise, equally likely
    assert values[:, 2].std() == pytest.approx(0.05, rel=0.05)


def test_current_defaults_draw_what_they_always_drew():
    # The extended process with the new options off must consume exactly the old draws (bit-identical episodes).
    process = make_current("gauss_markov")
    a, b = np.random.default_rng(3), np.random.default_rng(3)
    state = process.reset(a)
    expected = (min(max(0.15 + 0.05 * b.standard_normal(), 0.0), 0.5), 0.2 * b.standard_normal(),
                b.uniform(-math.pi, math.pi))
    assert state == pytest.approx(expected, abs=0) and a.random() == b.random()
    assert process.state_dim == 3 and process.n_noise == 2


@pytest.mark.parametrize("spec, match", [
    ({"kind": "gauss_markov", "mean_speed": 0.9, "speed_bounds": (0.0, 1.5)}, "speed_bounds"),
    ({"kind": "gauss_markov", "step_speed": 0.1}, "step_time"),
    ({"kind": "gauss_markov", "vertical_std": 0.5}, "vertical_std"),
    ({"kind": "constant", "speed": (0.0, 2.0)}, "speed"),
    ({"kind": "gauss_markov", "mean_speed": True}, "mean_speed"),
])
def test_current_rejects_out_of_range(spec, match):
    with pytest.raises(ValueError, match=match):
        make_current(spec)


def test_processes_accept_numpy_scalars_and_reject_excess_force():
    assert make_current({"kind": "gauss_markov", "mean_speed": np.float32(0.3)}).mean_speed == pytest.approx(0.3)
    assert make_sway_disturbance({"kind": "ou", "std": np.int64(3)}).std == 3.0
    with pytest.raises(ValueError, match="std"):
        make_sway_disturbance({"kind": "ou", "std": 100.0})


# -- waves -------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("water_depth", [None, 30.0])
def test_dispersion_relation_matches_a_root_finder(water_depth):
    for period in (3.0, 6.0, 12.0):
        w = 2 * math.pi / period
        h = 1e9 if water_depth is None else water_depth
        reference = optimize.brentq(lambda k, h=h, w=w: GRAVITY * k * math.tanh(k * h) - w * w, 1e-8, 10.0, xtol=1e-14)
        assert wave_number(w, water_depth) == pytest.approx(reference, rel=1e-10)


@pytest.mark.parametrize("water_depth", [None, 25.0])
def test_regular_wave_orbital_velocity_matches_airy_at_two_depths(water_depth):
    waves = Waves(height=1.0, period=6.0, direction=0.4, spectrum="regular", water_depth=water_depth)
    state = waves.reset(np.random.default_rng(0))
    flow = waves.bind(state)
    w = 2 * math.pi / 6.0
    k = wave_number(w, water_depth)
    t = np.linspace(0.0, 6.0, 2001)
    ops = ArrayOps(t.size)
    for z in (2.0, 12.0):
        v_n, v_e, v_d, *_ = flow.flow(ops, t, 3.0 + 0 * t, -2.0 + 0 * t, z + 0 * t)
        horizontal = np.hypot(v_n, v_e)
        if water_depth is None:
            amp_h = amp_v = 0.5 * w * math.exp(-k * z)
        else:
            h = water_depth
            amp_h = 0.5 * w * math.cosh(k * (h - z)) / math.sinh(k * h)
            amp_v = 0.5 * w * math.sinh(k * (h - z)) / math.sinh(k * h)
        assert horizontal.max() == pytest.approx(amp_h, rel=1e-4)
        assert np.abs(v_d).max() == pytest.approx(amp_v, rel=1e-4)
        # horizontal velocity is along the travel direction
        assert np.allclose(np.arctan2(v_e, v_n)[horizontal > 0.5 * amp_h] % math.pi, 0.4, atol=1e-9)


def test_wave_flow_is_divergence_free_and_its_acceleration_is_the_time_derivative():
    waves = Waves(height=2.0, period=8.0, direction=-1.0, spectrum="jonswap", components=12, water_depth=40.0)
    flow = waves.bind(waves.reset(np.random.default_rng(5)))
    t, x, y, z, eps = 7.3, 4.0, -3.0, 6.0, 1e-4

    def f(t_, x_, y_, z_):
        return np.array(flow.flow(FLOAT_OPS, t_, x_, y_, z_))

    div = ((f(t, x + eps, y, z)[0] - f(t, x - eps, y, z)[0]) + (f(t, x, y + eps, z)[1] - f(t, x, y - eps, z)[1])
           + (f(t, x, y, z + eps)[2] - f(t, x, y, z - eps)[2])) / (2 * eps)
    assert abs(div) < 1e-7
    dv_dt = (f(t + eps, x, y, z)[:3] - f(t - eps, x, y, z)[:3]) / (2 * eps)
    np.testing.assert_allclose(f(t, x, y, z)[3:], dv_dt, atol=1e-7)
    # along a moving vehicle's path: the total derivative of v(t, p + V t)
    vel = np.array([0.8, -0.4, 0.3])
    along = (f(t + eps, *(np.array([x, y, z]) + eps * vel))[:3] - f(t - eps, *(np.array([x, y, z]) - eps * vel))[:3])
    moving = np.array(flow.flow(FLOAT_OPS, t, x, y, z, *vel))
    np.testing.assert_allclose(moving[:3], f(t, x, y, z)[:3], atol=0)
    np.testing.assert_allclose(moving[3:], along / (2 * eps), atol=1e-7)


def test_jonswap_components_give_the_significant_height():
    waves = Waves(height=2.0, period=8.0, spectrum="jonswap", components=32)
    state = waves.reset(np.random.default_rng(1))
    amplitudes = np.array(state[1::4])
    assert 4.0 * math.sqrt(0.5 * np.sum(amplitudes**2)) == pytest.approx(2.0, rel=1e-12)
    # the shape follows the spectrum: m0 of the density over a wide band is Hs^2 / 16 (DNV normalisation)
    omega = np.linspace(0.2, 6.0, 20001)
    m0 = np.trapezoid(jonswap(omega, 2.0, 8.0), omega)
    assert 4.0 * math.sqrt(m0) == pytest.approx(2.0, rel=0.02)


@pytest.mark.parametrize("spec, match", [
    ({"height": 0.0}, "height"), ({"height": 3.0, "period": 2.0}, "breaking"), ({"period": True}, "period"),
    ({"spectrum": "pm"}, "spectrum"), ({"heigth": 1.0}, "unknown"), ({"water_depth": 0.1}, "water_depth"),
])
def test_waves_reject_bad_specs(spec, match):
    with pytest.raises(ValueError, match=match):
        make_waves(spec)


def test_flows_add():
    a, b = UniformFlow(0.1, 0.2, 0.0), UniformFlow(-0.3, 0.1, 0.05)
    assert FlowSum((a, b)).flow(FLOAT_OPS, 0.0, 0.0, 0.0, 5.0) == pytest.approx((-0.2, 0.3, 0.05, 0, 0, 0))


# -- mismatch, loads, faults -------------------------------------------------------------------------------------


def test_mismatch_factors_are_independent_and_log_uniform():
    nominal = coefficients.load("hong2022")
    mismatch = make_mismatch({"k": 2.0, "mass": True, "I_z": True, "thrust_gain": True})
    rng = np.random.default_rng(0)
    samples = [mismatch.sample(nominal, rng) for _ in range(2000)]
    names = mismatch.names
    logs = np.array([[math.log(getattr(c, n) / getattr(nominal, n)) for n in names] + [math.log(g)]
                     for c, g in samples]) / math.log(2.0)
    for j in range(logs.shape[1]):
        assert stats.kstest((logs[:, j] + 1.0) / 2.0, "uniform").pvalue > 1e-3, names[j] if j < len(names) else "gain"
    corr = np.corrcoef(logs.T)
    assert np.max(np.abs(corr - np.eye(len(corr)))) < 0.1
    c0 = samples[0][0]
    assert c0.weight == nominal.weight and c0.buoyancy == nominal.buoyancy
    assert make_mismatch(1.0) is None and make_mismatch(None) is None
    with pytest.raises(ValueError, match="k"):
        make_mismatch(10.0)
    with pytest.raises(ValueError, match="k"):
        make_mismatch(True)


def test_loads_range_and_distribution():
    loads = make_loads({"surge": 0.3, "heave": 0.1, "yaw": 0.2})
    authority = ThrusterLayout.default().wrench_limits[0]
    rng = np.random.default_rng(2)
    draws = np.array([loads.sample(rng, tuple(authority)) for _ in range(4000)])
    bounds = np.array([0.3, 0.1, 0.2]) * authority
    assert np.all(np.abs(draws) <= bounds)
    for j in range(3):
        assert stats.kstest(draws[:, j] / bounds[j], "uniform", args=(-1, 2)).pvalue > 1e-3
    extreme = make_loads({"surge": 0.3, "distribution": "bounds"})
    assert {abs(v[0]) for v in (extreme.sample(rng, tuple(authority)) for _ in range(50))} == {0.3 * authority[0]}
    with pytest.raises(ValueError, match="surge"):
        make_loads({"surge": 0.8})
    assert make_loads(0.0) is None


def test_fault_timing_gains_and_groups():
    layout = ThrusterLayout.default()
    assert thruster_group(layout, "horizontal") == (0, 1) and thruster_group(layout, "vertical") == (2, 3)
    faults = make_thruster_faults({"gain_spread": 0.1, "weak_loss": 0.3, "failure": 0.0,
                                   "failure_time": (10.0, 40.0), "group": "horizontal"})
    rng = np.random.default_rng(4)
    episodes = [faults.sample(rng, layout) for _ in range(3000)]
    times = np.array([e.failure_time for e in episodes])
    assert stats.kstest((times - 10.0) / 30.0, "uniform").pvalue > 1e-3
    for e in episodes[:200]:
        failed = [i for i in range(4) if e.gains_after[i] != e.gains[i]]
        assert len(failed) == 1 and failed[0] in (0, 1) and e.gains_after[failed[0]] == 0.0
        assert all(0.9 * 0.7 - 1e-12 <= g <= 1.1 for g in e.gains)
    weak = np.array([np.argmin(np.array(e.gains) / 1.1) for e in episodes])
    assert set(weak.tolist()) <= {0, 1} and abs(np.mean(weak == 0) - 0.5) < 0.05
    with pytest.raises(ValueError, match="failure"):
        make_thruster_faults({"failure": 1.0})
    with pytest.raises(ValueError, match="group"):
        make_thruster_faults({"weak_loss": 0.2, "group": "lateral"})
    assert make_thruster_faults({}) is None


# -- levels ------------------------------------------------------------------------------------------------------


def test_level_tables_are_ordered():
    for task in TASK_NAMES:
        rows = [level_table(task, level) for level in LEVELS]
        assert rows[0]["delay"] == 0 and rows[0]["mismatch"] is None and rows[0]["navigation"] is None
        delays = [r["delay"] for r in rows]
        ks = [r["mismatch"] or 1.0 for r in rows]
        loads = [r["loads"] or 0.0 for r in rows]
        assert delays == sorted(delays) and ks == sorted(ks) and loads == sorted(loads)
        speeds = [0.0 if not isinstance(r["current"], dict) else r["current"]["mean_speed"] for r in rows[1:]]
        assert speeds == sorted(speeds)
    assert level_table("auv_env/Waypoint-v1", "hard") == level_table("waypoint", "hard")
    with pytest.raises(ValueError, match="scenario"):
        level_table("waypoint", "insane")


def test_step_flow_interpolates_the_ends_and_is_exact_for_cubics():
    from auv_env.physics.waves import StepFlow

    def cubic(s):  # a cubic in time and its derivative, per NED axis
        return (np.array([0.1 + 0.5 * s - 2.0 * s**3, -0.2 + s * s, 0.05 * s]),
                np.array([0.5 - 6.0 * s * s, 2.0 * s, 0.05]))

    (v0, a0), (v1, a1) = cubic(0.0), cubic(0.2)
    flow = StepFlow((*v0, *a0), (*v1, *a1), 3.0, 0.2)
    for s in (0.0, 0.05, 0.13, 0.2):
        v, a = cubic(s)
        np.testing.assert_allclose(flow.flow(FLOAT_OPS, 3.0 + s, 0.0, 0.0, 0.0), (*v, *a), atol=1e-12)
