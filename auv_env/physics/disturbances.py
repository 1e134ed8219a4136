"""Sway-disturbance processes and ocean currents, seeded from the environment's RNG.

Every process is a frozen spec with a per-episode state tuple. :meth:`reset` draws the initial state
from a ``numpy.random.Generator`` (scalar, once per episode); :meth:`step` and :meth:`value` are written
against :mod:`auv_env.ops` so the single and the vector environment share them. Per-step randomness
arrives as ``noise``: ``n_noise`` standard normals drawn by the environment from the same generator.

Stochastic processes use the exact discretisation of the first-order (Ornstein-Uhlenbeck /
Gauss-Markov) model ``x' = -(x - mean)/T + sqrt(2/T) std w``::

    x[k+1] = mean + (x[k] - mean) a + std sqrt(1 - a^2) n[k],   a = exp(-dt / T),  n[k] ~ N(0, 1)

so the stationary standard deviation is ``std`` and the autocorrelation ``exp(-|lag|/T)`` whatever ``dt``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any, ClassVar

import numpy as np

from auv_env.ops import TWO_PI
from auv_env.validation import check_positive, check_range


def ou_step(mean: Any, x: Any, std: float, time_constant: float, dt: float, noise: Any) -> Any:
    """One exact step of a stationary OU process (see the module docstring)."""
    a = math.exp(-dt / time_constant)
    return mean + (x - mean) * a + std * math.sqrt(1.0 - a * a) * noise


def _check_finite(owner: str, **values: float) -> None:
    for key, value in values.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value)):
            raise ValueError(f"{owner}: {key} must be a finite number, got {value!r}")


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
        check_positive("sinusoid disturbance", period=self.period)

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
        object.__setattr__(self, "speed", check_range("constant current", "speed", self.speed, minimum=0.0))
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
    and an OU deviation with ``direction_std`` and ``direction_time_constant``. Both start stationary.
    """

    mean_speed: float = 0.15
    speed_std: float = 0.05
    speed_time_constant: float = 60.0
    speed_bounds: tuple[float, float] = (0.0, 0.5)
    direction_std: float = 0.2
    direction_time_constant: float = 60.0
    kind: ClassVar[str] = "gauss_markov"
    state_dim: ClassVar[int] = 3  # speed, direction deviation, mean direction
    n_noise: ClassVar[int] = 2

    def __post_init__(self) -> None:
        name = "gauss_markov current"
        _check_finite(name, mean_speed=self.mean_speed)
        check_positive(name, speed_std=self.speed_std, speed_time_constant=self.speed_time_constant,
                        direction_std=self.direction_std, direction_time_constant=self.direction_time_constant)
        bounds = check_range(name, "speed_bounds", self.speed_bounds, minimum=0.0)
        if not bounds[0] <= self.mean_speed <= bounds[1]:
            raise ValueError(f"{name}: mean_speed {self.mean_speed} lies outside speed_bounds {bounds}")
        object.__setattr__(self, "speed_bounds", bounds)

    def reset(self, rng: np.random.Generator) -> tuple[float, ...]:
        """Draw the stationary speed, deviation and the episode's mean direction."""
        low, high = self.speed_bounds
        speed = min(max(self.mean_speed + self.speed_std * float(rng.standard_normal()), low), high)
        deviation = self.direction_std * float(rng.standard_normal())
        mean_direction = float(rng.uniform(-math.pi, math.pi))
        return (speed, deviation, mean_direction)

    def step(self, ops: Any, state: Sequence[Any], t: Any, dt: float, noise: Sequence[Any]) -> tuple[Any, ...]:
        """Exact Gauss-Markov steps, speed limited to the bounds."""
        speed = ou_step(self.mean_speed, state[0], self.speed_std, self.speed_time_constant, dt, noise[0])
        deviation = ou_step(0.0, state[1], self.direction_std, self.direction_time_constant, dt, noise[1])
        return (ops.clip(speed, *self.speed_bounds), deviation, state[2])

    def value(self, ops: Any, state: Sequence[Any], t: Any) -> tuple[Any, Any, float]:
        """Current (V_N, V_E, V_D) in m/s."""
        direction = state[2] + state[1]
        return (state[0] * ops.cos(direction), state[0] * ops.sin(direction), 0.0)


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
    return cls(**params)


def make_sway_disturbance(spec: Any) -> Process:
    """A sway-disturbance process from None, a kind name, ``{"kind": ..., **params}`` or an instance."""
    return _make(spec, SWAY_DISTURBANCES, "disturbance")


def make_current(spec: Any) -> Process:
    """A current process from None, a kind name, ``{"kind": ..., **params}`` or an instance."""
    return _make(spec, CURRENTS, "current")
