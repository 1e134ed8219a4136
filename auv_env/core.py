"""The composition every environment shares: dynamics + thrusters + disturbances + task, stepped once.

:class:`Simulation` holds the resolved, validated configuration. Its per-episode sampling
(:meth:`Simulation.sample_episode`) is scalar Python drawing from one generator; its per-step update
(:meth:`Simulation.step`) is written against :mod:`auv_env.ops`, so :class:`auv_env.env.AUVEnv` runs it
on floats and :class:`auv_env.vector.AUVVectorEnv` on ``(N,)`` arrays. There is no second copy of the
physics, the thruster model, the disturbance processes or the rewards.

Stressors (:mod:`auv_env.scenarios`, :mod:`auv_env.physics.waves`, :mod:`auv_env.sensing`) enter here too: a
plant mismatch, constant loads, thruster faults, waves, navigation sensors and an action delay. Their
per-episode draws come from a *scenario generator* seeded by one integer drawn from the env's generator after
every draw that existed before them, so with every stressor off the draws - and the results - are exactly those
of the v0 environments, and with stressors on the episode's plant, start, reference and disturbance noise are
still those of the nominal episode on the same seed (until the first refill of the noise block, step 128).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

import coefficients as coefficient_sets
from auv_env.ops import FLOAT_OPS
from auv_env.physics import dynamics
from auv_env.physics.disturbances import FlowSum, Process, UniformFlow, make_current, make_sway_disturbance
from auv_env.physics.thrusters import ThrusterLayout, ThrusterModel, layout_from_config
from auv_env.physics.waves import StepFlow, WaveFlow, make_waves
from auv_env.scenarios.faults import make_thruster_faults
from auv_env.scenarios.levels import LEVELS
from auv_env.scenarios.loads import make_loads
from auv_env.scenarios.mismatch import make_mismatch
from auv_env.scenarios.randomization import Randomization
from auv_env.sensing import MEASUREMENT_NAMES, make_navigation
from auv_env.tasks.base import ObservationSpec, Task
from auv_env.validation import check_flag, check_number, is_number
from coefficients import CoefficientSet

ACTION_MODES = ("wrench", "thrusters")
INTEGRATORS = ("adaptive", "fixed", "relative")
#: Per-step normal draws are taken from the episode's generator in blocks of this many steps.
NOISE_BLOCK = 128
#: A body speed (m/s) or yaw rate (rad/s) beyond this is a numerical runaway, not motion of this vehicle (top speed
#: ~1 m/s); the step that produces it (or a non-finite value) ends the episode as ``"diverged"``.
RUNAWAY_SPEED = 25.0
#: Reward of the step on which the simulation diverged (replaces whatever the diverged state would give).
DIVERGED_PENALTY = -100.0
#: ``info["failure"]`` values, indexed by the failure code the simulation keeps per vehicle.
FAILURE_NAMES = ("", "broached", "too_deep", "task", "diverged")
#: Largest accepted action delay (control steps).
MAX_DELAY = 3

COMMON_OBSERVATION: tuple[ObservationSpec, ...] = (
    ObservationSpec("surge_speed", "u, body surge velocity over ground", "m/s", 5.0),
    ObservationSpec("sway_speed", "v, body sway velocity over ground", "(m/s) / 0.5", 5.0),
    ObservationSpec("heave_speed", "w, body heave velocity over ground", "(m/s) / 0.5", 5.0),
    ObservationSpec("yaw_rate", "r, yaw rate", "(rad/s) / 0.5", 5.0),
    ObservationSpec("depth", "z scaled to [-1, 1] over [0, max_depth]", "2 z / max_depth - 1", 5.0),
)
DISTURBANCE_OBSERVATION: tuple[ObservationSpec, ...] = (
    ObservationSpec("sway_disturbance", "d_Y, the sway disturbance force (only with observe_disturbance)",
                    "N / 10", 5.0),
    ObservationSpec("current_surge", "current along body x (only with observe_disturbance)", "m/s", 5.0),
    ObservationSpec("current_sway", "current along body y (only with observe_disturbance)", "m/s", 5.0),
)


def observation_spec(layout: ThrusterLayout, task: Task,
                     observe_disturbance: bool) -> tuple[ObservationSpec, ...]:
    """Observation components, in order: common part, one thrust level per thruster, task part, disturbance."""
    thrust = tuple(
        ObservationSpec(f"thrust_{t.name}", f"thrust of the {t.name} thruster over its limit", "-", 1.0)
        for t in layout.thrusters)
    extra = DISTURBANCE_OBSERVATION if observe_disturbance else ()
    return COMMON_OBSERVATION + thrust + task.observation_spec + extra


@dataclass
class Episode:
    """Everything drawn at a reset for one vehicle (scalars and tuples)."""

    coefficients: CoefficientSet
    state: tuple[float, ...]
    ref: dict[str, Any]
    progress: dict[str, Any]
    disturbance: tuple[float, ...]
    current: tuple[float, ...]
    noise: np.ndarray | None  # (NOISE_BLOCK, n_noise)
    #: Per-episode stressor state, each entry a tuple of floats (see :meth:`Simulation.sample_episode`).
    stress: dict[str, tuple[float, ...]] | None = None
    #: The scenario generator of this episode (refills ``stress_noise``), None without stressors.
    stress_rng: np.random.Generator | None = None
    stress_noise: np.ndarray | None = None  # (NOISE_BLOCK, n_stress_noise)
    #: Task progress evaluated on the navigation estimate (for the observation), with navigation on.
    nav_progress: dict[str, Any] | None = None


class SimState:
    """Per-episode mutable state of one vehicle (floats) or N vehicles (arrays), owned by an env."""

    __slots__ = ("control_energy", "current", "disturbance", "failed", "failure", "forces", "nav_progress",
                 "path_length", "progress", "reached", "saturated_time", "squared_errors", "state", "steps", "stress",
                 "t", "thruster_energy", "time_to_goal")

    def __init__(self, episode: Episode, n_thrusters: int, n_errors: int) -> None:
        self.state: tuple[Any, ...] = episode.state
        self.forces: tuple[Any, ...] = (0.0,) * n_thrusters
        self.t: Any = 0.0
        self.steps: Any = 0
        self.disturbance: tuple[Any, ...] = episode.disturbance
        self.current: tuple[Any, ...] = episode.current
        self.progress: dict[str, Any] = dict(episode.progress)
        self.path_length: Any = 0.0
        self.control_energy: Any = 0.0
        self.thruster_energy: Any = 0.0
        self.saturated_time: Any = 0.0
        self.squared_errors: tuple[Any, ...] = (0.0,) * n_errors
        self.reached: Any = False
        self.failed: Any = False
        self.failure: Any = 0  # index into FAILURE_NAMES of the first failure
        self.time_to_goal: Any = math.nan
        self.stress: dict[str, tuple[Any, ...]] = dict(episode.stress or {})
        self.nav_progress: dict[str, Any] = dict(episode.nav_progress or {})


class StepResult:
    """Outputs of one generic step (components)."""

    __slots__ = ("current", "disturbance", "diverged", "failed", "observation", "reward", "success", "tau",
                 "terminated")

    def __init__(self, observation: list[Any], reward: Any, terminated: Any, success: Any, failed: Any,
                 tau: tuple[Any, ...], disturbance: Any, current: Any, diverged: Any = False) -> None:
        self.observation = observation
        self.reward = reward
        self.terminated = terminated
        self.success = success
        self.failed = failed
        self.tau = tau
        self.disturbance = disturbance
        self.current = current
        self.diverged = diverged


class Simulation:
    """Resolved configuration plus the sampling and stepping code shared by the single and vector envs.

    Args:
        task: The control task.
        coefficients: Nominal set: a name, a TOML path, or a :class:`coefficients.CoefficientSet`.
        randomization: Randomisation spec (see :mod:`auv_env.scenarios.randomization`), or None.
        perturbation: Shorthand for ``randomization={"perturbation": p}``; not both.
        disturbance: Sway-disturbance process spec (see :mod:`auv_env.physics.disturbances`).
        current: Ocean-current process spec.
        dt: Control period (s).
        substeps: Minimum number of RK4 sub-steps per control period; more are taken where the state is stiff
            (:func:`auv_env.physics.dynamics.substeps_for`), so that every step meets
            :data:`auv_env.physics.dynamics.RK4_TOLERANCE`.
        integrator: ``"adaptive"`` (default, the v1 ids) or ``"fixed"``: exactly ``substeps`` RK4 steps per period,
            the v0 ids' legacy integrator (inaccurate at dt = 0.2 s; kept so that published v0 results reproduce);
            ``"relative"`` (DepthHeading-v3's; opt-in elsewhere): the adaptive sub-steps, integrating the velocity
            relative to a current or wave flow uniform in space (``relative=True`` of
            :func:`auv_env.physics.dynamics.integrate_components`: as accurate, cheaper with a current or waves, but
            not the default's numbers; without a current or waves it is the default, bit for bit).
        action_mode: ``"wrench"`` or ``"thrusters"``.
        thruster_lag: Apply each thruster's first-order lag.
        thrusters: Thruster layout (None: the default layout).
        observe_disturbance: Append the sway disturbance and body-frame current to the observation.
        max_depth: Depth (m) beyond which the episode fails; reaching z < 0 (broaching) fails too.
        action_cost: Reward penalty per unit mean squared normalised action, per step.
        waves: Sea state (:mod:`auv_env.physics.waves`), or None.
        mismatch: Plant mismatch (:mod:`auv_env.scenarios.mismatch`), or None.
        loads: Constant unknown loads (:mod:`auv_env.scenarios.loads`), or None.
        thruster_faults: Thruster faults (:mod:`auv_env.scenarios.faults`), or None.
        navigation: Navigation sensors (:mod:`auv_env.sensing`); None/"perfect": the truth is observed.
        delay: Control steps (0-3) between an action and its effect; the first ``delay`` steps of an episode
            apply the zero action (no thrust).
        scenario: The level name the stressors were resolved from (recorded by :meth:`describe`).
    """

    def __init__(self, task: Task, coefficients: Any = "hong2022", randomization: Any = None,
                 perturbation: float | None = None, disturbance: Any = "ou", current: Any = None,
                 dt: float = 0.2, substeps: int = 1, action_mode: str = "wrench", thruster_lag: bool = True,
                 thrusters: Any = None, observe_disturbance: bool = False, max_depth: float = 50.0,
                 action_cost: float = 0.05, waves: Any = None, mismatch: Any = None, loads: Any = None,
                 thruster_faults: Any = None, navigation: Any = None, delay: int = 0,
                 scenario: str = "nominal", integrator: str = "adaptive") -> None:
        self.task = task
        self.nominal = coefficient_sets.resolve(coefficients)
        if perturbation is not None and randomization is not None:
            raise ValueError("give either randomization or perturbation, not both")
        if perturbation is not None:
            if not (is_number(perturbation) and 0.0 <= perturbation < 1.0):  # as Randomization.uniform checks
                raise ValueError(f"perturbation must be a number in [0, 1), got {perturbation!r}")
            randomization = float(perturbation) if perturbation > 0 else None
        self.randomization: Randomization | None = Randomization.from_config(randomization)
        if self.randomization is not None:  # fail at construction, not at the first reset
            self.randomization.sample(self.nominal, np.random.default_rng(0))
        self.disturbance: Process = make_sway_disturbance(disturbance)
        self.current: Process = make_current(current)
        # Physical ranges: a control period of an AUV autopilot is 10 ms - 1 s; sub-steps beyond MAX_SUBSTEPS
        # are never needed (the rule chooses them); Table 1's rated depth is 50 m, a research tank is deeper.
        self.dt = check_number("dt", dt, 0.01, 1.0, "s")
        self.substeps = check_number("substeps", substeps, 1, dynamics.MAX_SUBSTEPS, integer=True)
        if integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {list(INTEGRATORS)}, got {integrator!r}")
        self.integrator = integrator
        if action_mode not in ACTION_MODES:
            raise ValueError(f"action_mode must be one of {list(ACTION_MODES)}, got {action_mode!r}")
        self.action_mode = action_mode
        self.thruster_lag = check_flag("thruster_lag", thruster_lag)
        self.observe_disturbance = check_flag("observe_disturbance", observe_disturbance)
        self.max_depth = check_number("max_depth", max_depth, 0.0, 1000.0, "m", low_open=True)
        self.action_cost = check_number("action_cost", action_cost, 0.0, 100.0)
        for key in ("depth_range", "depth_limits", "goal_depth_limits"):  # the task's depths inside the depth range
            bounds = getattr(task, key, None)
            if bounds is not None and not (bounds[0] >= 0.0 and bounds[1] < self.max_depth):
                raise ValueError(f"{key} {tuple(bounds)} must lie inside [0, max_depth) = [0, {self.max_depth:g}) m")
        self.layout: ThrusterLayout = layout_from_config(thrusters)
        self._prepare_thruster_constants()
        self.n_sway_noise = self.disturbance.n_noise
        self.n_noise = self.disturbance.n_noise + self.current.n_noise
        self.observation_spec = observation_spec(self.layout, task, observe_disturbance)
        self.action_dim = 3 if action_mode == "wrench" else self.layout.count
        self._prepare_stressors(waves, mismatch, loads, thruster_faults, navigation, delay, scenario)

    def _prepare_stressors(self, waves: Any, mismatch: Any, loads: Any, thruster_faults: Any, navigation: Any,
                           delay: Any, scenario: Any) -> None:
        if not isinstance(scenario, str) or scenario not in LEVELS:
            raise ValueError(f"scenario must be one of {list(LEVELS)}, got {scenario!r}")
        self.scenario = scenario
        self.waves = make_waves(waves)
        if self.waves is not None and self.waves.water_depth is not None and self.waves.water_depth < self.max_depth:
            raise ValueError(f"waves: water_depth ({self.waves.water_depth:g} m) must be at least max_depth "
                             f"({self.max_depth:g} m): the vehicle may not go below the sea bed")
        self.mismatch = make_mismatch(mismatch)
        self.loads = make_loads(loads)
        self.faults = make_thruster_faults(thruster_faults)
        self.navigation = make_navigation(navigation)
        if isinstance(delay, (bool, np.bool_)) or not isinstance(delay, (int, np.integer)) or not (
                0 <= delay <= MAX_DELAY):
            raise ValueError(f"delay must be an integer number of control steps in [0, {MAX_DELAY}], got {delay!r}")
        self.delay = int(delay)
        faults = self.faults
        self.thrust_gains = faults is not None or (self.mismatch is not None and self.mismatch.thrust_gain)
        self.deadband_forces = None
        self.fault_lag = None
        if faults is not None:
            if faults.deadband > 0.0:
                self.deadband_forces = tuple(faults.deadband * f for f in self.thruster_model.f_max)
            if faults.lag_factor != 1.0 and self.thruster_lag:
                self.fault_lag = tuple(self.thruster_model.lag_factor(T * faults.lag_factor)
                                       for T in self.layout.time_constants.tolist())
        self.n_stress_noise = 0 if self.navigation is None else self.navigation.n_noise
        self.stressed = any(x is not None for x in (self.waves, self.mismatch, self.loads, faults, self.navigation)
                            ) or self.delay > 0

    # -- constants -----------------------------------------------------------------------------
    def _prepare_thruster_constants(self) -> None:
        self.thruster_model = model = ThrusterModel(self.layout, self.action_mode, self.dt, self.thruster_lag)
        self.thrust_scales, self.symmetric_thrust = model.thrust_scales, model.symmetric_thrust
        self.prediction_substeps = self._prediction_substeps()

    def _prediction_substeps(self) -> int:
        """A fixed sub-step count for model-based controllers' predictions (their model is the nominal set).

        The sub-step rule evaluated at a fast turn at top speed - full-authority surge speed, 10 % of it in sway,
        half the full-authority heave speed and 30 % of the full-moment yaw rate - which covers the closed-loop
        operating envelope: over LOS/PID episodes on all four tasks the one-step prediction error against the
        plant stays below :data:`~auv_env.physics.dynamics.RK4_TOLERANCE` (tests/test_accuracy.py; with hong2022
        this gives 5 sub-steps, and 3 already keep the error below 7e-4). The rule's worst corner (every speed at
        its maximum at once, which the thrusters cannot produce together) would ask 18.
        """
        c = self.nominal
        pos, _ = self.layout.wrench_limits
        u = dynamics.steady_speed(c.X_u, c.X_uu, float(pos[0]))
        w = dynamics.steady_speed(c.Z_w, c.Z_ww, float(pos[1]) + abs(c.weight - c.buoyancy))
        r = dynamics.steady_speed(c.N_r, c.N_rr, float(pos[2]))
        envelope = (0.0, 0.0, 0.0, 0.0, u, 0.1 * u, 0.5 * w, 0.3 * r)
        rate = dynamics.stiffness_bound(FLOAT_OPS, envelope, dynamics.model_parameters(c), None)
        return dynamics.substeps_for(rate, self.dt, self.substeps)

    def wrench_to_action(self, tau: Sequence[float]) -> np.ndarray:
        """The normalised action that requests ``tau`` (clipped to [-1, 1]; thrusters mode: allocated)."""
        return self.thruster_model.action_from_wrench(tau)

    # -- per episode (scalar) --------------------------------------------------------------------
    def sample_episode(self, rng: np.random.Generator, coefficients: CoefficientSet | None = None) -> Episode:
        """Draw one episode: coefficients, start state and reference, disturbance/current state, noise.

        The order of draws is fixed: this is what makes a vector sub-environment and a single
        environment seeded alike identical.
        """
        if coefficients is None:
            coeffs = self.nominal if self.randomization is None else self.randomization.sample(self.nominal, rng)
        else:
            coeffs = coefficient_sets.resolve(coefficients)
        state, ref = self.task.sample(rng)
        progress = self.task.init_progress(ref, state)
        dist = self.disturbance.reset(rng)
        cur = self.current.reset(rng)
        noise = rng.standard_normal((NOISE_BLOCK, self.n_noise)) if self.n_noise else None
        state = tuple(float(v) for v in state)
        if not self.stressed:
            return Episode(coeffs, state, ref, progress, dist, cur, noise)
        # Stressors: one integer from the env's generator seeds this episode's scenario generator, after all
        # the draws above; its draws, in order: mismatch, faults, loads, waves, navigation, navigation noise.
        srng = np.random.default_rng(int(rng.integers(0, 2**63 - 1)))
        stress: dict[str, tuple[float, ...]] = {}
        gain = 1.0
        if self.mismatch is not None:
            mismatched, gain = self.mismatch.sample(coeffs, srng)
            if coefficients is None:  # a plant fixed by the caller stays as given
                coeffs = mismatched
        if self.thrust_gains:
            n = self.layout.count
            if self.faults is not None:
                faults = self.faults.sample(srng, self.layout)
                gains, after, failure_time = faults.gains, faults.gains_after, faults.failure_time
            else:
                gains, after, failure_time = (1.0,) * n, (1.0,) * n, math.inf
            stress["gains"] = tuple(g * gain for g in gains)
            stress["gains_after"] = tuple(g * gain for g in after)
            stress["failure_time"] = (failure_time,)
        if self.loads is not None:
            stress["loads"] = self.loads.sample(srng, self.thruster_model.tau_pos)
        if self.waves is not None:
            stress["waves"] = self.waves.reset(srng)
        nav_progress = None
        if self.navigation is not None:
            nav = self.navigation.reset(srng, state)
            estimate, measurements = self.navigation.initial(nav)
            stress["nav"], stress["estimate"] = tuple(nav), tuple(estimate)
            stress["measurements"] = tuple(measurements[k] for k in MEASUREMENT_NAMES)
            nav_progress = self.task.init_progress(ref, estimate)
        if self.delay:
            stress["pending"] = (0.0,) * (self.delay * self.action_dim)
        snoise = srng.standard_normal((NOISE_BLOCK, self.n_stress_noise)) if self.n_stress_noise else None
        return Episode(coeffs, state, ref, progress, dist, cur, noise, stress, srng, snoise, nav_progress)

    def new_sim_state(self, episode: Episode) -> SimState:
        """Fresh per-episode state."""
        return SimState(episode, self.layout.count, len(self.task.error_names))

    # -- per step (generic) ----------------------------------------------------------------------
    def observation(self, ops: Any, sim: SimState, task_obs: list[Any], disturbance: Any,
                    current: Any, state: Sequence[Any] | None = None) -> list[Any]:
        """Full observation components: common part, thrust levels, task part, optional disturbance.

        ``state``: what the vehicle knows of its state (the navigation estimate); default the true state.
        """
        s = sim.state if state is None else state
        obs = [
            ops.clip(s[4], -5.0, 5.0),
            ops.clip(s[5] / 0.5, -5.0, 5.0),
            ops.clip(s[6] / 0.5, -5.0, 5.0),
            ops.clip(s[7] / 0.5, -5.0, 5.0),
            ops.clip(2.0 * s[2] / self.max_depth - 1.0, -5.0, 5.0),
        ]
        if self.symmetric_thrust:
            obs += [f * inv_hi for f, (_, inv_hi) in zip(sim.forces, self.thrust_scales)]
        else:
            obs += [f * ops.where(f >= 0.0, inv_hi, inv_lo)
                    for f, (inv_lo, inv_hi) in zip(sim.forces, self.thrust_scales)]
        obs += task_obs
        if self.observe_disturbance:
            if current is None:
                u_c = v_c = ops.zeros_like(s[0])
            else:
                c, sn = ops.cos(s[3]), ops.sin(s[3])
                u_c, v_c = current[0] * c + current[1] * sn, current[1] * c - current[0] * sn
            obs += [ops.clip(disturbance / 10.0, -5.0, 5.0), ops.clip(u_c, -5.0, 5.0), ops.clip(v_c, -5.0, 5.0)]
        return obs

    def initial_observation(self, ops: Any, sim: SimState, ref: Mapping[str, Any]) -> list[Any]:
        """Observation at a reset (no step taken)."""
        known = sim.stress["estimate"] if self.navigation is not None else sim.state
        progress = sim.nav_progress if self.navigation is not None else sim.progress
        result = self.task.evaluate(ops, ref, progress, known, sim.t)
        return self.observation(ops, sim, result.observation, self.disturbance.value(ops, sim.disturbance, sim.t),
                                self.current.value(ops, sim.current, sim.t), known)

    def thruster_gains(self, ops: Any, sim: SimState) -> tuple[Any, ...] | None:
        """Each thruster's thrust factor now (faults and the mismatch's thrust gain), or None (all 1)."""
        if not self.thrust_gains:
            return None
        st = sim.stress
        failed = sim.t >= st["failure_time"][0]
        return tuple(ops.where(failed, a, b) for a, b in zip(st["gains_after"], st["gains"]))

    # -- waves: the integrator in a time- and depth-varying flow --------------------------------------------
    def _flow(self, current: Sequence[Any] | None, wave_state: Sequence[Any]) -> Any:
        waves = WaveFlow(tuple(wave_state), self.waves.components, self.waves.water_depth)
        return waves if current is None else FlowSum((UniformFlow(*current), waves))

    def _step_flow(self, ops: Any, state: Sequence[Any], current: Any, wave_state: Any, t: Any) -> Any:
        """This control step's flow: exact at every RK4 stage, or its expansion at the step's start (waves docs)."""
        flow = self._flow(current, wave_state)
        if self.waves.evaluation == "stage":
            return flow
        c, sn = ops.cos(state[3]), ops.sin(state[3])
        xdot, ydot, zdot = state[4] * c - state[5] * sn, state[4] * sn + state[5] * c, state[6]
        dt = self.dt
        ends = ((t, t + dt), (state[0], state[0] + dt * xdot), (state[1], state[1] + dt * ydot),
                (state[2], state[2] + dt * zdot))
        if ops.batched:  # both ends in one evaluation on (2, N) arrays (the wave sum is a loop of array operations)
            both = flow.flow(ops, *(np.stack(np.broadcast_arrays(*pair)) for pair in ends), xdot, ydot, zdot)
            both = [c if np.ndim(c) == 2 else np.broadcast_to(c, (2, *np.shape(c))) for c in both]
            return StepFlow(tuple(c[0] for c in both), tuple(c[1] for c in both), t, dt)
        start = flow.flow(ops, *(pair[0] for pair in ends), xdot, ydot, zdot)
        end = flow.flow(ops, *(pair[1] for pair in ends), xdot, ydot, zdot)
        return StepFlow(tuple(start), tuple(end), t, dt)

    def step(self, ops: Any, sim: SimState, params: dynamics.ModelParameters, ref: Mapping[str, Any],
             action: Sequence[Any], noise: Sequence[Any], stress_noise: Sequence[Any] = ()) -> StepResult:
        """Advance ``sim`` by one control period under a (clipped, finite) normalised ``action``.

        ``stress_noise``: this step's :attr:`n_stress_noise` standard normals (navigation sensors).
        """
        dt = self.dt
        model = self.thruster_model
        stress = sim.stress
        applied = action
        if self.delay:  # FIFO: the action sent ``delay`` steps ago acts now
            pending = stress["pending"]
            applied = pending[:self.action_dim]
            stress["pending"] = tuple(pending[self.action_dim:]) + tuple(action)
        commanded, saturated = model.commanded_forces(ops, applied)
        if self.deadband_forces is not None:
            commanded = [ops.where(ops.abs(c) < band, 0.0 * c, c) for c, band in zip(commanded, self.deadband_forces)]
        delivered, after = model.respond(ops, sim.forces, commanded, self.fault_lag)
        sim.forces = tuple(after)
        gains = self.thruster_gains(ops, sim)
        if gains is not None:
            delivered = [f * g for f, g in zip(delivered, gains)]
        tau = model.wrench(ops, delivered)
        plant_tau = tau if self.loads is None else [a + b for a, b in zip(tau, stress["loads"])]
        d = self.disturbance.value(ops, sim.disturbance, sim.t)
        cur = self.current.value(ops, sim.current, sim.t)
        previous = sim.state
        flow = None if self.waves is None else self._step_flow(ops, previous, cur, stress["waves"], sim.t)
        if self.integrator == "fixed":  # v0: a fixed number of RK4 steps, whatever the stiffness
            s = (dynamics.rk4_components(ops, previous, plant_tau, params, dt, d, cur, ops.abs, self.substeps)
                 if flow is None else dynamics.rk4_flow_components(ops, previous, plant_tau, params, dt, d, flow, sim.t,
                                                                     ops.abs, self.substeps))
        else:
            s = dynamics.integrate_components(ops, previous, plant_tau, params, dt, d, None if flow else cur,
                                              self.substeps, flow=flow, time=sim.t,
                                              relative=self.integrator == "relative")
        # NaN compares False, so this also catches non-finite states; the diverged vehicle keeps its last state.
        ok = (ops.abs(s[4]) + ops.abs(s[5]) + ops.abs(s[6]) + ops.abs(s[7])) < RUNAWAY_SPEED
        if ops.batched:
            diverged = ~ok
            if diverged.any():
                s = tuple(ops.where(ok, a, b) for a, b in zip(s, previous))
                warnings.warn(f"auv_env: the simulation diverged in sub-environment(s) {np.flatnonzero(diverged)};"
                              " those episodes end (info['failure'] == 'diverged')", RuntimeWarning, stacklevel=3)
        else:
            diverged = not ok
            if diverged:
                s = previous
                warnings.warn("auv_env: the simulation diverged; the episode ends (info['failure'] == 'diverged')",
                              RuntimeWarning, stacklevel=3)
        sim.state = s
        k = self.n_sway_noise
        sim.disturbance = self.disturbance.step(ops, sim.disturbance, sim.t, dt, noise[:k])
        sim.current = self.current.step(ops, sim.current, sim.t, dt, noise[k:])
        known = s
        if self.navigation is not None:
            nav, known, measurements = self.navigation.step(ops, stress["nav"], s, sim.t, dt, stress_noise)
            stress["nav"], stress["estimate"] = tuple(nav), tuple(known)
            stress["measurements"] = tuple(measurements[name] for name in MEASUREMENT_NAMES)
        sim.t = t = sim.t + dt
        sim.steps = sim.steps + 1
        task = self.task
        result = task.evaluate(ops, ref, sim.progress, s, t)
        sim.progress = result.progress
        z = s[2]
        broached, too_deep = z < 0.0, z > self.max_depth
        failed = result.failure | broached | too_deep | diverged
        success = result.success & (diverged == False)  # noqa: E712 - Python bools and arrays alike
        terminated = failed | (success & task.success_terminates)
        action_sq = 0.0
        for a in action:
            action_sq = action_sq + a * a
        # bool * float is 0.0 or the value, on Python bools and numpy arrays alike
        reward = (result.reward - self.action_cost / len(action) * action_sq
                  + success * task.success_bonus - failed * task.failure_penalty)
        reward = ops.where(diverged, DIVERGED_PENALTY, reward)
        code = ops.where(diverged, 4, ops.where(broached, 1, ops.where(too_deep, 2, ops.where(failed, 3, 0))))
        sim.failure = ops.where(sim.failed, sim.failure, code)
        # episode metrics
        dx, dy, dz = s[0] - previous[0], s[1] - previous[1], z - previous[2]
        sim.path_length = sim.path_length + ops.sqrt(dx * dx + dy * dy + dz * dz)
        sim.control_energy = sim.control_energy + (tau[0] * tau[0] + tau[1] * tau[1] + tau[2] * tau[2]) * dt
        thrust_sq = 0.0
        for f in delivered:
            thrust_sq = thrust_sq + f * f
        sim.thruster_energy = sim.thruster_energy + thrust_sq * dt
        sim.saturated_time = sim.saturated_time + saturated * dt
        sim.squared_errors = tuple([acc + e * e for acc, e in zip(sim.squared_errors, result.errors)])
        sim.time_to_goal = ops.where(success & (sim.reached == False), t, sim.time_to_goal)  # noqa: E712
        sim.reached = sim.reached | success
        sim.failed = sim.failed | failed
        if self.observe_disturbance:
            d_obs = self.disturbance.value(ops, sim.disturbance, t)
            cur_obs = self.current.value(ops, sim.current, t)
        else:
            d_obs = cur_obs = None
        task_obs = result.observation
        if self.navigation is not None:  # the observation comes from the onboard navigation solution
            seen = task.evaluate(ops, ref, sim.nav_progress, known, t)
            sim.nav_progress = seen.progress
            task_obs = seen.observation
        obs = self.observation(ops, sim, task_obs, d_obs, cur_obs, known)
        return StepResult(obs, reward, terminated, success, failed, tau, d, cur, diverged)

    def episode_metrics(self, ops: Any, sim: SimState) -> dict[str, Any]:
        """Metrics of the episode so far (call at its end): success, time to goal, RMS errors, energy."""
        steps = ops.maximum(sim.steps, 1)
        rms = {name: ops.sqrt(acc / steps) for name, acc in zip(self.task.error_names, sim.squared_errors)}
        metrics = {
            "success": self.task.episode_success(ops, sim.reached, sim.failed, rms),
            "failed": sim.failed,
            "time_to_goal": sim.time_to_goal,
            "duration": sim.t,
            "path_length": sim.path_length,
            "control_energy": sim.control_energy,
            "thruster_energy": sim.thruster_energy,
            "saturated_time": sim.saturated_time,
        }
        metrics.update({f"rms_{name}": value for name, value in rms.items()})
        return metrics

    def describe(self) -> dict[str, Any]:
        """The resolved configuration as plain data (for run folders)."""
        return {
            "task": {"name": self.task.name, **self.task.describe()},
            "coefficients": self.nominal.name,
            "randomization": None if self.randomization is None else self.randomization.describe(),
            "disturbance": self.disturbance.describe(),
            "current": self.current.describe(),
            "dt": self.dt, "substeps": self.substeps, "integrator": self.integrator, "action_mode": self.action_mode,
            "thruster_lag": self.thruster_lag, "observe_disturbance": self.observe_disturbance,
            "max_depth": self.max_depth, "action_cost": self.action_cost,
            "scenario": self.describe_scenario(),
        }

    def describe_scenario(self) -> dict[str, Any]:
        """The level and every resolved stressor (plain data; task options are in ``describe()["task"]``)."""

        def spec(x: Any) -> Any:
            return None if x is None else x.describe()

        return {"level": self.scenario, "current": self.current.describe(), "disturbance": self.disturbance.describe(),
                "waves": spec(self.waves), "mismatch": spec(self.mismatch), "loads": spec(self.loads),
                "thruster_faults": spec(self.faults), "navigation": spec(self.navigation), "delay": self.delay}
