"""Small scripted controllers, rollout helpers and a script loader shared by the tests."""

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np


def goal_seeking_action(env, away: bool = False) -> np.ndarray:
    """Heading/depth PD towards (or away from) the Waypoint goal, from the true state (wrench mode)."""
    u = env.unwrapped
    x, y, z, psi, _, _, w, r = u.state
    ref = u.reference
    dx, dy = ref["goal_x"] - x, ref["goal_y"] - y
    if away:
        dx, dy = -dx, -dy
    bearing = math.atan2(dy, dx)
    err = (bearing - psi + math.pi) % (2 * math.pi) - math.pi
    tau_n = 4.0 * err - 2.0 * r
    tau_x = 40.0 if abs(err) < 0.6 else 8.0
    if math.hypot(dx, dy) < 4.0 and not away:
        tau_x = 15.0
    tau_z = 20.0 * (ref["goal_z"] - z) - 30.0 * w + 3.0
    return np.clip(np.array([tau_x / 40.0, tau_z / 40.0, tau_n / 6.4]), -1, 1).astype(np.float32)


def rollout(env, policy, seed, max_steps=10_000):
    """Run one episode; return (observations, rewards, terminated, truncated, last info)."""
    obs, info = env.reset(seed=seed)
    observations, rewards = [obs], []
    for _ in range(max_steps):
        obs, reward, terminated, truncated, info = env.step(policy(env))
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            return np.array(observations), np.array(rewards), terminated, truncated, info
    raise AssertionError("episode did not end")


def load_script(path: Path):
    """Import a script that is not in a package (``studies/``, ``benchmarks/``) as a module named after its file."""
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module
