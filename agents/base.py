"""The controller interface: SB3's ``predict`` for model-based controllers, on single and vector envs.

Every controller is constructed from the environment it will drive (a Gymnasium env, this package's
vector env, or an SB3 ``DummyVecEnv`` around single envs, also under ``VecNormalize``/``VecMonitor``) and
implements ``predict(observation, state=None, episode_start=None, deterministic=True) -> (action, state)``,
returning actions in the env's normalised action space. So SB3's ``evaluate_policy`` scores MPC, PID and RL
models on identical seeds with no glue.

Model-based controllers are full-state feedback: they read the navigation state (``env.unwrapped.state``),
the task reference, the time and the thrusters' delivered thrust - what an onboard navigation system and the
mission plan provide - and the *nominal* coefficient set. They never read the disturbance, the current or the
plant's randomised coefficients.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from auv_env.core import Simulation


class PlantView:
    """What a controller may read from one (sub-)environment."""

    def __init__(self, env: Any, index: int | None = None) -> None:
        self._env = env
        self._index = index

    @property
    def simulation(self) -> Simulation:
        """Resolved configuration: task, dt, thruster layout, limits."""
        return self._env.simulation

    def state(self) -> np.ndarray:
        """Navigation state ``[x, y, z, psi, u, v, w, r]``."""
        s = self._env.state
        return s if self._index is None else s[self._index]

    def reference(self) -> dict[str, Any]:
        """The task reference of the current episode."""
        ref = self._env.reference
        return ref if self._index is None else ref[self._index]

    def time(self) -> float:
        """Time since the episode started (s)."""
        t = self._env.time
        return float(t if self._index is None else t[self._index])

    def thruster_forces(self) -> np.ndarray:
        """Delivered thrust per thruster (N)."""
        f = self._env.thruster_forces
        return f if self._index is None else f[self._index]

    @property
    def nominal_coefficients(self) -> Any:
        """The nominal coefficient set (not the randomised plant)."""
        return self._env.nominal_coefficients


def plant_views(env: Any) -> list[PlantView]:
    """One :class:`PlantView` per sub-environment of ``env`` (see the module docstring for what is accepted)."""
    from auv_env.env import AUVEnv
    from auv_env.vector import AUVVectorEnv

    inner = env
    for _ in range(20):  # SB3 wrappers (VecNormalize, VecMonitor, ...) keep the wrapped env in .venv
        if hasattr(inner, "envs") or not hasattr(inner, "venv"):
            break
        inner = inner.venv
    if hasattr(inner, "envs"):  # SB3 DummyVecEnv or Gymnasium SyncVectorEnv
        return [PlantView(_unwrap_single(e)) for e in inner.envs]
    unwrapped = getattr(inner, "unwrapped", inner)
    if isinstance(unwrapped, AUVVectorEnv):
        return [PlantView(unwrapped, i) for i in range(unwrapped.num_envs)]
    if isinstance(unwrapped, AUVEnv):
        return [PlantView(unwrapped)]
    raise TypeError(f"cannot drive {type(env).__name__}: expected an auv_env environment, its vector env, or an "
                    "SB3 DummyVecEnv of them (SubprocVecEnv hides the plant in other processes)")


def _unwrap_single(env: Any) -> Any:
    from auv_env.env import AUVEnv

    unwrapped = getattr(env, "unwrapped", env)
    if not isinstance(unwrapped, AUVEnv):
        raise TypeError(f"sub-environment {type(env).__name__} is not an auv_env environment")
    return unwrapped


class Controller:
    """Base class: SB3-style ``predict`` over every sub-environment, per-episode memory reset.

    Subclasses implement :meth:`reset_memory` (per sub-environment) and :meth:`wrench` (the desired
    ``[tau_X, tau_Z, tau_N]`` for sub-environment ``i``); the base converts to the env's normalised action.
    """

    def __init__(self, env: Any) -> None:
        self.views = plant_views(env)
        self.simulation = self.views[0].simulation
        self.nominal = self.views[0].nominal_coefficients
        self._last_time = [float("inf")] * len(self.views)
        for i in range(len(self.views)):
            self.reset_memory(i)

    @property
    def num_envs(self) -> int:
        """Number of sub-environments driven."""
        return len(self.views)

    def reset_memory(self, index: int) -> None:
        """Forget sub-environment ``index``'s episode (integrators, warm starts, segment index)."""

    def wrench(self, index: int, view: PlantView) -> np.ndarray:
        """Desired generalised force ``[tau_X, tau_Z, tau_N]`` (N, N, N m) for sub-environment ``index``."""
        raise NotImplementedError

    def to_action(self, tau: np.ndarray) -> np.ndarray:
        """A desired wrench as the env's normalised action (thrusters mode: allocated and saturated)."""
        sim = self.simulation
        if sim.action_mode == "wrench":
            return sim.wrench_to_action(tau)
        forces = sim.layout.allocate(tau)
        return np.where(forces >= 0, forces / sim.layout.max_forces, -forces / sim.layout.min_forces)

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """SB3's signature: actions for a single observation ``(obs_dim,)`` or a batch ``(n_envs, obs_dim)``."""
        obs = np.asarray(observation)
        batched = obs.ndim == 2
        if batched and obs.shape[0] != self.num_envs:
            raise ValueError(f"got {obs.shape[0]} observations for {self.num_envs} sub-environments")
        if not batched and self.num_envs != 1:
            raise ValueError("a single observation needs a controller built on a single environment")
        starts = np.zeros(self.num_envs, dtype=bool) if episode_start is None else np.atleast_1d(episode_start)
        actions = []
        for i, view in enumerate(self.views):
            t = view.time()
            if starts[i] or t < self._last_time[i] or t == 0.0:  # a new episode began
                self.reset_memory(i)
            self._last_time[i] = t
            actions.append(np.asarray(self.to_action(self.wrench(i, view)), dtype=np.float32))
        out = np.stack(actions)
        return (out if batched else out[0]), state
