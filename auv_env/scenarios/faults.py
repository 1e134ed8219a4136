"""Thruster faults: gain errors, a weak thruster, a slower response, a deadband and a failure at a random time.

``thruster_faults={...}`` acts on the one thruster model (:class:`auv_env.physics.thrusters.ThrusterModel`):

* ``gain_spread = s``: each thruster delivers ``g_i`` times the modelled thrust, ``g_i ~ U(1 - s, 1 + s)``
  per episode (propeller wear, fouling, calibration);
* ``weak_loss = l``: one thruster of ``group``, chosen uniformly per episode, delivers ``(1 - l)`` of it;
* ``lag_factor = m``: every time constant is ``m`` times the layout's (a slower motor controller);
* ``deadband = d``: a thruster commanded below ``d`` times its largest thrust gives none (the dead zone of
  an ESC around zero speed);
* ``failure = f`` with ``failure_time = (t0, t1)``: one thruster of ``group`` (drawn independently of the weak
  one) drops to the fraction ``f`` of its thrust (0: it stops) from the first control step starting at or
  after a time drawn uniformly in ``[t0, t1]`` s, for the rest of the episode.

What the controller sees: the thrust levels in the observation are the commanded thrusters' lag states (what
an RPM feedback reports), not the delivered thrust, so gain errors and failures are unobserved; the truth is in
``env.unwrapped.thruster_gains`` for analysis. Draws, in order, only for the enabled parts: the gains (one per
thruster), the weak thruster, the failed thruster and the failure time.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from auv_env.scenarios.mismatch import number
from auv_env.validation import check_range

GROUPS = ("horizontal", "vertical", "any")
_OWNER = "thruster_faults"


def thruster_group(layout: Any, group: str) -> tuple[int, ...]:
    """Indices of the layout's thrusters in ``group`` (horizontal: thrust direction mostly in the x-y plane)."""
    out = []
    for i, t in enumerate(layout.thrusters):
        horizontal = abs(t.direction[2]) < 0.5
        if group == "any" or (group == "horizontal") == horizontal:
            out.append(i)
    return tuple(out)


@dataclass(frozen=True)
class FaultEpisode:
    """One episode's faults: per-thruster gains before and after the failure time (s)."""

    gains: tuple[float, ...]
    gains_after: tuple[float, ...]
    failure_time: float


@dataclass(frozen=True)
class ThrusterFaults:
    """Fault spec (see the module docstring).

    Attributes:
        gain_spread: Half-width of the per-thruster gain draw, in [0, 0.5].
        weak_loss: Thrust fraction lost by one thruster, in [0, 1].
        lag_factor: Multiplier of every time constant, in [1, 10].
        deadband: Command below this fraction of the thruster's largest thrust gives none, in [0, 0.3].
        failure: Remaining thrust fraction of the failed thruster after the event, in [0, 1); None: no event.
        failure_time: Window (s) of the failure time.
        group: Candidates for the weak and the failed thruster: ``"horizontal"``, ``"vertical"`` or ``"any"``.
    """

    gain_spread: float = 0.0
    weak_loss: float = 0.0
    lag_factor: float = 1.0
    deadband: float = 0.0
    failure: float | None = None
    failure_time: tuple[float, float] = (10.0, 40.0)
    group: str = "horizontal"

    def __post_init__(self) -> None:
        object.__setattr__(self, "gain_spread", number(_OWNER, "gain_spread", self.gain_spread, 0.0, 0.5))
        object.__setattr__(self, "weak_loss", number(_OWNER, "weak_loss", self.weak_loss, 0.0, 1.0))
        object.__setattr__(self, "lag_factor", number(_OWNER, "lag_factor", self.lag_factor, 1.0, 10.0))
        object.__setattr__(self, "deadband", number(_OWNER, "deadband", self.deadband, 0.0, 0.3))
        if self.failure is not None:
            value = number(_OWNER, "failure", self.failure, 0.0, 1.0)
            if value == 1.0:
                raise ValueError(f"{_OWNER}: failure is the remaining thrust fraction, in [0, 1); got 1.0")
            object.__setattr__(self, "failure", value)
        object.__setattr__(self, "failure_time", check_range(_OWNER, "failure_time", self.failure_time, minimum=0.0))
        if self.group not in GROUPS:
            raise ValueError(f"{_OWNER}: group must be one of {list(GROUPS)}, got {self.group!r}")

    @property
    def active(self) -> bool:
        """Whether any part is enabled."""
        return bool(self.gain_spread or self.weak_loss or self.lag_factor != 1.0 or self.deadband
                    or self.failure is not None)

    def sample(self, rng: np.random.Generator, layout: Any) -> FaultEpisode:
        """Draw one episode's gains and failure (see the module docstring for the order)."""
        n = layout.count
        gains = [1.0] * n
        if self.gain_spread > 0.0:
            gains = [1.0 + float(v) for v in rng.uniform(-self.gain_spread, self.gain_spread, n)]
        candidates = thruster_group(layout, self.group)
        if not candidates:
            raise ValueError(f"{_OWNER}: the layout has no {self.group} thruster")
        if self.weak_loss > 0.0:
            weak = candidates[int(rng.integers(len(candidates)))]
            gains[weak] *= 1.0 - self.weak_loss
        after = list(gains)
        failure_time = float("inf")
        if self.failure is not None:
            failed = candidates[int(rng.integers(len(candidates)))]
            failure_time = float(rng.uniform(*self.failure_time))
            after[failed] *= self.failure
        return FaultEpisode(tuple(gains), tuple(after), failure_time)

    def describe(self) -> dict[str, Any]:
        """The spec as a plain dict."""
        return {"gain_spread": self.gain_spread, "weak_loss": self.weak_loss, "lag_factor": self.lag_factor,
                "deadband": self.deadband, "failure": self.failure, "failure_time": self.failure_time,
                "group": self.group}


def make_thruster_faults(spec: Any) -> ThrusterFaults | None:
    """None (no faults), a mapping of :class:`ThrusterFaults` fields, or an instance (inactive -> None)."""
    if spec is None:
        return None
    if not isinstance(spec, (Mapping, ThrusterFaults)):
        raise ValueError(f"{_OWNER}: expected None, a mapping such as {{'gain_spread': 0.1}} or a ThrusterFaults; "
                         f"got {spec!r}")
    if isinstance(spec, Mapping):
        allowed = {"gain_spread", "weak_loss", "lag_factor", "deadband", "failure", "failure_time", "group"}
        unknown = sorted(set(spec) - allowed)
        if unknown:
            raise ValueError(f"{_OWNER}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
        spec = ThrusterFaults(**dict(spec))
    return spec if spec.active else None
