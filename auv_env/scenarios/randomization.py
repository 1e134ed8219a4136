"""Domain randomisation: typed specs that turn a nominal set into a valid sampled set, from a given RNG.

A :class:`Randomization` holds one distribution per coefficient (or for ``"all"`` 12 hydrodynamic
coefficients of Eq. 3) and/or a joint Gaussian from a covariance (e.g. the one an estimate produced):

* ``relative_uniform: p``  -> ``c0 (1 + U(-p, p))``
* ``relative_normal: s``   -> ``c0 (1 + N(0, s^2))``
* ``range: [low, high]``   -> ``U(low, high)`` (absolute, SI units)
* ``covariance: {scale: k}`` -> ``N(c0, k^2 Sigma)`` with ``Sigma`` the nominal set's ``uncertainty`` (or a
  given :class:`coefficients.Uncertainty`), applied before the per-coefficient distributions.

Every sample is validated as a :class:`coefficients.CoefficientSet`; an invalid draw (say a damping
coefficient that changed sign) is redrawn, up to ``max_tries`` times, after which a clear error is raised.
Nothing is ever silently clipped.

Config form (YAML/TOML/dict)::

    {"perturbation": 0.2}                                   # +/-20 % uniform on all 12 coefficients
    {"coefficients": {"all": {"relative_normal": 0.1}, "Y_v": {"range": [-30.0, -5.0]}},
     "covariance": {"scale": 1.0}, "max_tries": 100}
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from auv_env.validation import is_number
from coefficients import HYDRODYNAMIC_NAMES, NUMERIC_NAMES, CoefficientError, CoefficientSet, Uncertainty

_KINDS = ("relative_uniform", "relative_normal", "range")


@dataclass(frozen=True)
class Distribution:
    """How one coefficient is drawn. ``kind`` is one of ``relative_uniform``, ``relative_normal``, ``range``."""

    kind: str
    value: tuple[float, ...]

    def __post_init__(self) -> None:
        if self.kind not in _KINDS:
            raise ValueError(f"randomization: unknown distribution {self.kind!r}; choose from {list(_KINDS)}")
        values = tuple(float(v) for v in (self.value if isinstance(self.value, (tuple, list)) else (self.value,)))
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"randomization: {self.kind} needs finite numbers, got {self.value!r}")
        if self.kind == "range":
            if len(values) != 2 or values[0] > values[1]:
                raise ValueError(f"randomization: range needs [low, high] with low <= high, got {self.value!r}")
        elif len(values) != 1 or values[0] < 0:
            raise ValueError(f"randomization: {self.kind} needs one non-negative number, got {self.value!r}")
        object.__setattr__(self, "value", values)

    def draw(self, nominal: float, rng: np.random.Generator) -> float:
        """One sample around ``nominal``."""
        if self.kind == "relative_uniform":
            return nominal * (1.0 + float(rng.uniform(-self.value[0], self.value[0])))
        if self.kind == "relative_normal":
            return nominal * (1.0 + self.value[0] * float(rng.standard_normal()))
        return float(rng.uniform(self.value[0], self.value[1]))


@dataclass(frozen=True)
class Randomization:
    """A coefficient randomisation spec (see the module docstring).

    Attributes:
        distributions: Per-coefficient distributions, by field name.
        covariance_scale: If set, first draw jointly from ``N(c0, scale^2 Sigma)``.
        covariance: The ``Sigma`` to use; ``None`` means the nominal set's own ``uncertainty``.
        max_tries: Redraws allowed when a sample is invalid.
    """

    distributions: Mapping[str, Distribution] = field(default_factory=dict)
    covariance_scale: float | None = None
    covariance: Uncertainty | None = None
    max_tries: int = 100

    def __post_init__(self) -> None:
        unknown = sorted(set(self.distributions) - set(NUMERIC_NAMES))
        if unknown:
            raise ValueError(f"randomization: unknown coefficient(s) {unknown}")
        scale = self.covariance_scale
        if scale is not None and not (scale >= 0 and math.isfinite(scale)):
            raise ValueError(f"randomization: covariance scale must be >= 0, got {self.covariance_scale!r}")
        if not (isinstance(self.max_tries, int) and self.max_tries >= 1):
            raise ValueError(f"randomization: max_tries must be a positive integer, got {self.max_tries!r}")
        object.__setattr__(self, "distributions", dict(self.distributions))

    @classmethod
    def uniform(cls, perturbation: float) -> Randomization:
        """``+/- perturbation`` relative uniform on all 12 hydrodynamic coefficients (0.2 -> +/-20 %).

        The same check as the env's ``perturbation`` keyword: a number in [0, 1).
        """
        if not (is_number(perturbation) and 0.0 <= perturbation < 1.0):
            raise ValueError(f"perturbation must be a number in [0, 1), got {perturbation!r}")
        dist = Distribution("relative_uniform", (float(perturbation),))
        return cls({name: dist for name in HYDRODYNAMIC_NAMES})

    @classmethod
    def from_config(cls, spec: Any) -> Randomization | None:
        """Parse ``None``, a :class:`Randomization`, a number (perturbation) or a mapping (module docstring)."""
        if spec is None or isinstance(spec, Randomization):
            return spec
        if is_number(spec):
            return None if spec == 0 else cls.uniform(float(spec))
        if not isinstance(spec, Mapping):
            raise ValueError(f"randomization: expected None, a number or a mapping, got {spec!r}")
        allowed = {"perturbation", "coefficients", "covariance", "max_tries"}
        unknown = sorted(set(spec) - allowed)
        if unknown:
            raise ValueError(f"randomization: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
        distributions: dict[str, Distribution] = {}
        if "perturbation" in spec:
            distributions.update(cls.uniform(spec["perturbation"]).distributions)
        per = spec.get("coefficients", {}) or {}
        if not isinstance(per, Mapping):
            raise ValueError("randomization: 'coefficients' must map names to distributions")
        for name, dist in per.items():
            if not isinstance(dist, Mapping) or len(dist) != 1:
                raise ValueError(f"randomization: {name}: expected one of {list(_KINDS)} with its value, got {dist!r}")
            ((kind, value),) = dist.items()
            targets = HYDRODYNAMIC_NAMES if name == "all" else (name,)
            if name != "all" and name not in NUMERIC_NAMES:
                raise ValueError(f"randomization: unknown coefficient {name!r}")
            for target in targets:
                distributions[target] = Distribution(kind, value)
        scale = None
        if "covariance" in spec:
            cov = spec["covariance"]
            if not isinstance(cov, Mapping) or set(cov) - {"scale"}:
                raise ValueError(f"randomization: covariance must be {{scale: k}}, got {cov!r}")
            scale = float(cov.get("scale", 1.0))
        return cls(distributions, scale, None, int(spec.get("max_tries", 100)))

    def describe(self) -> dict[str, Any]:
        """A plain-dict description (for run folders and info)."""
        return {
            "coefficients": {k: {d.kind: list(d.value) if d.kind == "range" else d.value[0]}
                             for k, d in self.distributions.items()},
            "covariance": None if self.covariance_scale is None else {"scale": self.covariance_scale},
            "max_tries": self.max_tries,
        }

    def sample(self, nominal: CoefficientSet, rng: np.random.Generator) -> CoefficientSet:
        """A valid randomised copy of ``nominal``, drawn only from ``rng``.

        Raises:
            RuntimeError: no valid sample in ``max_tries`` draws (the spec is too wide for this set).
        """
        sigma = None
        names: tuple[str, ...] = ()
        if self.covariance_scale is not None:
            unc = self.covariance if self.covariance is not None else nominal.uncertainty
            if unc is None:
                raise ValueError(
                    f"randomization: covariance sampling requested but set {nominal.name!r} has no uncertainty"
                )
            names, sigma = unc.names, unc.matrix * self.covariance_scale**2
        last_error = ""
        for _ in range(self.max_tries):
            values = {}
            if sigma is not None:
                draw = rng.multivariate_normal(np.array([getattr(nominal, n) for n in names]), sigma, method="eigh")
                values.update({n: float(v) for n, v in zip(names, draw)})
            for name, dist in self.distributions.items():
                values[name] = dist.draw(values.get(name, getattr(nominal, name)), rng)
            try:
                return nominal.with_values(name=f"{nominal.name}~randomized", **values)
            except CoefficientError as exc:
                last_error = str(exc)
        raise RuntimeError(
            f"randomization: no valid coefficient set in {self.max_tries} draws from {nominal.name!r}; "
            f"last problem: {last_error}"
        )
