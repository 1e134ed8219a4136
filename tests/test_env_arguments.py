"""Bad environment arguments: one clear error naming the argument, at construction (issue 9, section 3)."""

import gymnasium as gym
import numpy as np
import pytest

import auv_env  # noqa: F401
from auv_env.physics.thrusters import Thruster

REJECTED = [
    ({"perturbation": 1.5}, "perturbation"),
    ({"randomization": {"perturbation": 2.0}}, "perturbation"),  # the same check for both spellings
    ({"randomization": 1.5}, "perturbation"),
    ({"perturbation": True}, "perturbation"),
    ({"time_limit": True}, "time_limit"),  # a boolean is not a number of steps (it gave one-step episodes)
    ({"time_limit": 0}, "time_limit"),
    ({"time_limit": 2.5}, "time_limit"),
    ({"dt": 5.0}, "dt"),
    ({"dt": 0.0}, "dt"),
    ({"dt": float("nan")}, "dt"),
    ({"substeps": 0}, "substeps"),
    ({"substeps": 10_000}, "substeps"),
    ({"substeps": 2.0}, "substeps"),
    ({"max_depth": True}, "max_depth"),
    ({"max_depth": -1.0}, "max_depth"),
    ({"depth_range": (5.0, 80.0)}, "depth_range"),  # the start depth must lie inside [0, max_depth)
    ({"max_depth": 10.0}, "depth_range"),  # ... also when max_depth shrinks below the task's default range
    ({"action_cost": -0.1}, "action_cost"),
    ({"thruster_lag": 1}, "thruster_lag"),
    ({"observe_disturbance": "yes"}, "observe_disturbance"),
    ({"action_mode": "torque"}, "action_mode"),
]


@pytest.mark.parametrize(("kwargs", "name"), REJECTED, ids=[str(k) for k, _ in REJECTED])
def test_bad_argument_is_rejected_naming_it(kwargs, name):
    with pytest.raises(ValueError, match=name):
        gym.make("auv_env/Waypoint-v1", **kwargs)


@pytest.mark.parametrize("kwargs", [
    {"perturbation": np.float64(0.2)}, {"randomization": np.float32(0.2)}, {"time_limit": np.int64(50)},
    {"dt": np.float64(0.1)}, {"substeps": np.int64(2)}, {"action_cost": np.float32(0.1)},
    {"thruster_lag": np.bool_(False)}, {"max_depth": np.int32(60)},
])
def test_numpy_scalars_are_accepted(kwargs):
    env = gym.make("auv_env/Waypoint-v1", **kwargs)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)


@pytest.mark.parametrize(("kwargs", "name"), [
    ({"time_constant": 100.0}, "time_constant"), ({"time_constant": -0.1}, "time_constant"),
    ({"max_force": True}, "max_force"), ({"max_force": float("nan")}, "max_force"), ({"min_force": 5.0}, "min_force"),
    ({"max_force": 1e5}, "max_force"),
])
def test_thruster_ranges(kwargs, name):
    with pytest.raises(ValueError, match=name):
        Thruster("t", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), **kwargs)


def test_step_after_the_end_needs_a_reset():
    env = gym.make("auv_env/Waypoint-v1", time_limit=2)
    env.reset(seed=0)
    env.step(np.zeros(3, dtype=np.float32))
    _, _, terminated, truncated, _ = env.step(np.zeros(3, dtype=np.float32))
    assert truncated or terminated
    with pytest.raises(RuntimeError, match="reset"):
        env.unwrapped.step(np.zeros(3, dtype=np.float32))
    env.reset(seed=1)
    env.step(np.zeros(3, dtype=np.float32))  # a reset makes it usable again


def test_render_history_is_bounded():
    env = gym.make("auv_env/StationKeeping-v2", render_mode="rgb_array", time_limit=100)
    env.unwrapped.render_history = 30
    env.reset(seed=0)
    for _ in range(60):
        env.step(np.zeros(3, dtype=np.float32))
    assert len(env.unwrapped._history) == 30
    frame = env.render()
    assert frame.shape == (480, 960, 3) and frame.dtype == np.uint8
