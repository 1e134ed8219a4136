"""Elementary operations for code that must run on one vehicle (floats) and on N vehicles (arrays).

Task rewards, observations, thrusters and disturbance processes are written once against these
namespaces: :data:`FLOAT_OPS` evaluates on Python floats (the single environment's hot path: no
numpy per-call overhead on a handful of numbers), :class:`ArrayOps` on ``(N,)`` numpy arrays (the
native vector environment). Only operators that mean the same on both are used in that code: arithmetic,
comparisons, ``%``, and ``|``/``&`` on booleans.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


class _Bound:
    """Copies the class's functions into the instance dict: hot loops then pay a dict lookup, not a descriptor."""

    def __init__(self) -> None:
        for klass in reversed(type(self).__mro__):
            for name, value in vars(klass).items():
                if not name.startswith("_") and isinstance(value, staticmethod):
                    self.__dict__[name] = value.__func__


class FloatOps(_Bound):
    """Operations on Python floats."""

    batched = False
    cos = staticmethod(math.cos)
    sin = staticmethod(math.sin)
    sqrt = staticmethod(math.sqrt)
    exp = staticmethod(math.exp)
    atan2 = staticmethod(math.atan2)
    hypot = staticmethod(math.hypot)
    abs = staticmethod(abs)
    minimum = staticmethod(min)
    maximum = staticmethod(max)

    @staticmethod
    def clip(x: float, low: float, high: float) -> float:
        """``x`` limited to ``[low, high]``."""
        return low if x < low else (high if x > high else x)

    @staticmethod
    def where(cond: bool, a: Any, b: Any) -> Any:
        """``a`` if ``cond`` else ``b``."""
        return a if cond else b

    @staticmethod
    def take(table: Any, index: int) -> Any:
        """``table[index]`` for this vehicle's row of a per-episode table."""
        return table[index]

    @staticmethod
    def to_int(x: Any) -> int:
        """Integer part (towards zero)."""
        return int(x)

    @staticmethod
    def zeros_like(x: Any) -> float:
        """Zero of the backend's type."""
        return 0.0


class ArrayOps(_Bound):
    """Operations on ``(N,)`` numpy arrays; ``take`` picks one column per row of ``(N, K)`` tables."""

    batched = True
    cos = staticmethod(np.cos)
    sin = staticmethod(np.sin)
    sqrt = staticmethod(np.sqrt)
    exp = staticmethod(np.exp)
    atan2 = staticmethod(np.arctan2)
    hypot = staticmethod(np.hypot)
    abs = staticmethod(np.abs)
    minimum = staticmethod(np.minimum)
    maximum = staticmethod(np.maximum)
    where = staticmethod(np.where)

    def __init__(self, n: int) -> None:
        super().__init__()
        self.n = n
        self.rows = np.arange(n)

    @staticmethod
    def clip(x: np.ndarray, low: Any, high: Any) -> np.ndarray:
        """``x`` limited to ``[low, high]`` elementwise."""
        return np.minimum(np.maximum(x, low), high)

    def take(self, table: np.ndarray, index: np.ndarray) -> np.ndarray:
        """``table[i, index[i]]`` for every row i."""
        return table[self.rows, index]

    @staticmethod
    def to_int(x: np.ndarray) -> np.ndarray:
        """Integer part (towards zero)."""
        return np.asarray(x).astype(np.int64)

    @staticmethod
    def zeros_like(x: Any) -> np.ndarray:
        """Zeros shaped like ``x``."""
        return np.zeros_like(np.asarray(x, dtype=float))


class CasadiOps:
    """Operations on CasADi symbols (``SX``/``MX``), for code shared with the NMPC's prediction model."""

    batched = False

    def __init__(self) -> None:
        import casadi

        self.cos, self.sin, self.sqrt, self.exp = casadi.cos, casadi.sin, casadi.sqrt, casadi.exp
        self.atan2, self.abs = casadi.atan2, casadi.fabs
        self.minimum, self.maximum = casadi.fmin, casadi.fmax
        self.where = casadi.if_else
        self.hypot = lambda a, b: casadi.sqrt(a * a + b * b)

    def clip(self, x: Any, low: Any, high: Any) -> Any:
        """``x`` limited to ``[low, high]``."""
        return self.minimum(self.maximum(x, low), high)

    @staticmethod
    def zeros_like(x: Any) -> float:
        """Zero (CasADi broadcasts scalars)."""
        return 0.0


_CASADI_OPS: CasadiOps | None = None


def casadi_ops() -> CasadiOps:
    """The shared :class:`CasadiOps` (built on first use: importing casadi is only needed by its users)."""
    global _CASADI_OPS
    if _CASADI_OPS is None:
        _CASADI_OPS = CasadiOps()
    return _CASADI_OPS


FLOAT_OPS = FloatOps()
TWO_PI = 2.0 * math.pi


def wrap_angle(angle: Any) -> Any:
    """Angle wrapped to [-pi, pi) (works on floats and arrays)."""
    return (angle + math.pi) % TWO_PI - math.pi
