"""Plant-model mismatch: independent log-uniform factors on the plant's coefficients, drawn per episode.

``mismatch=k`` (or ``{"k": k, ...}``) multiplies each of the 12 hydrodynamic coefficients of the episode's plant
by its own factor ``exp(U(-ln k, ln k))`` - log-uniform on ``[1/k, k]``, so "twice" and "half" are equally likely
and the sign of every derivative is kept. Optionally also ``mass`` and ``I_z`` (the weight and buoyancy stay: an
offset between them is the ``loads`` stressor) and a common ``thrust_gain`` of all thrusters (propeller or
battery-voltage error), returned beside the set. The controllers keep the nominal set, so this is the model
error they face. It is applied after the ``randomization``/``perturbation`` draw of the plant, with draws from
the scenario generator (see :mod:`auv_env.scenarios.levels`). Every sample is a validated
:class:`coefficients.CoefficientSet`; an invalid one (an effective inertia <= 0) is redrawn.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from coefficients import HYDRODYNAMIC_NAMES, CoefficientError, CoefficientSet

#: Largest accepted factor bound ``k`` (x[1/5, 5] already exceeds typical identification errors).
MAX_K = 5.0
_OWNER = "mismatch"


def number(owner: str, key: str, value: Any, low: float, high: float) -> float:
    """A finite number in ``[low, high]`` (numpy scalars accepted, booleans rejected), naming owner and key."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{owner}: {key} must be a number, got {value!r}")
    value = float(value)
    if not (math.isfinite(value) and low <= value <= high):
        raise ValueError(f"{owner}: {key} must lie in [{low:g}, {high:g}], got {value!r}")
    return value


def flag(owner: str, key: str, value: Any) -> bool:
    """A boolean option (numpy booleans accepted), naming owner and key."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{owner}: {key} must be True or False, got {value!r}")
    return bool(value)


@dataclass(frozen=True)
class Mismatch:
    """Log-uniform coefficient factors ``x[1/k, k]`` (see the module docstring).

    Attributes:
        k: Factor bound, in [1, 5] (1: no mismatch).
        mass: Also draw a factor for the rigid-body mass.
        I_z: Also draw a factor for the yaw inertia.
        thrust_gain: Also draw a common factor for all thrusters' thrust.
        max_tries: Redraws allowed when a sample is invalid.
    """

    k: float = 2.0
    mass: bool = False
    I_z: bool = False
    thrust_gain: bool = False
    max_tries: int = 100

    def __post_init__(self) -> None:
        object.__setattr__(self, "k", number(_OWNER, "k", self.k, 1.0, MAX_K))
        for key in ("mass", "I_z", "thrust_gain"):
            object.__setattr__(self, key, flag(_OWNER, key, getattr(self, key)))
        if isinstance(self.max_tries, bool) or not isinstance(self.max_tries, int) or self.max_tries < 1:
            raise ValueError(f"{_OWNER}: max_tries must be a positive integer, got {self.max_tries!r}")

    @property
    def names(self) -> tuple[str, ...]:
        """Coefficients that receive a factor, in draw order."""
        return HYDRODYNAMIC_NAMES + (("mass",) if self.mass else ()) + (("I_z",) if self.I_z else ())

    def factors(self, rng: np.random.Generator, count: int) -> list[float]:
        """``count`` independent log-uniform factors on ``[1/k, k]``, in one generator call.

        The same numbers, in the same order, as ``count`` scalar draws: the generator fills the array draw by draw.
        """
        log_k = math.log(self.k)
        return [math.exp(u) for u in rng.uniform(-log_k, log_k, count).tolist()]

    def sample(self, plant: CoefficientSet, rng: np.random.Generator) -> tuple[CoefficientSet, float]:
        """The mismatched plant and the thrust gain (1.0 unless ``thrust_gain``), drawn only from ``rng``."""
        last = ""
        names = self.names
        base = [getattr(plant, name) for name in names]
        count = len(names) + self.thrust_gain
        for _ in range(self.max_tries):
            factors = self.factors(rng, count)  # one call per try: a reset's cost, not one call per coefficient
            values = {name: value * f for name, value, f in zip(names, base, factors)}
            gain = factors[-1] if self.thrust_gain else 1.0
            try:
                return plant.with_values(name=f"{plant.name}~mismatch", **values), gain
            except CoefficientError as exc:
                last = str(exc)
        raise RuntimeError(f"{_OWNER}: no valid set in {self.max_tries} draws from {plant.name!r}; "
                           f"last problem: {last}")

    def describe(self) -> dict[str, Any]:
        """The spec as a plain dict."""
        return {"k": self.k, "mass": self.mass, "I_z": self.I_z, "thrust_gain": self.thrust_gain}


def make_mismatch(spec: Any) -> Mismatch | None:
    """None / 1 (no mismatch), a factor bound ``k``, a mapping of :class:`Mismatch` fields, or an instance."""
    if spec is None or isinstance(spec, Mismatch):
        return spec
    if isinstance(spec, Mapping):
        allowed = {"k", "mass", "I_z", "thrust_gain", "max_tries"}
        unknown = sorted(set(spec) - allowed)
        if unknown:
            raise ValueError(f"{_OWNER}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
        out = Mismatch(**dict(spec))
    else:
        out = Mismatch(number(_OWNER, "k", spec, 1.0, MAX_K))
    return None if out.k == 1.0 and not out.thrust_gain else out
