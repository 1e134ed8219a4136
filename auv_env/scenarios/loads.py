"""Constant unknown loads: a buoyancy offset (W - B), a surge bias and a yaw-moment bias, drawn per episode.

``loads=f`` (or ``{"surge": f_X, "heave": f_Z, "yaw": f_N}``) adds a constant generalised force
``(L_X, L_Z, L_N)`` to the thrusters' ``tau`` for the whole episode, each drawn uniformly in
``[-f, f] x`` the axis' thrust authority (the largest force or moment the layout delivers alone on that axis,
``ThrusterLayout.wrench_limits``: 40 N, 40 N, 6.4 N m by default). They model a payload or flooding changing
the net weight (``L_Z``, positive down = heavier), tether or payload drag (``L_X``) and an asymmetric
appendage or a misaligned thruster (``L_N``). ``distribution="bounds"`` draws ``+/- f`` with a random sign
instead (the worst case of the range). Nothing is observed; ``env.unwrapped.loads`` gives the truth for
analysis. Fractions are limited to 0.5: beyond it a controller has too little authority left to act.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from auv_env.scenarios.mismatch import number

MAX_FRACTION = 0.5
DISTRIBUTIONS = ("uniform", "bounds")
_OWNER = "loads"


@dataclass(frozen=True)
class Loads:
    """Load fractions per axis (of the axis' authority) and how they are drawn."""

    surge: float = 0.0
    heave: float = 0.0
    yaw: float = 0.0
    distribution: str = "uniform"

    def __post_init__(self) -> None:
        for key in ("surge", "heave", "yaw"):
            object.__setattr__(self, key, number(_OWNER, key, getattr(self, key), 0.0, MAX_FRACTION))
        if self.distribution not in DISTRIBUTIONS:
            raise ValueError(f"{_OWNER}: distribution must be one of {list(DISTRIBUTIONS)}, got {self.distribution!r}")

    def sample(self, rng: np.random.Generator, authority: tuple[float, float, float]) -> tuple[float, float, float]:
        """``(L_X, L_Z, L_N)`` in (N, N, N m) for one episode: three draws from ``rng`` (surge, heave, yaw)."""
        out = []
        draws = rng.uniform(-1.0, 1.0, 3).tolist()  # the same numbers as three scalar draws, in one call
        for fraction, limit, u in zip((self.surge, self.heave, self.yaw), authority, draws):
            if self.distribution == "bounds":
                u = 1.0 if u >= 0.0 else -1.0
            out.append(u * fraction * float(limit))
        return (out[0], out[1], out[2])

    def describe(self) -> dict[str, Any]:
        """The spec as a plain dict."""
        return {"surge": self.surge, "heave": self.heave, "yaw": self.yaw, "distribution": self.distribution}


def make_loads(spec: Any) -> Loads | None:
    """None / 0 (no loads), one fraction for all three axes, a mapping of :class:`Loads` fields, or an instance."""
    if spec is None or isinstance(spec, Loads):
        return spec
    if isinstance(spec, Mapping):
        allowed = {"surge", "heave", "yaw", "distribution"}
        unknown = sorted(set(spec) - allowed)
        if unknown:
            raise ValueError(f"{_OWNER}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
        out = Loads(**dict(spec))
    else:
        f = number(_OWNER, "loads", spec, 0.0, MAX_FRACTION)
        out = Loads(f, f, f)
    return None if out.surge == out.heave == out.yaw == 0.0 else out
