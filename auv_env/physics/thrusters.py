"""Thruster layout, allocation, saturation and first-order lag.

The vehicle of Hong et al. (2022) has four thrusters driving surge, heave and yaw (Section 2.1). A
thruster ``i`` at body position ``p_i = (x_i, y_i, z_i)`` (m) pushing along the unit vector
``d_i = (dx_i, dy_i, dz_i)`` with force ``f_i`` (N) contributes

    tau_X = dx_i f_i,   tau_Z = dz_i f_i,   tau_N = (x_i dy_i - y_i dx_i) f_i,

so ``tau = B f`` with the 3 x n allocation matrix ``B``. Sway is unactuated, so a thruster may not
have a lateral component (``dy_i = 0``); roll and pitch moments are outside the 4-DOF model.

Default limits (derivation)
---------------------------
Table 1 gives a speed range of 0-2 knots. At the top speed U = 2 kn = 1.0289 m/s the surge equation of
Eq. 3 at steady state needs ``tau_X = -(X_u U + X_uu U|U|) = 20.40 * 1.0289 + 18.20 * 1.0289^2
= 40.26 N`` with the ``hong2022`` set, i.e. 20.1 N for each of the two horizontal thrusters. The
default is a round 20 N per thruster in both directions, which gives a top speed of
``steady_speed(-20.40, -18.20, 40.0) = 1.0245 m/s = 1.99 kn``. The vertical thrusters get the same
20 N, so the heave authority (40 N) is far above the 3 N net buoyancy.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from auv_env.validation import is_number

#: Per-thruster force limit of the default layout (N); see the module docstring for the derivation.
DEFAULT_MAX_FORCE = 20.0
#: Largest accepted thrust per thruster (N) and lag time constant (s): the physical range checked on construction.
MAX_THRUST = 1000.0
MAX_TIME_CONSTANT = 5.0
#: Default first-order time constant of the thrust response (s); small electric thrusters are 0.1-0.2 s.
DEFAULT_TIME_CONSTANT = 0.15


@dataclass(frozen=True)
class Thruster:
    """One fixed thruster.

    Attributes:
        name: Label, e.g. ``"port"``.
        position: Body-frame position (x, y, z) in m.
        direction: Unit thrust direction in the body frame; normalised on construction.
        max_force: Largest forward thrust (N), > 0.
        min_force: Largest reverse thrust as a negative number (N), < 0.
        time_constant: First-order lag time constant (s), >= 0 (0: instantaneous).
    """

    name: str
    position: tuple[float, float, float]
    direction: tuple[float, float, float]
    max_force: float = DEFAULT_MAX_FORCE
    min_force: float = -DEFAULT_MAX_FORCE
    time_constant: float = DEFAULT_TIME_CONSTANT

    def __post_init__(self) -> None:
        pos = tuple(float(v) for v in self.position)
        dirn = tuple(float(v) for v in self.direction)
        if len(pos) != 3 or not all(math.isfinite(v) for v in pos):
            raise ValueError(f"thruster {self.name!r}: position must be 3 finite numbers, got {self.position!r}")
        norm = math.sqrt(sum(v * v for v in dirn)) if len(dirn) == 3 else 0.0
        if not (norm > 0.0 and math.isfinite(norm)):
            raise ValueError(
                f"thruster {self.name!r}: direction must be a non-zero 3-vector, got {self.direction!r}"
            )
        dirn = tuple(v / norm for v in dirn)
        if abs(dirn[1]) > 1e-12:
            raise ValueError(
                f"thruster {self.name!r}: direction has a sway component {dirn[1]:.3g}; "
                "sway is unactuated in this model"
            )
        # physical ranges: thrusters of small AUVs deliver up to a few hundred N and respond within seconds
        for key, value, low, high in (("max_force", self.max_force, 0.0, MAX_THRUST),
                                      ("min_force", -self.min_force if is_number(self.min_force) else None, 0.0,
                                       MAX_THRUST),
                                      ("time_constant", self.time_constant, 0.0, MAX_TIME_CONSTANT)):
            ok = is_number(value) and math.isfinite(value) and low <= value <= high
            if not ok or (key != "time_constant" and value == 0.0):
                side = {"max_force": "in (0, {h:g}] N", "min_force": "in [-{h:g}, 0) N (reverse thrust)",
                        "time_constant": "in [0, {h:g}] s"}[key].format(h=high)
                raise ValueError(f"thruster {self.name!r}: {key} must be {side}, got {getattr(self, key)!r}")
        object.__setattr__(self, "position", pos)
        object.__setattr__(self, "direction", dirn)


@dataclass(frozen=True)
class ThrusterLayout:
    """A set of thrusters and the maps between thruster forces ``f`` and ``tau = [tau_X, tau_Z, tau_N]``."""

    thrusters: tuple[Thruster, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "thrusters", tuple(self.thrusters))
        if not self.thrusters:
            raise ValueError("a thruster layout needs at least one thruster")
        rank = np.linalg.matrix_rank(self.allocation_matrix)
        if rank < 3:
            raise ValueError(f"thruster layout has rank {rank}: it cannot actuate surge, heave and yaw independently")

    @classmethod
    def default(cls, lateral_offset: float = 0.16, max_force: float = DEFAULT_MAX_FORCE,
                time_constant: float = DEFAULT_TIME_CONSTANT) -> ThrusterLayout:
        """Two horizontal thrusters at +/- ``lateral_offset`` (surge, yaw) and two vertical ones (heave)."""
        kw = {"max_force": max_force, "min_force": -max_force, "time_constant": time_constant}
        return cls((
            Thruster("port", (-0.25, -lateral_offset, 0.0), (1.0, 0.0, 0.0), **kw),
            Thruster("starboard", (-0.25, lateral_offset, 0.0), (1.0, 0.0, 0.0), **kw),
            Thruster("vertical_port", (0.0, -lateral_offset, 0.0), (0.0, 0.0, 1.0), **kw),
            Thruster("vertical_starboard", (0.0, lateral_offset, 0.0), (0.0, 0.0, 1.0), **kw),
        ))

    @property
    def count(self) -> int:
        """Number of thrusters."""
        return len(self.thrusters)

    @cached_property
    def allocation_matrix(self) -> np.ndarray:
        """``B`` (3 x n): ``tau = B f``. Rows tau_X, tau_Z, tau_N."""
        cols = []
        for t in self.thrusters:
            (x, y, _), (dx, dy, dz) = t.position, t.direction
            cols.append((dx, dz, x * dy - y * dx))
        matrix = np.array(cols, dtype=float).T
        matrix.setflags(write=False)
        return matrix

    @cached_property
    def pseudo_inverse(self) -> np.ndarray:
        """Moore-Penrose pseudo-inverse ``B^+`` (n x 3): the minimum-norm ``f`` with ``B f = tau``."""
        pinv = np.linalg.pinv(self.allocation_matrix)
        pinv.setflags(write=False)
        return pinv

    @cached_property
    def max_forces(self) -> np.ndarray:
        """Upper force limits (n,), N."""
        arr = np.array([t.max_force for t in self.thrusters])
        arr.setflags(write=False)
        return arr

    @cached_property
    def min_forces(self) -> np.ndarray:
        """Lower force limits (n,), negative, N."""
        arr = np.array([t.min_force for t in self.thrusters])
        arr.setflags(write=False)
        return arr

    @cached_property
    def time_constants(self) -> np.ndarray:
        """Lag time constants (n,), s."""
        arr = np.array([t.time_constant for t in self.thrusters])
        arr.setflags(write=False)
        return arr

    @cached_property
    def wrench_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Largest ``(positive, negative)`` magnitude of each tau component reachable alone (others zero).

        Solved as small linear programs over the thruster force box, so any layout is handled.
        """
        from scipy.optimize import linprog

        B = self.allocation_matrix
        bounds = list(zip(self.min_forces, self.max_forces, strict=True))
        pos, neg = np.zeros(3), np.zeros(3)
        for j in range(3):
            others = [k for k in range(3) if k != j]
            for sign, out in ((1.0, pos), (-1.0, neg)):
                res = linprog(-sign * B[j], A_eq=B[others], b_eq=np.zeros(2), bounds=bounds, method="highs")
                if not res.success:
                    raise ValueError(f"cannot compute the {['tau_X', 'tau_Z', 'tau_N'][j]} limit: {res.message}")
                out[j] = sign * float(B[j] @ res.x)
        pos.setflags(write=False)
        neg.setflags(write=False)
        return pos, neg

    def saturate(self, forces: np.ndarray) -> np.ndarray:
        """Clip forces (..., n) to the per-thruster limits."""
        return np.clip(forces, self.min_forces, self.max_forces)

    def allocate(self, tau: np.ndarray) -> np.ndarray:
        """Thruster forces (..., n) for a desired ``tau`` (..., 3): ``B^+ tau``, then saturated."""
        return self.saturate(np.asarray(tau, dtype=float) @ self.pseudo_inverse.T)

    def wrench(self, forces: np.ndarray) -> np.ndarray:
        """Generalised force (..., 3) produced by thruster forces (..., n)."""
        return np.asarray(forces, dtype=float) @ self.allocation_matrix.T


#: Relative margin below a force limit that still counts as "at the limit" (rounding of the allocation).
_SATURATION_TOLERANCE = 1e-9


def _matvec(sparse_rows: tuple[tuple[tuple[int, float], ...], ...], vec: Sequence[Any]) -> list[Any]:
    """``M @ vec`` for a matrix given by its non-zero entries per row (generic over the backend)."""
    out = []
    for row in sparse_rows:
        acc = 0.0
        for i, m in row:
            acc = acc + m * vec[i]
        out.append(acc)
    return out


class ThrusterModel:
    """The one actuator model: normalised action -> thruster commands -> lagged thrust -> generalised force.

    The environments (floats and arrays), the NMPC's prediction model (CasADi) and the controllers' action
    conversion all call these methods, written against :mod:`auv_env.ops`.

    * ``action_mode="wrench"``: the action is ``[tau_X, tau_Z, tau_N]`` normalised by
      :attr:`ThrusterLayout.wrench_limits` (each side's own limit); it is allocated with the pseudo-inverse
      ``B^+`` and each force limited.
    * ``action_mode="thrusters"``: one normalised command per thruster, scaled by that side's force limit.
    * The first-order lag ``T f' = f_cmd - f`` is discretised exactly for a command held over the step ``dt``:
      ``f(t + dt) = f_cmd + (f - f_cmd) a`` with ``a = exp(-dt / T)``, and the thrust acting on the vehicle is the
      mean over the step, ``f_cmd + (f - f_cmd) T / dt (1 - a)``.

    Args:
        layout: The thruster layout.
        action_mode: ``"wrench"`` or ``"thrusters"``.
        dt: Control period (s), for the lag.
        lag: Apply each thruster's lag (False: thrust follows the command at once).
    """

    def __init__(self, layout: ThrusterLayout, action_mode: str = "wrench", dt: float = 0.2, lag: bool = True) -> None:
        if action_mode not in ("wrench", "thrusters"):
            raise ValueError(f"action_mode must be 'wrench' or 'thrusters', got {action_mode!r}")
        self.layout, self.action_mode, self.dt, self.lag = layout, action_mode, float(dt), bool(lag)
        self.count = layout.count
        self.action_dim = 3 if action_mode == "wrench" else layout.count
        B_rows = [[float(v) for v in row] for row in layout.allocation_matrix]
        self.B_sparse = tuple(tuple((i, b) for i, b in enumerate(row) if b != 0.0) for row in B_rows)
        P_rows = [[float(v) for v in row] for row in layout.pseudo_inverse]
        self.P_sparse = tuple(tuple((j, p) for j, p in enumerate(row) if abs(p) > 1e-14) for row in P_rows)
        self.f_max = tuple(float(v) for v in layout.max_forces)
        self.f_min = tuple(float(v) for v in layout.min_forces)
        self.sat_min = tuple(lo * (1.0 - _SATURATION_TOLERANCE) for lo in self.f_min)
        self.sat_max = tuple(hi * (1.0 - _SATURATION_TOLERANCE) for hi in self.f_max)
        self.symmetric_thrust = all(-lo == hi for lo, hi in zip(self.f_min, self.f_max))
        self.thrust_scales = tuple((-1.0 / lo, 1.0 / hi) for lo, hi in zip(self.f_min, self.f_max))
        pos, neg = layout.wrench_limits
        self.tau_pos = tuple(float(v) for v in pos)
        self.tau_neg = tuple(float(v) for v in neg)
        self.symmetric_wrench = self.tau_pos == self.tau_neg
        self.P_scaled_sparse = tuple(tuple((j, p * self.tau_pos[j]) for j, p in row) for row in self.P_sparse)
        self.lag_factors = tuple(self.lag_factor(T) for T in layout.time_constants.tolist())

    def lag_factor(self, time_constant: float) -> tuple[float, float]:
        """``(mean, decay)`` of the exact lag over one step: the mean thrust weight and the end-of-step weight."""
        if not self.lag or time_constant <= 0.0:
            return 0.0, 0.0
        a = math.exp(-self.dt / time_constant)
        return time_constant / self.dt * (1.0 - a), a

    def commanded_forces(self, ops: Any, action: Sequence[Any], limit: bool = True) -> tuple[list[Any], Any]:
        """Thruster force commands from a normalised action, and whether any is at a limit.

        ``limit=False`` returns the unlimited allocation (the NMPC constrains it instead) and ``False``.
        """
        f_min, f_max = self.f_min, self.f_max
        if self.action_mode == "wrench":
            if self.symmetric_wrench:  # B^+ diag(tau_max) a in one product
                raw = _matvec(self.P_scaled_sparse, action)
            else:
                tau = [a * ops.where(a >= 0.0, p, n) for a, p, n in zip(action, self.tau_pos, self.tau_neg)]
                raw = _matvec(self.P_sparse, tau)
        elif self.symmetric_thrust:
            raw = [a * hi for a, hi in zip(action, f_max)]
        else:
            raw = [a * ops.where(a >= 0.0, hi, -lo) for a, lo, hi in zip(action, f_min, f_max)]
        if not limit:
            return list(raw), False
        saturated = False
        forces = []
        clip = ops.clip
        for f, lo, hi, sat_lo, sat_hi in zip(raw, f_min, f_max, self.sat_min, self.sat_max):
            saturated = saturated | (f >= sat_hi) | (f <= sat_lo)
            forces.append(clip(f, lo, hi))
        return forces, saturated

    def respond(self, ops: Any, forces: Sequence[Any], commanded: Sequence[Any],
                lag: Sequence[tuple[Any, Any]] | None = None) -> tuple[list[Any], list[Any]]:
        """``(mean thrust over the step, thrust at its end)`` of thrusters at ``forces`` commanded ``commanded``.

        ``lag``: per-thruster ``(mean, decay)`` factors (default: the layout's, :meth:`lag_factor`); they may be
        per-episode arrays (e.g. a faulty thruster's longer time constant).
        """
        if not self.lag and lag is None:
            return list(commanded), list(commanded)
        delivered, after = [], []
        for f, c, (mean, decay) in zip(forces, commanded, lag or self.lag_factors):
            gap = f - c
            delivered.append(c + gap * mean)
            after.append(c + gap * decay)
        return delivered, after

    def wrench(self, ops: Any, forces: Sequence[Any]) -> list[Any]:
        """``tau = B f``: the generalised force ``[tau_X, tau_Z, tau_N]`` of thruster forces."""
        return _matvec(self.B_sparse, forces)

    def action_from_wrench(self, tau: Any) -> np.ndarray:
        """The normalised action requesting the wrench ``tau`` (thrusters mode: allocated and limited)."""
        t = np.asarray(tau, dtype=float)
        if self.action_mode == "wrench":
            a = np.where(t >= 0, t / np.array(self.tau_pos), t / np.array(self.tau_neg))
            return np.clip(a, -1.0, 1.0)
        forces = self.layout.allocate(t)
        return np.where(forces >= 0, forces / self.layout.max_forces, -forces / self.layout.min_forces)


def layout_from_config(spec: Sequence[dict] | ThrusterLayout | None) -> ThrusterLayout:
    """A layout from ``None`` (the default), a layout, or a list of :class:`Thruster` keyword dicts."""
    if spec is None:
        return ThrusterLayout.default()
    if isinstance(spec, ThrusterLayout):
        return spec
    try:
        return ThrusterLayout(tuple(Thruster(**dict(item)) for item in spec))
    except TypeError as exc:
        raise ValueError(f"invalid thruster specification: {exc}") from None
