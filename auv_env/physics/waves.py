"""Wave-induced water velocity from linear (Airy) wave theory, as a time- and depth-varying flow.

A sea state of significant height ``height`` (m) and (peak) ``period`` (s) travelling towards ``direction``
(rad from north, clockwise towards east; ``None`` draws it uniformly per episode) is a sum of ``n`` long-crested
components ``i`` with amplitude ``a_i``, frequency ``w_i``, wave number ``k_i`` and a random phase ``p_i``::

    theta_i = k_i (x cos(beta) + y sin(beta)) - w_i t + p_i            (surface elevation a_i cos theta_i)
    horizontal velocity (along beta)   a_i w_i   C_i(z) cos theta_i
    v_d (NED, positive down)          -a_i w_i   S_i(z) sin theta_i
    C_i(z) = cosh(k_i (h - z)) / sinh(k_i h),  S_i(z) = sinh(k_i (h - z)) / sinh(k_i h)   (z: depth, down)
    dispersion  w_i^2 = g k_i tanh(k_i h);     deep water (h = None): C = S = exp(-k_i z), w_i^2 = g k_i

so the orbital velocities decay with depth ``z`` (the NED z coordinate is positive down, hence ``exp(-k z)``)
and vanish at the sea bed in finite depth. ``flow(ops, t, x, y, z, xdot, ydot, zdot)`` returns the NED velocity
and its rate of change along the path of a vehicle moving at ``(xdot, ydot, zdot)`` (without them: the local
``dv/dt``, which is the fluid acceleration to first order in the steepness) - what the dynamics needs for the
relative-velocity form with the Froude-Krylov and added-mass fluid-acceleration force (Fossen 2011, Sec. 10.3).

Spectra: ``"regular"`` is one component of height ``height`` (amplitude ``height / 2``); ``"jonswap"``
(DNV-RP-C205, ``gamma`` = 3.3 by default) is sampled by ``components`` frequencies, one per bin of width
``dw`` over ``[0.5, 3] w_p``, each jittered uniformly inside its bin per episode (so the record does not repeat),
with amplitudes ``sqrt(2 S(w_i) dw)`` rescaled so that ``4 sqrt(sum a_i^2 / 2) = height`` exactly.

Evaluation in the environment: ``evaluation="step"`` (default) evaluates the flow exactly twice per control step,
at its start and at its end on the straight path the vehicle's velocity at the start predicts (velocity and rate
along the path, the analytic ones), and integrates the step with the cubic Hermite interpolant of the two
(:class:`StepFlow`): the interpolation error is about ``(w dt)^4 / 384`` of the orbital velocity (2e-5 at
T = 4.5 s, dt = 0.2 s), plus what the vehicle's departure from the straight path within one step changes
(``k |dp|``, a few 1e-3); a test bounds the difference. ``"stage"`` evaluates the flow at every RK4 stage
(exact to the integrator, several times slower in the vector env).

Limits (what this leaves out): linear theory (small steepness; the steepness ``height / wavelength`` of the
peak component must stay below 1/7, the breaking limit); long-crested (no directional spreading); the wave
field is undisturbed by the vehicle (no diffraction/radiation) and exerts no loads beyond the flow (no
second-order drift forces, no vertical pitch/roll motions - the model has none); above the mean surface
(z < 0) the velocity of z = 0 is used, below the sea bed that of the bed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from auv_env.ops import TWO_PI

#: Gravitational acceleration (m/s^2).
GRAVITY = 9.81
SPECTRA = ("regular", "jonswap")
EVALUATIONS = ("step", "stage")
#: Accepted significant heights (m): up to a rough sea (sea state 6).
MAX_HEIGHT = 6.0
#: Accepted periods (s).
PERIOD_RANGE = (1.0, 25.0)
_OWNER = "waves"


def wave_number(omega: float, water_depth: float | None) -> float:
    """Wave number ``k`` (rad/m) of angular frequency ``omega`` from the dispersion relation (Newton)."""
    k = omega * omega / GRAVITY  # deep-water value, also the start of the iteration
    if water_depth is None:
        return k
    h = water_depth
    k = max(k, omega / math.sqrt(GRAVITY * h))  # shallow-water value is the larger one when kh is small
    for _ in range(50):
        th = math.tanh(k * h)
        f = GRAVITY * k * th - omega * omega
        df = GRAVITY * (th + k * h * (1.0 - th * th))
        step = f / df
        k -= step
        if abs(step) < 1e-14 * k:
            break
    return k


def jonswap(omega: Any, height: float, peak_period: float, gamma: float = 3.3) -> Any:
    """JONSWAP spectral density ``S(w)`` (m^2 s/rad), DNV-RP-C205 Eq. 3.5.5."""
    wp = TWO_PI / peak_period
    omega = np.asarray(omega, dtype=float)
    sigma = np.where(omega <= wp, 0.07, 0.09)
    shape = np.exp(-((omega - wp) ** 2) / (2.0 * sigma**2 * wp**2))
    a_gamma = 1.0 - 0.287 * math.log(gamma)
    return (a_gamma * 5.0 / 16.0 * height**2 * wp**4 * omega**-5.0 * np.exp(-1.25 * (omega / wp) ** -4)
            * gamma**shape)


def _number(key: str, value: Any) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{_OWNER}: {key} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{_OWNER}: {key} must be finite, got {value!r}")
    return value


@dataclass(frozen=True)
class Waves:
    """A linear sea state (see the module docstring). Per-episode state: direction, then (a, w, k, phase) per component.

    Attributes:
        height: Significant wave height (m), in (0, 6].
        period: Period of the regular wave / peak period of the spectrum (s), in [1, 25].
        direction: Direction the waves travel to (rad from north), or None: uniform per episode.
        spectrum: ``"regular"`` or ``"jonswap"``.
        components: Number of spectral components (JONSWAP), 1-64.
        gamma: JONSWAP peak-enhancement factor, in [1, 7].
        water_depth: Water depth (m), or None for deep water.
        evaluation: ``"step"`` (once per control step, linear over it) or ``"stage"`` (every RK4 stage).
    """

    height: float = 1.0
    period: float = 6.0
    direction: float | None = None
    spectrum: str = "regular"
    components: int = 10
    gamma: float = 3.3
    water_depth: float | None = None
    evaluation: str = "step"

    def __post_init__(self) -> None:
        height, period = _number("height", self.height), _number("period", self.period)
        if not 0.0 < height <= MAX_HEIGHT:
            raise ValueError(f"{_OWNER}: height must lie in (0, {MAX_HEIGHT:g}] m, got {self.height!r}")
        if not PERIOD_RANGE[0] <= period <= PERIOD_RANGE[1]:
            raise ValueError(f"{_OWNER}: period must lie in [{PERIOD_RANGE[0]:g}, {PERIOD_RANGE[1]:g}] s, "
                             f"got {self.period!r}")
        if self.evaluation not in EVALUATIONS:
            raise ValueError(f"{_OWNER}: evaluation must be one of {list(EVALUATIONS)}, got {self.evaluation!r}")
        if self.spectrum not in SPECTRA:
            raise ValueError(f"{_OWNER}: spectrum must be one of {list(SPECTRA)}, got {self.spectrum!r}")
        if isinstance(self.components, bool) or not isinstance(self.components, (int, np.integer)) or not (
                1 <= self.components <= 64):
            raise ValueError(f"{_OWNER}: components must be an integer in [1, 64], got {self.components!r}")
        gamma = _number("gamma", self.gamma)
        if not 1.0 <= gamma <= 7.0:
            raise ValueError(f"{_OWNER}: gamma must lie in [1, 7], got {self.gamma!r}")
        direction = None if self.direction is None else _number("direction", self.direction)
        depth = None if self.water_depth is None else _number("water_depth", self.water_depth)
        if depth is not None and not 1.0 <= depth <= 11000.0:
            raise ValueError(f"{_OWNER}: water_depth must lie in [1, 11000] m (or None: deep), got {depth!r}")
        object.__setattr__(self, "height", height)
        object.__setattr__(self, "period", period)
        object.__setattr__(self, "gamma", gamma)
        object.__setattr__(self, "direction", direction)
        object.__setattr__(self, "water_depth", depth)
        object.__setattr__(self, "components", int(self.components) if self.spectrum == "jonswap" else 1)
        k = wave_number(TWO_PI / period, depth)
        steepness = height / (TWO_PI / k)
        if steepness > 1.0 / 7.0:
            raise ValueError(f"{_OWNER}: height {height:g} m at period {period:g} s is steeper than the breaking "
                             f"limit (H/wavelength = {steepness:.3f} > 1/7); linear theory does not apply")

    @property
    def n_components(self) -> int:
        """Number of components."""
        return self.components

    @property
    def state_dim(self) -> int:
        """Direction plus four numbers per component."""
        return 1 + 4 * self.components

    def reset(self, rng: np.random.Generator) -> tuple[float, ...]:
        """Draw the episode's direction (if random), frequencies (JONSWAP) and phases, in that order."""
        direction = float(rng.uniform(-math.pi, math.pi)) if self.direction is None else self.direction
        wp = TWO_PI / self.period
        if self.spectrum == "regular":
            omegas = np.array([wp])
            amplitudes = np.array([0.5 * self.height])
        else:
            lo, hi = 0.5 * wp, 3.0 * wp
            dw = (hi - lo) / self.components
            omegas = lo + (np.arange(self.components) + rng.uniform(0.0, 1.0, self.components)) * dw
            amplitudes = np.sqrt(2.0 * jonswap(omegas, self.height, self.period, self.gamma) * dw)
            amplitudes *= (self.height / 4.0) / math.sqrt(0.5 * float(np.sum(amplitudes**2)))  # exact Hs
        phases = rng.uniform(0.0, TWO_PI, self.components)
        state = [direction]
        for a, w, p in zip(amplitudes.tolist(), omegas.tolist(), phases.tolist()):
            state += [a, w, wave_number(w, self.water_depth), p]
        return tuple(state)

    def bind(self, state: Sequence[Any]) -> WaveFlow:
        """The flow of one episode (or of a batch: state components may be (N,) arrays)."""
        return WaveFlow(tuple(state), self.components, self.water_depth)

    def describe(self) -> dict[str, Any]:
        """The spec as a plain dict."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class WaveFlow:
    """The wave flow of an episode: ``flow(ops, t, x, y, z) -> (v_n, v_e, v_d, a_n, a_e, a_d)``."""

    state: tuple[Any, ...]
    components: int
    water_depth: float | None

    @property
    def values(self) -> tuple[Any, ...]:
        """Its per-vehicle numbers (floats or arrays), for integrators that drop the vehicles that have finished."""
        return self.state

    def with_values(self, values: Sequence[Any]) -> WaveFlow:
        """The same sea state with other :attr:`values` (a subset of the vehicles, or one vehicle's floats)."""
        return WaveFlow(tuple(values), self.components, self.water_depth)

    def flow(self, ops: Any, t: Any, x: Any, y: Any, z: Any, xdot: Any = None, ydot: Any = None,
             zdot: Any = None) -> tuple[Any, ...]:
        """NED water velocity (m/s) at time ``t`` and position (x, y, z), and its rate of change (m/s^2).

        The rate is the derivative along the path of a vehicle moving at ``(xdot, ydot, zdot)`` (NED, m/s):
        ``dv/dt + (xdot d/dx + ydot d/dy + zdot d/dz) v``; without the velocity it is the local ``dv/dt``.
        """
        st = self.state
        cb, sb = ops.cos(st[0]), ops.sin(st[0])
        along = x * cb + y * sb
        moving = xdot is not None
        along_rate = (xdot * cb + ydot * sb) if moving else 0.0
        depth = ops.maximum(z, 0.0)
        h = self.water_depth
        if h is not None:
            depth = ops.minimum(depth, h)
        vh = vd = ah = ad = 0.0
        for i in range(self.components):
            a, w, k, p = st[1 + 4 * i: 5 + 4 * i]
            theta = k * along - w * t + p
            decay = ops.exp(-k * depth)
            if h is None:
                c_z = s_z = decay
            else:  # cosh(k (h - z)) / sinh(k h) and sinh(...) / sinh(k h), overflow-free
                image = ops.exp(-k * (2.0 * h - depth))
                norm = 1.0 - ops.exp(-2.0 * k * h)
                c_z, s_z = (decay + image) / norm, (decay - image) / norm
            c, s = ops.cos(theta), ops.sin(theta)
            aw = a * w
            vh = vh + aw * c_z * c
            vd = vd - aw * s_z * s
            if moving:  # d theta/dt along the path, and dC/dz = -k S, dS/dz = -k C
                theta_rate = k * along_rate - w
                ah = ah + aw * (-k * zdot * s_z * c - c_z * s * theta_rate)
                ad = ad - aw * (-k * zdot * c_z * s + s_z * c * theta_rate)
            else:
                ah = ah + aw * w * c_z * s
                ad = ad + aw * w * s_z * c
        return (vh * cb, vh * sb, vd, ah * cb, ah * sb, ad)

class StepFlow:
    """A flow over one control step ``[t0, t0 + dt]``: the cubic Hermite interpolant in time of its ends.

    ``start``/``end`` are ``(v_n, v_e, v_d, a_n, a_e, a_d)`` of a flow at the step's start and end (velocity and
    rate of change along the vehicle's path); the interpolant is uniform in space, so integrators evaluate it by
    time alone (:meth:`at`). Its power-basis coefficients are formed once, so each RK4 stage costs a few
    multiply-adds; on a batch each coefficient is one ``(3, N)`` array (the three axes), so a stage is a handful of
    array operations whatever the axes.
    """

    __slots__ = ("coefficients", "t0")

    def __init__(self, start: tuple[Any, ...], end: tuple[Any, ...], t0: Any, dt: float) -> None:
        self.t0 = t0
        axes = []
        for i in range(3):  # v(s) = v0 + a0 s + c2 s^2 + c3 s^3 with v(dt) = v1, v'(dt) = a1
            v0, a0, v1, a1 = start[i], start[i + 3], end[i], end[i + 3]
            jump = (v1 - v0) / dt
            c2 = (3.0 * jump - 2.0 * a0 - a1) / dt
            c3 = (a0 + a1 - 2.0 * jump) / (dt * dt)
            axes.append((v0, a0, c2, c3, 2.0 * c2))  # 2 c2 is exact: the rate's coefficient
        # coefficient-major: (v0, a0, c2, c3, 2 c2), each the three axes
        coefficients = [tuple(axis[j] for axis in axes) for j in range(5)]
        if any(isinstance(c, np.ndarray) and c.ndim for group in coefficients for c in group):
            coefficients = [np.array(np.broadcast_arrays(*group), dtype=float) for group in coefficients]
        self.coefficients = tuple(coefficients)

    @property
    def values(self) -> tuple[Any, ...]:
        """Its per-vehicle numbers (floats or arrays), for integrators that drop the vehicles that have finished."""
        return (self.t0, *(c for group in self.coefficients for c in group))

    def with_values(self, values: Any) -> StepFlow:
        """The same kind of flow with other :attr:`values` (a subset of the vehicles, or one vehicle's floats).

        ``values``: a sequence like :attr:`values`, or a ``(16, M)`` array of them (its rows stay views).
        """
        out = StepFlow.__new__(StepFlow)
        out.t0 = values[0]
        out.coefficients = tuple(values[1 + 3 * j: 4 + 3 * j] if isinstance(values, np.ndarray)
                                 else tuple(values[1 + 3 * j: 4 + 3 * j]) for j in range(5))
        return out

    def at(self, ops: Any, t: Any) -> tuple[tuple[Any, Any, Any], tuple[Any, Any, Any]]:
        """Interpolated velocity ``(v_n, v_e, v_d)`` at ``t`` and its time derivative (the flow is uniform in space)."""
        velocity = self.velocity(ops, t)
        s = t - self.t0
        _, c1, _, c3, c2x2 = self.coefficients
        s3 = 3.0 * s
        if isinstance(c1, np.ndarray):  # (3, N): all axes at once, Horner in place
            rate = s3 * c3
            rate += c2x2
            rate *= s
            rate += c1
            return velocity, (rate[0], rate[1], rate[2])
        (n1, e1, d1), (n3, e3, d3), (n2x2, e2x2, d2x2) = c1, c3, c2x2
        return velocity, (n1 + s * (n2x2 + s3 * n3), e1 + s * (e2x2 + s3 * e3), d1 + s * (d2x2 + s3 * d3))

    def velocity(self, ops: Any, t: Any) -> tuple[Any, Any, Any]:
        """The interpolated velocity at ``t`` (:meth:`at` without the rate; Horner, in place on arrays)."""
        s = t - self.t0
        c0, c1, c2, c3, _ = self.coefficients
        if isinstance(c0, np.ndarray):
            velocity = s * c3
            velocity += c2
            velocity *= s
            velocity += c1
            velocity *= s
            velocity += c0
            return velocity[0], velocity[1], velocity[2]
        (n0, e0, d0), (n1, e1, d1), (n2, e2, d2), (n3, e3, d3) = c0, c1, c2, c3
        return (n0 + s * (n1 + s * (n2 + s * n3)), e0 + s * (e1 + s * (e2 + s * e3)), d0 + s * (d1 + s * (d2 + s * d3)))

    def displacement(self, ops: Any, t: Any) -> tuple[Any, Any, Any]:
        """The water's displacement ``integral of the velocity from t0 to t`` (m, NED): the interpolant's, exactly."""
        s = t - self.t0
        c0, c1, c2, c3, _ = self.coefficients
        if isinstance(c0, np.ndarray):
            out = s * (0.25 * c3)
            out += c2 / 3.0
            out *= s
            out += 0.5 * c1
            out *= s
            out += c0
            out *= s
            return out[0], out[1], out[2]
        return tuple(s * (a0 + s * (0.5 * a1 + s * (a2 / 3.0 + s * (0.25 * a3))))
                     for a0, a1, a2, a3 in zip(c0, c1, c2, c3))

    def flow(self, ops: Any, t: Any, x: Any = None, y: Any = None, z: Any = None, xdot: Any = None, ydot: Any = None,
             zdot: Any = None) -> tuple[Any, ...]:
        """Interpolated velocity at ``t`` and its time derivative (positions and velocities do not matter)."""
        velocity, rate = self.at(ops, t)
        return (*velocity, *rate)


def make_waves(spec: Any) -> Waves | None:
    """``None`` (no waves), a :class:`Waves`, or a mapping of its fields (e.g. ``{"height": 1, "period": 6}``)."""
    if spec is None:
        return None
    if isinstance(spec, Waves):
        return spec
    if not isinstance(spec, Mapping):
        raise ValueError(f"{_OWNER}: expected None or a mapping such as {{'height': 1.0, 'period': 6.0}}, got {spec!r}")
    allowed = {f.name for f in fields(Waves)}
    unknown = sorted(set(spec) - allowed)
    if unknown:
        raise ValueError(f"{_OWNER}: unknown parameter(s) {unknown}; allowed: {sorted(allowed)}")
    return Waves(**dict(spec))
