"""Navigation sensors (auv_env.sensing.navigation) and the navigation filter (auv_env.sensing.ekf).

Statistical checks use bounds from the sample size (chi-square for variances, normal/binomial for means and
rates) at a two-sided level of 1e-6, on fixed seeds.
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy import stats

from auv_env.ops import FLOAT_OPS, ArrayOps, wrap_angle
from auv_env.sensing import MEASUREMENT_NAMES, NAV_STATE_NAMES, PRESETS, Navigation, make_navigation

ALPHA = 1e-6
Z = stats.norm.ppf(1 - ALPHA / 2)
DT = 0.2
TRUE = (3.0, -2.0, 7.0, 1.2, 0.8, 0.1, -0.05, 0.03)


def check_std(samples, sigma):
    """Sample std consistent with sigma (chi-square interval on the variance, known zero mean not assumed)."""
    x = np.asarray(samples, dtype=float)
    n = x.size
    lo, hi = stats.chi2.ppf([ALPHA / 2, 1 - ALPHA / 2], n - 1)
    q = (n - 1) * x.var(ddof=1) / sigma ** 2
    assert lo <= q <= hi, f"sample std {x.std(ddof=1):.5g} vs {sigma:.5g} (n={n})"


def check_mean(samples, mean, sigma):
    x = np.asarray(samples, dtype=float)
    assert abs(x.mean() - mean) <= Z * sigma / math.sqrt(x.size), f"mean {x.mean():.5g} vs {mean:.5g}"


def run_steps(nav, n_steps, seed=0, true=TRUE, episodes=1):
    """Measurements of a constant true state over n_steps per episode; list of (nav_state0, [measurements])."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(episodes):
        ns = nav.reset(rng, true)
        first = ns
        noise = rng.standard_normal((n_steps, nav.n_noise)).tolist()
        rows = []
        t = 0.0
        for k in range(n_steps):
            ns, est, m = nav.step(FLOAT_OPS, ns, true, t, DT, noise[k])
            t = (k + 1) * DT
            rows.append((m, est))
        out.append((first, rows))
    return out


# -- spec ------------------------------------------------------------------------------------------------
def test_make_navigation_forms():
    assert make_navigation(None) is None
    assert make_navigation("perfect") is None
    nav = make_navigation({"dvl_std": 0.04, "heading_std_deg": 3})
    assert nav.dvl_std == 0.04 and nav.heading_std == pytest.approx(3 * math.pi / 180)
    assert make_navigation(nav) is nav
    assert make_navigation("hard") == Navigation(**PRESETS["hard"])
    assert nav.position_init_std == nav.usbl_std
    d = nav.describe()
    assert d["kind"] == "sensors" and d["dvl_std"] == 0.04
    assert Navigation(**{k: v for k, v in d.items() if k != "kind"}) == nav
    with pytest.raises(dataclasses.FrozenInstanceError):
        nav.dvl_std = 1.0  # frozen
    assert len(NAV_STATE_NAMES) == nav.state_dim


@pytest.mark.parametrize(("key", "value"), [
    ("dvl_std", -0.01), ("dvl_scale", 0.5), ("dvl_dropout", 1.0), ("dvl_dropout", -0.1), ("depth_std", math.nan),
    ("heading_std_deg", 45), ("heading_bias_deg", -1), ("gyro_std", "0.1"), ("gyro_bias", True), ("usbl_std", 100),
    ("usbl_rate_hz", 20), ("position_init_std", math.inf),
])
def test_invalid_values_name_the_key(key, value):
    with pytest.raises(ValueError, match=key):
        make_navigation({key: value})


def test_unknown_keys_and_presets_rejected():
    with pytest.raises(ValueError, match="dvl_sigma"):
        make_navigation({"dvl_sigma": 0.1})
    with pytest.raises(ValueError, match="unknown preset 'medium'"):
        make_navigation("medium")
    with pytest.raises(ValueError, match="navigation"):
        make_navigation(3.0)


# -- sensor statistics -------------------------------------------------------------------------------------
def test_white_noise_stds():
    nav = Navigation(dvl_std=0.04, depth_std=0.1, heading_std_deg=3.0, gyro_std=0.01, usbl_rate_hz=0.0)
    (_, rows), = run_steps(nav, 20_000)
    m = {k: np.array([row[0][k] for row in rows]) for k in MEASUREMENT_NAMES}
    for key, i, sigma in (("dvl_u", 4, 0.04), ("dvl_v", 5, 0.04), ("dvl_w", 6, 0.04), ("depth", 2, 0.1),
                          ("yaw_rate", 7, 0.01)):
        check_std(m[key] - TRUE[i], sigma)
        check_mean(m[key], TRUE[i], sigma)
    e_psi = wrap_angle(m["heading"] - TRUE[3])
    check_std(e_psi, nav.heading_std)
    check_mean(e_psi, 0.0, nav.heading_std)
    assert np.all((m["heading"] >= -math.pi) & (m["heading"] < math.pi))
    assert np.all(m["dvl_valid"] == 1.0) and np.all(m["fix_valid"] == 0.0)


def test_per_episode_biases_and_scale_factor():
    nav = Navigation(dvl_scale=0.007, heading_bias_deg=1.0, gyro_bias=0.005)
    rng = np.random.default_rng(1)
    states = np.array([nav.reset(rng, TRUE) for _ in range(4000)])
    idx = {name: i for i, name in enumerate(NAV_STATE_NAMES)}
    for key, sigma in (("dvl_scale_error", 0.007), ("heading_bias", nav.heading_bias), ("gyro_bias", 0.005)):
        check_std(states[:, idx[key]], sigma)
        check_mean(states[:, idx[key]], 0.0, sigma)
    # the first fix comes uniformly within one period
    first = states[:, idx["next_fix_time"]]
    assert first.min() >= 0.0 and first.max() < 1.0
    assert stats.kstest(first, "uniform").pvalue > ALPHA
    # launch fix: position error std = position_init_std
    check_std(states[:, 0] - TRUE[0], nav.position_init_std)


def test_biases_and_scale_in_readings():
    """Within an episode the readings carry that episode's bias and scale factor."""
    nav = Navigation(dvl_std=0.04, dvl_scale=0.05, heading_std_deg=3.0, heading_bias_deg=5.0, gyro_std=0.01,
                     gyro_bias=0.02, usbl_rate_hz=0.0)
    (first, rows), = run_steps(nav, 20_000, seed=3)
    scale, hb, gb = first[10], first[11], first[12]
    assert abs(scale) > 0.005 and abs(hb) > 0.005 and abs(gb) > 0.002  # this seed draws visible errors
    dvl_u = np.array([r[0]["dvl_u"] for r in rows])
    check_mean(dvl_u, (1 + scale) * TRUE[4], 0.04)
    check_mean(wrap_angle(np.array([r[0]["heading"] for r in rows]) - TRUE[3]), hb, nav.heading_std)
    check_mean(np.array([r[0]["yaw_rate"] for r in rows]), TRUE[7] + gb, 0.01)


@pytest.mark.parametrize("p", [0.05, 0.3])
def test_dvl_dropout_rate_and_hold(p):
    nav = Navigation(dvl_dropout=p, usbl_rate_hz=0.0)
    (_, rows), = run_steps(nav, 20_000, seed=4)
    valid = np.array([r[0]["dvl_valid"] for r in rows])
    n = valid.size
    drops = int((valid == 0).sum())
    assert abs(drops - n * p) <= Z * math.sqrt(n * p * (1 - p))
    # during a dropout the readings read 0 and the onboard solution holds the last valid velocity
    for k in range(1, n):
        m, est = rows[k]
        if m["dvl_valid"] == 0.0:
            assert m["dvl_u"] == m["dvl_v"] == m["dvl_w"] == 0.0
            assert est[4:7] == rows[k - 1][1][4:7]
        else:
            assert est[4] == m["dvl_u"]


@pytest.mark.parametrize(("rate", "std"), [(1.0, 1.0), (0.3, 3.0), (10.0, 0.5)])
def test_usbl_fix_timing_and_noise(rate, std):
    nav = Navigation(usbl_std=std, usbl_rate_hz=rate)
    period = 1.0 / rate
    episodes = run_steps(nav, 600, seed=5, episodes=30)
    errors = []
    for first, rows in episodes:
        t0 = first[9]
        fixes = [k for k, (m, _) in enumerate(rows) if m["fix_valid"] == 1.0]
        # a fix arrives in the first step ending at or after each scheduled time t0 + j period
        scheduled = [math.ceil((t0 + j * period) / DT - 1e-9) - 1 for j in range(int((600 * DT - t0) / period) + 1)]
        expected = sorted({k for k in scheduled if k < 600})  # at most one fix per step
        assert fixes == expected
        for k in fixes:
            m = rows[k][0]
            errors += [m["fix_x"] - TRUE[0], m["fix_y"] - TRUE[1]]
        assert all(m["fix_x"] == 0.0 for m, _ in rows if m["fix_valid"] == 0.0)
    check_std(errors, std)
    check_mean(errors, 0.0, std)


def test_fix_blending_is_the_recursive_weighted_mean():
    """A vehicle at rest, noise-free DVL: the position is the precision-weighted mean of launch fix and fixes."""
    nav = Navigation(dvl_std=0.0, depth_std=0.0, heading_std_deg=0.0, gyro_std=0.0, usbl_std=0.5,
                     usbl_rate_hz=1.0, position_init_std=5.0)
    rest = (3.0, -2.0, 7.0, 1.2, 0.0, 0.0, 0.0, 0.0)
    (first, rows), = run_steps(nav, 200, seed=6, true=rest)
    fixes = [m["fix_x"] for m, _ in rows if m["fix_valid"] == 1.0]
    assert len(fixes) == 40
    w0, w = 1 / 25.0, 1 / 0.25
    expected = (first[0] * w0 + w * sum(fixes)) / (w0 + w * len(fixes))
    assert rows[-1][1][0] == pytest.approx(expected, rel=0, abs=1e-9)


def test_dead_reckoning_integrates_the_velocity():
    """Noise-free sensors, no fixes: the position follows the trapezoidal integral of R(psi) [u, v]."""
    nav = Navigation(dvl_std=0.0, depth_std=0.0, heading_std_deg=0.0, gyro_std=0.0, usbl_rate_hz=0.0,
                     position_init_std=0.0)
    s = (0.0, 0.0, 5.0, 0.3, 0.8, 0.1, 0.0, 0.0)
    (first, rows), = run_steps(nav, 100, seed=0, true=s)
    vn = 0.8 * math.cos(0.3) - 0.1 * math.sin(0.3)
    ve = 0.8 * math.sin(0.3) + 0.1 * math.cos(0.3)
    assert rows[-1][1][0] == pytest.approx(100 * DT * vn, abs=1e-9)
    assert rows[-1][1][1] == pytest.approx(100 * DT * ve, abs=1e-9)


def test_position_estimate_tracks_truth_on_a_moving_vehicle():
    """Dead reckoning + fixes on a turning vehicle: the onboard error stays well below the raw fix error."""
    nav = Navigation(dvl_std=0.02, heading_std_deg=1.0, usbl_std=2.0, usbl_rate_hz=0.5)
    rng = np.random.default_rng(7)
    speed, rate = 0.8, 0.05
    s = [0.0, 0.0, 5.0, 0.0, speed, 0.0, 0.0, rate]
    ns = nav.reset(rng, s)
    errs, t = [], 0.0
    for k in range(3000):
        # exact kinematics of a constant turn
        psi0, s[3] = s[3], s[3] + rate * DT
        s[0] += speed / rate * (math.sin(s[3]) - math.sin(psi0))
        s[1] += speed / rate * (math.cos(psi0) - math.cos(s[3]))
        ns, est, _ = nav.step(FLOAT_OPS, ns, tuple(s), t, DT, rng.standard_normal(nav.n_noise).tolist())
        t += DT
        if k > 500:
            errs.append(math.hypot(est[0] - s[0], est[1] - s[1]))
    raw = 2.0 * math.sqrt(2)  # RMS horizontal error of one fix
    assert math.sqrt(np.mean(np.square(errs))) < 0.5 * raw


# -- determinism and backends ------------------------------------------------------------------------------
def test_determinism_per_seed():
    nav = make_navigation("extreme")
    a = run_steps(nav, 300, seed=11, episodes=2)
    b = run_steps(nav, 300, seed=11, episodes=2)
    c = run_steps(nav, 300, seed=12, episodes=2)
    assert a == b
    assert a != c


@pytest.mark.parametrize("preset", ["moderate", "hard", "extreme"])
def test_float_and_array_backends_agree_exactly(preset):
    nav = Navigation(**{**PRESETS[preset], "gyro_bias": 0.01, "usbl_rate_hz": 3.0})
    n = 4
    rng = np.random.default_rng(2)
    trues = [tuple(float(v) for v in rng.normal(size=8)) for _ in range(n)]
    singles = [nav.reset(rng, s) for s in trues]
    batch = tuple(np.array([ns[j] for ns in singles]) for j in range(nav.state_dim))
    ops = ArrayOps(n)
    true_arr = tuple(np.array([s[j] for s in trues]) for j in range(8))
    t_arr = np.zeros(n)
    t = 0.0
    for k in range(200):
        noise = rng.standard_normal((n, nav.n_noise))
        before = tuple(a.copy() for a in true_arr)
        batch, est_b, m_b = nav.step(ops, batch, true_arr, t_arr, DT, [noise[:, j] for j in range(nav.n_noise)])
        assert all(np.array_equal(a, b) for a, b in zip(before, true_arr))  # the truth is only read
        for i in range(n):
            singles[i], est, m = nav.step(FLOAT_OPS, singles[i], trues[i], t, DT, noise[i].tolist())
            assert singles[i] == tuple(float(c[i]) for c in batch)
            assert est == tuple(float(c[i]) for c in est_b)
            assert m == {key: float(v[i]) for key, v in m_b.items()}
        t_arr = t_arr + DT
        t = t + DT


def test_initial_estimate_and_measurements():
    nav = make_navigation("hard")
    ns = nav.reset(np.random.default_rng(0), TRUE)
    est, m = nav.initial(ns)
    assert est == ns[:8]
    assert set(m) == set(MEASUREMENT_NAMES)
    assert m["fix_valid"] == 1.0 and m["fix_x"] == est[0] and m["heading"] == est[3]


# -- navigation filter (unit level; closed-loop checks are in test_fair_information.py) -------------------------
def _filter(nav=None):
    import coefficients
    from auv_env.sensing import NavigationFilter

    return NavigationFilter(nav or make_navigation("hard"), coefficients.load("hong2022"), DT)


def test_filter_jacobian_matches_finite_differences():
    from auv_env.physics import dynamics
    from auv_env.sensing import ekf

    f = _filter()
    x = np.array([1.0, 2.0, 5.0, 0.4, 0.9, 0.1, 0.05, 0.2, 3.0, -1.5, 0.5, 0.2, 0.01, 0.001, 0.003])
    tau = [20.0, -5.0, 1.0]
    n = dynamics.substeps_for(float(dynamics.stiffness_bound(FLOAT_OPS, x[:8].tolist(), f._params, None)), DT)
    assert n > 1  # the product of sub-step Jacobians is what is checked
    J = f.transition_jacobian(x, tau)

    def transition(z):
        wrench = [tau[0] + z[8], tau[1] + z[10], tau[2] + z[11]]
        vehicle = dynamics.rk4_step(z[:8], wrench, f.coefficients, DT, sway_disturbance=z[9], substeps=n)
        return np.concatenate([vehicle, [z[8], f._sway_decay * z[9], z[10], z[11]], z[12:]])

    h = 1e-6
    fd = np.column_stack([(transition(x + h * e) - transition(x - h * e)) / (2 * h) for e in np.eye(ekf.DIM)])
    np.testing.assert_allclose(J, fd, rtol=0, atol=1e-7)
    # and the mean goes through the env's integrator
    f.x, f.P = x.copy(), np.eye(ekf.DIM)
    f.predict(tau)
    wrench = (tau[0] + x[8], tau[1] + x[10], tau[2] + x[11])
    np.testing.assert_array_equal(f.x[:8], dynamics.integrate(x[:8], wrench, f.coefficients, DT, x[9]))


@pytest.mark.parametrize(("dvl_valid", "fix_valid"), [(1.0, 1.0), (0.0, 1.0), (1.0, 0.0), (0.0, 0.0)])
def test_filter_update_equals_the_information_form(dvl_valid, fix_valid):
    """One update against the textbook information form built here from the measurement equations."""
    from auv_env.sensing import ekf

    nav = make_navigation("hard")
    f = _filter(nav)
    rng = np.random.default_rng(8)
    A = rng.normal(size=(ekf.DIM, ekf.DIM))
    P0 = A @ A.T * 0.01 + np.eye(ekf.DIM) * 1e-3
    x0 = rng.normal(size=ekf.DIM) * 0.1
    x0[3] = 3.1  # near the wrap: the heading innovation must be wrapped
    f.x, f.P = x0.copy(), P0.copy()
    m = {"dvl_u": 0.5, "dvl_v": 0.05, "dvl_w": -0.02, "dvl_valid": dvl_valid, "depth": 0.3, "heading": -3.1,
         "yaw_rate": 0.02, "fix_x": 0.4, "fix_y": -0.3, "fix_valid": fix_valid}
    f.update(m)
    rows, z, std = [], [], []
    b_psi, b_r, s = 12, 13, 14

    def row(entries, value, predicted, sigma):
        h = np.zeros(ekf.DIM)
        for i, v in entries.items():
            h[i] = v
        rows.append(h)
        z.append(value - predicted)
        std.append(sigma)

    row({2: 1}, m["depth"], x0[2], nav.depth_std)
    row({3: 1, b_psi: 1}, x0[3] + x0[b_psi] + wrap_angle(m["heading"] - x0[3] - x0[b_psi]), x0[3] + x0[b_psi],
        nav.heading_std)
    row({7: 1, b_r: 1}, m["yaw_rate"], x0[7] + x0[b_r], nav.gyro_std)
    if dvl_valid:
        for i, key in ((4, "dvl_u"), (5, "dvl_v"), (6, "dvl_w")):
            row({i: 1 + x0[s], s: x0[i]}, m[key], (1 + x0[s]) * x0[i], nav.dvl_std)
    if fix_valid:
        row({0: 1}, m["fix_x"], x0[0], nav.usbl_std)
        row({1: 1}, m["fix_y"], x0[1], nav.usbl_std)
    H, y, Rinv = np.array(rows), np.array(z), np.diag(1 / np.square(std))
    P1 = np.linalg.inv(np.linalg.inv(P0) + H.T @ Rinv @ H)
    x1 = x0 + P1 @ H.T @ Rinv @ y
    np.testing.assert_allclose(f.P, P1, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(f.x, x1, rtol=1e-8, atol=1e-10)
