"""Single-vehicle Gymnasium environments (one class per task, one shared base).

Each environment composes :mod:`auv_env.physics.dynamics` (Eq. 3), :mod:`auv_env.physics.thrusters`, the disturbance and
current processes and a task, through :class:`auv_env.core.Simulation`, on plain floats.
"""

from __future__ import annotations

import copy
import math
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from auv_env.core import FAILURE_NAMES, NOISE_BLOCK, Simulation, observation_spec
from auv_env.ops import FLOAT_OPS
from auv_env.physics import dynamics
from auv_env.physics.thrusters import ThrusterLayout
from auv_env.scenarios.levels import STRESSOR_KEYS, check_level, level_table
from auv_env.sensing import MEASUREMENT_NAMES
from auv_env.tasks import DepthHeadingTask, ObservationSpec, PathFollowingTask, StationKeepingTask, Task, WaypointTask
from auv_env.validation import check_number
from coefficients import CoefficientSet

_COMMON_ARGUMENTS = """
    Common keyword arguments (validated at construction; an unknown one raises ``TypeError`` naming it):

    * ``coefficients`` (``"hong2022"``): a shipped set name, a TOML path, or a ``CoefficientSet``.
    * ``randomization`` (``None``): coefficient randomisation spec (see ``auv_env.scenarios.randomization``), resampled
      at every reset from the env's RNG; ``None`` is the nominal plant.
    * ``perturbation`` (``None``): shorthand, ``p`` -> +/- p relative uniform on all 12 hydrodynamic
      coefficients.
    * ``disturbance`` (``"ou"``): sway disturbance: ``None``/``"none"``, ``"constant"``, ``"sinusoid"``,
      ``"ou"`` (default std 2 N, correlation time 5 s), or ``{"kind": ..., **params}``.
    * ``current``: ``None``/``"none"``, ``"constant"``, ``"gauss_markov"`` or ``{"kind": ..., **params}``.
    * ``dt`` (0.2): control period in s; ``substeps`` (1): the minimum number of RK4 sub-steps per period (more are
      taken where the state is stiff); ``integrator`` (``"adaptive"``; DepthHeading-v3: ``"relative"``, the same
      sub-steps integrating the velocity relative to a current or wave flow uniform in space - as accurate, cheaper
      in a flow, identical in still water; ``"fixed"``: exactly ``substeps``, the v0 ids).
    * ``action_mode`` (``"wrench"``): ``"wrench"`` or ``"thrusters"``; ``thruster_lag`` (True);
      ``thrusters``: a ``ThrusterLayout`` or a list of thruster dicts (default layout otherwise).
    * ``observe_disturbance`` (False): append the sway disturbance and body-frame current to the observation.
    * ``max_depth`` (50.0 m, Table 1's rated depth); ``action_cost`` (0.05).
    * ``time_limit``: steps before truncation (default: the registered ``max_episode_steps``; use
      ``auv_env.make(id, max_episode_steps=N)`` to change both); ``render_mode``: ``"rgb_array"`` or ``"human"``.

    Benchmark stressors (all off by default; see ``auv_env.scenarios`` and the README's scenario section):

    * ``scenario`` (``"nominal"``): a difficulty level, ``"nominal"``, ``"moderate"``, ``"hard"`` or ``"extreme"``,
      that sets every stressor and the task's tightness from one table per task
      (``auv_env.scenarios.level_table(id, level)``); an explicit keyword overrides its entry. The resolved values
      are in ``info["scenario"]`` (at the reset and the episode's end) and ``simulation.describe()["scenario"]``.
    * ``current``: also ``{"kind": "gauss_markov", ..., "step_time": (t0, t1), "step_speed": dv, "step_angle": a,
      "vertical_std": s}`` (a step change at a random time; a vertical component).
    * ``waves``: ``{"height": Hs, "period": T, "direction": None, "spectrum": "regular" | "jonswap", ...}``: wave
      orbital velocities (linear theory, decaying with depth) as a time- and depth-varying current.
    * ``mismatch``: ``k`` or ``{"k": k, "mass": bool, "I_z": bool, "thrust_gain": bool}``: log-uniform factors
      ``x[1/k, k]`` on the plant's coefficients per episode (the controllers keep the nominal set).
    * ``loads``: a fraction ``f`` or ``{"surge": f, "heave": f, "yaw": f}``: constant unknown loads up to ``f`` of
      each axis' thrust authority per episode.
    * ``thruster_faults``: ``{"gain_spread", "weak_loss", "lag_factor", "deadband", "failure", "failure_time",
      "group"}``: gain errors, a weak thruster, slower response, a deadband, a failure at a random time.
    * ``navigation``: ``None``/``"perfect"`` (the truth is observed), a preset (``"moderate"``, ``"hard"``,
      ``"extreme"``) or a sensor data sheet (``auv_env.sensing.Navigation``): the observation is computed from the
      onboard navigation solution (``navigation_estimate``); reward, termination and metrics use the truth.
    * ``delay`` (0): the action acts ``delay`` control steps (0-3) after it is sent; the first ``delay`` steps
      of an episode apply the zero action. ``pending_actions`` holds the actions sent but not yet applied.
"""

_ACTION_SPACE = """
    ``Box(-1, 1, (3,), float32)`` in ``action_mode="wrench"``: normalised ``[tau_X, tau_Z, tau_N]``, scaled
    by the largest surge force, heave force and yaw moment the thruster layout can deliver alone (40 N, 40 N,
    6.4 N m for the default layout). The requested wrench is allocated to the thrusters with the
    pseudo-inverse of the allocation matrix and each thruster is limited, so combined demands beyond the
    layout's capability saturate. ``Box(-1, 1, (4,), float32)`` in ``action_mode="thrusters"``: one
    normalised command per thruster (+1 = full forward thrust, -1 = full reverse). Out-of-range actions are
    clipped to [-1, 1]; NaN or infinite actions raise ``ValueError``. With ``thruster_lag`` each thruster
    follows its command with a first-order lag (exact discretisation; the mean thrust over the step drives
    the dynamics).
"""

_VERSION_HISTORY = """
    * v1: accurate integration - RK4 sub-steps chosen each step from the stiffness of the state, so that a control
      step agrees with a high-accuracy solution of Eq. 3 to 1e-3 on the body velocities (v0 took one RK4 step per
      0.2 s period: up to 23 % off per step, and NaN on stiff randomised plants); a divergence guard
      (``info["failure"] == "diverged"``) and failure reasons in ``info["failure"]``; the ``scenario`` levels and the
      stressor keywords (``waves``, ``mismatch``, ``loads``, ``thruster_faults``, ``navigation``, ``delay``, current
      step changes, task tightness options), all off by default. Rewards, observations and tasks are unchanged.
    * v0: initial release; still registered with ``integrator="fixed"`` (one RK4 step per period unless
      ``substeps`` says more) so that results published with it reproduce. Use the newest version for new work.
"""


def _unset(value: Any) -> bool:
    """Whether a stressor keyword was left at its default (the level's entry applies)."""
    return isinstance(value, str) and value == "default"


def observation_table(specs: tuple[ObservationSpec, ...]) -> str:
    """The observation space as a Markdown table (index, name, meaning, scaling, bound)."""
    rows = ["    | index | name | meaning | scaling | bound |", "    | --- | --- | --- | --- | --- |"]
    for i, spec in enumerate(specs):
        rows.append(f"    | {i} | {spec.name} | {spec.meaning} | {spec.scale} | +/-{spec.bound:g} |")
    return "\n".join(rows)


class AUVEnv(gym.Env[np.ndarray, np.ndarray]):
    """Base class of the single-vehicle environments; see the task classes for their documentation.

    Documented attributes (read-only for controllers):

    * ``state``: the true model state ``[x, y, z, psi, u, v, w, r]`` (a fresh float64 array);
    * ``coefficients``: the :class:`coefficients.CoefficientSet` of the current episode's plant;
    * ``nominal_coefficients``: the set before randomisation (what a model-based controller may know);
    * ``reference``: the task reference (goal, path waypoints, reference schedule, target);
    * ``simulation``: the resolved configuration (time step, thruster layout, limits, task);
    * ``thruster_forces``: the thrust each thruster delivers now (the lag's state; also in the observation);
    * ``time``: simulated seconds since the reset;
    * ``tau``, ``sway_disturbance_value``, ``current_value``: what acted on the plant in the last step (for
      diagnostics and tests; a fair controller does not read the disturbance).
    * ``measurements``, ``navigation_estimate``: the navigation sensors' last readings and the onboard navigation
      solution (with ``navigation`` on; without it the estimate is the true state);
    * ``pending_actions``: actions sent but not yet applied (``(delay, action_dim)``, oldest first);
    * ``loads``, ``thruster_gains``: the episode's unknown loads and each thruster's thrust factor (truth, for
      analysis only).
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array", "human"], "render_fps": 5}
    task_class: ClassVar[type[Task]] = Task
    default_max_episode_steps: ClassVar[int] = 300
    #: The integrator when ``integrator`` is not given (see :class:`auv_env.core.Simulation`).
    default_integrator: ClassVar[str] = "adaptive"
    #: Most recent states kept for rendering (the track drawn in a frame).
    render_history: ClassVar[int] = 5000

    def __init__(self, *, scenario: str | None = None, coefficients: Any = "hong2022", randomization: Any = None,
                 perturbation: float | None = None, disturbance: Any = "default", current: Any = "default",
                 dt: float = 0.2, substeps: int = 1, action_mode: str = "wrench", thruster_lag: bool = True,
                 thrusters: Any = None, observe_disturbance: bool = False, max_depth: float = 50.0,
                 action_cost: float = 0.05, waves: Any = "default", mismatch: Any = "default", loads: Any = "default",
                 thruster_faults: Any = "default", navigation: Any = "default", delay: Any = "default",
                 integrator: str | None = None, time_limit: int | None = None, render_mode: str | None = None,
                 **task_kwargs: Any) -> None:
        level = check_level("nominal" if scenario is None else scenario)
        table = level_table(self.task_class.name, level)
        given = {"current": current, "disturbance": disturbance, "waves": waves, "mismatch": mismatch,
                 "loads": loads, "thruster_faults": thruster_faults, "navigation": navigation, "delay": delay}
        stressors = {key: table[key] if _unset(value) else value for key, value in given.items()}
        for key, value in table.items():  # the level's task tightness, unless given explicitly
            if key not in STRESSOR_KEYS:
                task_kwargs.setdefault(key, value)
        task = self._make_task(task_kwargs)
        self.simulation = Simulation(
            task, coefficients=coefficients, randomization=randomization, perturbation=perturbation, dt=dt,
            substeps=substeps, action_mode=action_mode, thruster_lag=thruster_lag, thrusters=thrusters,
            observe_disturbance=observe_disturbance, max_depth=max_depth, action_cost=action_cost, scenario=level,
            integrator=self.default_integrator if integrator is None else integrator, **stressors)
        self._scenario_info = self.simulation.describe_scenario()
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        if time_limit is not None:
            time_limit = check_number("time_limit", time_limit, 1, 10**7, "steps", integer=True)
        self.render_mode = render_mode
        self._time_limit = time_limit
        sim = self.simulation
        bounds = np.array([spec.bound for spec in sim.observation_spec], dtype=np.float32)
        self.observation_space = spaces.Box(-bounds, bounds, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (sim.action_dim,), dtype=np.float32)
        self.metadata = {**self.metadata, "render_fps": max(1, round(1.0 / sim.dt))}
        self._episode = None
        self._sim_state = None
        self._done = False
        self._figure = None

    @classmethod
    def _make_task(cls, task_kwargs: dict[str, Any]) -> Task:
        try:
            return cls.task_class(**task_kwargs)
        except TypeError as exc:
            import inspect

            allowed = [p for p in inspect.signature(cls.task_class.__init__).parameters if p != "self"]
            raise TypeError(f"{cls.__name__}: {exc}; the task's keyword arguments are {allowed}") from None

    # -- documented attributes -----------------------------------------------------------------------
    @property
    def state(self) -> np.ndarray:
        """True state ``[x, y, z, psi, u, v, w, r]`` (a copy)."""
        self._require_reset()
        return np.array(self._sim_state.state, dtype=np.float64)

    @property
    def coefficients(self) -> CoefficientSet:
        """Coefficient set of the current episode's plant."""
        self._require_reset()
        return self._episode.coefficients

    @property
    def nominal_coefficients(self) -> CoefficientSet:
        """The nominal (not randomised) coefficient set."""
        return self.simulation.nominal

    @property
    def reference(self) -> dict[str, Any]:
        """The task reference of the current episode (a copy)."""
        self._require_reset()
        return dict(self._episode.ref)

    @property
    def progress(self) -> dict[str, Any]:
        """The task's progress in the current episode, from the true state (a copy; truth, for analysis).

        What the task carries from step to step and rewards on, e.g. Waypoint's ``distance`` to the goal (m); see
        the task's ``init_progress`` and ``evaluate``.
        """
        self._require_reset()
        return dict(self._sim_state.progress)

    @property
    def thruster_forces(self) -> np.ndarray:
        """Thrust each thruster delivers now (N), the state of the thruster lag (a copy)."""
        self._require_reset()
        return np.array(self._sim_state.forces, dtype=np.float64)

    @property
    def time(self) -> float:
        """Simulated time since the reset (s)."""
        self._require_reset()
        return self._sim_state.t

    @property
    def time_limit(self) -> int:
        """Steps after which the environment truncates the episode and reports its metrics.

        The ``time_limit`` argument, else the registered ``max_episode_steps`` of the id (equal to the class
        default). ``gymnasium.make(id, max_episode_steps=N)`` changes only Gymnasium's ``TimeLimit`` wrapper,
        which the environment cannot see; use :func:`auv_env.make` (or pass ``time_limit=N`` too) so that both
        agree and the metrics arrive with the truncation.
        """
        return self._time_limit if self._time_limit is not None else self.default_max_episode_steps

    @property
    def navigation_estimate(self) -> np.ndarray:
        """The onboard navigation solution ``[x, y, z, psi, u, v, w, r]`` the observation is computed from (a copy).

        Without ``navigation`` it is the true state.
        """
        self._require_reset()
        if self.simulation.navigation is None:
            return self.state
        return np.array(self._sim_state.stress["estimate"], dtype=np.float64)

    @property
    def measurements(self) -> dict[str, float]:
        """The navigation sensors' readings of the last step (at the reset: the first readings); ``{}`` without them.

        Keys: ``dvl_u, dvl_v, dvl_w, dvl_valid, depth, heading, yaw_rate, fix_x, fix_y, fix_valid`` (validity flags
        1.0 / 0.0; see :mod:`auv_env.sensing.navigation`).
        """
        self._require_reset()
        if self.simulation.navigation is None:
            return {}
        return {name: float(v) for name, v in zip(MEASUREMENT_NAMES, self._sim_state.stress["measurements"])}

    @property
    def pending_actions(self) -> np.ndarray:
        """Normalised actions sent but not yet applied, ``(delay, action_dim)``, oldest first (applied next)."""
        self._require_reset()
        sim = self.simulation
        pending = self._sim_state.stress.get("pending", ())
        return np.array(pending, dtype=np.float64).reshape(sim.delay, sim.action_dim)

    @property
    def loads(self) -> np.ndarray:
        """The episode's unknown loads ``(L_X, L_Z, L_N)`` in (N, N, N m) (zeros without ``loads``; truth)."""
        self._require_reset()
        return np.array(self._sim_state.stress.get("loads", (0.0, 0.0, 0.0)), dtype=np.float64)

    @property
    def thruster_gains(self) -> np.ndarray:
        """Each thruster's thrust factor now (faults, the mismatch's thrust gain; ones without them; truth)."""
        self._require_reset()
        gains = self.simulation.thruster_gains(FLOAT_OPS, self._sim_state)
        return np.ones(self.simulation.layout.count) if gains is None else np.array(gains, dtype=np.float64)

    def _require_reset(self) -> None:
        if self._sim_state is None:
            raise RuntimeError("call reset() before using the environment")

    # -- Gymnasium API ----------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        """Start an episode. ``options={"coefficients": set_or_name}`` fixes this episode's plant."""
        super().reset(seed=seed)
        options = dict(options or {})
        override = options.pop("coefficients", None)
        if options:
            raise ValueError(f"unknown reset option(s) {sorted(options)}; supported: ['coefficients']")
        sim = self.simulation
        self._episode = sim.sample_episode(self.np_random, override)
        self._sim_state = sim.new_sim_state(self._episode)
        self._params = dynamics.model_parameters(self._episode.coefficients)
        self._noise = self._episode.noise.tolist() if self._episode.noise is not None else None
        self._noise_index = 0
        self._stress_noise = self._episode.stress_noise.tolist() if self._episode.stress_noise is not None else None
        self._done = False
        self._limit = self.time_limit
        self.tau = (0.0, 0.0, 0.0)
        self.sway_disturbance_value = sim.disturbance.value(FLOAT_OPS, self._sim_state.disturbance, 0.0)
        self.current_value = sim.current.value(FLOAT_OPS, self._sim_state.current, 0.0)
        obs = np.array(sim.initial_observation(FLOAT_OPS, self._sim_state, self._episode.ref), dtype=np.float32)
        if self.render_mode is not None:
            self._history = [self._sim_state.state]
            self._times = [0.0]
        return obs, {"coefficients": self._episode.coefficients, "scenario": copy.deepcopy(self._scenario_info)}

    def _action_values(self, action: Any) -> list[float]:
        if isinstance(action, np.ndarray) and action.ndim == 1:
            values = action.tolist()
        else:
            values = np.asarray(action, dtype=np.float64).reshape(-1).tolist()
        if len(values) != self.simulation.action_dim:
            raise ValueError(f"action must have {self.simulation.action_dim} components, got {len(values)}")
        out = []
        for v in values:
            if not math.isfinite(v):
                raise ValueError(f"action contains a non-finite value ({values}); NaN and inf are not valid actions")
            out.append(-1.0 if v < -1.0 else (1.0 if v > 1.0 else v))
        return out

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply a normalised action for one control period."""
        self._require_reset()
        if self._done:
            raise RuntimeError("the episode has ended (terminated or truncated): call reset() before step()")
        a = self._action_values(action)
        noise: list[float] = []
        stress_noise: list[float] = []
        if self._noise is not None or self._stress_noise is not None:
            if self._noise_index == NOISE_BLOCK:  # refill: the env's generator first, then the scenario's
                if self._noise is not None:
                    self._noise = self.np_random.standard_normal((NOISE_BLOCK, self.simulation.n_noise)).tolist()
                if self._stress_noise is not None:
                    self._stress_noise = self._episode.stress_rng.standard_normal(
                        (NOISE_BLOCK, self.simulation.n_stress_noise)).tolist()
                self._noise_index = 0
            if self._noise is not None:
                noise = self._noise[self._noise_index]
            if self._stress_noise is not None:
                stress_noise = self._stress_noise[self._noise_index]
            self._noise_index += 1
        sim_state = self._sim_state
        result = self.simulation.step(FLOAT_OPS, sim_state, self._params, self._episode.ref, a, noise, stress_noise)
        self.tau, self.sway_disturbance_value, self.current_value = result.tau, result.disturbance, result.current
        terminated = bool(result.terminated)
        truncated = (not terminated) and sim_state.steps >= self._limit
        info: dict[str, Any] = {"coefficients": self._episode.coefficients}
        if sim_state.failed:
            info["failure"] = FAILURE_NAMES[sim_state.failure]
        if terminated or truncated:
            self._done = True
            metrics = self.simulation.episode_metrics(FLOAT_OPS, sim_state)
            info["episode_metrics"] = metrics
            info["is_success"] = bool(metrics["success"])
            info["scenario"] = copy.deepcopy(self._scenario_info)
        if self.render_mode is not None:
            self._history.append(sim_state.state)
            self._times.append(sim_state.t)
            if len(self._history) > self.render_history:  # bounded memory over long episodes
                del self._history[0], self._times[0]
            if self.render_mode == "human":
                self.render()
        return np.array(result.observation, dtype=np.float32), float(result.reward), terminated, truncated, info

    # -- rendering ---------------------------------------------------------------------------------------
    def _depth_reference(self) -> list[float] | None:
        task = self.simulation.task
        if isinstance(task, DepthHeadingTask):
            return [task.references(FLOAT_OPS, self._episode.ref, t)[0] for t in self._times]
        return None

    def render(self) -> np.ndarray | None:
        """``rgb_array``: an ``(480, 960, 3)`` uint8 frame; ``human``: draws it in a window (if a display exists)."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        self._require_reset()
        from auv_env.render import render_frame

        c = self._episode.coefficients
        frame = render_frame(self._history, self._times, self.simulation.task.name, self._episode.ref, c.length,
                             c.width, self._depth_reference(),
                             title=f"{type(self).__name__}  t = {self._sim_state.t:.1f} s  set {c.name}")
        if self.render_mode == "rgb_array":
            return frame
        import matplotlib.pyplot as plt

        if self._figure is None:
            plt.ion()
            self._figure = plt.figure(figsize=(9.6, 4.8))
        self._figure.clf()
        self._figure.figimage(frame)
        plt.pause(0.001)
        return None

    def close(self) -> None:
        """Close the render window, if any."""
        if self._figure is not None:
            import matplotlib.pyplot as plt

            plt.close(self._figure)
            self._figure = None


def _compose_doc(cls: type[AUVEnv], description: str, rewards: str, starting: str, episode_end: str,
                 arguments: str, version_history: str = "") -> None:
    specs = observation_spec(ThrusterLayout.default(), cls.task_class(), observe_disturbance=False)
    cls.__doc__ = f"""{description.strip()}

    ## Action Space
{_ACTION_SPACE.rstrip()}

    ## Observation Space
    ``Box(-bound, bound, (n,), float32)``, body-frame and task-relative quantities an onboard controller would
    have, scaled to O(1) and clipped to the bounds. The disturbance is not observed unless
    ``observe_disturbance=True`` (three components appended). Default layout and options:

{observation_table(specs)}

    ## Rewards
    {rewards.strip()}
    Every step also subtracts ``action_cost * mean(action**2)``; a failure subtracts
    ``{cls.task_class.failure_penalty:g}``.

    ## Starting State
    {starting.strip()}

    ## Episode End
    {episode_end.strip()}
    Common failures (terminated): broaching (z < 0) or leaving the depth range (z > ``max_depth``).
    Truncated: after ``max_episode_steps`` steps (default {cls.default_max_episode_steps}, i.e.
    {cls.default_max_episode_steps * 0.2:g} s at dt = 0.2 s). At the end ``info["episode_metrics"]`` holds
    ``success, failed, time_to_goal, duration, path_length, control_energy`` (sum of ``|tau|^2 dt``),
    ``thruster_energy`` (sum of ``f_i^2 dt``), ``saturated_time`` and the RMS errors
    {", ".join(f"``rms_{n}``" for n in cls.task_class.error_names)}; ``info["is_success"]`` is set for SB3.
    Every ``info`` holds ``"coefficients"``, the plant's set.

    ## Arguments
{_COMMON_ARGUMENTS.rstrip()}

    Task keyword arguments: {arguments.strip()}

    ## Version History
{(version_history.rstrip() + _VERSION_HISTORY).strip(chr(10)).rstrip()}
"""


class WaypointEnv(AUVEnv):
    """Waypoint (the documentation is composed below)."""

    task_class = WaypointTask
    default_max_episode_steps = 300


class PathFollowingEnv(AUVEnv):
    """PathFollowing (the documentation is composed below)."""

    task_class = PathFollowingTask
    default_max_episode_steps = 500


class DepthHeadingEnv(AUVEnv):
    """DepthHeading (the documentation is composed below)."""

    task_class = DepthHeadingTask
    default_max_episode_steps = 600
    default_integrator = "relative"  # v3: the waves' flow integrated as the velocity relative to the water


class StationKeepingEnv(AUVEnv):
    """StationKeeping (the documentation is composed below)."""

    task_class = StationKeepingTask  # its default current (Gauss-Markov) is the nominal level's entry
    default_max_episode_steps = 600


_compose_doc(
    WaypointEnv,
    description="""
    ## Description
    Reach a 3-D goal position with the underactuated AUV of Hong et al. (2022) (surge, heave and yaw
    actuated; sway unactuated and disturbed). The goal is drawn per episode 10-30 m away horizontally at a
    random bearing, with a depth change of +/-5 m; the heading at the goal is free. The vehicle is
    directionally unstable above about 0.27 m/s, so the heading has to be actively controlled.
    """,
    rewards="Per step: the decrease of the 3-D distance to the goal (m), plus 10 on reaching it.",
    starting="At the origin, depth U(5, 20) m, heading U(-pi, pi), surge speed U(0, 0.5) m/s, at rest otherwise.",
    episode_end="""Terminated on success (distance below ``success_radius`` = 1 m) or when the distance exceeds
    the initial one by ``lost_margin`` (20 m).""",
    arguments="``distance_range``, ``depth_range``, ``goal_depth_change``, ``goal_depth_limits``, "
              "``success_radius``, ``lost_margin``, ``initial_speed`` (see ``WaypointTask``).",
)
_compose_doc(
    PathFollowingEnv,
    description="""
    ## Description
    Follow a piecewise-linear 3-D path: ``path="random"`` (3 segments of 15-25 m with course changes up to
    +/-75 deg and depth changes up to +/-3 m) or ``path="lawnmower"`` (a survey pattern of 20 m legs 8 m
    apart at constant depth). Line-of-sight guidance or any learned policy steers the underactuated vehicle
    by its heading; sway cannot be commanded.
    """,
    rewards="""Per step: the arc length gained along the path (m), minus 0.05 per metre of cross-track and of
    vertical error (each capped at 10 m), plus 10 on completing the path.""",
    starting="""Near the first waypoint: lateral offset U(-3, 3) m, heading within +/-1 rad of the first
    course, depth of the path start U(5, 20) m, surge speed 0.3 m/s.""",
    episode_end="""Terminated on success (past the end of the last segment) or when the cross-track or
    vertical error exceeds ``lost_distance`` (15 m).""",
    arguments="``path``, ``n_waypoints``, ``segment_length``, ``max_turn``, ``max_depth_change``, "
              "``depth_limits``, ``leg_length``, ``leg_spacing``, ``depth_range``, ``start_offset``, "
              "``start_heading_error``, ``lost_distance``, ``cross_track_weight``, ``vertical_weight``.",
)
_compose_doc(
    DepthHeadingEnv,
    description="""
    ## Description
    The classic autopilot problem: track time-varying references for depth, heading and surge speed. Six
    20 s segments; at each boundary the references jump (a step) or move smoothly (raised cosine over 8 s)
    to new targets: depth +/-5 m, heading +/-1.6 rad, speed U(0.3, 0.9) m/s. Reference values are in
    ``env.reference``; ``task.references(ops, ref, t)`` evaluates them at any time. The schedule is the mission
    plan: the observation previews the reference changes 1, 2 and 4 s ahead (``preview_times``), the look-ahead
    the NMPC's default 4 s horizon has.
    """,
    rewards="""Per step (v2): ``(exp(-(e_z/0.5)^2) + exp(-(e_psi/0.2)^2) + exp(-(e_u/0.1)^2)) / 3
    + 0.5 exp(-|e_z|/2)`` with errors in m, rad and m/s: the Gaussian depth score is flat beyond ~1 m while the
    reference steps by up to 5 m, so the dense approach score guides the depth from afar (v1: without it).""",
    starting="Depth U(5, 20) m, heading U(-pi, pi), surge speed U(0.3, 0.9) m/s (the first reference values).",
    episode_end="""No success termination; success at the end means no failure, RMS depth error below 1.5 m and
    RMS heading error below 0.35 rad.""",
    arguments="``n_segments``, ``segment_duration``, ``blend_time``, ``smooth_probability``, ``depth_range``, "
              "``depth_limits``, ``max_depth_change``, ``max_heading_change``, ``speed_range``, "
              "``depth_tolerance``, ``heading_tolerance``, ``speed_tolerance``, ``success_rms_depth``, "
              "``success_rms_heading``, ``approach_weight``, ``approach_scale``, ``preview_times``.",
    version_history="""
    * v3: the observation previews the reference (the changes of the depth, heading and speed references 1, 2 and
      4 s ahead; 9 components appended). The NMPC predicts over the known schedule, so without the preview a policy
      met every reference step unannounced while the NMPC saw it 4 s ahead (NMPC without preview: RMS depth 1.0 m
      instead of 0.6 m on the same 10 seeds). Dynamics, rewards, success criteria and levels are unchanged, so
      model-based controllers score the same on v2 and v3. And the integrator is ``"relative"``: in a current or
      the waves' flow (uniform in space) the velocity relative to the water is integrated - the same ODE, as
      accurate against DOP853, identical in still water (so at ``nominal``), different at the integrator's
      truncation level in a flow, and ~25 % faster at ``hard`` (waves). v2 stays registered (``preview_times=()``,
      ``integrator="adaptive"``).
    * v2: the reward (v1 trained PPO to 20 % success in 1M steps, RMS depth 2.3 m: the Gaussian depth score gave no
      gradient beyond ~1 m of the up-to-5 m reference steps): a dense approach score ``0.5 exp(-|e_z|/2)`` is added.
      Dynamics, observations, success criteria and the scenario levels are unchanged, so model-based controllers
      score the same on v1 and v2. v1 stays registered (``approach_weight=0``).
""",
)
_compose_doc(
    StationKeepingEnv,
    description="""
    ## Description
    Hold a position and heading against the OU sway disturbance and a slowly varying Gauss-Markov current
    (default mean 0.15 m/s, random direction). The vehicle cannot push sideways: against a cross current it
    has to turn into the flow, trading heading error for position error.
    """,
    rewards="""Per step (v2): ``P (1 + 0.25 H) + 0.5 exp(-d/5)`` with ``P = exp(-(d/1)^2)`` the on-station
    score, ``H = exp(-(e_psi/0.3)^2)`` the heading score, d the 3-D distance (m) to the target and e_psi the
    heading error (rad): the heading counts once on station, and the approach score guides from afar (v1:
    ``P + 0.25 H``).""",
    starting="""At rest within 3 m of the target (horizontally), depth within +/-1 m, heading within +/-0.5 rad
    of the target heading. Target depth U(5, 20) m, target heading U(-pi, pi).""",
    episode_end="""Terminated when the distance exceeds ``lost_distance`` (25 m). Success at the end means no
    failure and an RMS distance below 2 m.""",
    arguments="``depth_range``, ``start_offset``, ``start_depth_offset``, ``start_heading_error``, "
              "``position_tolerance``, ``heading_tolerance``, ``heading_weight``, ``approach_weight``, "
              "``approach_scale``, ``heading_gated``, ``lost_distance``, ``success_rms_distance``, "
              "``success_radius``, ``hold_time``.",
    version_history="""
    * v2: the reward (v1 trained PPO to 10 % success: holding the heading and drifting with the current was a
      local optimum): the heading score is gated by the on-station score and a dense approach score
      ``0.5 exp(-d/5)`` is added. Dynamics, observations, success criteria and the scenario levels are unchanged,
      so model-based controllers score the same on v1 and v2. v1 stays registered (``approach_weight=0,
      heading_gated=False``); the other tasks are at v1.
""",
)
