"""Argument validation shared by the tasks and the disturbance processes (errors name owner and key)."""

from __future__ import annotations

import math
from typing import Any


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
