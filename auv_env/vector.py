"""Native vector environments: N vehicles stepped together on ``(N,)`` arrays.

The same :class:`auv_env.core.Simulation` (dynamics, thrusters, disturbances, task) as the single
environment runs on arrays through :class:`auv_env.ops.ArrayOps`. Per-episode sampling is the single
environment's scalar code, run for each sub-environment with that sub-environment's own generator, so
sub-environment ``i`` reset with seed ``s + i`` reproduces a single environment reset with seed ``s + i``
step for step (a test checks this).

Autoreset follows Gymnasium 1.x: ``autoreset_mode="NextStep"`` (default, as ``SyncVectorEnv``): the step
after an episode ends resets that sub-environment, ignores its action and returns the reset observation with
reward 0 and ``terminated = truncated = False``; ``"SameStep"``: the sub-environment resets in the step that
ends its episode, the returned observation is the reset one, and ``info["final_obs"]`` / ``info["final_info"]``
hold the last observation and info (``_final_obs`` masks them).

Infos are dicts of arrays with ``_key`` masks (Gymnasium's vector convention): ``episode_metrics`` (a dict of
``(N,)`` arrays) and ``is_success`` where episodes ended, ``coefficients`` (an object array of sets) where they
(re)started.
"""

from __future__ import annotations

import copy
from typing import Any, ClassVar

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from auv_env.core import FAILURE_NAMES, NOISE_BLOCK, Episode, SimState, Simulation
from auv_env.env import AUVEnv, DepthHeadingEnv, PathFollowingEnv, StationKeepingEnv, WaypointEnv
from auv_env.ops import ArrayOps
from auv_env.physics import dynamics
from auv_env.sensing import MEASUREMENT_NAMES
from coefficients import CoefficientSet

_FAILURE_ARRAY = np.array(FAILURE_NAMES, dtype=object)
_SIM_FIELDS = ("path_length", "control_energy", "thruster_energy", "saturated_time", "reached", "failed", "failure",
               "time_to_goal", "t", "steps")


class AUVVectorEnv(VectorEnv):
    """N vehicles on one task, batched (see the module docstring and the single env's documentation).

    Args:
        num_envs: Number of sub-environments.
        max_episode_steps: Time limit in steps (default: the task's).
        autoreset_mode: ``"NextStep"`` (default) or ``"SameStep"`` (also an ``AutoresetMode``).
        render_mode: ``"rgb_array"`` renders sub-environment 0.
        **kwargs: The single environment's keyword arguments (coefficients, randomization, disturbance, ...).
    """

    single_env_class: ClassVar[type[AUVEnv]] = AUVEnv

    def __init__(self, num_envs: int = 1, max_episode_steps: int | None = None,
                 autoreset_mode: str | AutoresetMode = AutoresetMode.NEXT_STEP, render_mode: str | None = None,
                 **kwargs: Any) -> None:
        if not (isinstance(num_envs, int) and num_envs >= 1):
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        mode = AutoresetMode(autoreset_mode)
        if mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
            raise ValueError(f"autoreset_mode must be NextStep or SameStep, got {mode.value!r}")
        time_limit = kwargs.pop("time_limit", None)  # the single env's name for the same limit
        if time_limit is not None:
            max_episode_steps = time_limit
        # One single env, never stepped, resolves and validates the configuration exactly as gymnasium.make would.
        self._template = self.single_env_class(time_limit=max_episode_steps, render_mode=render_mode, **kwargs)
        self.simulation: Simulation = self._template.simulation
        self.num_envs = num_envs
        self.max_episode_steps = max_episode_steps or self.single_env_class.default_max_episode_steps
        self.render_mode = render_mode
        self.metadata = {**self._template.metadata, "autoreset_mode": mode}
        self.single_observation_space = self._template.observation_space
        self.single_action_space = self._template.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._ops = ArrayOps(num_envs)
        self._rngs: list[np.random.Generator] = [seeding.np_random(None)[0] for _ in range(num_envs)]
        self._sim: SimState | None = None
        self._prev_done = np.zeros(num_envs, dtype=bool)

    # -- seeding ----------------------------------------------------------------------------------------
    @property
    def np_random(self) -> np.random.Generator:
        """Generator of sub-environment 0 (each sub-environment has its own; see ``sub_env_rngs``)."""
        return self._rngs[0]

    @property
    def sub_env_rngs(self) -> list[np.random.Generator]:
        """The per-sub-environment generators."""
        return self._rngs

    # -- documented attributes -----------------------------------------------------------------------
    @property
    def state(self) -> np.ndarray:
        """True states, ``(N, 8)`` float64 (a copy)."""
        self._require_reset()
        return np.stack(self._sim.state, axis=1)

    @property
    def thruster_forces(self) -> np.ndarray:
        """Delivered thrust per thruster, ``(N, n_thrusters)`` (a copy)."""
        self._require_reset()
        return np.stack([np.broadcast_to(f, (self.num_envs,)) for f in self._sim.forces], axis=1)

    @property
    def time(self) -> np.ndarray:
        """Simulated time of each sub-environment (s), a copy."""
        self._require_reset()
        return np.array(self._sim.t, dtype=float)

    @property
    def coefficients(self) -> list[CoefficientSet]:
        """Each sub-environment's plant set for its current episode."""
        self._require_reset()
        return [ep.coefficients for ep in self._episodes]

    @property
    def nominal_coefficients(self) -> CoefficientSet:
        """The nominal (not randomised) set."""
        return self.simulation.nominal

    @property
    def reference(self) -> list[dict[str, Any]]:
        """Each sub-environment's task reference."""
        self._require_reset()
        return [dict(ep.ref) for ep in self._episodes]

    @property
    def progress(self) -> dict[str, np.ndarray]:
        """The task's progress in each sub-environment, from the true states: ``(N,)`` arrays by name (copies)."""
        self._require_reset()
        return {k: np.array(np.broadcast_to(v, (self.num_envs,))) for k, v in self._sim.progress.items()}

    @property
    def navigation_estimate(self) -> np.ndarray:
        """Onboard navigation solutions, ``(N, 8)`` (the true states without ``navigation``), a copy."""
        self._require_reset()
        if self.simulation.navigation is None:
            return self.state
        return np.stack(self._sim.stress["estimate"], axis=1)

    @property
    def measurements(self) -> dict[str, np.ndarray]:
        """The navigation sensors' last readings, each an ``(N,)`` array (``{}`` without ``navigation``)."""
        self._require_reset()
        if self.simulation.navigation is None:
            return {}
        return {name: np.array(v, dtype=float) for name, v in zip(MEASUREMENT_NAMES, self._sim.stress["measurements"])}

    @property
    def pending_actions(self) -> np.ndarray:
        """Actions sent but not yet applied, ``(N, delay, action_dim)``, oldest first."""
        self._require_reset()
        sim = self.simulation
        pending = self._sim.stress.get("pending", ())
        if not pending:
            return np.zeros((self.num_envs, 0, sim.action_dim))
        return np.stack(pending, axis=1).reshape(self.num_envs, sim.delay, sim.action_dim)

    @property
    def loads(self) -> np.ndarray:
        """Each sub-environment's unknown loads ``(N, 3)`` (N, N, N m; zeros without ``loads``)."""
        self._require_reset()
        loads = self._sim.stress.get("loads")
        return np.zeros((self.num_envs, 3)) if loads is None else np.stack(loads, axis=1)

    @property
    def thruster_gains(self) -> np.ndarray:
        """Each thruster's thrust factor now, ``(N, n_thrusters)`` (ones without faults)."""
        self._require_reset()
        gains = self.simulation.thruster_gains(self._ops, self._sim)
        if gains is None:
            return np.ones((self.num_envs, self.simulation.layout.count))
        return np.stack(np.broadcast_arrays(*gains), axis=1).astype(float)

    def _require_reset(self) -> None:
        if self._sim is None:
            raise RuntimeError("call reset() before using the environment")

    # -- episodes ---------------------------------------------------------------------------------------
    def _allocate(self, episodes: list[Episode]) -> None:
        n = self.num_envs
        sim = self.simulation
        task = sim.task
        scalar = [sim.new_sim_state(ep) for ep in episodes]
        state = SimState.__new__(SimState)
        state.state = tuple(np.array([s.state[j] for s in scalar], dtype=float) for j in range(8))
        state.forces = tuple(np.zeros(n) for _ in range(sim.layout.count))
        state.disturbance = tuple(np.array([s.disturbance[j] for s in scalar], dtype=float)
                                  for j in range(sim.disturbance.state_dim))
        state.current = tuple(np.array([s.current[j] for s in scalar], dtype=float)
                              for j in range(sim.current.state_dim))
        state.progress = {k: np.array([s.progress[k] for s in scalar]) for k in scalar[0].progress}
        state.nav_progress = {k: np.array([s.nav_progress[k] for s in scalar]) for k in scalar[0].nav_progress}
        state.stress = {key: tuple(np.array([s.stress[key][j] for s in scalar], dtype=float)
                                   for j in range(len(comps))) for key, comps in scalar[0].stress.items()}
        state.squared_errors = tuple(np.zeros(n) for _ in task.error_names)
        for name in _SIM_FIELDS:
            state.__setattr__(name, np.array([getattr(s, name) for s in scalar]))
        state.steps = state.steps.astype(np.int64)
        self._sim = state
        self._ref = {}
        for key in episodes[0].ref:
            self._ref[key] = np.array([ep.ref[key] for ep in episodes], dtype=float)
        self._params = dynamics.ModelParameters(*(np.array(col, dtype=float) for col in zip(
            *(dynamics.model_parameters(ep.coefficients) for ep in episodes))))
        k = sim.n_noise
        self._noise = np.stack([ep.noise for ep in episodes]) if k else None
        self._stress_noise = np.stack([ep.stress_noise for ep in episodes]) if sim.n_stress_noise else None
        self._noise_index = np.zeros(n, dtype=np.int64)
        self._episodes = list(episodes)

    def _write_episode(self, i: int, ep: Episode) -> None:
        """Replace sub-environment ``i``'s arrays by a fresh episode."""
        sim = self.simulation
        fresh = sim.new_sim_state(ep)
        st = self._sim
        for arr, value in zip(st.state, fresh.state):
            arr[i] = value
        for arr in st.forces:
            arr[i] = 0.0
        for arr, value in zip(st.disturbance, fresh.disturbance):
            arr[i] = value
        for arr, value in zip(st.current, fresh.current):
            arr[i] = value
        for key, value in fresh.progress.items():
            st.progress[key][i] = value
        for key, value in fresh.nav_progress.items():
            st.nav_progress[key][i] = value
        for key, comps in fresh.stress.items():
            for arr, value in zip(st.stress[key], comps):
                arr[i] = value
        for arr in st.squared_errors:
            arr[i] = 0.0
        for name in _SIM_FIELDS:
            getattr(st, name)[i] = getattr(fresh, name)
        for key, value in ep.ref.items():
            self._ref[key][i] = value
        for arr, value in zip(self._params, dynamics.model_parameters(ep.coefficients)):
            arr[i] = value
        if self._noise is not None:
            self._noise[i] = ep.noise
        if self._stress_noise is not None:
            self._stress_noise[i] = ep.stress_noise
        self._noise_index[i] = 0
        self._episodes[i] = ep

    def _ensure_arrays(self) -> None:
        """Make every per-vehicle quantity a writable ``(N,)`` array (generic code may return scalars)."""
        n = self.num_envs

        def full(value: Any) -> np.ndarray:
            if isinstance(value, np.ndarray) and value.shape == (n,):
                return value
            return np.array(np.broadcast_to(value, (n,)))

        st = self._sim
        st.forces = tuple(full(f) for f in st.forces)
        st.disturbance = tuple(full(v) for v in st.disturbance)
        st.current = tuple(full(v) for v in st.current)
        st.progress = {k: full(v) for k, v in st.progress.items()}
        st.nav_progress = {k: full(v) for k, v in st.nav_progress.items()}
        seen: set[int] = set()
        stress = {}
        for key, comps in st.stress.items():  # every component its own writable array (no aliases)
            out = []
            for v in comps:
                arr = full(v)
                if id(arr) in seen:
                    arr = arr.copy()
                seen.add(id(arr))
                out.append(arr)
            stress[key] = tuple(out)
        st.stress = stress
        for name in _SIM_FIELDS:
            setattr(st, name, full(getattr(st, name)))

    def _observation_array(self, comps: list[Any]) -> np.ndarray:
        obs = np.empty((self.num_envs, len(comps)), dtype=np.float32)
        for j, c in enumerate(comps):
            obs[:, j] = c
        return obs

    # -- Gymnasium API ----------------------------------------------------------------------------------
    def reset(self, *, seed: int | list[int | None] | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset all sub-environments (``seed``: an int ``s`` seeds sub-environment i with ``s + i``).

        ``options={"coefficients": set}`` fixes the plant of every sub-environment for these episodes.
        """
        n = self.num_envs
        if seed is None:
            seeds: list[int | None] = [None] * n
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"seed list must have num_envs={n} entries, got {len(seeds)}")
        for i, s in enumerate(seeds):
            if s is not None or self._sim is None:
                self._rngs[i] = seeding.np_random(s)[0]
        options = dict(options or {})
        override = options.pop("coefficients", None)
        if options:
            raise ValueError(f"unknown reset option(s) {sorted(options)}; supported: ['coefficients']")
        self._override = override
        episodes = [self.simulation.sample_episode(rng, override) for rng in self._rngs]
        self._allocate(episodes)
        self._prev_done[:] = False
        obs = self._observation_array(self.simulation.initial_observation(self._ops, self._sim, self._ref))
        info = {"coefficients": np.array([ep.coefficients for ep in episodes], dtype=object),
                "_coefficients": np.ones(n, dtype=bool), "scenario": copy.deepcopy(self._template._scenario_info)}
        self.tau = np.zeros((n, 3))
        return obs, info

    def _actions(self, actions: Any) -> list[np.ndarray]:
        arr = np.asarray(actions, dtype=np.float64)
        shape = (self.num_envs, self.simulation.action_dim)
        if arr.shape != shape:
            raise ValueError(f"actions must have shape {shape}, got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            bad = np.flatnonzero(~np.all(np.isfinite(arr), axis=1)).tolist()
            raise ValueError(f"actions contain non-finite values in sub-environment(s) {bad}")
        arr = np.clip(arr, -1.0, 1.0)
        return [arr[:, j] for j in range(shape[1])]

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Step all sub-environments (see the module docstring for autoreset)."""
        self._require_reset()
        sim, ops = self.simulation, self._ops
        a = self._actions(actions)
        resetting = self._prev_done.copy()
        noise: list[np.ndarray] = []
        stress_noise: list[np.ndarray] = []
        if self._noise is not None or self._stress_noise is not None:
            refill = np.flatnonzero((self._noise_index == NOISE_BLOCK) & ~resetting)
            for i in refill:  # the sub-env's generator first, then its episode's scenario generator (as single)
                if self._noise is not None:
                    self._noise[i] = self._rngs[i].standard_normal((NOISE_BLOCK, sim.n_noise))
                if self._stress_noise is not None:
                    self._stress_noise[i] = self._episodes[i].stress_rng.standard_normal(
                        (NOISE_BLOCK, sim.n_stress_noise))
                self._noise_index[i] = 0
            index = np.minimum(self._noise_index, NOISE_BLOCK - 1)
            if self._noise is not None:
                rows = self._noise[ops.rows, index]
                noise = [rows[:, j] for j in range(sim.n_noise)]
            if self._stress_noise is not None:
                rows = self._stress_noise[ops.rows, index]
                stress_noise = [rows[:, j] for j in range(sim.n_stress_noise)]
            self._noise_index += ~resetting
        result = sim.step(ops, self._sim, self._params, self._ref, a, noise, stress_noise)
        self._ensure_arrays()
        st = self._sim
        terminated = np.asarray(result.terminated, dtype=bool) & ~resetting
        truncated = (st.steps >= self.max_episode_steps) & ~terminated & ~resetting
        reward = np.asarray(result.reward, dtype=np.float64).copy()
        obs = self._observation_array(result.observation)
        self.tau = np.stack(np.broadcast_arrays(*result.tau), axis=1)
        info: dict[str, Any] = {}
        done = terminated | truncated
        failed_now = terminated & np.asarray(st.failed, dtype=bool)
        if failed_now.any():
            # the names by one lookup (FAILURE_NAMES[0] is ""): a Python loop over all N rows cost ~1 ms a step
            info["failure"] = _FAILURE_ARRAY[np.where(failed_now, st.failure, 0).astype(np.intp)]
            info["_failure"] = failed_now
        if done.any():
            metrics = sim.episode_metrics(ops, st)
            info["episode_metrics"] = {k: np.asarray(np.broadcast_to(v, (self.num_envs,))).copy()
                                       for k, v in metrics.items()}
            info["_episode_metrics"] = done.copy()
            info["is_success"] = np.asarray(info["episode_metrics"]["success"], dtype=bool) & done
            info["_is_success"] = done.copy()
        mode = self.metadata["autoreset_mode"]
        to_reset = resetting if mode == AutoresetMode.NEXT_STEP else done
        if to_reset.any():
            final_obs = obs.copy() if mode == AutoresetMode.SAME_STEP else None
            for i in np.flatnonzero(to_reset):
                self._write_episode(i, sim.sample_episode(self._rngs[i], self._override))
            fresh = self._observation_array(sim.initial_observation(ops, st, self._ref))
            obs[to_reset] = fresh[to_reset]
            coefficients = np.full(self.num_envs, None, dtype=object)  # filled on the reset rows only
            for i in np.flatnonzero(to_reset).tolist():
                coefficients[i] = self._episodes[i].coefficients
            info["coefficients"] = coefficients
            info["_coefficients"] = to_reset.copy()
            if mode == AutoresetMode.NEXT_STEP:
                reward[to_reset] = 0.0
            else:
                info["final_obs"] = np.array([final_obs[i] if d else None for i, d in enumerate(done)], dtype=object)
                info["_final_obs"] = done.copy()
                info["final_info"] = {k: v for k, v in info.items() if k in (
                    "episode_metrics", "_episode_metrics", "is_success", "_is_success", "failure", "_failure")}
                info["_final_info"] = done.copy()
        self._prev_done = done if mode == AutoresetMode.NEXT_STEP else np.zeros(self.num_envs, dtype=bool)
        return obs, reward, terminated, truncated, info

    def render(self) -> Any:
        """Render sub-environment 0 (``rgb_array`` only)."""
        if self.render_mode != "rgb_array":
            return None
        self._require_reset()
        from auv_env.render import render_frame

        ep = self._episodes[0]
        state = [float(c[0]) for c in self._sim.state]
        return render_frame([state], [float(self._sim.t[0])], self.simulation.task.name, ep.ref,
                            ep.coefficients.length, ep.coefficients.width, title="sub-environment 0")

    def close_extras(self, **kwargs: Any) -> None:
        """Nothing to release."""
        self._template.close()


def _vector_class(single: type[AUVEnv]) -> type[AUVVectorEnv]:
    name = single.__name__.replace("Env", "VectorEnv")
    doc = f"""Batched {single.__name__}: N vehicles, the same task, dynamics and rewards, on arrays.

    See :class:`auv_env.env.{single.__name__}` for the task and :mod:`auv_env.vector` for seeding and autoreset.
    """
    return type(name, (AUVVectorEnv,), {"single_env_class": single, "__doc__": doc, "__module__": __name__})


WaypointVectorEnv = _vector_class(WaypointEnv)
PathFollowingVectorEnv = _vector_class(PathFollowingEnv)
DepthHeadingVectorEnv = _vector_class(DepthHeadingEnv)
StationKeepingVectorEnv = _vector_class(StationKeepingEnv)

__all__ = ["AUVVectorEnv", "DepthHeadingVectorEnv", "PathFollowingVectorEnv", "StationKeepingVectorEnv",
           "WaypointVectorEnv"]
