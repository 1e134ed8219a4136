"""The SNAME prime (non-dimensional) system, with explicit density rho, length L and reference speed U.

Forces are divided by ``1/2 rho U^2 L^2`` and moments by ``1/2 rho U^2 L^3``; the motion variables by
``u' = u / U``, ``r' = r L / U``, ``u_dot' = u_dot L / U^2``, ``r_dot' = r_dot L^2 / U^2`` (Fossen 2011; SNAME
1950). A coefficient is a load over a motion variable, so its divisor follows::

    X_u'    = X_u    / (1/2 rho L^2 U)      N_r'    = N_r    / (1/2 rho L^4 U)
    X_uu'   = X_uu   / (1/2 rho L^2)        N_rr'   = N_rr   / (1/2 rho L^5)
    X_udot' = X_udot / (1/2 rho L^3)        N_rdot' = N_rdot / (1/2 rho L^5)
    m'      = m      / (1/2 rho L^3)        I_z'    = I_z    / (1/2 rho L^5)

(Y and Z like X.) Table 9 of Hong et al. (2022) follows from its dimensional values with rho = 998.2 kg/m^3,
L = 0.7615 m and U = 0.5 m/s, except X'_{u|u|} (see ``python -m coefficients reproduce``).
"""

from __future__ import annotations

from typing import Any

# name -> (power of L, power of U) in the divisor 1/2 rho L^a U^b
_SCALES: dict[str, tuple[int, int]] = {
    "X_udot": (3, 0), "Y_vdot": (3, 0), "Z_wdot": (3, 0), "N_rdot": (5, 0),
    "X_u": (2, 1), "Y_v": (2, 1), "Z_w": (2, 1), "N_r": (4, 1),
    "X_uu": (2, 0), "Y_vv": (2, 0), "Z_ww": (2, 0), "N_rr": (5, 0),
    "mass": (3, 0), "I_z": (5, 0),
}
PRIMED_NAMES = tuple(_SCALES)


def divisor(name: str, density: float, length: float, speed: float) -> float:
    """The number a dimensional coefficient ``name`` is divided by in the prime system."""
    if name not in _SCALES:
        raise KeyError(f"no prime scaling for {name!r}; known: {list(_SCALES)}")
    if not (density > 0 and length > 0 and speed > 0):
        raise ValueError(f"density, length and speed must be > 0, got {density}, {length}, {speed}")
    a, b = _SCALES[name]
    return 0.5 * density * length**a * speed**b


def to_prime(value: float, name: str, density: float, length: float, speed: float) -> float:
    """Dimensional -> primed."""
    return value / divisor(name, density, length, speed)


def from_prime(value: float, name: str, density: float, length: float, speed: float) -> float:
    """Primed -> dimensional."""
    return value * divisor(name, density, length, speed)


def primed_set(coeffs: Any, speed: float, density: float | None = None, length: float | None = None) -> dict:
    """All primed values of a set (``density``/``length`` default to the set's own)."""
    rho = coeffs.density if density is None else density
    L = coeffs.length if length is None else length
    return {n: to_prime(getattr(coeffs, n), n, rho, L, speed) for n in PRIMED_NAMES}
