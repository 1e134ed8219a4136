"""Fair information: with navigation on, controllers see measurements through the navigation filter, not the truth.

Also the navigation filter (auv_env.sensing.ekf) on env rollouts: accuracy against the raw readings and
consistency (NEES against chi-square bounds).
"""

import math
import re

import gymnasium as gym
import numpy as np
import pytest
from scipy import stats
from stable_baselines3.common.vec_env import DummyVecEnv

import auv_env  # noqa: F401  (registers the ids)
from agents.base import plant_views
from agents.los_pid import LOSPIDController
from auv_env.env import AUVEnv
from auv_env.ops import wrap_angle
from auv_env.sensing import FilterSettings, NavigationFilter, make_navigation

WAYPOINT = "auv_env/Waypoint-v1"


def drive(env, controller, seed, steps):
    """Run ``steps`` control steps (or to the episode's end); yield after each step."""
    obs, _ = env.reset(seed=seed)
    for _ in range(steps):
        action, _ = controller.predict(obs)
        obs, _, terminated, truncated, info = env.step(action)
        yield action, info
        if terminated or truncated:
            return


def test_plant_view_never_reads_the_truth(monkeypatch):
    """The controller runs with the env's true-state and plant-coefficient attributes made unreadable."""
    env = gym.make(WAYPOINT, navigation="hard")
    ctrl = LOSPIDController(env)
    assert ctrl.information == "filter" and not ctrl.oracle
    obs, _ = env.reset(seed=0)
    u = env.unwrapped
    view = ctrl.views[0]

    def forbidden(self):
        raise AssertionError("a fair controller read the truth")

    truths = []
    for _ in range(40):
        truths.append(u.state)
        with monkeypatch.context() as m:
            m.setattr(AUVEnv, "state", property(forbidden))
            m.setattr(AUVEnv, "coefficients", property(forbidden))
            action, _ = ctrl.predict(obs)
            estimate = view.state()
        # the view's state is the filter's estimate: close to the truth, never equal to it
        assert np.all(estimate != truths[-1])
        assert abs(estimate[0] - truths[-1][0]) < 5.0
        obs, *_ = env.step(action)
    with pytest.raises(PermissionError, match="oracle"):
        view.coefficients()


def test_oracle_view_reads_the_truth():
    env = gym.make(WAYPOINT, navigation="hard", perturbation=0.2)
    ctrl = LOSPIDController(env)
    env.reset(seed=1)
    oracle = plant_views(env, oracle=True)[0]
    np.testing.assert_array_equal(oracle.state(), env.unwrapped.state)
    assert oracle.coefficients() == env.unwrapped.coefficients
    assert oracle.coefficients() != env.unwrapped.nominal_coefficients
    # a view not driven by a controller gives the onboard solution the observation is computed from
    plain = plant_views(env)[0]
    np.testing.assert_array_equal(plain.state(), env.unwrapped.navigation_estimate)
    assert ctrl.views[0].filter is not None and plain.filter is None


def test_without_navigation_the_view_is_the_truth():
    env = gym.make(WAYPOINT)
    ctrl = LOSPIDController(env)
    assert ctrl.information == "truth" and ctrl.views[0].filter is None
    for _ in drive(env, ctrl, seed=2, steps=5):
        view = ctrl.views[0]
        s = env.unwrapped.state
        np.testing.assert_array_equal(view.state(), s)
        m = view.measurements()
        assert (m["dvl_u"], m["heading"], m["fix_x"], m["fix_valid"]) == (s[4], s[3], s[0], 1.0)
        assert view.pending_actions().shape == (0, 3)


def test_measurements_and_pending_actions_pass_through():
    env = gym.make(WAYPOINT, navigation="extreme", delay=2)
    ctrl = LOSPIDController(env)
    sent = []
    for action, _ in drive(env, ctrl, seed=3, steps=6):
        sent.append(action)
        view = ctrl.views[0]
        assert view.measurements() == env.unwrapped.measurements
        pending = view.pending_actions()
        assert pending.shape == (2, 3)
        np.testing.assert_array_equal(pending, np.array(sent[-2:]) if len(sent) >= 2 else pending)


@pytest.mark.parametrize(("delay", "action_mode"), [(0, "wrench"), (2, "wrench"), (0, "thrusters")])
def test_filter_predicts_with_the_wrench_the_plant_receives(delay, action_mode):
    """The wrench the filter is fed (from the actions sent and the thruster model) is exactly the plant's."""
    env = gym.make(WAYPOINT, navigation="hard", delay=delay, action_mode=action_mode)
    ctrl = LOSPIDController(env)
    for _ in drive(env, ctrl, seed=4, steps=30):
        np.testing.assert_array_equal(ctrl.views[0]._tau_applied, np.asarray(env.unwrapped.tau))


def test_one_filter_per_sub_env_vector_and_dummy_vec_env_match_single_envs():
    n, steps = 2, 25
    single_actions = []
    for i in range(n):
        env = gym.make(WAYPOINT, navigation="hard")
        single_actions.append(np.array([a for a, _ in drive(env, LOSPIDController(env), seed=10 + i, steps=steps)]))
    venv = gym.make_vec(WAYPOINT, num_envs=n, vectorization_mode="vector_entry_point", navigation="hard")
    vctrl = LOSPIDController(venv)
    assert len({id(v.filter) for v in vctrl.views}) == n
    obs, _ = venv.reset(seed=10)
    np.testing.assert_array_equal(_vector_actions(venv, vctrl, obs, steps), np.stack(single_actions))
    dummy = DummyVecEnv([lambda: gym.make(WAYPOINT, navigation="hard") for _ in range(n)])
    dctrl = LOSPIDController(dummy)
    dummy.seed(10)
    np.testing.assert_array_equal(_vector_actions(dummy, dctrl, dummy.reset(), steps), np.stack(single_actions))


def _vector_actions(venv, controller, obs, steps):
    """The controller's actions over ``steps`` steps of a vector env, (n_envs, steps, 3)."""
    actions = []
    for _ in range(steps):
        action, _ = controller.predict(obs)
        actions.append(action)
        obs, *_ = venv.step(action)
    return np.stack(actions, axis=1)


def test_filter_resets_each_episode():
    env = gym.make(WAYPOINT, navigation="hard")
    ctrl = LOSPIDController(env)
    list(drive(env, ctrl, seed=5, steps=20))
    obs, _ = env.reset(seed=6)
    ctrl.predict(obs)
    view = ctrl.views[0]
    m = env.unwrapped.measurements
    assert view.state()[0] == m["fix_x"] and view.state()[2] == m["depth"]  # initialised from the first readings


def _rollouts(navigation, perturbation, episodes, steps, settings=None):
    """Closed-loop LOS/PID rollouts with navigation on; a second filter (``settings``) runs alongside.

    Returns per-step arrays of (filter error, raw reading error) and per episode the final (error, covariance).
    """
    env = gym.make(WAYPOINT, navigation=navigation, perturbation=perturbation)
    u = env.unwrapped
    ctrl = LOSPIDController(env)
    sim = u.simulation
    nav = make_navigation(navigation)
    errors, raw, nees = [], [], []
    for ep in range(episodes):
        obs, _ = env.reset(seed=ep)
        f = NavigationFilter(nav, u.nominal_coefficients, sim.dt, sim.substeps, settings)
        f.reset(u.measurements, u.navigation_estimate)
        for _ in range(steps):
            action, _ = ctrl.predict(obs)
            obs, _, terminated, truncated, _ = env.step(action)
            f.predict(u.tau)  # = the wrench the controller's own filter uses (tested above)
            m = u.measurements
            f.update(m)
            s = u.state
            e = s - f.estimate
            e[3] = wrap_angle(e[3])
            errors.append(e)
            raw.append([m["fix_x"] - s[0] if m["fix_valid"] else np.nan, s[2] - m["depth"],
                        wrap_angle(m["heading"] - s[3]), m["dvl_u"] - s[4], m["yaw_rate"] - s[7]])
            if terminated or truncated:
                break
        nees.append((e, f.covariance))
    return np.array(errors), np.array(raw), nees


def test_filter_error_much_smaller_than_the_raw_readings():
    """On a +/-20 % plant with the hard sensor suite, with the filter's default settings."""
    errors, raw, _ = _rollouts("hard", 0.2, episodes=4, steps=150)
    rms = np.sqrt(np.mean(errors ** 2, axis=0))
    raw_rms = np.sqrt(np.nanmean(raw ** 2, axis=0))  # fix x, depth, heading, dvl u, gyro
    assert rms[0] < 0.5 * raw_rms[0]  # position vs a USBL fix (about 1 m)
    assert rms[2] < 0.5 * raw_rms[1]  # depth
    assert rms[3] < 0.5 * raw_rms[2]  # heading (3 deg noise + 1 deg bias)
    assert rms[4] < 0.7 * raw_rms[3]  # surge speed vs DVL
    assert rms[7] < 1.2 * raw_rms[4]  # yaw rate: the gyro is already good (no worse than the gyro)


def test_filter_is_consistent_with_a_matched_model():
    """NEES over independent episodes within chi-square bounds, with process noise matched to the plant.

    The plant is the nominal one with the env's default sway disturbance (OU, 2 N, 5 s: the filter's d_Y model)
    and no loads, so the load and acceleration noises are set to (nearly) zero. One NEES sample per episode (the
    filter's state at 10 s), so samples are independent. Heave speed is left out: with an exact, damped heave
    model and no heave disturbance its error decays to the integration error, far below any positive variance.
    """
    matched = FilterSettings(velocity_noise=(1e-12,) * 4, position_noise=(1e-12, 1e-12), load_walk=(1e-12,) * 3,
                             load_std=(1e-4, 1e-4, 1e-5))
    episodes, keep = 60, [0, 1, 2, 3, 4, 5, 7]
    _, _, finals = _rollouts("hard", 0.0, episodes=episodes, steps=50, settings=matched)
    nees = [e[keep] @ np.linalg.solve(P[np.ix_(keep, keep)], e[keep]) for e, P in finals]
    lo, hi = stats.chi2.ppf([5e-4, 1 - 5e-4], episodes * len(keep)) / episodes
    assert lo <= np.mean(nees) <= hi, (np.mean(nees), lo, hi)
    # and no single state is grossly inconsistent (each per-state mean ~ chi-square with `episodes` dof / episodes)
    per_state = np.mean([e[keep] ** 2 / np.diag(P)[keep] for e, P in finals], axis=0)
    lo1, hi1 = stats.chi2.ppf([5e-4, 1 - 5e-4], episodes) / episodes
    assert np.all((per_state > lo1) & (per_state < hi1)), per_state


def test_los_pid_succeeds_with_navigation_noise():
    for navigation in ("moderate", "hard"):
        env = gym.make(WAYPOINT, navigation=navigation)
        ctrl = LOSPIDController(env)
        for seed in range(3):
            info = {}
            for _, info in drive(env, ctrl, seed=seed, steps=400):
                pass
            assert info["episode_metrics"]["success"], (navigation, seed)


@pytest.mark.slow
def test_mpc_succeeds_with_moderate_navigation_noise():
    from agents.mpc import MPCController

    env = gym.make(WAYPOINT, navigation="moderate")
    ctrl = MPCController(env)
    assert ctrl.information == "filter"
    for seed in range(2):
        info = {}
        for _, info in drive(env, ctrl, seed=seed, steps=400):
            pass
        assert info["episode_metrics"]["success"], seed
    assert math.isfinite(np.median(ctrl.stats["solve_times"]))


def test_reading_the_view_between_steps_changes_nothing():
    """view.state() outside predict() brings the filter up to date once; the actions stay the same."""
    runs = []
    for peek in (False, True):
        env = gym.make(WAYPOINT, navigation="hard")
        ctrl = LOSPIDController(env)
        obs, _ = env.reset(seed=7)
        actions, peeked = [], []
        for _ in range(15):
            if peek:
                peeked.append(ctrl.views[0].state())
            action, _ = ctrl.predict(obs)
            actions.append(action)
            if peek:
                np.testing.assert_array_equal(ctrl.views[0].state(), peeked[-1])
            obs, *_ = env.step(action)
        runs.append(np.array(actions))
    np.testing.assert_array_equal(runs[0], runs[1])


def accuracy_table(perturbation=0.2, episodes=10, steps=150):
    """Print the README's accuracy table: raw readings vs onboard solution vs the controllers' EKF (RMS errors).

    ``python -c "from tests.test_fair_information import accuracy_table; accuracy_table()"`` (LOS/PID on
    Waypoint, seeds 100.., the first ``steps`` steps of each episode).
    """
    print("| level | quantity | raw reading | onboard solution | controller EKF |")
    print("| --- | --- | --- | --- | --- |")
    for level in ("moderate", "hard", "extreme"):
        env = gym.make(WAYPOINT, navigation=level, perturbation=perturbation)
        u, ctrl = env.unwrapped, LOSPIDController(env)
        filt, onboard, raw = [], [], []
        for ep in range(episodes):
            obs, _ = env.reset(seed=100 + ep)
            for k in range(steps):
                action, _ = ctrl.predict(obs)
                if k > 0:
                    s, m = u.state, u.measurements
                    e, o = s - ctrl.views[0].state(), s - u.navigation_estimate
                    e[3], o[3] = wrap_angle(e[3]), wrap_angle(o[3])
                    filt.append(e)
                    onboard.append(o)
                    raw.append([math.hypot(m["fix_x"] - s[0], m["fix_y"] - s[1]) if m["fix_valid"] else np.nan,
                                m["depth"] - s[2], wrap_angle(m["heading"] - s[3]),
                                m["dvl_u"] - s[4] if m["dvl_valid"] else np.nan, m["yaw_rate"] - s[7]])
                obs, _, terminated, truncated, _ = env.step(action)
                if terminated or truncated:
                    break
        filt, onboard, raw = np.array(filt), np.array(onboard), np.array(raw)
        e, o, r = (np.sqrt(np.nanmean(a ** 2, axis=0)) for a in (filt, onboard, raw))
        horizontal = [np.sqrt(np.mean(a[:, 0] ** 2 + a[:, 1] ** 2)) for a in (onboard, filt)]
        rows = [("horizontal position (m)", r[0], *horizontal), ("depth (m)", r[1], o[2], e[2]),
                ("heading (deg)", *np.degrees([r[2], o[3], e[3]])), ("surge speed (m/s)", r[3], o[4], e[4]),
                ("yaw rate (rad/s)", r[4], o[7], e[7])]
        for name, a, b, c in rows:
            print(f"| {level} | {name} | {a:.3g} | {b:.3g} | {c:.3g} |")


def test_filter_settings_resolve_from_a_mapping_and_name_the_bad_field():
    assert FilterSettings.resolve(None) == FilterSettings()
    given = FilterSettings(sway_std=3.0)
    assert FilterSettings.resolve(given) is given
    resolved = FilterSettings.resolve({"velocity_noise": [0.02, 0.02, 0.01, 0.02], "sway_time": 8})
    assert resolved == FilterSettings(velocity_noise=(0.02, 0.02, 0.01, 0.02), sway_time=8)
    assert resolved.velocity_noise == (0.02, 0.02, 0.01, 0.02)  # a YAML list becomes the tuple
    for bad, message in (({"bogus": 1}, "unknown key 'bogus'; known: ['velocity_noise'"),
                         ({"velocity_noise": [1, 2]}, "velocity_noise must be 4 numbers"),
                         ({"load_std": [1, -1, 1]}, "load_std must be non-negative finite numbers"),
                         ({"sway_std": 0}, "sway_std must be a positive number"),
                         ("loose", "expected a mapping of")):
        with pytest.raises(ValueError, match=re.escape(message)):
            FilterSettings.resolve(bad)


def test_controllers_run_their_filter_with_the_given_settings():
    from agents.mpc import MPCConfig

    settings = {"velocity_noise": [0.2, 0.2, 0.1, 0.2]}
    env = gym.make(WAYPOINT, navigation="hard")
    ctrl = LOSPIDController(env, filter_settings=settings)
    assert ctrl.views[0].filter.settings == FilterSettings.resolve(settings)
    assert LOSPIDController(env).views[0].filter.settings == FilterSettings()
    # a bad setting fails at construction, with or without navigation, before any episode
    with pytest.raises(ValueError, match="unknown key 'velocity'"):
        LOSPIDController(gym.make(WAYPOINT), filter_settings={"velocity": 1})
    assert MPCConfig(filter_settings=settings).filter_settings == settings
    with pytest.raises(ValueError, match="position_noise must be 2 numbers"):
        MPCConfig(filter_settings={"position_noise": [1.0]})
