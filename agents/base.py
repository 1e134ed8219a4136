"""The controller interface: SB3's ``predict`` for model-based controllers, on single and vector envs.

Every controller is constructed from the environment it will drive (a Gymnasium env, this package's
vector env, or an SB3 ``DummyVecEnv`` around single envs, also under ``VecNormalize``/``VecMonitor``) and
implements ``predict(observation, state=None, episode_start=None, deterministic=True) -> (action, state)``,
returning actions in the env's normalised action space. So SB3's ``evaluate_policy`` scores MPC, PID and RL
models on identical seeds with no glue.

Information each controller gets (fair information: what a vehicle could measure):

* **Navigation off** (``navigation=None``/``"perfect"``, the default): the navigation state is the true state
  ``[x, y, z, psi, u, v, w, r]`` - the observation is computed from it too, so the RL policy sees the same.
* **Navigation on**: :meth:`PlantView.state` is the estimate of a :class:`auv_env.sensing.NavigationFilter`
  (an EKF on the shared model with the controller's *nominal* coefficients, one per sub-environment) fed with
  the sensors' readings (:meth:`PlantView.measurements`: DVL, depth, heading, gyro, USBL fixes) and the wrench
  the thrusters deliver for the actions this controller sent; never the truth. Views not driven by a
  controller return the env's onboard navigation solution (``env.unwrapped.navigation_estimate``), the same
  estimate the RL policy's observation is computed from.
* Always: the task reference, the time, the thrusters' delivered thrust (also in the observation), the actions
  already sent but not yet applied (:meth:`PlantView.pending_actions`, with the ``delay`` stressor), and the
  nominal coefficient set. Never the disturbance, the current, the loads or the plant's coefficients.
* **Oracle** (``oracle=True``, a reference baseline only): the true state and the plant's true coefficients
  (:meth:`PlantView.coefficients`); ``controller.oracle`` (and ``controller.stats["oracle"]`` where a
  controller keeps stats) marks it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from auv_env.core import Simulation
from auv_env.ops import FLOAT_OPS


class PlantView:
    """What a controller may read from one (sub-)environment (see the module docstring).

    Args:
        env: The unwrapped single env, or the native vector env with ``index`` set.
        index: Sub-environment index in a vector env (None: a single env).
        oracle: Give the truth (state and plant coefficients): only for marked oracle baselines.
    """

    def __init__(self, env: Any, index: int | None = None, oracle: bool = False) -> None:
        if not isinstance(oracle, bool):
            raise ValueError(f"oracle must be True or False, got {oracle!r}")
        self._env = env
        self._index = index
        self.oracle = oracle
        self.filter: Any = None  # a NavigationFilter, attached by the controller driving this view
        self._tau_applied: np.ndarray | None = None
        self._filter_time: float | None = None

    def _pick(self, value: Any) -> Any:
        return value if self._index is None else value[self._index]

    @property
    def simulation(self) -> Simulation:
        """Resolved configuration: task, dt, thruster layout, limits."""
        return self._env.simulation

    @property
    def navigation(self) -> Any:
        """The env's navigation data sheet (:class:`auv_env.sensing.Navigation`), or None (truth observed)."""
        return getattr(self.simulation, "navigation", None)

    def state(self) -> np.ndarray:
        """Navigation state ``[x, y, z, psi, u, v, w, r]``: the truth only without navigation or for an oracle."""
        if self.oracle or self.navigation is None:
            return np.array(self._pick(self._env.state), dtype=float)
        if self.filter is not None:
            t = self.time()
            if self._filter_time != t:  # read outside predict(): bring the filter up to date first
                self.advance_filter(new_episode=self._filter_time is None or t == 0.0 or t < self._filter_time)
            return self.filter.estimate
        return np.array(self._pick(self._env.navigation_estimate), dtype=float)

    def measurements(self) -> dict[str, float]:
        """The sensors' readings of the last step (see :data:`auv_env.sensing.MEASUREMENT_NAMES`).

        Without navigation the readings are perfect (the true state, every reading valid).
        """
        if self.navigation is None:
            x, y, z, psi, u, v, w, r = (float(c) for c in self._pick(self._env.state))
            return {"dvl_u": u, "dvl_v": v, "dvl_w": w, "dvl_valid": 1.0, "depth": z, "heading": psi,
                    "yaw_rate": r, "fix_x": x, "fix_y": y, "fix_valid": 1.0}
        return {key: float(self._pick(value)) for key, value in self._env.measurements.items()}

    def pending_actions(self) -> np.ndarray:
        """Normalised actions already sent but not yet applied, ``(k, action_dim)``, oldest first."""
        pending = getattr(self._env, "pending_actions", None)
        dim = self.simulation.action_dim
        if pending is None:
            return np.zeros((0, dim))
        arr = np.asarray(pending, dtype=float)
        if self._index is not None and arr.ndim == 3:  # vector env: (N, k, action_dim)
            arr = arr[self._index]
        return arr.reshape(-1, dim)

    def coefficients(self) -> Any:
        """The plant's true coefficient set of this episode (oracle controllers only)."""
        if not self.oracle:
            raise PermissionError("the plant's coefficients are the truth: only an oracle controller "
                                  "(oracle=True) may read them; use nominal_coefficients")
        return self._pick(self._env.coefficients)

    def reference(self) -> dict[str, Any]:
        """The task reference of the current episode."""
        return self._pick(self._env.reference)

    def time(self) -> float:
        """Time since the episode started (s)."""
        return float(self._pick(self._env.time))

    def thruster_forces(self) -> np.ndarray:
        """Delivered thrust per thruster (N)."""
        return self._pick(self._env.thruster_forces)

    @property
    def nominal_coefficients(self) -> Any:
        """The nominal coefficient set (not the randomised plant)."""
        return self._env.nominal_coefficients

    # -- navigation filter ---------------------------------------------------------------------------
    def advance_filter(self, new_episode: bool) -> None:
        """Bring the filter to the current step.

        At a new episode it is reset from the first readings; otherwise it predicts with the wrench applied
        since the last call and fuses the new readings.
        """
        if self.filter is None or self.oracle or self.navigation is None:
            return
        t = self.time()
        if new_episode or self._filter_time is None or self._tau_applied is None:
            estimate = self._pick(self._env.navigation_estimate)
            self.filter.reset(self.measurements(), estimate)
        elif t != self._filter_time:
            steps = max(1, round((t - self._filter_time) / self.simulation.dt))
            for _ in range(steps):
                self.filter.predict(self._tau_applied)
            self.filter.update(self.measurements())
            if not np.all(np.isfinite(self.filter.x)):  # never hand a controller NaN: start again from the readings
                self.filter.reset(self.measurements(), self._pick(self._env.navigation_estimate))
        self._filter_time = t

    def record_action(self, action: np.ndarray) -> None:
        """Note the action sent now, for the filter's next prediction.

        The filter predicts with the wrench the thrusters deliver in this step for the action applied in it (the
        oldest pending one when actions arrive late), from the thrust they deliver now.
        """
        if self.filter is None:
            return
        pending = self.pending_actions()
        applied = pending[0] if len(pending) else np.asarray(action, dtype=float)
        model = self.simulation.thruster_model
        commanded, _ = model.commanded_forces(FLOAT_OPS, [float(a) for a in np.clip(applied, -1.0, 1.0)])
        forces = [float(f) for f in self.thruster_forces()]
        delivered, _ = model.respond(FLOAT_OPS, forces, commanded)
        self._tau_applied = np.array(model.wrench(FLOAT_OPS, delivered), dtype=float)


def plant_views(env: Any, oracle: bool = False) -> list[PlantView]:
    """One :class:`PlantView` per sub-environment of ``env`` (see the module docstring for what is accepted)."""
    from auv_env.env import AUVEnv
    from auv_env.vector import AUVVectorEnv

    inner = env
    for _ in range(20):  # SB3 wrappers (VecNormalize, VecMonitor, ...) keep the wrapped env in .venv
        if hasattr(inner, "envs") or not hasattr(inner, "venv"):
            break
        inner = inner.venv
    if hasattr(inner, "envs"):  # SB3 DummyVecEnv or Gymnasium SyncVectorEnv
        return [PlantView(_unwrap_single(e), oracle=oracle) for e in inner.envs]
    unwrapped = getattr(inner, "unwrapped", inner)
    if isinstance(unwrapped, AUVVectorEnv):
        return [PlantView(unwrapped, i, oracle=oracle) for i in range(unwrapped.num_envs)]
    if isinstance(unwrapped, AUVEnv):
        return [PlantView(unwrapped, oracle=oracle)]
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
    ``[tau_X, tau_Z, tau_N]`` for sub-environment ``i``); the base converts to the env's normalised action and,
    with navigation on, runs one navigation filter per sub-environment (reset with :meth:`reset_memory`).

    Args:
        env: The env it drives.
        oracle: Read the true state and the plant's coefficients (a marked oracle baseline, not a fair one).
        filter_settings: Process-noise assumptions of the navigation filter
            (:class:`auv_env.sensing.FilterSettings`, or a mapping of its fields; None: the defaults).
    """

    def __init__(self, env: Any, oracle: bool = False, filter_settings: Any = None) -> None:
        from auv_env.sensing.ekf import FilterSettings

        self.filter_settings = FilterSettings.resolve(filter_settings)  # checked with or without navigation
        self.views = plant_views(env, oracle=oracle)
        self.oracle = oracle
        self.simulation = self.views[0].simulation
        self.nominal = self.views[0].nominal_coefficients
        if isinstance(getattr(self, "stats", None), dict):
            self.stats["oracle"] = oracle
        navigation = self.views[0].navigation
        if navigation is not None and not oracle:
            from auv_env.sensing import NavigationFilter

            sim = self.simulation
            for view in self.views:  # the filter integrates like the env (sub-steps from the stiffness)
                view.filter = NavigationFilter(navigation, self.nominal, sim.dt, sim.substeps, self.filter_settings)
        self._last_time = [float("inf")] * len(self.views)
        for i in range(len(self.views)):
            self.reset_memory(i)

    @property
    def num_envs(self) -> int:
        """Number of sub-environments driven."""
        return len(self.views)

    @property
    def information(self) -> str:
        """What the controller reads as its state: ``"oracle"``, ``"truth"`` (navigation off) or ``"filter"``."""
        if self.oracle:
            return "oracle"
        return "truth" if self.views[0].navigation is None else "filter"

    def reset_memory(self, index: int) -> None:
        """Forget sub-environment ``index``'s episode (integrators, warm starts, segment index)."""

    def wrench(self, index: int, view: PlantView) -> np.ndarray:
        """Desired generalised force ``[tau_X, tau_Z, tau_N]`` (N, N, N m) for sub-environment ``index``."""
        raise NotImplementedError

    def to_action(self, tau: np.ndarray) -> np.ndarray:
        """A desired wrench as the env's normalised action (thrusters mode: allocated and saturated)."""
        return self.simulation.thruster_model.action_from_wrench(tau)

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
            new_episode = bool(starts[i] or t < self._last_time[i] or t == 0.0)
            view.advance_filter(new_episode)  # first, so reset_memory may read the new episode's estimate
            if new_episode:
                self.reset_memory(i)
            self._last_time[i] = t
            action = np.asarray(self.to_action(self.wrench(i, view)), dtype=np.float32)
            view.record_action(action)
            actions.append(action)
        out = np.stack(actions)
        return (out if batched else out[0]), state
