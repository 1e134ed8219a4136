"""Named, validated hydrodynamic coefficient sets and the tools that estimate them.

>>> import coefficients
>>> c = coefficients.load("hong2022")
>>> round(c.m11, 2)
22.98
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

from coefficients.io import dump_toml, from_mapping, load_file, to_toml_text
from coefficients.schema import (
    ADDED_MASS_NAMES,
    DAMPING_NAMES,
    HYDRODYNAMIC_NAMES,
    NUMERIC_NAMES,
    UNITS,
    CoefficientBatch,
    CoefficientError,
    CoefficientSet,
    Uncertainty,
    effective_inertias,
)

__all__ = [
    "ADDED_MASS_NAMES",
    "DAMPING_NAMES",
    "HYDRODYNAMIC_NAMES",
    "NUMERIC_NAMES",
    "UNITS",
    "CoefficientBatch",
    "CoefficientError",
    "CoefficientSet",
    "Uncertainty",
    "available",
    "dump_toml",
    "effective_inertias",
    "from_mapping",
    "load",
    "resolve",
    "to_toml_text",
]


def _sets_dir() -> Path:
    return Path(str(resources.files("coefficients") / "sets"))


def available() -> list[str]:
    """Names of the coefficient sets shipped with the package, sorted."""
    return sorted(p.stem for p in _sets_dir().glob("*.toml"))


def load(name_or_path: str | os.PathLike[str]) -> CoefficientSet:
    """Load a shipped set by name (see :func:`available`) or any TOML file by path.

    Raises:
        CoefficientError: unknown name, missing file, malformed TOML, unknown/missing keys or invalid
            values; the message names the file and the culprit.
    """
    text = os.fspath(name_or_path)
    path = Path(text)
    looks_like_path = path.suffix == ".toml" or os.sep in text or (os.altsep is not None and os.altsep in text)
    if looks_like_path or path.exists():
        return load_file(path)
    shipped = _sets_dir() / f"{text}.toml"
    if shipped.exists():
        return load_file(shipped)
    raise CoefficientError(f"unknown coefficient set {text!r}; shipped sets: {available()} (or give a .toml path)")


def resolve(spec: str | os.PathLike[str] | CoefficientSet) -> CoefficientSet:
    """A set from a name, a path, or a :class:`CoefficientSet` (returned unchanged)."""
    if isinstance(spec, CoefficientSet):
        return spec
    if isinstance(spec, (str, os.PathLike)):
        return load(spec)
    raise CoefficientError(f"coefficients: expected a set name, a TOML path or a CoefficientSet, got {spec!r}")
