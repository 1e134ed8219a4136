"""Identification of the 12 hydrodynamic coefficients from a free-running trajectory log.

A consumer of the shared model (:mod:`auv_env.physics.dynamics`) and of env rollouts, hence on the ``auv_env``
side of the dependency rule (``coefficients <- auv_env <- agents``); ``python -m coefficients identify`` calls it.

Two estimators:

* **equation error** (:func:`equation_error`, the fast default for clean data): given mass, I_z, W and B, Eq. 3 is
  linear in the 12 coefficients once the accelerations are known; they come from (non-uniform) central
  differences of the logged velocities. Exact on noise-free logs, but biased by velocity noise (differentiated
  noise sits in the regressors: errors in variables) and by an unknown disturbance;
* **output error** (:func:`output_error`, for real, noisy logs): the model of Eq. 3 (the shared
  :func:`auv_env.physics.dynamics.rk4_step`, evaluated on CasADi symbols) is simulated from the logged inputs over
  short segments (multiple shooting: each segment's initial state is a free variable, so the directionally
  unstable vehicle and the unmeasured disturbance cannot make the simulation drift away over a long log), and
  the coefficients, the segment states and optionally a sway disturbance (one constant, or one per segment)
  and a constant current minimise the sensor-noise-weighted error between simulated and measured depth,
  heading and body velocities (IPOPT). Channel noise levels are re-estimated from the residuals and the fit is
  repeated; standard errors come from the Gauss-Newton Hessian ``J^T W J`` (the Fisher information).

Identifiability (:class:`Identifiability`): the Fisher information of the fit, the condition number of its
correlation-scaled form and each coefficient's relative standard error; a coefficient whose relative standard
error exceeds 10 % is reported as not determined by the log.

Log format (CSV with a header row; one row per sample; SI units; column order free)
-----------------------------------------------------------------------------------
=================================  ===================================================================
``time``                           s, strictly increasing; irregular steps are allowed
``u, v, w``                        body velocities over ground (DVL), m/s
``r``                              yaw rate (gyro), rad/s
``z``                              depth, m (down positive)
``psi``                            heading, rad (wrapped or not; unwrapped on reading)
``x, y``                           optional NED position (dead reckoning / fixes), m - not used by the fits
``tau_X, tau_Z, tau_N``            the wrench acting from this row to the next (N, N, N m), or instead
``thrust_0 ... thrust_{k-1}``      per-thruster forces (N), mapped through the thruster layout ``tau = B f``
``sway_disturbance``               optional, a known sway force (N) (synthetic logs)
``dvl_valid``                      optional flag, 0/1: 0 marks ``u, v, w`` of that row missing
=================================  ===================================================================

An empty cell (or ``nan``) is a missing sample: a missing measurement gets no weight (output error) or removes
the equations that need it (equation error); a missing input holds the previous row's input (zero-order hold).
Any other non-numeric or infinite cell is an error naming the file, the line and the column.
"""

from __future__ import annotations

import collections
import csv
import functools
import itertools
import math
import os
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np

from auv_env.env import DepthHeadingEnv
from auv_env.physics import dynamics
from auv_env.physics.thrusters import ThrusterLayout
from coefficients.schema import HYDRODYNAMIC_NAMES, CoefficientError, CoefficientSet, Uncertainty

#: Required columns besides the input (``tau_*`` or ``thrust_*``).
MEASURED = ("u", "v", "w", "r", "z", "psi")
TAU_COLUMNS = ("tau_X", "tau_Z", "tau_N")
OPTIONAL = ("x", "y", "sway_disturbance", "dvl_valid")
LOG_COLUMNS = ("time", "x", "y", "z", "psi", "u", "v", "w", "r", *TAU_COLUMNS)
#: Default sensor noise levels for the first output-error pass (re-estimated from the residuals afterwards).
DEFAULT_SIGMA = {"z": 0.1, "psi": math.radians(3.0), "u": 0.04, "v": 0.04, "w": 0.04, "r": 0.01}
MIN_SAMPLES = 10
#: Relative standard error above which a coefficient counts as not determined by the log.
MAX_RELATIVE_STD = 0.1
#: The cluster-robust sandwich's clusters per global unknown, at least (fewer leave its middle matrix noisy or
#: singular: a 60 s log has 4 clusters of 15 s for 12 coefficients).
MIN_CLUSTERS_PER_UNKNOWN = 3
#: Iterations over which output error's Gauss-Newton judges that its cost has stalled (``stall_tol``).
STALL_WINDOW = 5


class LogError(CoefficientError):
    """A malformed trajectory log; the message names the file, the line and the column."""


# -- log format ------------------------------------------------------------------------------------------------
def load_log(path: str | os.PathLike[str], layout: ThrusterLayout | None = None) -> dict[str, np.ndarray]:
    """Read a trajectory log (format in the module docstring).

    Returns columns as float arrays (missing samples NaN, ``psi`` unwrapped, inputs held over gaps) with
    ``tau_X, tau_Z, tau_N`` always present.

    Raises:
        LogError: naming the file, line and column.
    """
    path = Path(path)
    if not path.exists():
        raise LogError(f"{path}: no such file")
    if not path.is_file():
        raise LogError(f"{path}: is not a file (a directory?)")
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.reader(handle))
    except UnicodeDecodeError as exc:
        raise LogError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    if not rows:
        raise LogError(f"{path}: empty; expected a header row with {list(('time', *MEASURED))} and inputs")
    header = [h.strip() for h in rows[0]]
    thrust = sorted((h for h in header if h.startswith("thrust_")), key=lambda h: int(h[7:]) if h[7:].isdigit() else -1)
    if any(not h[7:].isdigit() for h in thrust):
        raise LogError(f"{path}: thruster columns must be named thrust_0, thrust_1, ...; got {thrust}")
    has_tau = all(c in header for c in TAU_COLUMNS)
    if not has_tau and not thrust:
        raise LogError(f"{path}: no input columns; expected {list(TAU_COLUMNS)} or thrust_0, thrust_1, ...")
    inputs = list(TAU_COLUMNS) if has_tau else thrust
    missing = [c for c in ("time", *MEASURED) if c not in header]
    if missing:
        raise LogError(f"{path}: lacks column(s) {missing}; header is {header}")
    wanted = ["time", *MEASURED, *inputs, *(c for c in OPTIONAL if c in header)]
    index = {c: header.index(c) for c in wanted}
    data = {c: np.full(len(rows) - 1, np.nan) for c in wanted}
    n = 0
    for lineno, row in enumerate(rows[1:], start=2):
        if not row or all(not cell.strip() for cell in row):
            continue
        for c in wanted:
            cell = row[index[c]].strip() if index[c] < len(row) else ""
            if cell == "" or cell.lower() == "nan":
                continue
            try:
                value = float(cell)
            except ValueError:
                raise LogError(f"{path} line {lineno} column {c!r}: expected a number, got {cell!r}") from None
            if not math.isfinite(value):
                raise LogError(f"{path} line {lineno} column {c!r}: non-finite value {cell!r}")
            data[c][n] = value
        if not math.isfinite(data["time"][n]):
            raise LogError(f"{path} line {lineno} column 'time': missing")
        if n and data["time"][n] <= data["time"][n - 1]:
            raise LogError(f"{path} line {lineno} column 'time': not increasing ({data['time'][n - 1]!r} then "
                           f"{data['time'][n]!r})")
        n += 1
    data = {c: v[:n] for c, v in data.items()}
    if n < MIN_SAMPLES:
        raise LogError(f"{path}: {n} sample(s); at least {MIN_SAMPLES} are needed")
    for c in inputs:  # zero-order hold over missing inputs
        col = data[c]
        if not math.isfinite(col[0]):
            raise LogError(f"{path} line 2 column {c!r}: the first input must be present")
        idx = np.where(np.isfinite(col), np.arange(n), 0)
        data[c] = col[np.maximum.accumulate(idx)]
    if "dvl_valid" in data:
        bad = ~(data.pop("dvl_valid") > 0.5)
        for c in ("u", "v", "w"):
            data[c][bad] = np.nan
    ok = np.isfinite(data["psi"])
    if ok.sum() >= 2:
        data["psi"][ok] = np.unwrap(data["psi"][ok])
    if not has_tau:
        layout = layout or ThrusterLayout.default()
        B = np.asarray(layout.allocation_matrix, dtype=float)
        if B.shape[1] != len(thrust):
            raise LogError(f"{path}: {len(thrust)} thrust columns but the thruster layout has {B.shape[1]} thrusters")
        tau = np.column_stack([data.pop(c) for c in thrust]) @ B.T
        for j, c in enumerate(TAU_COLUMNS):
            data[c] = tau[:, j]
    return data


def save_log(log: Mapping[str, np.ndarray], path: str | os.PathLike[str]) -> None:
    """Write a trajectory log as CSV (missing samples as empty cells). Refuses to overwrite a file."""
    path = Path(path)
    if path.exists():
        raise LogError(f"{path}: exists; refusing to overwrite it")
    keys = [k for k in (*LOG_COLUMNS, "sway_disturbance") if k in log]
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("x", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(keys)
        for row in zip(*(np.asarray(log[k], dtype=float) for k in keys)):
            writer.writerow(["" if not math.isfinite(v) else repr(float(v)) for v in row])


# -- results ----------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Identifiability:
    """How well a log determines each coefficient.

    Attributes:
        fisher: Fisher information of the 12 coefficients (the inverse of their covariance).
        condition_number: Condition number of the correlation-scaled Fisher information (1 = orthogonal).
        relative_std: Standard error over the magnitude of the estimate, by coefficient.
    """

    fisher: np.ndarray
    condition_number: float
    relative_std: dict[str, float]

    def undetermined(self, max_relative_std: float = MAX_RELATIVE_STD) -> list[str]:
        """Coefficients the log does not determine (relative standard error above the bound)."""
        return [n for n, s in self.relative_std.items() if not s <= max_relative_std]


@dataclass(frozen=True)
class Identification:
    """Result of an identification: the estimate, its covariance and how well the log determined it."""

    method: str
    values: dict[str, float]
    std: dict[str, float]
    covariance: np.ndarray
    identifiability: Identifiability
    fit: dict[str, float]            # per channel: R^2 (equation error: per equation)
    samples: int
    extra: dict[str, Any] = field(default_factory=dict)  # disturbance/current estimates, noise levels, solver

    @property
    def condition_number(self) -> float:
        """Condition number of the correlation-scaled Fisher information."""
        return self.identifiability.condition_number

    @property
    def r2(self) -> dict[str, float]:
        """Alias of :attr:`fit` (R^2 by equation or channel)."""
        return self.fit

    def identifiable(self, max_relative_std: float = MAX_RELATIVE_STD) -> dict[str, bool]:
        """Coefficients whose relative standard error is below ``max_relative_std``."""
        bad = set(self.identifiability.undetermined(max_relative_std))
        return {n: n not in bad for n in self.values}


#: Eigenvalue of the correlation-scaled information, relative to its largest, below which a direction counts as
#: not determined at all (double precision cannot invert it meaningfully).
NULL_EIGENVALUE = 1e-12


def covariance_from_information(information: np.ndarray, what: str = "identify") -> np.ndarray:
    """The inverse of an information matrix ``J^T W J``, with infinite variance where the data determine nothing.

    A plain (pseudo-)inverse would give an unexcited coefficient zero variance - "perfectly determined". Here a
    parameter with no information, or with a share above 1 % of its unit vector in the null space of the
    correlation-scaled information (eigenvalues below :data:`NULL_EIGENVALUE` of the largest), gets variance
    ``inf`` (and zero covariances); the others get the inverse of their own block.

    Raises:
        CoefficientError: the information is not finite (``what`` names the caller).
    """
    F = 0.5 * (information + information.T)
    if not np.all(np.isfinite(F)):
        raise CoefficientError(f"{what}: the information matrix of the fit is not finite (the model's prediction "
                               "overflows on this log); check the log's units and inputs")
    p = len(F)
    d = np.sqrt(np.maximum(np.diag(F), 0.0))
    live = d > 1e-150 * max(float(d.max()), 1e-300)
    if live.any():
        idx = np.flatnonzero(live)
        w, V = np.linalg.eigh(F[np.ix_(idx, idx)] / np.outer(d[idx], d[idx]))
        null = w <= NULL_EIGENVALUE * max(float(w.max()), 1e-300)
        live[idx[np.sum(V[:, null] ** 2, axis=1) > 0.01]] = False
    cov = np.zeros((p, p))
    cov[np.diag_indices(p)] = np.inf
    idx = np.flatnonzero(live)
    if len(idx):
        Fs = F[np.ix_(idx, idx)] / np.outer(d[idx], d[idx])
        cov[np.ix_(idx, idx)] = np.linalg.pinv(Fs, hermitian=True) / np.outer(d[idx], d[idx])
    return cov


def _identifiability(values: np.ndarray, cov: np.ndarray) -> Identifiability:
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    ok = np.isfinite(std)
    fisher = np.zeros_like(cov)  # no information where the variance is infinite
    if ok.any():
        fisher[np.ix_(ok, ok)] = np.linalg.pinv(cov[np.ix_(ok, ok)], hermitian=True)
    if ok.all():
        d = np.sqrt(np.maximum(np.diag(fisher), 1e-300))
        cond = float(np.linalg.cond(fisher / np.outer(d, d)))
    else:
        cond = math.inf
    rel = {n: float(s / max(abs(v), 1e-12)) for n, v, s in zip(HYDRODYNAMIC_NAMES, values, std)}
    return Identifiability(fisher, cond, rel)


def _result(method: str, beta: np.ndarray, cov: np.ndarray, fit: dict[str, float], samples: int,
            extra: dict[str, Any] | None = None) -> Identification:
    with np.errstate(invalid="ignore"):  # inf variances of undetermined coefficients stay inf
        cov = np.where(np.isfinite(cov), 0.5 * (cov + cov.T), cov)
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    return Identification(method, dict(zip(HYDRODYNAMIC_NAMES, map(float, beta))),
                          dict(zip(HYDRODYNAMIC_NAMES, map(float, std))), cov, _identifiability(beta, cov), fit,
                          samples, extra or {})


# -- equation error ---------------------------------------------------------------------------------------------
#: The rows of Eq. 3's equation error, in the order :func:`equation_error_regressors` returns them.
EQUATIONS = ("surge", "sway", "heave", "yaw")


def equation_error_regressors(velocity: Any, acceleration: Any, tau: Any, vehicle: Any,
                              sway_disturbance: Any = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 3 as ``A beta = y``, linear in the 12 coefficients ``beta`` (:data:`HYDRODYNAMIC_NAMES`), no current.

    The one statement of which coefficient multiplies which signal (mass, I_z, W and B from ``vehicle``)::

        surge: -X_udot u' + Y_vdot v r - X_u u - X_uu |u|u              = tau_X - m u' + m v r
        sway:  -Y_vdot v' - X_udot u r - Y_v v - Y_vv |v|v              = d_Y - m v' - m u r
        heave: -Z_wdot w' - Z_w w - Z_ww |w|w                           = tau_Z + (W - B) - m w'
        yaw:   -N_rdot r' + (X_udot - Y_vdot) u v - N_r r - N_rr |r|r   = tau_N - I_z r'

    The differentiation scheme is the caller's: :func:`equation_error` passes central differences at each sample,
    the adaptive NMPC's RLS (:func:`agents.mpc.equation_error_rows`) averages the rows at both ends of a step with
    the step's difference quotient (trapezoid; every entry is linear in its signal, so that is the mean of each
    term over the step).

    Args:
        velocity: ``[..., 4]`` body velocities ``u, v, w, r``.
        acceleration: ``[..., 4]`` their derivatives (broadcast against ``velocity``).
        tau: ``[..., 3]`` wrench ``tau_X, tau_Z, tau_N``.
        vehicle: Supplies ``mass``, ``I_z``, ``weight`` and ``buoyancy``.
        sway_disturbance: Known sway force ``d_Y`` (broadcast).

    Returns:
        ``A`` of shape ``[..., 4, 12]`` and ``y`` of shape ``[..., 4]``, rows in the order :data:`EQUATIONS`.
    """
    vel, acc, tau = (np.asarray(x, dtype=float) for x in (velocity, acceleration, tau))
    shape = np.broadcast_shapes(vel.shape[:-1], acc.shape[:-1], tau.shape[:-1], np.shape(sway_disturbance))
    u, v, w, r = (np.broadcast_to(vel[..., j], shape) for j in range(4))
    du, dv, dw, dr = (np.broadcast_to(acc[..., j], shape) for j in range(4))
    tx, tz, tn = (np.broadcast_to(tau[..., j], shape) for j in range(3))
    d = np.broadcast_to(np.asarray(sway_disturbance, dtype=float), shape)
    m, iz, net = vehicle.mass, vehicle.I_z, vehicle.weight - vehicle.buoyancy
    col = {name: i for i, name in enumerate(HYDRODYNAMIC_NAMES)}
    A = np.zeros((*shape, len(EQUATIONS), len(HYDRODYNAMIC_NAMES)))
    for row, entries in enumerate((
            {"X_udot": -du, "Y_vdot": v * r, "X_u": -u, "X_uu": -np.abs(u) * u},
            {"Y_vdot": -dv, "X_udot": -u * r, "Y_v": -v, "Y_vv": -np.abs(v) * v},
            {"Z_wdot": -dw, "Z_w": -w, "Z_ww": -np.abs(w) * w},
            {"N_rdot": -dr, "X_udot": u * v, "Y_vdot": -u * v, "N_r": -r, "N_rr": -np.abs(r) * r})):
        for name, value in entries.items():
            A[..., row, col[name]] = value
    y = np.stack([tx - m * du + m * v * r, d - m * dv - m * u * r, tz + net - m * dw, tn - iz * dr], axis=-1)
    return A, y


def equation_error(log: Mapping[str, np.ndarray], vehicle: CoefficientSet) -> Identification:
    """Equation-error least squares of the 12 coefficients (mass, I_z, W, B from ``vehicle``).

    The regressors are :func:`equation_error_regressors` (Eq. 3 with the known terms on the right-hand side).
    Accelerations are second-order central differences on the (possibly irregular) time grid, used only where a
    sample and both neighbours are present; the input at a sample is the mean of the inputs of the intervals
    around it. Each equation is weighted by its residual level from a first pass; the covariance uses the
    reduced chi-square.
    """
    t = np.asarray(log["time"], dtype=float)
    if len(t) < MIN_SAMPLES:
        raise CoefficientError(f"identify: the log needs at least {MIN_SAMPLES} samples, got {len(t)}")
    u, v, w, r = (np.asarray(log[k], dtype=float) for k in ("u", "v", "w", "r"))
    du, dv, dw, dr = (np.gradient(x, t) for x in (u, v, w, r))
    dist = np.asarray(log.get("sway_disturbance", np.zeros_like(t)), dtype=float)
    dist = np.where(np.isfinite(dist), dist, 0.0)

    def centred(x: np.ndarray) -> np.ndarray:  # input acting around sample k: mean of intervals k-1 and k
        out = np.asarray(x, dtype=float).copy()
        out[1:] = 0.5 * (out[1:] + out[:-1])
        return out

    tx, tz, tn, d = (centred(x) for x in (log["tau_X"], log["tau_Z"], log["tau_N"], dist))
    present = np.isfinite(u) & np.isfinite(v) & np.isfinite(w) & np.isfinite(r)
    ok = np.zeros(len(t), dtype=bool)
    ok[1:-1] = present[1:-1] & present[:-2] & present[2:]
    if ok.sum() < MIN_SAMPLES:
        raise CoefficientError(f"identify: only {int(ok.sum())} samples have both neighbours present")
    u, v, w, r, du, dv, dw, dr, tx, tz, tn, d = (x[ok] for x in (u, v, w, r, du, dv, dw, dr, tx, tz, tn, d))
    n = len(u)
    A_k, y_k = equation_error_regressors(np.column_stack([u, v, w, r]), np.column_stack([du, dv, dw, dr]),
                                         np.column_stack([tx, tz, tn]), vehicle, d)
    blocks = {name: (A_k[:, i, :], y_k[:, i]) for i, name in enumerate(EQUATIONS)}
    A = np.vstack([b[0] for b in blocks.values()])
    y = np.concatenate([b[1] for b in blocks.values()])
    scale = np.linalg.norm(A, axis=0)
    if np.any(scale == 0.0):
        missing = [nm for nm, s in zip(HYDRODYNAMIC_NAMES, scale) if s == 0.0]
        raise CoefficientError(f"identify: the trajectory does not excite {missing}")
    beta = np.linalg.lstsq(A, y, rcond=None)[0]  # pass 1: per-equation residual levels
    sigma = []
    for Ab, yb in blocks.values():
        res = yb - Ab @ beta
        level = float(np.sqrt(np.mean(yb * yb))) + 1e-12
        sigma.append(np.full(len(yb), max(float(np.sqrt(np.mean(res * res))), 1e-9 * level)))
    wgt = 1.0 / np.concatenate(sigma)
    Aw, yw = A * wgt[:, None], y * wgt
    beta = np.linalg.lstsq(Aw, yw, rcond=None)[0]
    res_w = yw - Aw @ beta
    dof = len(yw) - A.shape[1]
    cov = covariance_from_information(Aw.T @ Aw, "identify (equation error)") * float(res_w @ res_w) / dof
    r2 = {}
    for name, (Ab, yb) in blocks.items():
        res = yb - Ab @ beta
        r2[name] = 1.0 - float(res @ res) / max(float(((yb - yb.mean()) ** 2).sum()), 1e-300)
    return _result("equation-error", beta, cov, r2, n)


def identify(log: Mapping[str, np.ndarray], vehicle: CoefficientSet) -> Identification:
    """Equation-error identification (the fast default); see :func:`equation_error`."""
    return equation_error(log, vehicle)


# -- output error -----------------------------------------------------------------------------------------------
_DYN = ("z", "psi", "u", "v", "w", "r")  # the states that enter Eq. 3 or are measured (x, y never do)
_STATE_INDEX = (dynamics.IZ, dynamics.IPSI, dynamics.IU, dynamics.IV, dynamics.IW, dynamics.IR)


def _vehicle_vector(vehicle: CoefficientSet) -> np.ndarray:
    return np.array([vehicle.mass, vehicle.I_z, vehicle.weight, vehicle.buoyancy])


@functools.lru_cache(maxsize=8)
def _step_function(substeps: int, smooth_abs: float | None) -> Any:
    """CasADi Function (s6, tau3, dt, theta12, d, current3, vehicle4) -> s6: the shared rk4_step on symbols.

    ``vehicle4`` = (mass, I_z, W, B). The state's x, y do not enter the dynamics and are left out.
    """
    import casadi as ca

    s6, tau, dt = ca.SX.sym("s", 6), ca.SX.sym("tau", 3), ca.SX.sym("dt")
    theta, d, cur, veh = ca.SX.sym("theta", 12), ca.SX.sym("d"), ca.SX.sym("current", 3), ca.SX.sym("vehicle", 4)
    coeffs = SimpleNamespace(mass=veh[0], I_z=veh[1], weight=veh[2], buoyancy=veh[3],
                             **{n: theta[i] for i, n in enumerate(HYDRODYNAMIC_NAMES)})
    state = ca.vertcat(0.0, 0.0, *[s6[i] for i in range(6)])
    nxt = dynamics.rk4_step(state, tau, coeffs, dt, d, cur, smooth_abs=smooth_abs, substeps=substeps)
    return ca.Function("step", [s6, tau, dt, theta, d, cur, veh], [nxt[2:]])


@functools.lru_cache(maxsize=8)
def _step_jacobian(substeps: int, smooth_abs: float | None, jit: bool) -> Any:
    """The step and its Jacobians with respect to state, coefficients, disturbance and current.

    Compiled once per process when a C compiler exists.
    """
    import casadi as ca

    step = _step_function(substeps, smooth_abs)
    sj, tj, dj, cj, vj = (ca.SX.sym(nm, k) for nm, k in (("s", 6), ("t", 12), ("d", 1), ("c", 3), ("v", 4)))
    uj, hj = ca.SX.sym("u", 3), ca.SX.sym("h")
    nxt = step(sj, uj, hj, tj, dj, cj, vj)
    return ca.Function("oe_step_jac", [sj, uj, hj, tj, dj, cj, vj],
                       [nxt, ca.jacobian(nxt, sj), ca.jacobian(nxt, tj), ca.jacobian(nxt, dj), ca.jacobian(nxt, cj)],
                       _jit_options() if jit else {})


def _jit_options() -> dict[str, Any]:
    """CasADi's own JIT (C via gcc, -O1) when a compiler exists: the step and its Jacobian run ~20x faster."""
    import shutil

    compiler = shutil.which("gcc") or shutil.which("cc")
    if compiler is None or os.environ.get("AUV_ENV_NO_JIT"):
        return {}
    return {"jit": True, "compiler": "shell", "jit_options": {"compiler": compiler, "flags": ["-O1"], "verbose": False},
            "jit_cleanup": True}


def output_error(log: Mapping[str, np.ndarray], vehicle: CoefficientSet, start: CoefficientSet | None = None, *,
                 segment_duration: float = 3.0, disturbance: str | None = "ramp", current: bool = False,
                 sigma: Mapping[str, float] | None = None, max_substep: float = 0.05, passes: int = 2,
                 smooth_abs: float | None = 1e-3, solver: str = "gauss-newton", max_iter: int = 100,
                 stall_tol: float = 0.05, disturbance_prior: tuple[float, float] = (2.0, 5.0),
                 covariance: str = "model", cluster_duration: float = 15.0,
                 jit: bool | None = None) -> Identification:
    """Output-error identification by multiple shooting over segments (module docstring).

    Args:
        log: A trajectory log (:func:`load_log`).
        vehicle: Supplies mass, I_z, W and B (not identified).
        start: Initial coefficients (a prior set or an equation-error estimate); default ``vehicle``.
        segment_duration: Length of the shooting segments (s); each has its own free initial state.
        disturbance: ``None`` (no sway disturbance), ``"constant"`` (one constant d_Y), ``"segment"`` (one
            constant d_Y per segment) or ``"ramp"`` (d_Y linear in time within each segment: level and slope per
            segment, for a disturbance that varies on the scale of a segment) or ``"ou"`` (one value per time step,
            with the prior of a stationary Ornstein-Uhlenbeck force of ``disturbance_prior`` = (std, correlation
            time), each segment's first value from the stationary law). ``"ou"`` is for *analysis*: its standard
            errors are the Cramer-Rao bound of the coefficients when the disturbance is unknown but its statistics
            are (free levels per segment also absorb a steady turn's sway damping force; a prior does not), but its
            estimate is the joint maximum a posteriori over coefficients and disturbance path, which is biased for
            the terms that scale the disturbance's effect (20 ten-minute study logs: X_udot, Y_vdot and Y_vv 3
            standard errors off on average, X_udot by -13 %, Y_vv by -35 %; 67 % coverage); use ``"ramp"`` for the
            estimate (mean z-scores within +-0.5 on the same logs).
        current: Estimate a constant horizontal current (V_N, V_E) as well.
        sigma: Channel noise levels for the first pass (default :data:`DEFAULT_SIGMA`).
        max_substep: Largest RK4 sub-step (s) of the prediction.
        passes: Fits; after each, channel noise levels are re-estimated from the residuals.
        smooth_abs: Smoothing of |.| for the derivatives (the error it makes is at most this, in m/s or rad/s).
        solver: ``"gauss-newton"`` (default: Levenberg-Marquardt on the Gauss-Newton Hessian, solved through
            the block-arrow structure - segment unknowns eliminated by a Schur complement) or ``"ipopt"`` (the
            same problem handed to IPOPT with the exact Hessian: the reference, several times slower).
        max_iter: Iteration limit per pass.
        stall_tol: Gauss-Newton stops (status ``"cost stalled"``) when :data:`STALL_WINDOW` iterations together
            lower the cost (half the chi-square) by less than ``stall_tol`` reduced chi-square units - on a poorly
            excited log's flat valley, where the estimate moves by a fraction of a standard error per step -
            besides converging (status ``"converged"``: no decrease from a Gauss-Newton step) and the iteration
            limit (``"iteration limit"``). 0 disables it.
        disturbance_prior: ``(std in N, correlation time in s)`` of the OU sway force for ``disturbance="ou"``
            (the study's disturbance: 2 N, 5 s).
        covariance: ``"model"`` (default): ``(J'WJ)^-1`` times the reduced chi-square, right for white residuals;
            ``"sandwich"`` (Gauss-Newton): cluster-robust, ``H^-1 (sum_c s_c s_c') H^-1`` with ``s_c`` the score
            of the coefficients over a cluster of consecutive segments spanning ``cluster_duration``, right also
            when the model errors are correlated in time (an unknown disturbance that the per-segment ramp follows
            only roughly); it needs at least :data:`MIN_CLUSTERS_PER_UNKNOWN` clusters per global unknown (the
            meat's rank and noise), i.e. a long log. ``extra`` holds both standard errors where both exist.
        cluster_duration: Span (s) of the sandwich's clusters; longer than the model errors' correlation time.
        jit: Compile the step and its Jacobian to C (CasADi's JIT with gcc; ~20 s once per process, then ~6x
            faster). Default: for logs of more than 1500 samples, when a compiler exists.

    Returns:
        The estimate with its Gauss-Newton covariance (scaled by the reduced chi-square);
        ``extra`` holds ``sway_disturbance`` (per segment), ``current``, ``sigma`` (per channel) and ``passes``
        (per pass: how it stopped - ``status`` - its ``iterations`` and final ``cost``). A coefficient the log
        does not determine at all has an infinite standard error (:func:`covariance_from_information`).
    """
    import casadi as ca

    if disturbance not in (None, "constant", "segment", "ramp", "ou"):
        raise CoefficientError(f"output_error: disturbance must be None, 'constant', 'segment', 'ramp' or 'ou', got "
                               f"{disturbance!r}")
    if disturbance in ("ramp", "ou") and solver == "ipopt":
        raise CoefficientError(f"output_error: disturbance={disturbance!r} is implemented for solver='gauss-newton' "
                               "only")
    if not (len(disturbance_prior) == 2 and all(isinstance(x, (int, float)) and math.isfinite(x) and x > 0
                                                for x in disturbance_prior)):
        raise CoefficientError(f"output_error: disturbance_prior must be (std in N, correlation time in s), both > 0, "
                               f"got {disturbance_prior!r}")
    if not (isinstance(segment_duration, (int, float)) and segment_duration > 0):
        raise CoefficientError(f"output_error: segment_duration must be > 0, got {segment_duration!r}")
    if covariance not in ("sandwich", "model"):
        raise CoefficientError(f"output_error: covariance must be 'sandwich' or 'model', got {covariance!r}")
    if not (isinstance(cluster_duration, (int, float)) and cluster_duration > 0):
        raise CoefficientError(f"output_error: cluster_duration must be > 0, got {cluster_duration!r}")
    if covariance == "sandwich" and solver != "gauss-newton":
        raise CoefficientError("output_error: covariance='sandwich' is implemented for solver='gauss-newton' only")
    if not (isinstance(stall_tol, (int, float)) and stall_tol >= 0):
        raise CoefficientError(f"output_error: stall_tol must be a number >= 0, got {stall_tol!r}")
    if solver not in ("gauss-newton", "ipopt"):
        raise CoefficientError(f"output_error: solver must be 'gauss-newton' or 'ipopt', got {solver!r}")
    start = start or vehicle
    t = np.asarray(log["time"], dtype=float)
    n = len(t)
    if n < MIN_SAMPLES:
        raise CoefficientError(f"identify: the log needs at least {MIN_SAMPLES} samples, got {n}")
    meas = np.column_stack([np.asarray(log[c], dtype=float) for c in _DYN])  # (n, 6), NaN = missing
    mask = np.isfinite(meas)
    if not mask.any(axis=0).all():
        raise CoefficientError(f"identify: channel(s) {[c for c, ok in zip(_DYN, mask.any(axis=0)) if not ok]} "
                               "have no sample")
    tau = np.column_stack([np.asarray(log[c], dtype=float) for c in TAU_COLUMNS])
    known_d = np.asarray(log.get("sway_disturbance", np.zeros(n)), dtype=float)
    known_d = np.where(np.isfinite(known_d), known_d, 0.0)
    steps = np.diff(t)
    substeps = max(1, math.ceil(float(steps.max()) / max_substep - 1e-9))
    # segments of about segment_duration; a segment's end sample is the next one's start
    bounds = [0]
    while bounds[-1] < n - 1:
        k = int(np.searchsorted(t, t[bounds[-1]] + segment_duration - 1e-9))
        bounds.append(min(max(k, bounds[-1] + 1), n - 1))
    if len(bounds) > 2 and bounds[-1] - bounds[-2] < 3:  # fold a tiny tail into the previous segment
        bounds.pop(-2)
    segments = list(itertools.pairwise(bounds))
    G = len(segments)
    K = max(b - a for a, b in segments)
    # padded to K steps with dt = 0 (the state stands still) and zero weights
    U, H, Dk = np.zeros((3, K * G)), np.zeros((1, K * G)), np.zeros((1, K * G))
    sample = np.full((G, K + 1), -1)  # sample index of each simulated column, -1 = not compared
    for g, (a, b) in enumerate(segments):
        U[:, g * K:g * K + b - a] = tau[a:b].T
        H[0, g * K:g * K + b - a] = steps[a:b]
        Dk[0, g * K:g * K + b - a] = known_d[a:b]
        last = b if g == G - 1 else b - 1
        sample[g, :last - a + 1] = np.arange(a, last + 1)

    theta0 = np.array([getattr(start, nm) for nm in HYDRODYNAMIC_NAMES])
    floor = 1e-3 * max(float(np.abs(theta0).max()), 1.0)  # signed scale: p = 1 is the start, p > 0 keeps the sign
    theta_scale = np.where(np.abs(theta0) >= floor, theta0, -floor)
    s_scale = np.array([1.0, 0.1, 0.1, 0.1, 0.1, 0.1])
    n_d = {None: 0, "constant": 1, "segment": G, "ramp": 2 * G, "ou": G * K}[disturbance]  # ramp: levels, slopes
    n_global = 12 + (disturbance == "constant") + 2 * bool(current)
    n_clusters = math.ceil(G / max(1, math.ceil(cluster_duration / segment_duration - 1e-9)))
    if covariance == "sandwich" and n_clusters < MIN_CLUSTERS_PER_UNKNOWN * n_global:
        raise CoefficientError(f"output_error: covariance='sandwich' needs at least {MIN_CLUSTERS_PER_UNKNOWN} "
                               f"clusters per unknown ({MIN_CLUSTERS_PER_UNKNOWN * n_global} of "
                               f"{cluster_duration:g} s); this log gives {n_clusters}: use covariance='model' or a "
                               "longer log")
    # ou: prior residuals P_g d_g per segment (d_g the K step values): d_0 / std, then the OU innovations
    # (d_k - a d_{k-1}) / (std sqrt(1 - a^2)), a = exp(-h / T); padded steps (no effect) get d_k / std
    n_prior = G * K if disturbance == "ou" else 0
    prior = np.zeros((G, K, K)) if disturbance == "ou" else None
    if prior is not None:
        d_std, d_time = (float(x) for x in disturbance_prior)
        h_seg = np.zeros((G, K))
        for g, (a, b) in enumerate(segments):
            h_seg[g, :b - a] = steps[a:b]
        for g in range(G):
            prior[g, 0, 0] = 1.0 / d_std
            for k in range(1, K):
                if h_seg[g, k] > 0:
                    a_k = math.exp(-h_seg[g, k - 1] / d_time)
                    q = d_std * math.sqrt(1.0 - a_k * a_k)
                    prior[g, k, k], prior[g, k, k - 1] = 1.0 / q, -a_k / q
                else:
                    prior[g, k, k] = 1.0 / d_std
    ramp = np.zeros((G, K))  # ramp: d = level + slope (t - t_start) / segment_duration within a segment
    for g, (a, b) in enumerate(segments):
        ramp[g, :b - a] = (t[a:b] - t[a]) / segment_duration
    n_c = 2 if current else 0
    filled = meas.copy()
    for j in range(6):
        ok = mask[:, j]
        filled[:, j] = np.interp(t, t[ok], meas[ok, j])
    S0 = np.array([filled[a] / s_scale for a, _ in segments]).T  # (6, G), scaled
    pvec = np.ones(12)
    D = np.zeros(n_d)
    C = np.zeros(n_c)
    cols = sample.ravel()
    used = cols >= 0
    Y = np.zeros((6, G * (K + 1)))
    Mk = np.zeros((6, G * (K + 1)), dtype=bool)
    Y[:, used] = np.where(mask, meas, 0.0)[cols[used]].T
    Mk[:, used] = mask[cols[used]].T
    sig = np.array([(sigma or DEFAULT_SIGMA)[c] for c in _DYN], dtype=float)
    stats: list[dict[str, Any]] = []

    def d_per_segment(Dv: np.ndarray) -> np.ndarray:
        if not n_d:
            return np.zeros(G)
        if disturbance == "ou":
            return np.zeros(G)
        return Dv[:G] if disturbance in ("segment", "ramp") else np.full(G, Dv[0])

    def c3(Cv: np.ndarray) -> np.ndarray:
        return np.array([Cv[0], Cv[1], 0.0]) if n_c else np.zeros(3)

    if solver == "gauss-newton":
        # forward sensitivities, step by step over all segments at once: J_{k+1} = A_k J_k + B_k
        use_jit = (n > 1500) if jit is None else bool(jit)
        stepj = _step_jacobian(substeps, smooth_abs, use_jit and bool(_jit_options())).map(G)
        veh = np.tile(_vehicle_vector(vehicle)[:, None], (1, G))
        m = 6 * (K + 1)
        U3, H3, D3 = U.reshape(3, G, K), H.reshape(1, G, K), Dk.reshape(1, G, K)

        def evaluate(pv, S, Dv, Cv, want_jac=True):
            th = np.tile((pv * theta_scale)[:, None], (1, G))
            dd = d_per_segment(Dv)
            cc = np.tile(c3(Cv)[:, None], (1, G))
            x = S * s_scale[:, None]                                     # (6, G)
            Xs = np.zeros((G, K + 1, 6))
            Xs[:, 0] = x.T
            slope = Dv[G:] if disturbance == "ramp" else np.zeros(G)
            d_ou = Dv.reshape(G, K) if disturbance == "ou" else np.zeros((G, K))
            sens = [np.tile(np.diag(s_scale), (G, 1, 1)), np.zeros((G, 6, 12)), np.zeros((G, 6, 1)),
                    np.zeros((G, 6, 3)), np.zeros((G, 6, 1))]
            J = [np.zeros((G, K + 1, 6, w_)) for w_ in (6, 12, 1, 3, 1)]
            J[0][:, 0] = sens[0]
            if disturbance == "ou":  # d state / d (step value of the disturbance)
                sens_ou, J_ou = np.zeros((G, 6, K)), np.zeros((G, K + 1, 6, K))
            for k in range(K):
                out = stepj(x, U3[:, :, k], H3[:, :, k], th,
                            (dd + slope * ramp[:, k] + d_ou[:, k] + D3[0, :, k])[None, :], cc, veh)
                x = np.asarray(out[0])
                Xs[:, k + 1] = x.T
                if want_jac:
                    A = np.asarray(out[1]).reshape(6, G, 6).transpose(1, 0, 2)  # (G, 6, 6): d next / d state
                    for i, width in enumerate((6, 12, 1, 3)):
                        prop = np.einsum("gij,gjk->gik", A, sens[i])
                        if i:
                            prop = prop + np.asarray(out[i + 1]).reshape(6, G, width).transpose(1, 0, 2)
                        sens[i] = prop
                        J[i][:, k + 1] = prop
                    B_d = np.asarray(out[3]).reshape(6, G, 1).transpose(1, 0, 2)
                    sens[4] = np.einsum("gij,gjk->gik", A, sens[4]) + B_d * ramp[:, k, None, None]
                    J[4][:, k + 1] = sens[4]
                    if disturbance == "ou":
                        sens_ou = np.einsum("gij,gjk->gik", A, sens_ou)
                        sens_ou[:, :, k] += B_d[:, :, 0]
                        J_ou[:, k + 1] = sens_ou
            Wt = np.where(Mk, 1.0 / sig[:, None], 0.0).reshape(6, G, K + 1).transpose(1, 2, 0)  # (G, K+1, 6)
            Yg = Y.reshape(6, G, K + 1).transpose(1, 2, 0)
            r = ((Xs - Yg) * Wt).reshape(G, m)
            if prior is not None:  # the disturbance's prior residuals follow each segment's measurements
                r = np.concatenate([r, np.einsum("gkj,gj->gk", prior, d_ou)], axis=1)
            if not want_jac:
                return r, None
            w = Wt.reshape(G, m, 1)
            Js = J[0].reshape(G, m, 6) * w
            Jt = J[1].reshape(G, m, 12) * w * theta_scale[None, None, :]
            Jd = J[2].reshape(G, m, 1) * w
            Jc = J[3].reshape(G, m, 3)[:, :, :2] * w
            Je = J[4].reshape(G, m, 1) * w
            if prior is None:
                return r, (Js, Jt, Jd, Jc, Je, None)
            pad = [np.concatenate([X, np.zeros((G, K, X.shape[2]))], axis=1) for X in (Js, Jt, Jd, Jc, Je)]
            Jo = np.concatenate([J_ou.reshape(G, m, K) * w, prior], axis=1)
            return r, (*pad, Jo)

        def local_block(J):
            Js, _, Jd, _, Je, Jo = J
            return {"segment": np.concatenate([Js, Jd], axis=2), "ramp": np.concatenate([Js, Jd, Je], axis=2),
                    "ou": np.concatenate([Js, Jo], axis=2) if Jo is not None else None}.get(disturbance, Js)

        def global_block(J):
            _, Jt, Jd, Jc, _, _ = J
            return np.concatenate([Jt] + ([Jd] if disturbance == "constant" else []) + ([Jc] if n_c else []), axis=2)

        dof_fit = max(int(mask.sum()) + n_prior - (12 + 6 * G + n_d + n_c), 1)

        def solve(pv, S, Dv, Cv):
            lam = 1e-3
            r, J = evaluate(pv, S, Dv, Cv)
            cost = 0.5 * float(np.sum(r * r))
            history = [cost]
            for it in range(max_iter):
                loc = local_block(J)   # (G, m, nl): each segment's own unknowns
                Jg = global_block(J)   # (G, m, ng): the coefficients (and a constant disturbance, the current)
                Hll = np.einsum("gmi,gmj->gij", loc, loc)
                Hlg = np.einsum("gmi,gmj->gij", loc, Jg)
                Hgg = np.einsum("gmi,gmj->ij", Jg, Jg)
                bl = np.einsum("gmi,gm->gi", loc, r)
                bg = np.einsum("gmi,gm->i", Jg, r)
                nl = loc.shape[2]
                while True:
                    Hll_d = Hll + lam * (np.einsum("gii->gi", Hll)[:, :, None] * np.eye(nl) + 1e-12 * np.eye(nl))
                    Hgg_d = Hgg + lam * (np.diag(np.diag(Hgg)) + 1e-12 * np.eye(len(Hgg)))
                    try:  # a flat log can leave the damped system singular: then damp more, like a bad step
                        inv = np.linalg.inv(Hll_d)
                        S_c = Hgg_d - np.einsum("gij,gik,gkl->jl", Hlg, inv, Hlg)
                        rhs = bg - np.einsum("gij,gik,gk->j", Hlg, inv, bl)
                        dg = -np.linalg.solve(S_c, rhs)
                        dl = -np.einsum("gij,gj->gi", inv, bl + np.einsum("gij,j->gi", Hlg, dg))
                    except np.linalg.LinAlgError:
                        dg = dl = None
                    if dg is None or not (np.all(np.isfinite(dg)) and np.all(np.isfinite(dl))):
                        lam *= 4.0
                        if lam > 1e12:
                            return pv, S, Dv, Cv, {"status": "stalled", "iterations": it, "cost": cost}
                        continue
                    pv_n = pv + dg[:12]
                    k0 = 12
                    Dv_n, Cv_n = Dv.copy(), Cv.copy()
                    if disturbance == "constant":
                        Dv_n = Dv + dg[k0:k0 + 1]
                        k0 += 1
                    if n_c:
                        Cv_n = Cv + dg[k0:k0 + 2]
                    S_n = S + dl[:, :6].T
                    if disturbance == "segment":
                        Dv_n = Dv + dl[:, 6]
                    elif disturbance == "ramp":
                        Dv_n = Dv + np.concatenate([dl[:, 6], dl[:, 7]])
                    elif disturbance == "ou":
                        Dv_n = Dv + dl[:, 6:].ravel()
                    # a step into a region where the simulation blows up (e.g. a damping term of the wrong sign)
                    # gives a non-finite cost and is rejected like any step that does not decrease the cost
                    with np.errstate(over="ignore", invalid="ignore"):
                        r_n, _ = evaluate(pv_n, S_n, Dv_n, Cv_n, want_jac=False)
                        cost_n = 0.5 * float(np.sum(r_n * r_n))
                    if np.isfinite(cost_n) and cost_n <= cost:
                        break
                    lam *= 4.0
                    if lam > 1e12:
                        return pv, S, Dv, Cv, {"status": "stalled", "iterations": it, "cost": cost}
                decrease = (cost - cost_n) / max(cost, 1e-300)
                pv, S, Dv, Cv = pv_n, S_n, Dv_n, Cv_n
                lam = max(lam / 3.0, 1e-9)
                r, J = evaluate(pv, S, Dv, Cv)
                cost = cost_n
                history.append(cost)
                # converged: no more decrease from a Gauss-Newton step (not a tiny damped one)
                if lam < 1.0 and (decrease < 1e-10 or float(np.max(np.abs(dg[:12]))) < 1e-10):
                    return pv, S, Dv, Cv, {"status": "converged", "iterations": it + 1, "cost": cost}
                # stalled: STALL_WINDOW iterations that together lower the cost (half the chi-square, in units of
                # the reduced chi-square) by less than stall_tol: a poorly excited log's flat valley, along which
                # Levenberg-Marquardt creeps for hundreds of steps, each moving the estimate by a tiny fraction of
                # its standard error (a decrease d means a move of about sqrt(2 d) standard errors)
                unit = 2.0 * cost / dof_fit
                if len(history) > STALL_WINDOW and history[-STALL_WINDOW - 1] - cost < stall_tol * unit:
                    return pv, S, Dv, Cv, {"status": "cost stalled", "iterations": it + 1, "cost": cost}
            return pv, S, Dv, Cv, {"status": "iteration limit", "iterations": max_iter, "cost": cost}

        for _ in range(max(1, passes)):
            pvec, S0, D, C, info = solve(pvec, S0, D, C)
            stats.append(info)
            r, _ = evaluate(pvec, S0, D, C, want_jac=False)
            e = r[:, :m].reshape(G, K + 1, 6)
            mk = Mk.reshape(6, G, K + 1).transpose(1, 2, 0)
            sig = np.maximum(np.array([sig[j] * math.sqrt(float(np.mean(e[:, :, j][mk[:, :, j]] ** 2)))
                                       for j in range(6)]), 1e-6)  # floor: clean synthetic logs
        if stats[-1]["status"] == "stalled" and stats[-1]["iterations"] == 0 and len(stats) == 1:
            raise CoefficientError("output_error: Gauss-Newton made no progress from the starting set")
        r, J = evaluate(pvec, S0, D, C)
        loc, Jg = local_block(J), global_block(J)
        Hll = np.einsum("gmi,gmj->gij", loc, loc)
        Hlg = np.einsum("gmi,gmj->gij", loc, Jg)
        if not all(np.all(np.isfinite(x)) for x in (r, Hll, Hlg, Jg)):
            raise CoefficientError("output_error: the model's prediction overflows on this log; check the log's units "
                                   "and inputs")
        Hll_inv = np.linalg.pinv(Hll, hermitian=True)
        S_c = np.einsum("gmi,gmj->ij", Jg, Jg) - np.einsum("gij,gik,gkl->jl", Hlg, Hll_inv, Hlg)
        cov_g = covariance_from_information(S_c, "output_error")  # the global block of (J'J)^-1
        # cluster-robust sandwich: each segment's score of the global unknowns (its own unknowns projected out),
        # summed over clusters of consecutive segments spanning cluster_duration, so that model errors correlated
        # over a few seconds (a disturbance the ramp does not follow) count at their real weight
        J_eff = Jg - np.einsum("gmi,gij,gjk->gmk", loc, Hll_inv, Hlg)
        scores = np.einsum("gmi,gm->gi", J_eff, r)
        per = max(1, math.ceil(cluster_duration / segment_duration - 1e-9))
        sums = np.add.reduceat(scores, np.arange(0, G, per), axis=0)
        n_cl = len(sums)
        meat = sums.T @ sums * (n_cl / max(n_cl - 1, 1))
        fin = np.isfinite(np.diag(cov_g))
        cov_sandwich = np.where(np.isfinite(cov_g), 0.0, cov_g)
        cov_sandwich[np.ix_(fin, fin)] = cov_g[np.ix_(fin, fin)] @ meat[np.ix_(fin, fin)] @ cov_g[np.ix_(fin, fin)]
        n_z = 12 + 6 * G + n_d + n_c - n_prior  # a prior residual per disturbance value: those count as data
        resid = r.ravel()
        resid_obs = r[:, :m].ravel()
    else:
        step = _step_function(substeps, smooth_abs)
        veh_dm = ca.DM(_vehicle_vector(vehicle))
        s_sym, th_sym, d_sym, c_sym = ca.SX.sym("s", 6), ca.SX.sym("th", 12), ca.SX.sym("d"), ca.SX.sym("c", 3)
        u_sym, h_sym, k_sym = ca.SX.sym("u", 3, K), ca.SX.sym("h", 1, K), ca.SX.sym("kd", 1, K)
        traj, s_k = [s_sym], s_sym
        for k in range(K):
            s_k = step(s_k, u_sym[:, k], h_sym[k], th_sym, d_sym + k_sym[k], c_sym, veh_dm)
            traj.append(s_k)
        X_sym = ca.horzcat(*traj)
        seg_in = [s_sym, u_sym, h_sym, k_sym, th_sym, d_sym, c_sym]
        p = ca.MX.sym("p", 12)
        S0s = ca.MX.sym("S0", 6, G)
        Ds = ca.MX.sym("D", n_d) if n_d else None
        Cs = ca.MX.sym("C", n_c) if n_c else None
        cur = ca.vertcat(Cs, 0.0) if n_c else ca.DM.zeros(3, 1)
        d_all = (Ds.T if disturbance == "segment" else ca.repmat(Ds, 1, G)) if n_d else ca.DM.zeros(1, G)
        X = ca.Function("oe_segment", seg_in, [X_sym]).map(G)(
            S0s * ca.repmat(ca.DM(s_scale), 1, G), U, H, Dk, ca.repmat(p * theta_scale, 1, G), d_all,
            ca.repmat(cur, 1, G))
        zs = ca.vertcat(p, ca.vec(S0s), *(x for x in (Ds, Cs) if x is not None))
        data = ca.MX.sym("data", 2 * 6 * G * (K + 1))
        Yp, Wp = ca.reshape(data[:6 * G * (K + 1)], 6, G * (K + 1)), ca.reshape(data[6 * G * (K + 1):], 6, G * (K + 1))
        res = ca.vec((X - Yp) * Wp)
        res_fn = ca.Function("oe_residual", [zs, data], [res])
        jac_fn = ca.Function("oe_jacobian", [zs, data], [ca.jacobian(res, zs)])
        nlp = ca.nlpsol("oe", "ipopt", {"x": zs, "p": data, "f": 0.5 * ca.dot(res, res)},
                        {"ipopt.print_level": 0, "print_time": False, "ipopt.max_iter": max_iter, "ipopt.tol": 1e-9,
                         "ipopt.sb": "yes"})
        z0 = np.concatenate([pvec, S0.ravel(order="F"), D, C])
        for _ in range(max(1, passes)):
            pdata = np.concatenate([Y.ravel(order="F"), np.where(Mk, 1.0 / sig[:, None], 0.0).ravel(order="F")])
            sol = nlp(x0=z0, p=pdata)
            stats.append({"status": nlp.stats()["return_status"], "iterations": nlp.stats()["iter_count"]})
            z0 = np.asarray(sol["x"]).ravel()
            e = np.asarray(res_fn(z0, pdata)).reshape(-1, 6).T
            sig = np.maximum(np.array([sig[j] * math.sqrt(float(np.mean(e[j, Mk[j]] ** 2))) for j in range(6)]), 1e-6)
        if stats[-1]["status"] not in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
            raise CoefficientError(f"output_error: IPOPT did not converge ({stats[-1]['status']})")
        pdata = np.concatenate([Y.ravel(order="F"), np.where(Mk, 1.0 / sig[:, None], 0.0).ravel(order="F")])
        resid = np.asarray(res_fn(z0, pdata)).ravel()
        Jz = np.asarray(ca.DM(jac_fn(z0, pdata)).full())
        cov_z = covariance_from_information(Jz.T @ Jz, "output_error")
        glob = list(range(12)) + list(range(12 + 6 * G + (n_d if disturbance == "segment" else 0), len(z0)))
        cov_g = cov_z[np.ix_(glob, glob)]
        pvec = z0[:12]
        off = 12 + 6 * G
        D, C = z0[off:off + n_d], z0[off + n_d:]
        n_z = len(z0)
    m_obs = int(mask.sum())
    dof = max(m_obs - n_z, 1)
    scale = float(resid @ resid) / dof
    with np.errstate(invalid="ignore"):
        cov = np.where(np.isinf(cov_g[:12, :12]), np.inf, cov_g[:12, :12] * scale * np.outer(theta_scale, theta_scale))
        std_model = np.sqrt(np.diag(cov))
        std_sandwich = None
        if solver == "gauss-newton" and n_clusters >= MIN_CLUSTERS_PER_UNKNOWN * n_global:
            cov_s = np.where(np.isinf(cov_sandwich[:12, :12]), np.inf,
                             cov_sandwich[:12, :12] * np.outer(theta_scale, theta_scale))
            std_sandwich = np.sqrt(np.diag(cov_s))
            if covariance == "sandwich":
                cov = cov_s
    beta = pvec * theta_scale
    fit = {}
    Wt = np.where(Mk, 1.0 / sig[:, None], 0.0)
    if solver == "ipopt":  # weighted residuals as (6, columns), in the column order of Y
        e_all = resid.reshape(-1, 6).T
    else:
        e_all = resid_obs.reshape(G, K + 1, 6).transpose(2, 0, 1).reshape(6, -1)
    for j, c in enumerate(_DYN):
        ok = Mk[j]
        y_c = Y[j, ok]
        err = e_all[j, ok] / Wt[j, ok]
        fit[c] = 1.0 - float(np.sum(err ** 2)) / max(float(np.sum((y_c - y_c.mean()) ** 2)), 1e-300)
    extra: dict[str, Any] = {"sigma": dict(zip(_DYN, sig.tolist())), "segments": G, "substeps": substeps,
                             "covariance": covariance, "std_model": dict(zip(HYDRODYNAMIC_NAMES, std_model.tolist())),
                             **({"std_sandwich": dict(zip(HYDRODYNAMIC_NAMES, std_sandwich.tolist()))}
                                if std_sandwich is not None else {}),
                             "solver": solver, "passes": stats}
    if n_d:
        extra["sway_disturbance"] = np.asarray(D).tolist()
    if n_c:
        extra["current"] = np.asarray(C).tolist()
    return _result("output-error", beta, cov, fit, m_obs, extra)


def identified_set(result: Identification, vehicle: CoefficientSet, name: str, source: str) -> CoefficientSet:
    """A validated set with the identified coefficients, the vehicle's other data and the covariance."""
    notes = {n: f"identified ({result.method}) from a trajectory, relative std "
                f"{result.identifiability.relative_std[n]:.2%}" for n in HYDRODYNAMIC_NAMES}
    base = {k: v for k, v in vehicle.values().items() if k not in HYDRODYNAMIC_NAMES}
    # a coefficient the log does not determine at all (infinite variance) keeps its value but gets no covariance
    known = [i for i, n in enumerate(HYDRODYNAMIC_NAMES) if math.isfinite(result.std[n])]
    for i, n in enumerate(HYDRODYNAMIC_NAMES):
        if i not in known:
            notes[n] = f"not determined by the trajectory ({result.method}): the starting value, no covariance"
    block = result.covariance[np.ix_(known, known)]
    cov = tuple(map(tuple, 0.5 * (block + block.T)))
    try:
        return CoefficientSet(name=name, source=source, **base, **result.values, notes=notes,
                              uncertainty=Uncertainty(tuple(HYDRODYNAMIC_NAMES[i] for i in known), cov)
                              if known else None)
    except CoefficientError as exc:
        undetermined = result.identifiability.undetermined()
        why = (f"; the log does not determine {undetermined} (relative std > {MAX_RELATIVE_STD:.0%}): excite those "
               "motions more" if undetermined else "")
        raise CoefficientError(f"identify: the identified coefficients are not a valid set: {exc}{why}") from None


# -- experiment design and synthetic logs -----------------------------------------------------------------------
def exciting_rollout(coefficients: Any = "hong2022", duration: float = 240.0, dt: float = 0.02, seed: int = 0,
                     perturbation: float | None = None, disturbance: Any = None, substeps: int = 1,
                     heave_amplitude: float = 0.5, yaw_amplitude: float = 0.9,
                     heave_gain: float = 1.0, design: str = "multisine") -> dict[str, np.ndarray]:
    """A free-running trajectory with multi-sine (or random-step) surge, heave and yaw input, logged from the env.

    Uses ``DepthHeading-v3`` with no current and no thruster lag (so the logged ``tau`` is what acted), a
    depth-keeping term (scaled by ``heave_gain``) in the heave input, and random-phase multi-sines of
    0.02-0.5 Hz with amplitudes ``heave_amplitude`` and ``yaw_amplitude`` (normalised actions). The logged
    ``sway_disturbance`` is the truth (drop it to pretend it is unknown). For noisy logs excite harder
    (``heave_amplitude=1.0, heave_gain=0.5``): the quadratic heave damping needs large heave speeds.
    ``design="steps"`` replaces the multi-sines by random levels held 1.5-6 s (:func:`_random_steps`; no yaw-rate
    feedback): twice the heave speed and 1.7x the yaw rate, which over 10-minute noisy logs halves Z_ww's
    standard error (11 -> 4 %) and Z_w's (4 -> 3 %).
    """
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise CoefficientError(f"duration must be a positive number of seconds, got {duration!r}")
    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and 0 < dt <= duration):
        raise CoefficientError(f"dt must be > 0 s and <= the duration, got {dt!r}")
    steps = round(duration / dt)
    env = DepthHeadingEnv(coefficients=coefficients, disturbance=disturbance, current=None, thruster_lag=False, dt=dt,
                          time_limit=steps + 1, perturbation=perturbation, depth_range=(20.0, 20.0),
                          substeps=substeps)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    if design not in DESIGNS:
        raise CoefficientError(f"design must be one of {list(DESIGNS)}, got {design!r}")
    freqs = np.geomspace(0.02, 0.5, 8)
    phases = rng.uniform(0, 2 * math.pi, (3, len(freqs)))
    times = np.arange(steps) * dt
    sines = np.stack([np.sin(2 * math.pi * freqs[None, :] * times[:, None] + phases[j]).sum(axis=1) / len(freqs)
                      for j in range(3)])
    if design == "steps":
        sines = _random_steps(rng, times, steps)
    rows = []
    for k in range(steps):
        state = env.state
        if design == "steps":  # the levels themselves; no yaw-rate feedback: tight turns at every speed
            surge = sines[0, k]
            yaw = float(np.clip(yaw_amplitude * sines[2, k], -1, 1))
        else:
            surge = 0.55 + 0.45 * np.tanh(2.0 * sines[0, k])
            yaw = np.clip(yaw_amplitude * sines[2, k] - 0.3 * state[7], -1, 1)
        heave = np.clip(heave_gain * (0.08 * (20.0 - state[2]) - 0.5 * state[6]) + heave_amplitude * sines[1, k],
                        -1, 1)
        _, _, terminated, truncated, _ = env.step(np.array([surge, heave, yaw]))
        rows.append(np.concatenate([[times[k]], state, env.tau, [env.sway_disturbance_value]]))
        if terminated or truncated:
            break
    data = np.array(rows)
    return {name: data[:, j] for j, name in enumerate((*LOG_COLUMNS, "sway_disturbance"))}


#: Manoeuvre designs of :func:`exciting_rollout`.
DESIGNS = ("multisine", "steps")


def _random_steps(rng: np.random.Generator, times: np.ndarray, steps: int) -> np.ndarray:
    """Piecewise-constant random levels (surge in [0.2, 1], heave in [-1, 1], yaw +-[0.4, 1]), each held 1.5-6 s.

    Sway is unactuated; it is excited by turning at speed (``u r``): steps of the yaw command at random surge
    levels give sway transients at every speed (Y_v) and tight turns at high speed large sideslip (Y_vv); heave
    steps give large heave speeds (Z_ww).
    """
    out = np.zeros((3, steps))
    for j, (lo, hi, signed) in enumerate(((0.2, 1.0, False), (-1.0, 1.0, False), (0.4, 1.0, True))):
        k, sign = 0, 1.0
        while k < steps:
            hold = int(np.searchsorted(times, times[k] + rng.uniform(1.5, 6.0)))
            level = rng.uniform(lo, hi)
            if signed:
                sign = -sign if rng.random() < 0.7 else sign
                level *= sign
            out[j, k:max(hold, k + 1)] = level
            k = max(hold, k + 1)
    return out


def add_navigation_noise(log: Mapping[str, np.ndarray], rng: np.random.Generator,
                         sigma: Mapping[str, float] | None = None) -> dict[str, np.ndarray]:
    """A copy of ``log`` with white Gaussian sensor noise, without the true disturbance.

    Default levels :data:`DEFAULT_SIGMA`: DVL 0.04 m/s, depth 0.1 m, heading 3 deg, gyro 0.01 rad/s.
    """
    sigma = dict(DEFAULT_SIGMA if sigma is None else sigma)
    out = {k: np.array(v, dtype=float) for k, v in log.items() if k != "sway_disturbance"}
    for c in _DYN:
        out[c] = out[c] + sigma[c] * rng.standard_normal(len(out[c]))
    return out


def coverage(estimates: Sequence[Identification], truths: Sequence[CoefficientSet], z: float = 1.959964) -> dict:
    """Share of coefficients whose ``z``-sigma interval covers the truth, overall and by coefficient."""
    hits = np.array([[abs(e.values[n] - getattr(c, n)) <= z * e.std[n] for n in HYDRODYNAMIC_NAMES]
                     for e, c in zip(estimates, truths)])
    return {"overall": float(hits.mean()), "by_coefficient": dict(zip(HYDRODYNAMIC_NAMES, hits.mean(axis=0).tolist()))}


# -- calibration study ------------------------------------------------------------------------------------------
#: The study's noisy-log design: a 10-minute log at 5 Hz, OU sway disturbance (2 N, 5 s), hard excitation.
STUDY_DISTURBANCE = {"kind": "ou", "std": 2.0, "correlation_time": 5.0}
STUDY_EXCITATION = {"heave_amplitude": 1.0, "heave_gain": 0.5, "yaw_amplitude": 1.0}


def random_vehicle(seed: int, spread: float = 0.3, base: str = "hong2022") -> CoefficientSet:
    """A held-out vehicle: every hydrodynamic coefficient of ``base`` scaled by U(1 - spread, 1 + spread)."""
    import coefficients

    rng = np.random.default_rng(seed)
    c = coefficients.load(base)
    return c.with_values(name=f"random{seed}", **{n: getattr(c, n) * rng.uniform(1 - spread, 1 + spread)
                                                  for n in HYDRODYNAMIC_NAMES})


def study_draw(seed: int, duration: float = 600.0, dt: float = 0.2, design: str = "steps",
               known_disturbance: bool = False) -> dict[str, Any]:
    """One draw of the calibration study: a random vehicle, a noisy log, output and equation error on it.

    ``known_disturbance`` adds two analysis-only fits: ``"output-error, disturbance known"``, given the true sway
    force (an oracle), whose standard errors are the Cramer-Rao bound of a log whose disturbance were measured,
    and ``"output-error, OU prior"`` (``disturbance="ou"`` with the true statistics, started at the truth), whose
    standard errors are the bound when only the disturbance's statistics are known: what the unknown
    disturbance costs, whatever model of it a fit uses.
    """
    import coefficients

    truth = random_vehicle(10_000 + seed)
    log = exciting_rollout(truth, duration=duration, dt=dt, seed=seed, disturbance=STUDY_DISTURBANCE, substeps=4,
                           design=design, **STUDY_EXCITATION)
    noisy = add_navigation_noise(log, np.random.default_rng(20_000 + seed))
    fits = [("output-error", output_error(noisy, truth, start=coefficients.load("hong2022"))),
            ("equation-error", equation_error(noisy, truth))]
    if known_disturbance:
        oracle = dict(noisy, sway_disturbance=log["sway_disturbance"])
        fits.append(("output-error, disturbance known",
                     output_error(oracle, truth, start=coefficients.load("hong2022"), disturbance=None)))
        prior = (STUDY_DISTURBANCE["std"], STUDY_DISTURBANCE["correlation_time"])
        fits.append(("output-error, OU prior", output_error(noisy, truth, start=truth, disturbance="ou",
                                                            segment_duration=6.0, disturbance_prior=prior)))
    out: dict[str, Any] = {"seed": seed, "design": design,
                           "truth": {n: getattr(truth, n) for n in HYDRODYNAMIC_NAMES},
                           "status": [p["status"] for p in fits[0][1].extra["passes"]],
                           "covariance": fits[0][1].extra["covariance"]}
    for label, res in fits:
        out[label] = {n: {"value": res.values[n], "std": res.std[n],
                          "rel_error": res.values[n] / getattr(truth, n) - 1.0,
                          "z": (res.values[n] - getattr(truth, n)) / max(res.std[n], 1e-300),
                          **{f"z_{kind}": (res.values[n] - getattr(truth, n)) / max(res.extra[f"std_{kind}"][n], 1e-300)
                             for kind in ("model", "sandwich") if f"std_{kind}" in res.extra}}
                      for n in HYDRODYNAMIC_NAMES}
    return out


def _study_main(argv: Sequence[str] | None = None) -> int:
    import argparse
    import json

    parser = argparse.ArgumentParser(prog="python -m auv_env.identification",
                                     description="calibration study of output- vs equation-error identification")
    parser.add_argument("--draws", type=int, default=20)
    parser.add_argument("--duration", type=float, default=600.0)
    parser.add_argument("--design", choices=DESIGNS, default="steps", help="the manoeuvre (exciting_rollout)")
    parser.add_argument("--known-disturbance", action="store_true",
                        help="also fit with the true disturbance given (an oracle): the information it costs")
    parser.add_argument("--json", help="write the per-draw results here (new file)")
    args = parser.parse_args(argv)
    if args.draws < 1 or not args.duration > 0:
        print("error: --draws must be >= 1 and --duration > 0", file=sys.stderr)
        return 2
    if args.json and Path(args.json).exists():
        print(f"error: --json: {args.json} exists; refusing to overwrite it", file=sys.stderr)
        return 2
    draws = [study_draw(i, args.duration, design=args.design, known_disturbance=args.known_disturbance)
             for i in range(args.draws)]
    print(f"{args.draws} draws, {args.duration:g} s logs ({args.design} manoeuvre), DVL 0.04 m/s, depth 0.1 m, "
          "heading 3 deg, gyro 0.01 rad/s, OU sway disturbance 2 N / 5 s")
    known = "output-error, disturbance known"
    print(f"{'coefficient':12s} {'OE max|err|':>11s} {'OE RMS err':>10s} {'OE cover95':>10s} {'OE zRMS':>8s} "
          f"{'OE med std':>10s}" + (f" {'known-d std':>11s} {'OU-prior std':>11s}" if args.known_disturbance else "") +
          f"   {'EE mean err':>11s} {'EE cover95':>10s}")
    hits = []
    for n in HYDRODYNAMIC_NAMES:
        e = np.array([d["output-error"][n]["rel_error"] for d in draws])
        z = np.array([d["output-error"][n]["z"] for d in draws])
        rel_std = np.array([d["output-error"][n]["std"] / abs(d["truth"][n]) for d in draws])
        ee = np.array([d["equation-error"][n]["rel_error"] for d in draws])
        zee = np.array([d["equation-error"][n]["z"] for d in draws])
        hits.append(np.abs(z) <= 1.959964)
        line = (f"{n:12s} {np.abs(e).max():11.2%} {np.sqrt(np.mean(e * e)):10.2%} {np.mean(np.abs(z) <= 1.96):10.0%} "
                f"{np.sqrt(np.mean(z * z)):8.2f} {np.median(rel_std):10.2%}")
        if args.known_disturbance:
            line += "".join(f" {np.median([d[k][n]['std'] / abs(d['truth'][n]) for d in draws]):11.2%}"
                            for k in (known, "output-error, OU prior"))
        print(line + f"   {np.mean(ee):+11.1%} {np.mean(np.abs(zee) <= 1.96):10.0%}")
    h = np.array(hits)
    within = np.mean([[abs(d["output-error"][n]["rel_error"]) <= 0.05 for n in HYDRODYNAMIC_NAMES] for d in draws])
    zs = np.array([[d["output-error"][n].get("z_sandwich", np.nan) for n in HYDRODYNAMIC_NAMES] for d in draws])
    by = np.mean(np.abs(zs) <= 1.959964, axis=0)
    print(f"output error: 95 % intervals cover the truth for {h.mean():.1%} of coefficient-draws "
          f"({draws[0]['covariance']} covariance; the cluster-robust sandwich: {np.mean(np.abs(zs) <= 1.959964):.1%}, "
          f"lowest {HYDRODYNAMIC_NAMES[int(np.argmin(by))]} {by.min():.0%}); "
          f"{within:.1%} of coefficient-draws within 5 %; passes stopped: "
          + ", ".join(f"{k} {v}" for k, v in sorted(collections.Counter(x for d in draws
                                                                        for x in d["status"]).items())))
    if args.json:
        Path(args.json).write_text(json.dumps(draws, indent=1), encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(_study_main())
