"""Sway-disturbance processes and ocean currents, seeded from the environment's RNG.

Every process is a frozen spec with a per-episode state tuple. :meth:`reset` draws the initial state
from a ``numpy.random.Generator`` (scalar, once per episode); :meth:`step` and :meth:`value` are written
against :mod:`auv_env.ops` so the single and the vector environment share them. Per-step randomness
arrives as ``noise``: ``n_noise`` standard normals drawn by the environment from the same generator.

Stochastic processes use the exact discretisation of the first-order (Ornstein-Uhlenbeck /
Gauss-Markov) model ``x' = -(x - mean)/T + sqrt(2/T) std w``::

    x[k+1] = mean + (x[k] - mean) a + std sqrt(1 - a^2) n[k],   a = exp(-dt / T),  n[k] ~ N(0, 1)

so the stationary standard deviation is ``std`` and the autocorrelation ``exp(-|lag|/T)`` whatever ``dt``.

Physical ranges (checked at construction): sway forces up to :data:`MAX_SWAY_FORCE` (the surge thrust
authority of the default layout), current speeds up to :data:`MAX_CURRENT_SPEED` (about the vehicle's top
speed, 1.02 m/s: beyond it no controller can hold station), vertical currents up to :data:`MAX_VERTICAL_CURRENT`.

Flows
-----
The water velocity the dynamics see is a *flow*: an object with
``flow(ops, t, x, y, z, xdot, ydot, zdot) -> (v_n, v_e, v_d, a_n, a_e, a_d)``, the NED water velocity (m/s) at
time ``t`` and NED position ``(x, y, z)`` and its rate of change (m/s^2) along the path of a vehicle moving at
``(xdot, ydot, zdot)``. A current process gives a
:class:`UniformFlow` per control step (uniform in space and held over the step, so its acceleration is zero);
:mod:`auv_env.physics.waves` gives wave orbital velocities that vary with time and depth; :class:`FlowSum`
adds them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any, ClassVar

import numpy as np

from auv_env.ops import TWO_PI
from auv_env.validation import check_positive, check_range

#: Largest sway-disturbance force accepted (N): the surge thrust authority of the default layout.
MAX_SWAY_FORCE = 40.0
#: Largest horizontal current speed accepted (m/s), about the vehicle's top speed (1.02 m/s).
MAX_CURRENT_SPEED = 1.0
#: Largest vertical current accepted (m/s); measured upwellings are of the order of cm/s.
MAX_VERTICAL_CURRENT = 0.2


def ou_step(mean: Any, x: Any, std: float, time_constant: float, dt: float, noise: Any) -> Any:
    """One exact step of a stationary OU process (see the module docstring)."""
    a = math.exp(-dt / time_constant)
    return mean + (x - mean) * a + std * math.sqrt(1.0 - a * a) * noise


def _check_finite(owner: str, **values: float) -> None:
    for key, value in values.items():
        if isinstance(value, bool) or not (isinstance(value, (int, float)) and math.isfinite(value)):
            raise ValueError(f"{owner}: {key} must be a finite number, got {value!r}")


def _check_at_most(owner: str, limit: float, unit: str, **values: float) -> None:
    for key, value in values.items():
        if abs(value) > limit:
            raise ValueError(f"{owner}: |{key}| must be at most {limit:g} {unit}, got {value!r}")


def _as_float(value: Any) -> Any:
    """Convert numpy scalars to float (so ``np.float64(0.3)`` and ``0.3`` mean the same); anything else unchanged."""
    if isinstance(value, np.generic) and not isinstance(value, np.bool_):
        return value.item()
    return value


# --------------------------------------------------------------------------------------------------
# Flows: water velocity and its time derivative, NED, as the dynamics query them.


@dataclass(frozen=True)
class UniformFlow:
    """A uniform, steady flow ``(v_n, v_e, v_d)`` (m/s): what a current process gives for one control step."""

    v_n: Any
    v_e: Any
    v_d: Any = 0.0

    def flow(self, ops: Any, t: Any, x: Any, y: Any, z: Any, xdot: Any = None, ydot: Any = None,
             zdot: Any = None) -> tuple[Any, ...]:
        """Velocity (NED, m/s) and its rate of change (zero, also along a moving vehicle's path)."""
        return (self.v_n, self.v_e, self.v_d, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class FlowSum:
    """The sum of several flows (e.g. a current plus waves)."""

    parts: tuple[Any, ...]

    def flow(self, ops: Any, t: Any, x: Any, y: Any, z: Any, xdot: Any = None, ydot: Any = None,
             zdot: Any = None) -> tuple[Any, ...]:
        """Component-wise sum of the parts' velocities and rates of change."""
        total = list(self.parts[0].flow(ops, t, x, y, z, xdot, ydot, zdot))
        for part in self.parts[1:]:
            for i, value in enumerate(part.flow(ops, t, x, y, z, xdot, ydot, zdot)):
                total[i] = total[i] + value
        return tuple(total)


class Process:
    """Base of disturbance and current processes."""

    kind: ClassVar[str] = ""
    state_dim: ClassVar[int] = 0
    n_noise: ClassVar[int] = 0

    def reset(self, rng: np.random.Generator) -> tuple[float, ...]:
        """Initial state for a new episode, drawn from ``rng``."""
        return ()

    def step(self, ops: Any, state: Sequence[Any], t: Any, dt: float, noise: Sequence[Any]) -> tuple[Any, ...]:
        """State after ``dt`` seconds (``t`` is the time at the start of the step)."""
        return tuple(state)

    def describe(self) -> dict[str, Any]:
        """The spec as a plain dict (for logs and run folders)."""
        return {"kind": self.kind, **{f.name: getattr(self, f.name) for f in fields(self)}}  # type: ignore[arg-type]


# --------------------------------------------------------------------------------------------------
# Sway disturbance: a force d_Y (N) in the sway equation of Eq. 3.


@dataclass(frozen=True)
class NoDisturbance(Process):
    """No sway disturbance."""

    kind: ClassVar[str] = "none"

    def value(self, ops: Any, state: Sequence[Any], t: Any) -> Any:
        """Sway force (N)."""
        return 0.0


@dataclass(frozen=True)
class ConstantDisturbance(Process):
    """A constant sway force per episode, drawn uniformly from ``[low, high]`` (N)."""

    low: float = -3.0
    high: float = 3.0
    kind: ClassVar[str] = "constant"
    state_dim: ClassVar[int] = 1

    def __post_init__(self) -> None:
        _check_finite("constant disturbance", low=self.low, high=self.high)
        _check_at_most("constant disturbance", MAX_SWAY_FORCE, "N", low=self.low, high=self.high)
        object.__setattr__(self, "low", float(self.low))
        object.__setattr__(self, "high", float(self.high))
        if self.low > self.high:
            raise ValueError(f"constant disturbance: low ({self.low}) must not exceed high ({self.high})")

    def reset(self, rng: np.random.Generator) -> tuple[float, ...]:
        """Draw the episode's force."""
        return (float(rng.uniform(self.low, self.high)),)

    def value(self, ops: Any, state: Sequence[Any], t: Any) -> Any:
        """Sway force (N)."""
        return state[0]


@dataclass(frozen=True)
class SinusoidDisturbance(Process):
    """``amplitude sin(2 pi t / period + phase)`` (N), phase uniform per episode (e.g. wave-induced sway)."""

    amplitude: float = 3.0
    period: float = 20.0
    kind: ClassVar[str] = "sinusoid"
    state_dim: ClassVar[int] = 1

    def __post_init__(self) -> None:
        _check_finite("sinusoid disturbance", amplitude=self.amplitude)
        _check_at_most("sinusoid disturbance", MAX_SWAY_FORCE, "N", amplitude=self.amplitude)
        check_positive("sinusoid disturbance", period=self.period)
        object.__setattr__(self, "amplitude", float(self.amplitude))
        object.__setattr__(self, "period", float(self.period))

    def reset(self, rng: np.random.Generator) -> tuple[float, ...]:
        """Draw the episode's phase."""
        return (float(rng.uniform(0.0, TWO_PI)),)

    def value(self, ops: Any, state: Sequence[Any], t: Any) -> Any:
        """Sway force (N)."""
        return self.amplitude * ops.sin(TWO_PI * t / self.period + state[0])


@dataclass(frozen=True)
class OUDisturbance(Process):
    """Ornstein-Uhlenbeck sway force: stationary ``std`` (N), ``correlation_time`` (s), started stationary."""

    std: float = 2.0
    correlation_time: float = 5.0
    mean: float = 0.0
    kind: ClassVar[str] = "ou"
    state_dim: ClassVar[int] = 1
    n_noise: ClassVar[int] = 1

    def __post_init__(self) -> None:
        check_positive("ou disturbance", std=self.std, correlation_time=self.correlation_time)
        _check_finite("ou disturbance", mean=self.mean)
        _check_at_most("ou disturbance", MAX_SWAY_FORCE, "N", std=self.std, mean=self.mean)
        for key in ("std", "correlation_time", "mean"):
            object.__setattr__(self, key, float(getattr(self, key)))

    def reset(self, rng: np.random.Generator) -> tuple[float, ...]:
        """Draw from the stationary distribution."""
        return (float(self.mean + self.std * rng.standard_normal()),)

    def step(self, ops: Any, state: Sequence[Any], t: Any, dt: float, noise: Sequence[Any]) -> tuple[Any, ...]:
        """Exact OU step."""
        return (ou_step(self.mean, state[0], self.std, self.correlation_time, dt, noise[0]),)

    def value(self, ops: Any, state: Sequence[Any], t: Any) -> Any:
        """Sway force (N)."""
        return state[0]


# --------------------------------------------------------------------------------------------------
# Ocean currents: horizontal, irrotational, uniform; (V_N, V_E, V_D) in m/s in NED.


@dataclass(frozen=True)
class NoCurrent(Process):
    """Still water."""

    kind: ClassVar[str] = "none"

    def value(self, ops: Any, state: Sequence[Any], t: Any) -> None:
        """Current (V_N, V_E, V_D) in m/s, or None for still water."""
        return None


@dataclass(frozen=True)
class ConstantCurrent(Process):
    """A constant current per episode: speed uniform in ``speed`` (m/s), direction uniform in ``direction``.

    ``direction`` is where the water flows *to*, in rad from north (clockwise towards east).
    """

    speed: tuple[float, float] = (0.0, 0.3)
    direction: tuple[float, float] = (-math.pi, math.pi)
    kind: ClassVar[str] = "constant"
    state_dim: ClassVar[int] = 2

    def __post_init__(self) -> None:
        speed = check_range("constant current", "speed", self.speed, minimum=0.0)
        _check_at_most("constant current", MAX_CURRENT_SPEED, "m/s", speed=speed[1])
        object.__setattr__(self, "speed", speed)
        object.__setattr__(self, "direction", check_range("constant current", "direction", self.direction))

    def reset(self, rng: np.random.Generator) -> tuple[float, ...]:
        """Draw speed and direction."""
        speed = float(rng.uniform(*self.speed))
        direction = float(rng.uniform(*self.direction))
        return (speed * math.cos(direction), speed * math.sin(direction))

    def value(self, ops: Any, state: Sequence[Any], t: Any) -> tuple[Any, Any, float]:
        """Current (V_N, V_E, V_D) in m/s."""
        return (state[0], state[1], 0.0)


@dataclass(frozen=True)
class GaussMarkovCurrent(Process):
    """Slowly varying current (Fossen 2011, Sec. 8.3): first-order Gauss-Markov speed and direction.

    Speed: OU about ``mean_speed`` with stationary ``speed_std`` and ``speed_time_constant``, limited to
    ``speed_bounds`` (m/s). Direction (rad, where the water flows to): a mean drawn uniformly per episode
    and an OU deviation with ``direction_std`` and ``direction_time_constant`` (so the direction drifts by
    about ``direction_std`` around the episode's mean, with that correlation time). Both start stationary.

    Optional, all off by default (then the process and its draws are exactly those of earlier versions):

    * a **step change** at a time uniform in ``step_time = (t0, t1)`` s: the speed jumps by ``step_speed``
      (m/s, then limited to ``speed_bounds``) and the direction turns by ``step_angle`` rad, clockwise or
      anticlockwise with equal probability (e.g. a tidal-front crossing);
    * a **vertical component** ``v_d`` (m/s, positive down): OU about 0 with ``vertical_std`` and
      ``vertical_time_constant``.

    Extra draws come after the original three at the reset (step time, step sign, vertical start) and one
    extra standard normal per step for the vertical component.
    """

    mean_speed: float = 0.15
    speed_std: float = 0.05
    speed_time_constant: float = 60.0
    speed_bounds: tuple[float, float] = (0.0, 0.5)
    direction_std: float = 0.2
    direction_time_constant: float = 60.0
    step_time: tuple[float, float] | None = None
    step_speed: float = 0.0
    step_angle: float = 0.0
    vertical_std: float = 0.0
    vertical_time_constant: float = 60.0
    kind: ClassVar[str] = "gauss_markov"

    def __post_init__(self) -> None:
        name = "gauss_markov current"
        _check_finite(name, mean_speed=self.mean_speed, step_speed=self.step_speed, step_angle=self.step_angle,
                      vertical_std=self.vertical_std)
        check_positive(name, speed_std=self.speed_std, speed_time_constant=self.speed_time_constant,
                       direction_std=self.direction_std, direction_time_constant=self.direction_time_constant,
                       vertical_time_constant=self.vertical_time_constant)
        bounds = check_range(name, "speed_bounds", self.speed_bounds, minimum=0.0)
        _check_at_most(name, MAX_CURRENT_SPEED, "m/s", speed_bounds=bounds[1], step_speed=self.step_speed)
        if not bounds[0] <= self.mean_speed <= bounds[1]:
            raise ValueError(f"{name}: mean_speed {self.mean_speed} lies outside speed_bounds {bounds}")
        if not 0.0 <= self.vertical_std <= MAX_VERTICAL_CURRENT:
            raise ValueError(f"{name}: vertical_std must lie in [0, {MAX_VERTICAL_CURRENT}] m/s, "
                             f"got {self.vertical_std!r}")
        if abs(self.step_angle) > math.pi:
            raise ValueError(f"{name}: |step_angle| must be at most pi rad, got {self.step_angle!r}")
        if self.step_time is not None:
            object.__setattr__(self, "step_time", check_range(name, "step_time", self.step_time, minimum=0.0))
        elif self.step_speed != 0.0 or self.step_angle != 0.0:
            raise ValueError(f"{name}: step_speed/step_angle need step_time = (t0, t1), the window of the step")
        object.__setattr__(self, "speed_bounds", bounds)
        for key in ("mean_speed", "speed_std", "speed_time_constant", "direction_std", "direction_time_constant",
                    "step_speed", "step_angle", "vertical_std", "vertical_time_constant"):
            object.__setattr__(self, key, float(getattr(self, key)))

    @property
    def has_step(self) -> bool:
        """Whether a step change is configured."""
        return self.step_time is not None

    @property
    def state_dim(self) -> int:  # type: ignore[override]
        """speed, direction deviation, mean direction [, step time, step sign] [, vertical]."""
        return 3 + 2 * self.has_step + (self.vertical_std > 0.0)

    @property
    def n_noise(self) -> int:  # type: ignore[override]
        """Two standard normals per step, three with the vertical component."""
        return 2 + (self.vertical_std > 0.0)

    def reset(self, rng: np.random.Generator) -> tuple[float, ...]:
        """Draw the stationary speed, deviation and the episode's mean direction (then the optional parts)."""
        low, high = self.speed_bounds
        speed = min(max(self.mean_speed + self.speed_std * float(rng.standard_normal()), low), high)
        deviation = self.direction_std * float(rng.standard_normal())
        mean_direction = float(rng.uniform(-math.pi, math.pi))
        state: tuple[float, ...] = (speed, deviation, mean_direction)
        if self.has_step:
            state += (float(rng.uniform(*self.step_time)), 1.0 if rng.uniform() < 0.5 else -1.0)
        if self.vertical_std > 0.0:
            state += (self.vertical_std * float(rng.standard_normal()),)
        return state

    def step(self, ops: Any, state: Sequence[Any], t: Any, dt: float, noise: Sequence[Any]) -> tuple[Any, ...]:
        """Exact Gauss-Markov steps, speed limited to the bounds."""
        speed = ou_step(self.mean_speed, state[0], self.speed_std, self.speed_time_constant, dt, noise[0])
        deviation = ou_step(0.0, state[1], self.direction_std, self.direction_time_constant, dt, noise[1])
        out = (ops.clip(speed, *self.speed_bounds), deviation, *state[2:])
        if self.vertical_std > 0.0:
            vertical = ou_step(0.0, state[-1], self.vertical_std, self.vertical_time_constant, dt, noise[2])
            out = (*out[:-1], ops.clip(vertical, -MAX_VERTICAL_CURRENT, MAX_VERTICAL_CURRENT))
        return out

    def value(self, ops: Any, state: Sequence[Any], t: Any) -> tuple[Any, Any, Any]:
        """Current (V_N, V_E, V_D) in m/s."""
        speed = state[0]
        direction = state[2] + state[1]
        if self.has_step:
            after = t >= state[3]
            speed = ops.clip(speed + after * self.step_speed, *self.speed_bounds)
            direction = direction + after * (state[4] * self.step_angle)
        v_d = state[-1] if self.vertical_std > 0.0 else 0.0
        return (speed * ops.cos(direction), speed * ops.sin(direction), v_d)


SWAY_DISTURBANCES: Mapping[str, type[Process]] = {
    cls.kind: cls for cls in (NoDisturbance, ConstantDisturbance, SinusoidDisturbance, OUDisturbance)
}
CURRENTS: Mapping[str, type[Process]] = {cls.kind: cls for cls in (NoCurrent, ConstantCurrent, GaussMarkovCurrent)}


def _make(spec: Any, registry: Mapping[str, type[Process]], what: str) -> Process:
    if spec is None:
        return registry["none"]()
    if isinstance(spec, Process):
        if type(spec) not in registry.values():
            raise ValueError(f"{what}: {type(spec).__name__} is not a {what} process; choose from {sorted(registry)}")
        return spec
    if isinstance(spec, str):
        spec = {"kind": spec}
    if not isinstance(spec, Mapping):
        raise ValueError(f"{what}: expected None, a kind name, a mapping with 'kind', or a process; got {spec!r}")
    params = dict(spec)
    kind = params.pop("kind", None)
    if kind not in registry:
        raise ValueError(f"{what}: unknown kind {kind!r}; choose from {sorted(registry)}")
    cls = registry[kind]
    allowed = {f.name for f in fields(cls)}  # type: ignore[arg-type]
    unknown = sorted(set(params) - allowed)
    if unknown:
        raise ValueError(f"{what} {kind!r}: unknown parameter(s) {unknown}; allowed: {sorted(allowed)}")
    params = {k: tuple(_as_float(x) for x in v) if isinstance(v, (list, tuple)) else _as_float(v)
              for k, v in params.items()}
    try:
        return cls(**params)
    except TypeError as exc:  # e.g. a number compared with a string
        raise ValueError(f"{what} {kind!r}: invalid parameter value ({exc})") from None


def make_sway_disturbance(spec: Any) -> Process:
    """A sway-disturbance process from None, a kind name, ``{"kind": ..., **params}`` or an instance."""
    return _make(spec, SWAY_DISTURBANCES, "disturbance")


def make_current(spec: Any) -> Process:
    """A current process from None, a kind name, ``{"kind": ..., **params}`` or an instance."""
    return _make(spec, CURRENTS, "current")
