"""Reading and writing coefficient sets as TOML.

Schema (every section and key is required unless marked optional; unknown keys are rejected)::

    name = "hong2022"                 # identifier
    source = "Hong et al. 2022 ..."   # provenance: citation, table numbers
    [vehicle]                         # mass (kg), I_z (kg m^2), weight and buoyancy (N),
    mass = 16.5                       # length, width, height (m)
    ...
    [fluid]
    density = 998.2                   # kg/m^3
    [added_mass]                      # X_udot, Y_vdot, Z_wdot (kg), N_rdot (kg m^2)
    [linear_damping]                  # X_u, Y_v, Z_w (N s/m), N_r (N m s/rad)
    [quadratic_damping]               # X_uu, Y_vv, Z_ww (N s^2/m^2), N_rr (N m s^2/rad^2)
    [notes]                           # optional: field = "how it was obtained"
    [uncertainty]                     # optional: either names + covariance, or std = {field = value}
    names = ["X_u", "X_uu"]
    covariance = [[0.1, 0.0], [0.0, 0.2]]

Numbers are written with ``repr`` so that a round trip reproduces every float bit for bit.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from coefficients.schema import (  # the writer lives with the schema; re-exported here
    SECTIONS,
    UNITS,
    CoefficientError,
    CoefficientSet,
    Uncertainty,
    dump_toml,
    format_toml_value,
    to_toml_text,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised only on Python 3.10
    import tomli as tomllib

_TOP_LEVEL_REQUIRED = ("name", "source", *SECTIONS)
_TOP_LEVEL_OPTIONAL = ("notes", "uncertainty")


def read_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Parse a TOML file, turning syntax errors into a :class:`CoefficientError` naming the file."""
    path = Path(path)
    if path.is_dir():
        raise CoefficientError(f"{path}: is a directory, expected a TOML file")
    try:
        with path.open("rb") as handle:
            return tomllib.load(handle)
    except FileNotFoundError:
        raise CoefficientError(f"{path}: no such file") from None
    except UnicodeDecodeError as exc:
        raise CoefficientError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except tomllib.TOMLDecodeError as exc:
        raise CoefficientError(f"{path}: malformed TOML: {exc}") from None
    except OSError as exc:
        raise CoefficientError(f"{path}: cannot read: {exc.strerror or exc}") from None


def check_keys(entry: Mapping[str, Any], required: tuple[str, ...], optional: tuple[str, ...], where: str,
               error: type[CoefficientError] = CoefficientError) -> None:
    """Reject unknown and missing keys of a parsed table, naming ``where`` and the keys."""
    unknown = sorted(set(entry) - set(required) - set(optional))
    if unknown:
        raise error(f"{where}: unknown key(s) {unknown}; expected {list(required + optional)}")
    missing = [k for k in required if k not in entry]
    if missing:
        raise error(f"{where}: missing key(s) {missing}")


def from_mapping(data: Mapping[str, Any], origin: str = "<mapping>") -> CoefficientSet:
    """Build a validated :class:`CoefficientSet` from parsed TOML, naming ``origin`` in errors."""
    check_keys(data, _TOP_LEVEL_REQUIRED, _TOP_LEVEL_OPTIONAL, f"{origin} (top level)")
    values: dict[str, Any] = {"name": data["name"], "source": data["source"]}
    for section, spec in SECTIONS.items():
        table = data[section]
        if not isinstance(table, Mapping):
            raise CoefficientError(f"{origin}: [{section}] must be a table, got {type(table).__name__}")
        expected = [n for n, _, _ in spec]
        check_keys(table, tuple(expected), (), f"{origin}: [{section}]")
        for n in expected:
            value = table[n]
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise CoefficientError(f"{origin}: [{section}] {n} must be a number ({UNITS[n]}), got {value!r}")
            values[n] = float(value)
    notes = data.get("notes", {})
    if not isinstance(notes, Mapping):
        raise CoefficientError(f"{origin}: [notes] must be a table")
    values["notes"] = dict(notes)
    if "uncertainty" in data:
        values["uncertainty"] = _parse_uncertainty(data["uncertainty"], origin)
    try:
        return CoefficientSet(**values)
    except CoefficientError as exc:
        raise CoefficientError(f"{origin}: {exc}") from None


def _parse_uncertainty(table: Any, origin: str) -> Uncertainty:
    if not isinstance(table, Mapping):
        raise CoefficientError(f"{origin}: [uncertainty] must be a table")
    keys = set(table)
    try:
        if keys == {"std"}:
            std = table["std"]
            if not isinstance(std, Mapping):
                raise CoefficientError("std must be a table of field = standard error")
            return Uncertainty.from_std({k: float(v) for k, v in std.items()})
        if keys == {"names", "covariance"}:
            return Uncertainty(tuple(table["names"]), tuple(tuple(row) for row in table["covariance"]))
    except CoefficientError as exc:
        raise CoefficientError(f"{origin}: [uncertainty] {exc}") from None
    except (TypeError, ValueError) as exc:
        raise CoefficientError(f"{origin}: [uncertainty] {exc}") from None
    raise CoefficientError(
        f"{origin}: [uncertainty] must hold either 'std' or both 'names' and 'covariance', got keys {sorted(keys)}"
    )


def load_file(path: str | os.PathLike[str]) -> CoefficientSet:
    """Read and validate a coefficient-set TOML file."""
    return from_mapping(read_toml(path), origin=str(path))


__all__ = ["check_keys", "dump_toml", "format_toml_value", "from_mapping", "load_file", "read_toml",
           "to_toml_text"]
