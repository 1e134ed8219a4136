"""DepthHeading-v3's reference preview: closed form, v2 kept reproducible, options checked, spaces consistent."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import auv_env
from auv_env.ops import FloatOps
from auv_env.tasks.depth_heading import DepthHeadingTask

N_V2 = 14  # 5 common + 4 thrust levels + 5 task components


def test_preview_components_closed_form() -> None:
    task = DepthHeadingTask(preview_times=(1.0, 2.0, 4.0))
    _, ref = task.sample(np.random.default_rng(5))
    state = (0.0, 0.0, 9.0, 0.4, 0.5, 0.0, 0.0, 0.0)
    for t in (0.0, 17.5, 19.9, 38.0, 115.0, 119.8):  # before, across and after segment boundaries, at the end
        obs = task.evaluate(FloatOps, ref, {}, state, t).observation
        z0, psi0, u0 = task.references(FloatOps, ref, t)
        assert len(obs) == 5 + 3 * 3
        for i, tau in enumerate((1.0, 2.0, 4.0)):
            z1, psi1, u1 = task.references(FloatOps, ref, t + tau)
            expected = [(z1 - z0) / 5.0, (psi1 - psi0) / math.pi, (u1 - u0) / 0.5]
            assert obs[5 + 3 * i: 8 + 3 * i] == pytest.approx(expected, abs=1e-12)
    # a step that lies 1.5 s ahead shows in the 2 s and 4 s look-ahead only
    t = task.segment_duration - 1.5
    obs = task.evaluate(FloatOps, ref, {}, state, t).observation
    step = ref["z_ref"][2] - ref["z_ref"][1]
    if not ref["smooth"][2]:
        assert obs[5] == pytest.approx(0.0, abs=1e-12)
        assert obs[8] == pytest.approx(step / 5.0, abs=1e-12) and obs[11] == pytest.approx(step / 5.0, abs=1e-12)


def test_v2_is_v3_without_the_preview() -> None:
    actions = np.random.default_rng(2).uniform(-1.0, 1.0, (80, 3)).astype(np.float32)
    with pytest.warns(DeprecationWarning):
        v2 = gym.make("auv_env/DepthHeading-v2")
    v3 = gym.make("auv_env/DepthHeading-v3")
    assert v2.observation_space.shape == (N_V2,) and v3.observation_space.shape == (N_V2 + 9,)
    o2, _ = v2.reset(seed=4)
    o3, _ = v3.reset(seed=4)
    for a in actions:
        np.testing.assert_array_equal(o3[:N_V2], o2)
        assert v3.observation_space.contains(o3)
        o2, r2, *_ = v2.step(a)
        o3, r3, *_ = v3.step(a)
        assert r2 == r3
    np.testing.assert_array_equal(v2.unwrapped.state, v3.unwrapped.state)
    names = [spec.name for spec in v3.unwrapped.simulation.observation_spec]
    assert names[N_V2:N_V2 + 3] == ["depth_reference_change_1s", "heading_reference_change_1s",
                                    "speed_reference_change_1s"]


def test_vector_env_has_the_preview_too() -> None:
    venv = gym.make_vec("auv_env/DepthHeading-v3", num_envs=3, vectorization_mode="vector_entry_point")
    env = gym.make("auv_env/DepthHeading-v3")
    obs, _ = venv.reset(seed=[7, 8, 9])
    single, _ = env.reset(seed=8)
    np.testing.assert_allclose(obs[1], single, rtol=0, atol=1e-6)
    assert obs.shape == (3, N_V2 + 9)


@pytest.mark.parametrize("bad", [(2.0, 1.0), (0.0,), (-1.0,), (1.0, 1.0), (math.inf,), "1", (True,), 3.0])
def test_preview_times_are_checked(bad) -> None:
    with pytest.raises(ValueError, match="preview_times"):
        DepthHeadingTask(preview_times=bad)


def test_no_preview_is_the_v2_layout() -> None:
    assert DepthHeadingTask(preview_times=()).observation_spec == DepthHeadingTask.observation_spec
    assert "observation_spec" not in DepthHeadingTask().describe()
    assert auv_env.DEPTH_HEADING_V2_OBSERVATION == {"preview_times": (), "integrator": "adaptive"}


def _run(env_id: str, steps: int = 60, **kwargs) -> np.ndarray:
    env = gym.make(env_id, **kwargs)
    env.reset(seed=3)
    rng = np.random.default_rng(9)
    states = []
    for _ in range(steps):
        env.step(rng.uniform(-1.0, 1.0, 3).astype(np.float32))
        states.append(np.array(env.unwrapped.state))
    return np.array(states)


def test_v3_integrates_the_relative_velocity() -> None:
    """v3's integrator is "relative": identical to the adaptive one in still water, within its accuracy in waves."""
    assert gym.make("auv_env/DepthHeading-v3").unwrapped.simulation.integrator == "relative"
    with pytest.warns(DeprecationWarning):
        assert gym.make("auv_env/DepthHeading-v2").unwrapped.simulation.integrator == "adaptive"
    np.testing.assert_array_equal(_run("auv_env/DepthHeading-v3"),
                                  _run("auv_env/DepthHeading-v3", integrator="adaptive"))
    waves = {"height": 1.0, "period": 6.0}
    relative = _run("auv_env/DepthHeading-v3", waves=waves, depth_range=(3.0, 3.0))
    adaptive = _run("auv_env/DepthHeading-v3", waves=waves, depth_range=(3.0, 3.0), integrator="adaptive")
    assert not np.array_equal(relative, adaptive)  # the waves do act, and the two differ at truncation level
    np.testing.assert_allclose(relative, adaptive, rtol=0, atol=1e-3)
