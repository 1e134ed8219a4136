import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import DummyVecEnv

import auv_env
from agents.evaluate import evaluate
from agents.evaluate import main as evaluate_main
from agents.los_pid import LOSPIDController
from agents.mpc import MPCConfig, MPCController


def _episodes(env, controller, seeds):
    out = []
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        start = True
        while True:
            action, _ = controller.predict(obs, episode_start=np.array([start]))
            start = False
            obs, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                out.append(info["episode_metrics"])
                break
    return out


def test_mpc_waypoint_success_on_six_seeds():
    env = gym.make("auv_env/Waypoint-v1")
    mpc = MPCController(env)
    metrics = _episodes(env, mpc, range(100, 106))
    assert all(m["success"] for m in metrics)
    assert mpc.stats["failures"] == 0
    assert mpc.solve_time_summary()["median"] < 0.05  # generous: a regression guard, not the speed goal


@pytest.mark.slow  # five 600-step episodes (~30-60 s on 2 cores): the bounds hold for the mean over these seeds
def test_mpc_depth_heading_tracking_bounds():
    env = gym.make("auv_env/DepthHeading-v3")
    metrics = _episodes(env, MPCController(env), range(5))
    assert np.mean([m["rms_depth"] for m in metrics]) < 0.8  # m (step changes of up to 5 m every 20 s)
    assert np.mean([m["rms_heading"] for m in metrics]) < 0.15  # rad
    assert np.mean([m["rms_speed"] for m in metrics]) < 0.1  # m/s
    assert all(m["success"] for m in metrics)


@pytest.mark.parametrize("env_id", ["auv_env/PathFollowing-v1", "auv_env/StationKeeping-v2"])
def test_mpc_runs_every_task(env_id):
    env = gym.make(env_id)
    mpc = MPCController(env)
    metrics = _episodes(env, mpc, range(2))
    assert not any(m["failed"] for m in metrics)
    if env_id.endswith("PathFollowing-v1"):
        assert all(m["success"] for m in metrics) and np.mean([m["rms_cross_track"] for m in metrics]) < 1.5


def test_pid_reaches_waypoints_and_follows_paths():
    env = gym.make("auv_env/Waypoint-v1")
    assert all(m["success"] for m in _episodes(env, LOSPIDController(env), range(10)))
    for kwargs in ({}, {"path": "lawnmower"}):
        env = gym.make("auv_env/PathFollowing-v1", **kwargs)
        metrics = _episodes(env, LOSPIDController(env), range(6))
        assert all(m["success"] for m in metrics)
        assert np.mean([m["rms_cross_track"] for m in metrics]) < 1.0  # m
        assert np.mean([m["rms_vertical"] for m in metrics]) < 0.5  # m


def test_pid_depth_heading_and_station_keeping():
    env = gym.make("auv_env/DepthHeading-v3")
    metrics = _episodes(env, LOSPIDController(env), range(4))
    assert np.mean([m["rms_depth"] for m in metrics]) < 1.5 and np.mean([m["rms_heading"] for m in metrics]) < 0.3
    env = gym.make("auv_env/StationKeeping-v2")
    metrics = _episodes(env, LOSPIDController(env), range(4))
    assert not any(m["failed"] for m in metrics) and np.mean([m["rms_distance"] for m in metrics]) < 3.0


def test_injected_solver_failures_are_reported_not_raised(caplog):
    env = auv_env.make("auv_env/Waypoint-v1", max_episode_steps=20)
    mpc = MPCController(env, depth_bounds=(-3.0, -2.0), jit=False, max_iter=5)  # above the surface: infeasible
    with caplog.at_level("DEBUG", logger="agents.mpc"):
        metrics = _episodes(env, mpc, [0])
    assert mpc.stats["failures"] > 1 and mpc.stats["fallback_safe"] > 0
    fallbacks = [r for r in caplog.records if "falling back" in r.getMessage() or "MPC solve" in r.getMessage()]
    warned = [r for r in fallbacks if r.levelname == "WARNING"]
    assert len(warned) == 2 and len(fallbacks) == mpc.stats["fallback_plan"] + mpc.stats["fallback_safe"] + 1
    assert metrics[0]["duration"] > 0
    env = auv_env.make("auv_env/Waypoint-v1", max_episode_steps=15)
    ipopt = MPCController(env, solver="ipopt", max_iter=0)
    _episodes(env, ipopt, [0])
    assert ipopt.stats["failures"] == ipopt.stats["solves"] > 0


def test_ipopt_reference_route_solves():
    env = auv_env.make("auv_env/Waypoint-v1", max_episode_steps=30)
    mpc = MPCController(env, solver="ipopt", horizon=10)
    _episodes(env, mpc, [1])
    assert mpc.stats["solves"] == 30 and mpc.stats["failures"] == 0


def test_evaluate_policy_works_unchanged():
    env = gym.make("auv_env/Waypoint-v1")
    for controller in (LOSPIDController(env), MPCController(env)):
        mean, std = evaluate_policy(controller, env, n_eval_episodes=2, deterministic=True)
        assert np.isfinite(mean) and mean > 0
    venv = DummyVecEnv([lambda: gym.make("auv_env/Waypoint-v1") for _ in range(2)])
    mean, _ = evaluate_policy(LOSPIDController(venv), venv, n_eval_episodes=4)
    assert mean > 0


def test_controllers_drive_the_native_vector_env():
    venv = gym.make_vec("auv_env/DepthHeading-v3", num_envs=3, vectorization_mode="vector_entry_point")
    obs, _ = venv.reset(seed=0)
    for controller in (LOSPIDController(venv), MPCController(venv)):
        for _ in range(5):
            actions, _ = controller.predict(obs)
            assert actions.shape == (3, 3) and actions.dtype == np.float32
            obs, *_ = venv.step(actions)


def test_offset_free_estimate_converges_to_a_constant_disturbance():
    env = gym.make("auv_env/StationKeeping-v2", current=None, disturbance={"kind": "constant", "low": 4.0,
                                                                            "high": 4.0})
    mpc = MPCController(env, offset_free=True)
    obs, _ = env.reset(seed=0)
    for _ in range(120):
        action, _ = mpc.predict(obs)
        obs, *_ = env.step(action)
    assert mpc._memory[0]["dist"][1] == pytest.approx(4.0, rel=0.2)


@pytest.mark.parametrize("axes", [("surge", "sway"), ("surge", "sway", "heave", "yaw")])
def test_offset_free_estimates_the_unknown_loads_on_the_axes_it_covers(axes):
    # loads of 30 % of the authority with random signs on surge, heave and yaw, no sway disturbance: the estimate
    # converges to env.unwrapped.loads (the truth) on every covered axis; uncovered axes stay at zero
    env = gym.make("auv_env/DepthHeading-v3", disturbance=None,
                   loads={"surge": 0.3, "heave": 0.3, "yaw": 0.3, "distribution": "bounds"})
    mpc = MPCController(env, offset_free=True, disturbance_axes=list(axes))  # a YAML list is accepted
    obs, _ = env.reset(seed=1)
    for _ in range(300):
        action, _ = mpc.predict(obs)
        obs, *_ = env.step(action)
    loads_x, loads_z, loads_n = env.unwrapped.loads
    assert min(abs(loads_x), abs(loads_z), abs(loads_n)) > 1.0
    surge, sway, heave, yaw = mpc._memory[0]["dist"]
    assert surge == pytest.approx(loads_x, rel=0.02)
    if "heave" in axes:
        assert (heave, yaw) == (pytest.approx(loads_z, rel=0.02), pytest.approx(loads_n, rel=0.02))
        assert abs(sway) < 0.05
    else:  # the heave and yaw loads are left to the depth and heading loops (and leak into the sway estimate)
        assert heave == yaw == 0.0 and abs(sway) > 0.5


@pytest.mark.parametrize("axes", ["heave", [], ["surge", "surge"], ["pitch"]])
def test_offset_free_axes_are_checked(axes):
    with pytest.raises(ValueError, match="disturbance_axes"):
        MPCConfig(offset_free=True, disturbance_axes=axes)


def test_thrusters_action_mode():
    env = gym.make("auv_env/Waypoint-v1", action_mode="thrusters")
    for controller in (LOSPIDController(env), MPCController(env)):
        metrics = _episodes(env, controller, [3])
        assert metrics[0]["success"]


def test_evaluate_script(tmp_path, capsys):
    assert evaluate_main(["--controller", "pid", "--env", "auv_env/Waypoint-v1", "--episodes", "2",
                          "--csv", str(tmp_path / "e.csv"), "--plot", str(tmp_path / "e.png")]) == 0
    out = capsys.readouterr().out
    assert "success" in out and (tmp_path / "e.csv").exists() and (tmp_path / "e.png").exists()
    result = evaluate("mpc", "auv_env/Waypoint-v1", episodes=2, perturbation=0.2)
    assert "solve_times" in result and result["success_rate"] >= 0.5


def test_controllers_on_bluerov2_heavy():
    """Both controllers take their gains / model from the env's nominal set: the BlueROV2 Heavy reaches waypoints."""
    env = gym.make("auv_env/Waypoint-v1", coefficients="bluerov2_heavy")
    assert all(m["success"] for m in _episodes(env, MPCController(env), [0, 1]))
    pid = _episodes(env, LOSPIDController(env), [0, 1])  # LOS/PID times out on seed 1 (no failure)
    assert pid[0]["success"] and not any(m["failed"] for m in pid)


def test_nmpc_cross_track_no_worse_than_los_pid():
    """PathFollowing on the same seeds: the NMPC's cross-track RMS is no worse than LOS/PID's."""
    env = gym.make("auv_env/PathFollowing-v1")
    seeds = range(200, 204)
    rms = {}
    for name, controller in (("pid", LOSPIDController(env)), ("mpc", MPCController(env))):
        metrics = _episodes(env, controller, seeds)
        assert all(m["success"] for m in metrics), name
        rms[name] = float(np.mean([m["rms_cross_track"] for m in metrics]))
    assert rms["mpc"] <= rms["pid"], rms
