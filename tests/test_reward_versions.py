"""The v2 rewards of StationKeeping and DepthHeading, and their v1 kept reproducible (same dynamics, v1 reward)."""

from __future__ import annotations

import contextlib
import math

import gymnasium as gym
import numpy as np
import pytest

import auv_env
from auv_env.ops import FloatOps
from auv_env.tasks.depth_heading import DepthHeadingTask
from auv_env.tasks.station_keeping import StationKeepingTask

REF = {"target_x": 0.0, "target_y": 0.0, "target_z": 10.0, "target_psi": 0.3}


def _reward(task: StationKeepingTask, x: float, y: float, z: float, psi: float) -> float:
    state = (x, y, z, psi, 0.0, 0.0, 0.0, 0.0)
    return float(task.evaluate(FloatOps, REF, task.init_progress(REF, state), state, 1.0).reward)


@pytest.mark.parametrize(("x", "y", "dz", "e_psi"), [(0.0, 0.0, 0.0, 0.0), (1.0, -0.5, 0.2, 0.4),
                                                     (6.0, 3.0, -1.0, -2.5), (20.0, 0.0, 0.0, 0.1)])
def test_v2_reward_closed_form(x: float, y: float, dz: float, e_psi: float) -> None:
    d = math.sqrt(x * x + y * y + dz * dz)
    on_station, heading = math.exp(-d * d), math.exp(-((e_psi / 0.3) ** 2))
    expected = on_station * (1.0 + 0.25 * heading) + 0.5 * math.exp(-d / 5.0)
    assert _reward(StationKeepingTask(), x, y, 10.0 + dz, 0.3 - e_psi) == pytest.approx(expected, rel=1e-12)
    v1 = StationKeepingTask(**auv_env.STATION_KEEPING_V1_REWARD)
    assert _reward(v1, x, y, 10.0 + dz, 0.3 - e_psi) == pytest.approx(on_station + 0.25 * heading, rel=1e-12)


def test_far_from_station_the_v2_reward_still_points_home() -> None:
    """Where v1's reward is flat (a few metres off, heading right) v2's grows as the vehicle closes in."""
    v1, v2 = StationKeepingTask(**auv_env.STATION_KEEPING_V1_REWARD), StationKeepingTask()
    far, nearer = (4.0, 0.0, 10.0, 0.3), (3.0, 0.0, 10.0, 0.3)
    assert _reward(v1, *nearer) - _reward(v1, *far) < 1e-3
    assert _reward(v2, *nearer) - _reward(v2, *far) > 0.03
    # on station, the heading decides (gated); far away it hardly matters in v2, fully in v1
    assert _reward(v2, 0.0, 0.0, 10.0, 0.3) - _reward(v2, 0.0, 0.0, 10.0, 0.3 + math.pi / 2) == pytest.approx(0.25,
                                                                                                          rel=1e-3)
    assert _reward(v2, *far) - _reward(v2, 4.0, 0.0, 10.0, 0.3 + math.pi / 2) < 1e-6
    assert _reward(v1, *far) - _reward(v1, 4.0, 0.0, 10.0, 0.3 + math.pi / 2) == pytest.approx(0.25, rel=1e-3)


@pytest.mark.parametrize("task", ["StationKeeping", "DepthHeading"])
def test_v1_and_v2_differ_only_in_the_reward(task: str) -> None:
    rng = np.random.default_rng(3)
    actions = rng.uniform(-1.0, 1.0, (60, 3)).astype(np.float32)
    runs = {}
    for env_id in (f"auv_env/{task}-v1", f"auv_env/{task}-v2"):
        # Gymnasium warns on every id that has a newer version (DepthHeading is at v3: its v2 added the preview)
        with pytest.warns(DeprecationWarning) if env_id not in auv_env.ENV_IDS else contextlib.nullcontext():
            env = gym.make(env_id)
        obs, _ = env.reset(seed=11)
        rows = [obs]
        rewards = []
        for a in actions:
            obs, reward, terminated, truncated, info = env.step(a)
            rows.append(obs)
            rewards.append(reward)
        runs[env_id] = (np.array(rows), np.array(rewards), np.array(env.unwrapped.state))
    (o1, r1, s1), (o2, r2, s2) = runs.values()
    np.testing.assert_array_equal(o1, o2)
    np.testing.assert_array_equal(s1, s2)
    assert not np.allclose(r1, r2)


def test_reward_options_are_checked() -> None:
    with pytest.raises(ValueError, match="heading_gated"):
        StationKeepingTask(heading_gated=1)
    with pytest.raises(ValueError, match="approach_weight"):
        StationKeepingTask(approach_weight=-0.1)
    with pytest.raises(ValueError, match="approach_scale"):
        StationKeepingTask(approach_scale=0.0)



@pytest.mark.parametrize(("e_z", "e_psi", "e_u"), [(0.0, 0.0, 0.0), (0.7, -0.1, 0.05), (-4.0, 1.0, 0.3)])
def test_depth_heading_v2_reward_closed_form(e_z: float, e_psi: float, e_u: float) -> None:
    task, v1 = DepthHeadingTask(), DepthHeadingTask(**auv_env.DEPTH_HEADING_V1_REWARD)
    rng = np.random.default_rng(0)
    _, ref = task.sample(rng)
    z_ref, psi_ref, u_ref = task.references(FloatOps, ref, 1.0)
    state = (0.0, 0.0, z_ref - e_z, psi_ref - e_psi, u_ref - e_u, 0.0, 0.0, 0.0)
    gaussian = (math.exp(-((e_z / 0.5) ** 2)) + math.exp(-((e_psi / 0.2) ** 2)) + math.exp(-((e_u / 0.1) ** 2))) / 3
    assert float(v1.evaluate(FloatOps, ref, {}, state, 1.0).reward) == pytest.approx(gaussian, rel=1e-12)
    assert float(task.evaluate(FloatOps, ref, {}, state, 1.0).reward) == pytest.approx(
        gaussian + 0.5 * math.exp(-abs(e_z) / 2.0), rel=1e-12)
    with pytest.raises(ValueError, match="approach_weight"):
        DepthHeadingTask(approach_weight=True)
