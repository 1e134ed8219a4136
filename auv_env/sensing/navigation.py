"""Navigation sensors and the onboard navigation solution (the ``navigation`` stressor).

A :class:`Navigation` is a frozen, validated sensor data sheet. Like the disturbance processes
(:mod:`auv_env.physics.disturbances`) it has a per-episode state tuple: :meth:`Navigation.reset` draws the
episode's constant errors from a ``numpy.random.Generator`` (scalar, once per episode) and
:meth:`Navigation.step` is written against :mod:`auv_env.ops`, so the single env (floats) and the vector env
(``(N,)`` arrays) share it and give identical numbers. Per-step randomness arrives as ``noise``:
:attr:`Navigation.n_noise` standard normals per step, drawn by the environment. The true state is only read.

Sensors (all measured at the end of the step, time ``t + dt``):

* **DVL** (bottom lock, body velocity over ground): ``(1 + s) [u, v, w] + dvl_std n``; the scale-factor error
  ``s ~ N(0, dvl_scale^2)`` is drawn per episode and common to the three beams' solution (a sound-speed error).
  With probability ``dvl_dropout`` per step the DVL loses lock (``dvl_valid = 0``, the values read 0): the
  Bernoulli draw is a standard normal below its quantile ``Phi^-1(dvl_dropout)``.
* **Depth** (pressure): ``z + depth_std n``.
* **Heading** (compass / AHRS): ``wrap(psi + b + heading_std n)`` in [-pi, pi), bias ``b ~ N(0, heading_bias^2)``
  per episode.
* **Yaw-rate gyro**: ``r + b_r + gyro_std n``, bias ``b_r ~ N(0, gyro_bias^2)`` per episode.
* **USBL** horizontal fixes: ``[x, y] + usbl_std n`` every ``1 / usbl_rate_hz`` seconds, the first one at a time
  drawn uniformly in ``[0, period)`` per episode (``fix_valid = 1`` in the step a fix arrives, else 0 and the
  values read 0; at most one fix per step). ``usbl_rate_hz = 0``: no fixes (pure dead reckoning).

Onboard navigation solution (the ``estimate`` the env computes the observation from; what a vehicle's
navigation computer would report without a dynamic model):

* ``z`` = depth reading, ``r`` = gyro reading, ``psi`` = heading reading unwrapped next to the previous
  estimate (continuous like the true heading);
* ``u, v, w`` = the DVL reading, held at the last valid one during dropouts;
* ``x, y``: dead reckoning, trapezoidal integration of the NED velocity ``R(psi) [u, v]`` formed from the
  estimates, blended with each USBL fix by a scalar Kalman gain ``K = P / (P + usbl_std^2)``. ``P`` (m^2 per
  axis) starts at ``position_init_std^2`` (the launch fix) and grows each step by
  ``dt^2 (dvl_std^2 + U^2 (heading_std^2 + heading_bias^2 + dvl_scale^2))`` with ``U`` the estimated speed:
  every velocity error is treated as white at the step level (so biases drift faster than ``P`` says, and the
  blend under-weights fixes a little when biases dominate).

At a reset the estimate is a first reading of every sensor and a launch fix of the position
(``position_init_std``, default ``usbl_std``), so :meth:`Navigation.initial` gives the estimate and the
measurements before the first step.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from statistics import NormalDist
from typing import Any, ClassVar

import numpy as np

from auv_env.ops import wrap_angle

#: Names of the measurement components, in the order :meth:`Navigation.step` returns them.
MEASUREMENT_NAMES: tuple[str, ...] = ("dvl_u", "dvl_v", "dvl_w", "dvl_valid", "depth", "heading", "yaw_rate",
                                      "fix_x", "fix_y", "fix_valid")
#: Layout of the per-episode navigation state tuple.
NAV_STATE_NAMES: tuple[str, ...] = ("x", "y", "z", "psi", "u", "v", "w", "r", "position_variance", "next_fix_time",
                                    "dvl_scale_error", "heading_bias", "gyro_bias")
_DEG = math.pi / 180.0

#: Data-sheet values of the issue's levels; :mod:`auv_env.scenarios` levels name these presets (others: defaults).
PRESETS: Mapping[str, Mapping[str, float]] = {
    "moderate": {"dvl_std": 0.01, "depth_std": 0.02, "heading_std_deg": 0.5},
    "hard": {"dvl_std": 0.04, "dvl_scale": 0.007, "depth_std": 0.1, "heading_std_deg": 3.0, "heading_bias_deg": 1.0,
             "usbl_std": 1.0, "usbl_rate_hz": 1.0},
    "extreme": {"dvl_std": 0.04, "dvl_scale": 0.007, "dvl_dropout": 0.1, "depth_std": 0.25, "heading_std_deg": 6.0,
                "heading_bias_deg": 1.0, "usbl_std": 3.0, "usbl_rate_hz": 0.2},
}

# (lower, upper, upper inclusive) bounds of every field: physically sensible sensor grades
_RANGES: Mapping[str, tuple[float, float, bool]] = {
    "dvl_std": (0.0, 1.0, True),
    "dvl_scale": (0.0, 0.1, True),
    "dvl_dropout": (0.0, 1.0, False),
    "depth_std": (0.0, 5.0, True),
    "heading_std_deg": (0.0, 30.0, True),
    "heading_bias_deg": (0.0, 30.0, True),
    "gyro_std": (0.0, 0.5, True),
    "gyro_bias": (0.0, 0.5, True),
    "usbl_std": (0.0, 50.0, True),
    "usbl_rate_hz": (0.0, 10.0, True),
    "position_init_std": (0.0, 100.0, True),
}


@dataclass(frozen=True)
class Navigation:
    """Navigation-sensor data sheet (see the module docstring). Defaults are a good survey-class suite.

    Args:
        dvl_std: DVL white noise per axis (m/s), in [0, 1]. Typical 0.01-0.04.
        dvl_scale: Standard deviation of the per-episode DVL scale-factor error (fraction), in [0, 0.1]. 0.007 = 0.7 %.
        dvl_dropout: Probability per step that the DVL has no bottom lock, in [0, 1).
        depth_std: Depth-sensor white noise (m), in [0, 5]. Typical 0.02-0.25.
        heading_std_deg: Heading white noise (deg), in [0, 30]. Typical 0.5-6.
        heading_bias_deg: Standard deviation of the per-episode heading bias (deg), in [0, 30].
        gyro_std: Yaw-rate gyro white noise (rad/s), in [0, 0.5].
        gyro_bias: Standard deviation of the per-episode gyro bias (rad/s), in [0, 0.5].
        usbl_std: USBL fix noise per horizontal axis (m), in [0, 50]. Typical 1-3.
        usbl_rate_hz: USBL fix rate (Hz), in [0, 10]; 0 disables fixes. Typical 0.2-1.
        position_init_std: Error of the launch position per axis (m), in [0, 100]; None: ``usbl_std``.
    """

    dvl_std: float = 0.01
    dvl_scale: float = 0.0
    dvl_dropout: float = 0.0
    depth_std: float = 0.02
    heading_std_deg: float = 0.5
    heading_bias_deg: float = 0.0
    gyro_std: float = 0.002
    gyro_bias: float = 0.0
    usbl_std: float = 1.0
    usbl_rate_hz: float = 1.0
    position_init_std: float | None = None

    kind: ClassVar[str] = "sensors"
    #: Standard normals per step: DVL (3), dropout (1), depth, heading, gyro, USBL (2).
    n_noise: ClassVar[int] = 9
    state_dim: ClassVar[int] = len(NAV_STATE_NAMES)

    def __post_init__(self) -> None:
        if self.position_init_std is None:
            object.__setattr__(self, "position_init_std", self.usbl_std)
        for f in fields(self):
            value = getattr(self, f.name)
            low, high, closed = _RANGES[f.name]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"navigation: {f.name} must be a finite number, got {value!r}")
            if value < low or value > high or (value == high and not closed):
                interval = f"[{low:g}, {high:g}{']' if closed else ')'}"
                raise ValueError(f"navigation: {f.name} must lie in {interval}, got {value!r}")
            object.__setattr__(self, f.name, float(value))

    # -- derived constants ------------------------------------------------------------------------------
    @property
    def heading_std(self) -> float:
        """Heading white noise (rad)."""
        return self.heading_std_deg * _DEG

    @property
    def heading_bias(self) -> float:
        """Standard deviation of the heading bias (rad)."""
        return self.heading_bias_deg * _DEG

    @property
    def fix_period(self) -> float:
        """Seconds between USBL fixes (inf without fixes)."""
        return math.inf if self.usbl_rate_hz == 0.0 else 1.0 / self.usbl_rate_hz

    @property
    def dropout_threshold(self) -> float:
        """A standard normal below this means a DVL dropout (``Phi^-1(dvl_dropout)``; -inf for none)."""
        return -math.inf if self.dvl_dropout == 0.0 else NormalDist().inv_cdf(self.dvl_dropout)

    def describe(self) -> dict[str, Any]:
        """The data sheet as a plain dict (for logs and run folders)."""
        return {"kind": self.kind, **{f.name: getattr(self, f.name) for f in fields(self)}}

    # -- per episode (scalar) -------------------------------------------------------------------------
    def reset(self, rng: np.random.Generator, true_state: Sequence[float]) -> tuple[float, ...]:
        """Draw the episode's sensor errors and first readings; the navigation state (see NAV_STATE_NAMES).

        Draws, in order: DVL scale error, heading bias, gyro bias, first USBL fix time, launch fix (2), first
        DVL (3), depth, heading and gyro readings.
        """
        x, y, z, psi, u, v, w, r = (float(c) for c in true_state)
        scale = self.dvl_scale * float(rng.standard_normal())
        heading_bias = self.heading_bias * float(rng.standard_normal())
        gyro_bias = self.gyro_bias * float(rng.standard_normal())
        first_fix = float(rng.uniform(0.0, self.fix_period)) if self.usbl_rate_hz > 0 else math.inf
        n = rng.standard_normal(8).tolist()
        p0 = self.position_init_std
        k = 1.0 + scale
        return (x + p0 * n[0], y + p0 * n[1], z + self.depth_std * n[5],
                wrap_angle(psi + heading_bias + self.heading_std * n[6]),
                k * u + self.dvl_std * n[2], k * v + self.dvl_std * n[3], k * w + self.dvl_std * n[4],
                r + gyro_bias + self.gyro_std * n[7],
                p0 * p0, first_fix, scale, heading_bias, gyro_bias)

    def initial(self, nav_state: Sequence[Any]) -> tuple[tuple[Any, ...], dict[str, Any]]:
        """Estimate and measurements at a reset (the first readings and the launch fix), before any step."""
        est = tuple(nav_state[:8])
        one = nav_state[8] * 0.0 + 1.0  # of the backend's type
        measurements = {"dvl_u": est[4], "dvl_v": est[5], "dvl_w": est[6], "dvl_valid": one, "depth": est[2],
                        "heading": est[3], "yaw_rate": est[7], "fix_x": est[0], "fix_y": est[1], "fix_valid": one}
        return est, measurements

    # -- per step (generic) ---------------------------------------------------------------------------
    def step(self, ops: Any, nav_state: Sequence[Any], true_state: Sequence[Any], t: Any, dt: float,
             noise: Sequence[Any]) -> tuple[tuple[Any, ...], tuple[Any, ...], dict[str, Any]]:
        """Measure ``true_state`` (at time ``t + dt``, the end of the step) and update the onboard solution.

        Args:
            ops: :data:`auv_env.ops.FLOAT_OPS` or an :class:`auv_env.ops.ArrayOps`.
            nav_state: This episode's navigation state (from :meth:`reset` or the previous step).
            true_state: The true state at the end of the step (8 components); only read.
            t: Time at the start of the step (s).
            dt: Step length (s).
            noise: :attr:`n_noise` standard normals for this step.

        Returns:
            ``(new_nav_state, estimate, measurements)``: the estimate ``[x, y, z, psi, u, v, w, r]`` and the
            measurement components named in :data:`MEASUREMENT_NAMES` (validity flags as 1.0 / 0.0).
        """
        x, y, z, psi, u, v, w, r = true_state
        (x0, y0, _, psi0, u0, v0, w0, _, P, next_fix, scale, heading_bias, gyro_bias) = nav_state
        where = ops.where
        k = 1.0 + scale
        valid = noise[3] >= self.dropout_threshold
        dvl_u = where(valid, k * u + self.dvl_std * noise[0], 0.0)
        dvl_v = where(valid, k * v + self.dvl_std * noise[1], 0.0)
        dvl_w = where(valid, k * w + self.dvl_std * noise[2], 0.0)
        depth = z + self.depth_std * noise[4]
        heading = wrap_angle(psi + heading_bias + self.heading_std * noise[5])
        yaw_rate = r + gyro_bias + self.gyro_std * noise[6]
        # onboard solution
        u1, v1, w1 = where(valid, dvl_u, u0), where(valid, dvl_v, v0), where(valid, dvl_w, w0)
        psi1 = psi0 + wrap_angle(heading - psi0)
        c0, s0, c1, s1 = ops.cos(psi0), ops.sin(psi0), ops.cos(psi1), ops.sin(psi1)
        half = 0.5 * dt
        x1 = x0 + half * ((u0 * c0 - v0 * s0) + (u1 * c1 - v1 * s1))
        y1 = y0 + half * ((u0 * s0 + v0 * c0) + (u1 * s1 + v1 * c1))
        angular = self.heading_std ** 2 + self.heading_bias ** 2 + self.dvl_scale ** 2
        P = P + dt * dt * (self.dvl_std ** 2 + (u1 * u1 + v1 * v1) * angular)
        zero = 0.0 * depth
        if self.usbl_rate_hz > 0:
            t1 = t + dt
            fix = t1 >= next_fix
            fix_x = where(fix, x + self.usbl_std * noise[7], 0.0)
            fix_y = where(fix, y + self.usbl_std * noise[8], 0.0)
            R = self.usbl_std ** 2
            gain = where(fix, P / (P + R + 1e-12), 0.0)
            x1 = x1 + gain * (fix_x - x1)
            y1 = y1 + gain * (fix_y - y1)
            P = (1.0 - gain) * P
            period = self.fix_period
            missed = ops.to_int(ops.maximum(t1 - next_fix, 0.0) / period)  # > 0 only if the rate exceeds 1 / dt
            next_fix = where(fix, next_fix + period * (missed + 1), next_fix)
            fix_valid = where(fix, 1.0, 0.0) + zero
        else:
            fix_x = fix_y = fix_valid = zero
        new_state = (x1, y1, depth, psi1, u1, v1, w1, yaw_rate, P, next_fix, scale, heading_bias, gyro_bias)
        measurements = {"dvl_u": dvl_u, "dvl_v": dvl_v, "dvl_w": dvl_w, "dvl_valid": where(valid, 1.0, 0.0) + zero,
                        "depth": depth, "heading": heading, "yaw_rate": yaw_rate,
                        "fix_x": fix_x, "fix_y": fix_y, "fix_valid": fix_valid}
        return new_state, new_state[:8], measurements


def make_navigation(spec: Any) -> Navigation | None:
    """A :class:`Navigation` from a spec, or None when the truth is observed.

    ``spec``: None or ``"perfect"`` (None), a preset name (``"moderate"``, ``"hard"``, ``"extreme"``:
    :data:`PRESETS`), a mapping of data-sheet keys (unknown keys are rejected), or an instance.
    """
    if spec is None or (isinstance(spec, str) and spec == "perfect"):
        return None
    if isinstance(spec, Navigation):
        return spec
    if isinstance(spec, str):
        if spec not in PRESETS:
            raise ValueError(f"navigation: unknown preset {spec!r}; choose from {['perfect', *PRESETS]} or give a "
                             "mapping of sensor keys")
        return Navigation(**PRESETS[spec])
    if not isinstance(spec, Mapping):
        raise ValueError(f"navigation: expected None, 'perfect', a preset name, a mapping or a Navigation; "
                         f"got {spec!r}")
    allowed = [f.name for f in fields(Navigation)]
    unknown = sorted(set(spec) - set(allowed))
    if unknown:
        raise ValueError(f"navigation: unknown key(s) {unknown}; allowed: {allowed}")
    return Navigation(**spec)
