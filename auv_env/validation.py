"""Argument validation shared by the tasks and the disturbance processes (errors name owner and key)."""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np


def check_range(owner: str, key: str, value: Any, minimum: float | None = None) -> tuple[float, float]:
    """Validate a ``(low, high)`` pair, naming the owner and key in errors."""
    try:
        low, high = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{owner}: {key} must be a (low, high) pair, got {value!r}") from None
    if not (math.isfinite(low) and math.isfinite(high) and low <= high):
        raise ValueError(f"{owner}: {key} must be finite with low <= high, got {value!r}")
    if minimum is not None and low < minimum:
        raise ValueError(f"{owner}: {key} must be >= {minimum}, got {value!r}")
    return (low, high)


def check_positive(owner: str, **values: Any) -> None:
    """Validate positive finite numbers, naming the owner and key in errors."""
    for key, value in values.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value > 0):
            raise ValueError(f"{owner}: {key} must be a positive number, got {value!r}")


def is_number(value: Any) -> bool:
    """A real number (Python or numpy scalar), not a boolean."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def check_number(key: str, value: Any, low: float, high: float, unit: str = "", *, integer: bool = False,
                 low_open: bool = False) -> float | int:
    """A finite number in ``[low, high]`` (``(low, high]`` with ``low_open``), as a Python float or int.

    numpy scalars are accepted, booleans rejected; errors name ``key`` and the range.
    """
    kind = "an integer" if integer else "a number"
    lo = "(" if low_open else "["
    span = f"{lo}{low:g}, {high:g}]" + (f" {unit}" if unit else "")
    ok = is_number(value) and math.isfinite(value) and (value > low if low_open else value >= low) and value <= high
    if ok and integer:
        ok = isinstance(value, numbers.Integral)
    if not ok:
        raise ValueError(f"{key} must be {kind} in {span}, got {value!r}")
    return int(value) if integer else float(value)


def check_flag(key: str, value: Any) -> bool:
    """``True`` or ``False`` (numpy booleans accepted); errors name ``key``."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{key} must be True or False, got {value!r}")
    return bool(value)
