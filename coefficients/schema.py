"""Coefficient sets: the identified parameters of the 4-DOF model (Hong et al. 2022, Eq. 3).

Names follow SNAME (1950) as used by Fossen (2011): ``X_u`` is the partial derivative of the surge
force X with respect to the surge velocity u, ``X_uu`` is the quadratic term the paper writes
X_{u|u|}, ``X_udot`` the added-mass derivative X_{u̇}. All values are dimensional SI.

Sign conventions (those of Eq. 3, Fossen's):

* damping derivatives (``X_u, Y_v, Z_w, N_r`` and the quadratic ``X_uu, Y_vv, Z_ww, N_rr``) are
  negative (or zero): the hydrodynamic force opposes the motion;
* added-mass derivatives (``X_udot, Y_vdot, Z_wdot, N_rdot``) are usually negative, so the
  effective inertias ``m11 = m - X_udot`` etc. exceed the rigid-body ones; validation only requires
  the effective inertias to be positive;
* ``weight`` W and ``buoyancy`` B are forces in N; z points down, so ``W - B < 0`` makes the
  vehicle rise.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

#: Rigid-body and hydrostatic quantities: (name, unit, description).
VEHICLE_FIELDS: tuple[tuple[str, str, str], ...] = (
    ("mass", "kg", "rigid-body mass m"),
    ("I_z", "kg m^2", "rigid-body yaw moment of inertia about the body z axis"),
    ("weight", "N", "weight W = m g"),
    ("buoyancy", "N", "buoyancy B = rho g V"),
    ("length", "m", "overall length L (the prime system's reference length)"),
    ("width", "m", "overall width (rendering and geometry only)"),
    ("height", "m", "overall height (rendering and geometry only)"),
)

#: Added-mass derivatives, in the order of the diagonal of M: (name, unit, description).
ADDED_MASS_FIELDS: tuple[tuple[str, str, str], ...] = (
    ("X_udot", "kg", "surge added-mass derivative X_{u dot}"),
    ("Y_vdot", "kg", "sway added-mass derivative Y_{v dot}"),
    ("Z_wdot", "kg", "heave added-mass derivative Z_{w dot}"),
    ("N_rdot", "kg m^2", "yaw added-inertia derivative N_{r dot}"),
)

LINEAR_DAMPING_FIELDS: tuple[tuple[str, str, str], ...] = (
    ("X_u", "N s/m", "linear surge damping"),
    ("Y_v", "N s/m", "linear sway damping"),
    ("Z_w", "N s/m", "linear heave damping"),
    ("N_r", "N m s/rad", "linear yaw damping"),
)

QUADRATIC_DAMPING_FIELDS: tuple[tuple[str, str, str], ...] = (
    ("X_uu", "N s^2/m^2", "quadratic surge damping X_{u|u|}"),
    ("Y_vv", "N s^2/m^2", "quadratic sway damping Y_{v|v|}"),
    ("Z_ww", "N s^2/m^2", "quadratic heave damping Z_{w|w|}"),
    ("N_rr", "N m s^2/rad^2", "quadratic yaw damping N_{r|r|}"),
)

FLUID_FIELDS: tuple[tuple[str, str, str], ...] = (("density", "kg/m^3", "water density rho"),)

#: TOML section -> the fields it holds.
SECTIONS: Mapping[str, tuple[tuple[str, str, str], ...]] = MappingProxyType(
    {
        "vehicle": VEHICLE_FIELDS,
        "fluid": FLUID_FIELDS,
        "added_mass": ADDED_MASS_FIELDS,
        "linear_damping": LINEAR_DAMPING_FIELDS,
        "quadratic_damping": QUADRATIC_DAMPING_FIELDS,
    }
)

#: The 12 hydrodynamic coefficients of Eq. 3 (Table 9 of the paper), in a fixed order.
HYDRODYNAMIC_NAMES: tuple[str, ...] = tuple(
    name for group in (ADDED_MASS_FIELDS, LINEAR_DAMPING_FIELDS, QUADRATIC_DAMPING_FIELDS) for name, _, _ in group
)
DAMPING_NAMES: tuple[str, ...] = tuple(n for n, _, _ in LINEAR_DAMPING_FIELDS + QUADRATIC_DAMPING_FIELDS)
ADDED_MASS_NAMES: tuple[str, ...] = tuple(n for n, _, _ in ADDED_MASS_FIELDS)
#: Every numeric field of a set, in declaration order.
NUMERIC_NAMES: tuple[str, ...] = tuple(n for group in SECTIONS.values() for n, _, _ in group)
UNITS: Mapping[str, str] = MappingProxyType({n: u for group in SECTIONS.values() for n, u, _ in group})
DESCRIPTIONS: Mapping[str, str] = MappingProxyType({n: d for group in SECTIONS.values() for n, _, d in group})
_POSITIVE_NAMES = ("mass", "I_z", "length", "width", "height", "density")
_NON_NEGATIVE_NAMES = ("weight", "buoyancy")


class FrozenMapping(Mapping[str, Any]):
    """A read-only, picklable mapping (``types.MappingProxyType`` cannot be pickled or deep-copied)."""

    __slots__ = ("_data",)

    def __init__(self, data: Mapping[str, Any] | None = None) -> None:
        self._data = dict(data or {})

    def __getitem__(self, key: str) -> Any:
        return self._data[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __repr__(self) -> str:
        return f"FrozenMapping({self._data!r})"

    def __reduce__(self) -> tuple[Any, ...]:
        return (FrozenMapping, (self._data,))


class CoefficientError(ValueError):
    """A coefficient set, or the file it came from, is invalid. The message names the culprit."""


def effective_inertias(c: Any) -> tuple[Any, Any, Any, Any]:
    """Diagonal of M = M_RB + M_A for Eq. 3: ``(m11, m22, m33, m44)``.

    The seed paper prints m22 = m - Y_udot, m33 = m - Z_udot and m44 = m - N_udot; the correct
    expressions (Fossen 2011, diagonal added mass) are used here:
    m11 = m - X_udot, m22 = m - Y_vdot, m33 = m - Z_wdot, m44 = I_z - N_rdot.

    Works on anything with the named attributes: a :class:`CoefficientSet` (floats), a
    :class:`CoefficientBatch` (arrays) or an object holding CasADi symbols.
    """
    return (c.mass - c.X_udot, c.mass - c.Y_vdot, c.mass - c.Z_wdot, c.I_z - c.N_rdot)


@dataclass(frozen=True)
class Uncertainty:
    """Joint uncertainty of some coefficients: a covariance matrix over named fields.

    Attributes:
        names: The coefficient names the rows/columns of ``covariance`` refer to.
        covariance: Symmetric positive semi-definite matrix, in the squared units of the fields.
    """

    names: tuple[str, ...]
    covariance: tuple[tuple[float, ...], ...]

    def __post_init__(self) -> None:
        names = tuple(self.names)
        cov = np.asarray(self.covariance, dtype=float)
        n = len(names)
        unknown = [name for name in names if name not in NUMERIC_NAMES]
        if unknown:
            raise CoefficientError(f"uncertainty: unknown coefficient name(s) {unknown}")
        if len(set(names)) != n:
            raise CoefficientError(f"uncertainty: duplicate names in {list(names)}")
        if cov.shape != (n, n):
            raise CoefficientError(
                f"uncertainty: covariance must be {n}x{n} for names {list(names)}, got shape {cov.shape}"
            )
        if not np.all(np.isfinite(cov)):
            raise CoefficientError("uncertainty: covariance has non-finite entries")
        if not np.allclose(cov, cov.T, rtol=1e-9, atol=1e-12 * max(1.0, float(np.abs(cov).max(initial=0.0)))):
            raise CoefficientError("uncertainty: covariance is not symmetric")
        if n and np.linalg.eigvalsh(0.5 * (cov + cov.T)).min() < -1e-9 * max(1.0, float(np.abs(cov).max())):
            raise CoefficientError("uncertainty: covariance is not positive semi-definite")
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "covariance", tuple(tuple(float(v) for v in row) for row in cov))

    @classmethod
    def from_std(cls, std: Mapping[str, float]) -> Uncertainty:
        """Independent uncertainties from standard errors (a diagonal covariance)."""
        names = tuple(std)
        return cls(names, tuple(tuple(float(std[a]) ** 2 if a == b else 0.0 for b in names) for a in names))

    @property
    def matrix(self) -> np.ndarray:
        """The covariance as a fresh ``(n, n)`` array."""
        return np.array(self.covariance, dtype=float).reshape(len(self.names), len(self.names))

    @property
    def std(self) -> dict[str, float]:
        """Standard errors (square roots of the covariance diagonal), by name."""
        return {n: math.sqrt(max(self.covariance[i][i], 0.0)) for i, n in enumerate(self.names)}


@dataclass(frozen=True)
class CoefficientSet:
    """One named, validated set of coefficients for Eq. 3, with provenance.

    Attributes:
        name: Short identifier, e.g. ``"hong2022"``.
        source: Citation or description of where the values come from.
        mass: Rigid-body mass m (kg), > 0.
        I_z: Rigid-body yaw inertia (kg m^2), > 0.
        weight: W (N), >= 0.
        buoyancy: B (N), >= 0. ``W - B`` enters the heave equation (z down).
        length: Overall length L (m), > 0; reference length of the prime system.
        width: Overall width (m), > 0.
        height: Overall height (m), > 0.
        density: Water density rho (kg/m^3), > 0; used by the prime system.
        X_udot: Surge added-mass derivative (kg). ``m - X_udot`` must be > 0.
        Y_vdot: Sway added-mass derivative (kg). ``m - Y_vdot`` must be > 0.
        Z_wdot: Heave added-mass derivative (kg). ``m - Z_wdot`` must be > 0.
        N_rdot: Yaw added-inertia derivative (kg m^2). ``I_z - N_rdot`` must be > 0.
        X_u: Linear surge damping (N s/m), <= 0.
        Y_v: Linear sway damping (N s/m), <= 0.
        Z_w: Linear heave damping (N s/m), <= 0.
        N_r: Linear yaw damping (N m s/rad), <= 0.
        X_uu: Quadratic surge damping X_{u|u|} (N s^2/m^2), <= 0.
        Y_vv: Quadratic sway damping Y_{v|v|} (N s^2/m^2), <= 0.
        Z_ww: Quadratic heave damping Z_{w|w|} (N s^2/m^2), <= 0.
        N_rr: Quadratic yaw damping N_{r|r|} (N m s^2/rad^2), <= 0.
        notes: Per-value notes (how a value was obtained, e.g. "estimated"), keyed by field name.
        uncertainty: Optional joint uncertainty (covariance) of some coefficients.
    """

    name: str
    source: str
    mass: float
    I_z: float
    weight: float
    buoyancy: float
    length: float
    width: float
    height: float
    density: float
    X_udot: float
    Y_vdot: float
    Z_wdot: float
    N_rdot: float
    X_u: float
    Y_v: float
    Z_w: float
    N_r: float
    X_uu: float
    Y_vv: float
    Z_ww: float
    N_rr: float
    notes: Mapping[str, str] = field(default_factory=dict, repr=False)
    uncertainty: Uncertainty | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise CoefficientError(f"name: expected a non-empty string, got {self.name!r}")
        if not isinstance(self.source, str):
            raise CoefficientError(f"source: expected a string, got {self.source!r}")
        for n in NUMERIC_NAMES:
            value = getattr(self, n)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
                raise CoefficientError(f"{n}: expected a number, got {value!r}")
            value = float(value)
            if not math.isfinite(value):
                raise CoefficientError(f"{n}: must be finite, got {value!r}")
            object.__setattr__(self, n, value)
        for n in _POSITIVE_NAMES:
            if getattr(self, n) <= 0.0:
                raise CoefficientError(f"{n}: must be > 0 ({UNITS[n]}), got {getattr(self, n)!r}")
        for n in _NON_NEGATIVE_NAMES:
            if getattr(self, n) < 0.0:
                raise CoefficientError(f"{n}: must be >= 0 ({UNITS[n]}), got {getattr(self, n)!r}")
        for n in DAMPING_NAMES:
            if getattr(self, n) > 0.0:
                raise CoefficientError(
                    f"{n}: damping coefficients must be <= 0 (the force opposes the motion), got {getattr(self, n)!r}"
                )
        labels = ("m11 = mass - X_udot", "m22 = mass - Y_vdot", "m33 = mass - Z_wdot", "m44 = I_z - N_rdot")
        for added, label, value in zip(ADDED_MASS_NAMES, labels, effective_inertias(self), strict=True):
            if value <= 0.0:
                raise CoefficientError(
                    f"{added}: makes {label} = {value!r} <= 0; the effective inertia must be positive"
                )
        notes = dict(self.notes)
        for key, text in notes.items():
            if key not in NUMERIC_NAMES and key not in ("name", "source"):
                raise CoefficientError(f"notes: unknown field {key!r}")
            if not isinstance(text, str):
                raise CoefficientError(f"notes.{key}: expected a string, got {text!r}")
        object.__setattr__(self, "notes", FrozenMapping(notes))
        if self.uncertainty is not None and not isinstance(self.uncertainty, Uncertainty):
            raise CoefficientError(f"uncertainty: expected an Uncertainty, got {type(self.uncertainty).__name__}")

    # -- derived quantities (computed, never stored) -------------------------------------------
    @property
    def m11(self) -> float:
        """Surge effective mass m - X_udot (kg)."""
        return effective_inertias(self)[0]

    @property
    def m22(self) -> float:
        """Sway effective mass m - Y_vdot (kg)."""
        return effective_inertias(self)[1]

    @property
    def m33(self) -> float:
        """Heave effective mass m - Z_wdot (kg)."""
        return effective_inertias(self)[2]

    @property
    def m44(self) -> float:
        """Yaw effective inertia I_z - N_rdot (kg m^2)."""
        return effective_inertias(self)[3]

    @property
    def net_buoyancy(self) -> float:
        """B - W (N); positive means the vehicle floats up."""
        return self.buoyancy - self.weight

    @property
    def std_errors(self) -> dict[str, float]:
        """Standard errors of the coefficients with a stated uncertainty (empty if none)."""
        return {} if self.uncertainty is None else self.uncertainty.std

    # -- conversion ----------------------------------------------------------------------------
    def values(self) -> dict[str, float]:
        """All numeric fields as a new dict, in declaration order."""
        return {n: getattr(self, n) for n in NUMERIC_NAMES}

    def hydrodynamic_vector(self) -> np.ndarray:
        """The 12 hydrodynamic coefficients in :data:`HYDRODYNAMIC_NAMES` order."""
        return np.array([getattr(self, n) for n in HYDRODYNAMIC_NAMES], dtype=float)

    def with_values(self, *, name: str | None = None, source: str | None = None, **values: float) -> CoefficientSet:
        """A validated copy with some fields replaced (the original is untouched)."""
        unknown = sorted(set(values) - set(NUMERIC_NAMES))
        if unknown:
            raise CoefficientError(f"unknown coefficient field(s) {unknown}")
        changes: dict[str, Any] = dict(values)
        if name is not None:
            changes["name"] = name
        if source is not None:
            changes["source"] = source
        return replace(self, **changes)

    def to_toml(self, path: str | Any) -> None:
        """Write the set as a TOML file that :func:`coefficients.load` reads back identically."""
        dump_toml(self, path)


class CoefficientBatch:
    """Coefficients of N vehicles as arrays of shape ``(N,)``, for the batched dynamics.

    Built from validated :class:`CoefficientSet` values, so every row is valid. Rows can be replaced
    (domain randomisation resamples one sub-environment at a time) with :meth:`set_row`.
    """

    def __init__(self, sets: Sequence[CoefficientSet]) -> None:
        if len(sets) == 0:
            raise CoefficientError("CoefficientBatch needs at least one set")
        self._sets: list[CoefficientSet] = list(sets)
        for n in NUMERIC_NAMES:
            setattr(self, n, np.array([getattr(s, n) for s in sets], dtype=float))

    def __len__(self) -> int:
        return len(self._sets)

    def set_row(self, index: int, coeffs: CoefficientSet) -> None:
        """Replace vehicle ``index`` by a validated set."""
        self._sets[index] = coeffs
        for n in NUMERIC_NAMES:
            getattr(self, n)[index] = getattr(coeffs, n)

    def row(self, index: int) -> CoefficientSet:
        """The validated set behind vehicle ``index``."""
        return self._sets[index]

    def rows(self) -> Iterable[CoefficientSet]:
        """All sets, in order."""
        return tuple(self._sets)


# -- TOML text (the reader is coefficients.io; schema documented there) ------------------------------------
def format_toml_value(value: Any) -> str:
    """A float, string or list as TOML text (floats with ``repr``, so they read back bit for bit)."""
    if isinstance(value, float):
        if not math.isfinite(value):
            raise CoefficientError(f"cannot write non-finite value {value!r} to TOML")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)  # JSON string escapes are valid TOML basic strings
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(format_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot format {value!r} as TOML")


def _key(name: str) -> str:
    return name if name.replace("_", "").isalnum() else json.dumps(name)


def to_toml_text(coeffs: CoefficientSet) -> str:
    """The TOML text of a set (see the module docstring for the schema)."""
    lines = [
        "# Coefficient set for the 4-DOF model of Hong et al. (2022), Eq. 3. SI units; SNAME names.",
        f"name = {format_toml_value(coeffs.name)}",
        f"source = {format_toml_value(coeffs.source)}",
    ]
    for section, spec in SECTIONS.items():
        lines += ["", f"[{section}]"]
        lines += [f"{n} = {format_toml_value(getattr(coeffs, n))}  # {u}" for n, u, _ in spec]
    if coeffs.notes:
        lines += ["", "[notes]"]
        lines += [f"{_key(k)} = {format_toml_value(v)}" for k, v in coeffs.notes.items()]
    if coeffs.uncertainty is not None:
        unc = coeffs.uncertainty
        lines += ["", "[uncertainty]", "# standard errors: " + ", ".join(f"{k} = {v:.4g}" for k, v in unc.std.items())]
        lines.append(f"names = {format_toml_value(list(unc.names))}")
        lines.append("covariance = [")
        lines += [f"  {format_toml_value(list(row))}," for row in unc.covariance]
        lines.append("]")
    return "\n".join(lines) + "\n"


def dump_toml(coeffs: CoefficientSet, path: str | os.PathLike[str]) -> None:
    """Write ``coeffs`` to ``path`` (parent folders are created)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(to_toml_text(coeffs), encoding="utf-8")
