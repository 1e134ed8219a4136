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

import csv
import itertools
import math
import os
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


def _identifiability(values: np.ndarray, cov: np.ndarray) -> Identifiability:
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    try:
        fisher = np.linalg.inv(cov)
    except np.linalg.LinAlgError:
        fisher = np.linalg.pinv(cov)
    d = np.sqrt(np.maximum(np.diag(fisher), 1e-300))
    cond = float(np.linalg.cond(fisher / np.outer(d, d)))
    rel = {n: float(s / max(abs(v), 1e-12)) for n, v, s in zip(HYDRODYNAMIC_NAMES, values, std)}
    return Identifiability(fisher, cond, rel)


def _result(method: str, beta: np.ndarray, cov: np.ndarray, fit: dict[str, float], samples: int,
            extra: dict[str, Any] | None = None) -> Identification:
    cov = 0.5 * (cov + cov.T)
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    return Identification(method, dict(zip(HYDRODYNAMIC_NAMES, map(float, beta))),
                          dict(zip(HYDRODYNAMIC_NAMES, map(float, std))), cov, _identifiability(beta, cov), fit,
                          samples, extra or {})


# -- equation error ---------------------------------------------------------------------------------------------
def equation_error(log: Mapping[str, np.ndarray], vehicle: CoefficientSet) -> Identification:
    """Equation-error least squares of the 12 coefficients (mass, I_z, W, B from ``vehicle``).

    Eq. 3 with the known terms on the right-hand side (no current)::

        surge: -X_udot u' + Y_vdot v r - X_u u - X_uu |u|u              = tau_X - m u' + m v r
        sway:  -Y_vdot v' - X_udot u r - Y_v v - Y_vv |v|v              = d_Y - m v' - m u r
        heave: -Z_wdot w' - Z_w w - Z_ww |w|w                           = tau_Z + (W - B) - m w'
        yaw:   -N_rdot r' + (X_udot - Y_vdot) u v - N_r r - N_rr |r|r   = tau_N - I_z r'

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
    m, iz, net = vehicle.mass, vehicle.I_z, vehicle.weight - vehicle.buoyancy
    n = len(u)
    col = {name: i for i, name in enumerate(HYDRODYNAMIC_NAMES)}

    def block(entries: dict[str, np.ndarray]) -> np.ndarray:
        A = np.zeros((n, len(HYDRODYNAMIC_NAMES)))
        for name, values in entries.items():
            A[:, col[name]] = values
        return A

    blocks = {
        "surge": (block({"X_udot": -du, "Y_vdot": v * r, "X_u": -u, "X_uu": -np.abs(u) * u}), tx - m * du + m * v * r),
        "sway": (block({"Y_vdot": -dv, "X_udot": -u * r, "Y_v": -v, "Y_vv": -np.abs(v) * v}), d - m * dv - m * u * r),
        "heave": (block({"Z_wdot": -dw, "Z_w": -w, "Z_ww": -np.abs(w) * w}), tz + net - m * dw),
        "yaw": (block({"N_rdot": -dr, "X_udot": u * v, "Y_vdot": -u * v, "N_r": -r, "N_rr": -np.abs(r) * r}),
                tn - iz * dr),
    }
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
    cov = np.linalg.pinv(Aw.T @ Aw) * float(res_w @ res_w) / dof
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


def _step_function(vehicle: CoefficientSet, substeps: int, smooth_abs: float | None) -> Any:
    """CasADi Function (s6, tau3, dt, theta12, d, current3) -> s6: the shared rk4_step on symbols."""
    import casadi as ca

    s6, tau, dt = ca.SX.sym("s", 6), ca.SX.sym("tau", 3), ca.SX.sym("dt")
    theta, d, cur = ca.SX.sym("theta", 12), ca.SX.sym("d"), ca.SX.sym("current", 3)
    coeffs = SimpleNamespace(mass=vehicle.mass, I_z=vehicle.I_z, weight=vehicle.weight, buoyancy=vehicle.buoyancy,
                             **{n: theta[i] for i, n in enumerate(HYDRODYNAMIC_NAMES)})
    state = ca.vertcat(0.0, 0.0, *[s6[i] for i in range(6)])  # x, y do not enter the dynamics
    nxt = dynamics.rk4_step(state, tau, coeffs, dt, d, cur, smooth_abs=smooth_abs, substeps=substeps)
    return ca.Function("step", [s6, tau, dt, theta, d, cur], [nxt[2:]])


def output_error(log: Mapping[str, np.ndarray], vehicle: CoefficientSet, start: CoefficientSet | None = None, *,
                 segment_duration: float = 5.0, disturbance: str | None = "segment", current: bool = False,
                 sigma: Mapping[str, float] | None = None, max_substep: float = 0.05, passes: int = 2,
                 smooth_abs: float | None = 1e-3, max_iter: int = 200) -> Identification:
    """Output-error identification by multiple shooting over segments (module docstring).

    Args:
        log: A trajectory log (:func:`load_log`).
        vehicle: Supplies mass, I_z, W and B (not identified).
        start: Initial coefficients (a prior set or an equation-error estimate); default ``vehicle``.
        segment_duration: Length of the shooting segments (s); each has its own free initial state.
        disturbance: ``None`` (no sway disturbance), ``"constant"`` (one constant d_Y) or ``"segment"`` (one
            constant d_Y per segment: a slowly varying disturbance).
        current: Estimate a constant horizontal current (V_N, V_E) as well.
        sigma: Channel noise levels for the first pass (default :data:`DEFAULT_SIGMA`).
        max_substep: Largest RK4 sub-step (s) of the prediction.
        passes: Fits; after each, channel noise levels are re-estimated from the residuals.
        smooth_abs: Smoothing of |.| for the derivatives (the error it makes is at most this, in m/s or rad/s).
        max_iter: IPOPT iteration limit per pass.

    Returns:
        The estimate with its Gauss-Newton covariance (scaled by the reduced chi-square);
        ``extra`` holds ``sway_disturbance`` (per segment), ``current``, ``sigma`` (per channel) and solver stats.
    """
    import casadi as ca

    if disturbance not in (None, "constant", "segment"):
        raise CoefficientError(f"output_error: disturbance must be None, 'constant' or 'segment', got {disturbance!r}")
    if not segment_duration > 0:
        raise CoefficientError(f"output_error: segment_duration must be > 0, got {segment_duration!r}")
    start = start or vehicle
    t = np.asarray(log["time"], dtype=float)
    n = len(t)
    if n < MIN_SAMPLES:
        raise CoefficientError(f"identify: the log needs at least {MIN_SAMPLES} samples, got {n}")
    meas = np.column_stack([np.asarray(log[c], dtype=float) for c in _DYN])  # (n, 6), NaN = missing
    mask = np.isfinite(meas)
    tau = np.column_stack([np.asarray(log[c], dtype=float) for c in TAU_COLUMNS])
    known_d = np.asarray(log.get("sway_disturbance", np.zeros(n)), dtype=float)
    known_d = np.where(np.isfinite(known_d), known_d, 0.0)
    steps = np.diff(t)
    substeps = max(1, math.ceil(float(steps.max()) / max_substep - 1e-9))
    # segments: runs of samples of about segment_duration; each simulated from its first sample
    bounds = [0]
    while bounds[-1] < n - 1:
        k = int(np.searchsorted(t, t[bounds[-1]] + segment_duration - 1e-9))
        bounds.append(min(max(k, bounds[-1] + 1), n - 1))
    if len(bounds) > 2 and bounds[-1] - bounds[-2] < 3:  # fold a tiny tail into the previous segment
        bounds.pop(-2)
    segments = list(itertools.pairwise(bounds))
    G = len(segments)
    step = _step_function(vehicle, substeps, smooth_abs)

    theta0 = np.array([getattr(start, nm) for nm in HYDRODYNAMIC_NAMES])
    floor = 1e-3 * max(float(np.abs(theta0).max()), 1.0)  # signed scale: p = 1 is the start, p > 0 keeps the sign
    theta_scale = np.where(np.abs(theta0) >= floor, theta0, -floor)
    s_scale = np.array([1.0, 0.1, 0.1, 0.1, 0.1, 0.1])
    n_d = {None: 0, "constant": 1, "segment": G}[disturbance]
    n_c = 2 if current else 0
    p = ca.MX.sym("p", 12)                        # theta / theta_scale
    S0 = ca.MX.sym("S0", 6, G)                    # segment initial states / s_scale
    D = ca.MX.sym("D", n_d) if n_d else None      # sway disturbance (N)
    C = ca.MX.sym("C", n_c) if n_c else None      # current (m/s)
    theta = p * theta_scale
    cur = ca.vertcat(C, 0.0) if n_c else ca.DM.zeros(3, 1)
    # segments padded to a common length K with dt = 0 steps (the state stands still) and zero weights
    K = max(b - a for a, b in segments)
    U = np.zeros((3, K * G))
    H = np.zeros((1, K * G))
    Dk = np.zeros((1, K * G))
    cols = np.zeros(((K + 1) * G), dtype=int)  # sample index of each simulated column
    used = np.zeros(((K + 1) * G), dtype=bool)
    for g, (a, b) in enumerate(segments):
        U[:, g * K:g * K + b - a] = tau[a:b].T
        H[0, g * K:g * K + b - a] = steps[a:b]
        Dk[0, g * K:g * K + b - a] = known_d[a:b]
        last = b if g == G - 1 else b - 1  # a segment's end sample is the next one's start
        cols[g * (K + 1):g * (K + 1) + last - a + 1] = np.arange(a, last + 1)
        used[g * (K + 1):g * (K + 1) + last - a + 1] = True
    s_sym, th_sym, d_sym, c_sym = ca.SX.sym("s", 6), ca.SX.sym("th", 12), ca.SX.sym("d"), ca.SX.sym("c", 3)
    u_sym, h_sym, k_sym = ca.SX.sym("u", 3, K), ca.SX.sym("h", 1, K), ca.SX.sym("kd", 1, K)
    traj, s_k = [s_sym], s_sym
    for k in range(K):
        s_k = step(s_k, u_sym[:, k], h_sym[k], th_sym, d_sym + k_sym[k], c_sym)
        traj.append(s_k)
    seg = ca.Function("oe_segment", [s_sym, u_sym, h_sym, k_sym, th_sym, d_sym, c_sym], [ca.horzcat(*traj)])
    seg_all = seg.map(G)
    d_all = (D.T if disturbance == "segment" else ca.repmat(D, 1, G)) if n_d else ca.DM.zeros(1, G)
    X = seg_all(S0 * ca.repmat(ca.DM(s_scale), 1, G), U, H, Dk, ca.repmat(theta, 1, G), d_all, ca.repmat(cur, 1, G))
    sim_idx = np.flatnonzero(used)
    sim = X[:, sim_idx.tolist()]  # (6, n): the simulated state at every sample
    assert np.array_equal(cols[sim_idx], np.arange(n))
    z = ca.vertcat(p, ca.vec(S0), *(x for x in (D, C) if x is not None))
    data = ca.MX.sym("data", 12 * n)  # measurements Y (6, n), then weights W (6, n): 1/sigma, 0 where missing
    Y, W = ca.reshape(data[:6 * n], 6, n), ca.reshape(data[6 * n:], 6, n)
    res = ca.vec((sim - Y) * W)
    res_fn = ca.Function("oe_residual", [z, data], [res])
    jac_fn = ca.Function("oe_jacobian", [z, data], [ca.jacobian(res, z)])
    nlp = {"x": z, "p": data, "f": 0.5 * ca.dot(res, res)}
    solver = ca.nlpsol("oe", "ipopt", nlp, {"ipopt.print_level": 0, "print_time": False, "ipopt.max_iter": max_iter,
                                            "ipopt.tol": 1e-10, "ipopt.sb": "yes"})
    # starting point: coefficients from `start`; segment states from the measurements (gaps interpolated)
    filled = meas.copy()
    for j in range(6):
        ok = mask[:, j]
        filled[:, j] = np.interp(t, t[ok], meas[ok, j]) if ok.any() else 0.0
    s0 = np.array([filled[a] / s_scale for a, _ in segments]).T
    z0 = np.concatenate([np.ones(12), s0.ravel(order="F"), np.zeros(n_d + n_c)])
    Ymat = np.where(mask, meas, 0.0).T
    sig = np.array([(sigma or DEFAULT_SIGMA)[c] for c in _DYN], dtype=float)
    stats: list[dict[str, Any]] = []
    for _ in range(max(1, passes)):
        Wmat = np.where(mask, 1.0 / sig, 0.0).T
        pdata = np.concatenate([Ymat.ravel(order="F"), Wmat.ravel(order="F")])
        sol = solver(x0=z0, p=pdata)
        stats.append({"status": solver.stats()["return_status"], "iterations": solver.stats()["iter_count"]})
        z0 = np.asarray(sol["x"]).ravel()
        e = np.asarray(res_fn(z0, pdata)).reshape(n, 6).T  # weighted residuals (6, n)
        sig = np.array([sig[j] * math.sqrt(float(np.mean(e[j, mask[:, j]] ** 2))) if mask[:, j].any() else sig[j]
                        for j in range(6)])
        sig = np.maximum(sig, 1e-9)
    if not stats[-1]["status"].startswith("Solve_Succeeded"):
        raise CoefficientError(f"output_error: IPOPT did not converge ({stats[-1]['status']})")
    Wmat = np.where(mask, 1.0 / sig, 0.0).T
    pdata = np.concatenate([Ymat.ravel(order="F"), Wmat.ravel(order="F")])
    e = np.asarray(res_fn(z0, pdata)).ravel()
    J = np.asarray(ca.DM(jac_fn(z0, pdata)).full())
    m_obs = int(mask.sum())
    dof = max(m_obs - len(z0), 1)
    cov_z = np.linalg.pinv(J.T @ J) * float(e @ e) / dof
    cov = cov_z[:12, :12] * np.outer(theta_scale, theta_scale)
    beta = z0[:12] * theta_scale
    fit = {}
    e6 = (e.reshape(n, 6).T) * sig[:, None]
    for j, c in enumerate(_DYN):
        ok = mask[:, j]
        y_c = meas[ok, j]
        fit[c] = 1.0 - float(np.sum(e6[j, ok] ** 2)) / max(float(np.sum((y_c - y_c.mean()) ** 2)), 1e-300)
    extra: dict[str, Any] = {"sigma": dict(zip(_DYN, sig.tolist())), "segments": G, "substeps": substeps,
                             "solver": stats}
    off = 12 + 6 * G
    if n_d:
        extra["sway_disturbance"] = z0[off:off + n_d].tolist()
        extra["sway_disturbance_std"] = np.sqrt(np.maximum(np.diag(cov_z)[off:off + n_d], 0.0)).tolist()
    if n_c:
        extra["current"] = z0[off + n_d:off + n_d + 2].tolist()
    return _result("output-error", beta, cov, fit, m_obs, extra)


def identified_set(result: Identification, vehicle: CoefficientSet, name: str, source: str) -> CoefficientSet:
    """A validated set with the identified coefficients, the vehicle's other data and the covariance."""
    notes = {n: f"identified ({result.method}) from a trajectory, relative std "
                f"{result.identifiability.relative_std[n]:.2%}" for n in HYDRODYNAMIC_NAMES}
    base = {k: v for k, v in vehicle.values().items() if k not in HYDRODYNAMIC_NAMES}
    cov = tuple(map(tuple, 0.5 * (result.covariance + result.covariance.T)))
    try:
        return CoefficientSet(name=name, source=source, **base, **result.values, notes=notes,
                              uncertainty=Uncertainty(HYDRODYNAMIC_NAMES, cov))
    except CoefficientError as exc:
        raise CoefficientError(f"identify: the identified coefficients are not a valid set: {exc}") from None


# -- experiment design and synthetic logs -----------------------------------------------------------------------
def exciting_rollout(coefficients: Any = "hong2022", duration: float = 240.0, dt: float = 0.02, seed: int = 0,
                     perturbation: float | None = None, disturbance: Any = None,
                     substeps: int = 1) -> dict[str, np.ndarray]:
    """A free-running trajectory with multi-sine surge, heave and yaw excitation, logged from the env.

    Uses ``DepthHeading-v0`` with no current and no thruster lag (so the logged ``tau`` is what acted), a
    depth-keeping term in the heave input, and Schroeder-phased multi-sines of 0.02-0.5 Hz. The logged
    ``sway_disturbance`` is the truth (drop it to pretend it is unknown).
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
    freqs = np.geomspace(0.02, 0.5, 8)
    phases = rng.uniform(0, 2 * math.pi, (3, len(freqs)))
    times = np.arange(steps) * dt
    sines = np.stack([np.sin(2 * math.pi * freqs[None, :] * times[:, None] + phases[j]).sum(axis=1) / len(freqs)
                      for j in range(3)])
    rows = []
    for k in range(steps):
        state = env.state
        surge = 0.55 + 0.45 * np.tanh(2.0 * sines[0, k])
        heave = np.clip(0.08 * (20.0 - state[2]) - 0.5 * state[6] + 0.5 * sines[1, k], -1, 1)
        yaw = np.clip(0.9 * sines[2, k] - 0.3 * state[7], -1, 1)
        _, _, terminated, truncated, _ = env.step(np.array([surge, heave, yaw]))
        rows.append(np.concatenate([[times[k]], state, env.tau, [env.sway_disturbance_value]]))
        if terminated or truncated:
            break
    data = np.array(rows)
    return {name: data[:, j] for j, name in enumerate((*LOG_COLUMNS, "sway_disturbance"))}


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
