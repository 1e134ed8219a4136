"""Identification from a logged free-running trajectory by equation-error least squares on Eq. 3.

Given mass, I_z, W and B, Eq. 3 is linear in the 12 hydrodynamic coefficients. Moving the known terms to the
right-hand side (no current)::

    surge: -X_udot u' + Y_vdot v r - X_u u - X_uu |u|u              = tau_X - m u' + m v r
    sway:  -Y_vdot v' - X_udot u r - Y_v v - Y_vv |v|v              = d_Y - m v' - m u r
    heave: -Z_wdot w' - Z_w w - Z_ww |w|w                           = tau_Z + (W - B) - m w'
    yaw:   -N_rdot r' + (X_udot - Y_vdot) u v - N_r r - N_rr |r|r   = tau_N - I_z r'

Accelerations come from central differences of the logged velocities; the input at a sample is the mean of
the (zero-order-hold) inputs of the two intervals around it, which matches the central difference. Each
equation is weighted by its residual level from a first pass; the covariance uses the reduced chi-square.
Identifiability is reported as the condition number of the column-normalised design and each coefficient's
relative standard error.

Log format (CSV, header row): ``time, x, y, z, psi, u, v, w, r, tau_X, tau_Z, tau_N`` and optionally
``sway_disturbance``; ``tau_*`` at a row acts from that sample to the next.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from coefficients.campaign import CampaignError, read_csv
from coefficients.schema import HYDRODYNAMIC_NAMES, CoefficientError, CoefficientSet, Uncertainty

LOG_COLUMNS = ("time", "x", "y", "z", "psi", "u", "v", "w", "r", "tau_X", "tau_Z", "tau_N")


@dataclass(frozen=True)
class Identification:
    """Result of :func:`identify`: the estimate, its covariance and how well the excitation determined it."""

    values: dict[str, float]
    std: dict[str, float]
    covariance: np.ndarray
    condition_number: float
    r2: dict[str, float]
    samples: int

    def identifiable(self, max_relative_std: float = 0.1) -> dict[str, bool]:
        """Coefficients whose relative standard error is below ``max_relative_std``."""
        return {n: abs(self.std[n]) <= max_relative_std * max(abs(self.values[n]), 1e-12) for n in self.values}


def load_log(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read a trajectory log (see the module docstring)."""
    path = Path(path)
    cols = read_csv(path, LOG_COLUMNS, str(path), 10)
    with path.open(encoding="utf-8") as handle:
        header = [h.strip() for h in handle.readline().split(",")]
    if "sway_disturbance" in header:
        cols.update(read_csv(path, ("sway_disturbance",), str(path), 10))
    if np.any(np.diff(cols["time"]) <= 0):
        raise CampaignError(f"{path}: time must be strictly increasing")
    return cols


def save_log(log: dict[str, np.ndarray], path: str | os.PathLike[str]) -> None:
    """Write a trajectory log as CSV."""
    keys = list(LOG_COLUMNS) + (["sway_disturbance"] if "sway_disturbance" in log else [])
    data = np.column_stack([log[k] for k in keys])
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(path, data, delimiter=",", header=",".join(keys), comments="", fmt="%.17g")


def identify(log: dict[str, np.ndarray], vehicle: CoefficientSet) -> Identification:
    """Equation-error least squares of the 12 hydrodynamic coefficients (mass, I_z, W, B from ``vehicle``)."""
    t = np.asarray(log["time"], dtype=float)
    if len(t) < 10:
        raise CoefficientError("identify: the log needs at least 10 samples")
    u, v, w, r = (np.asarray(log[k], dtype=float) for k in ("u", "v", "w", "r"))
    du, dv, dw, dr = (np.gradient(x, t) for x in (u, v, w, r))
    tau = {k: np.asarray(log[k], dtype=float) for k in ("tau_X", "tau_Z", "tau_N")}
    dist = np.asarray(log.get("sway_disturbance", np.zeros_like(t)), dtype=float)

    def centred(x: np.ndarray) -> np.ndarray:  # input acting around sample k: mean of intervals k-1 and k
        out = x.copy()
        out[1:] = 0.5 * (x[1:] + x[:-1])
        return out

    k = slice(1, len(t) - 1)  # central differences only
    u, v, w, r, du, dv, dw, dr = (x[k] for x in (u, v, w, r, du, dv, dw, dr))
    tx, tz, tn, d = (centred(x)[k] for x in (tau["tau_X"], tau["tau_Z"], tau["tau_N"], dist))
    m, iz, net = vehicle.mass, vehicle.I_z, vehicle.weight - vehicle.buoyancy
    n = len(u)
    zero = np.zeros(n)
    col = {name: i for i, name in enumerate(HYDRODYNAMIC_NAMES)}

    def block(entries: dict[str, np.ndarray]) -> np.ndarray:
        A = np.zeros((n, len(HYDRODYNAMIC_NAMES)))
        for name, values in entries.items():
            A[:, col[name]] = values
        return A

    blocks = {
        "surge": (block({"X_udot": -du, "Y_vdot": v * r, "X_u": -u, "X_uu": -np.abs(u) * u}), tx - m * du + m * v * r),
        "sway": (block({"Y_vdot": -dv, "X_udot": -u * r, "Y_v": -v, "Y_vv": -np.abs(v) * v}), d - m * dv - m * u * r),
        "heave": (block({"Z_wdot": -dw, "Z_w": -w, "Z_ww": -np.abs(w) * w}), tz + net - m * dw + zero),
        "yaw": (block({"N_rdot": -dr, "X_udot": u * v, "Y_vdot": -u * v, "N_r": -r, "N_rr": -np.abs(r) * r}),
                tn - iz * dr),
    }
    A = np.vstack([b[0] for b in blocks.values()])
    y = np.concatenate([b[1] for b in blocks.values()])
    used = np.any(A != 0.0, axis=0)
    if not used.all():
        missing = [nm for nm, u_ in zip(HYDRODYNAMIC_NAMES, used) if not u_]
        raise CoefficientError(f"identify: the trajectory does not excite {missing}")
    # pass 1: per-equation residual levels; pass 2: weighted fit
    beta = np.linalg.lstsq(A, y, rcond=None)[0]
    sigma = []
    for Ab, yb in blocks.values():
        res = yb - Ab @ beta
        scale = float(np.sqrt(np.mean(yb * yb))) + 1e-12
        sigma.append(np.full(len(yb), max(float(np.sqrt(np.mean(res * res))), 1e-9 * scale)))
    wgt = 1.0 / np.concatenate(sigma)
    Aw, yw = A * wgt[:, None], y * wgt
    beta = np.linalg.lstsq(Aw, yw, rcond=None)[0]
    res_w = yw - Aw @ beta
    dof = len(yw) - A.shape[1]
    cov = np.linalg.inv(Aw.T @ Aw) * float(res_w @ res_w) / dof
    norms = np.linalg.norm(Aw, axis=0)
    cond = float(np.linalg.cond(Aw / norms))
    r2 = {}
    for (name, (Ab, yb)) in blocks.items():
        res = yb - Ab @ beta
        r2[name] = 1.0 - float(res @ res) / max(float(((yb - yb.mean()) ** 2).sum()), 1e-300)
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    return Identification(dict(zip(HYDRODYNAMIC_NAMES, beta.tolist())), dict(zip(HYDRODYNAMIC_NAMES, std.tolist())),
                          cov, cond, r2, n)


def identified_set(result: Identification, vehicle: CoefficientSet, name: str, source: str) -> CoefficientSet:
    """A validated set with the identified coefficients, the vehicle's other data and the covariance."""
    notes = {n: f"identified from a trajectory, relative std {result.std[n] / max(abs(result.values[n]), 1e-12):.2%}"
             for n in HYDRODYNAMIC_NAMES}
    base = {k: v for k, v in vehicle.values().items() if k not in HYDRODYNAMIC_NAMES}
    cov = tuple(map(tuple, 0.5 * (result.covariance + result.covariance.T)))
    try:
        return CoefficientSet(name=name, source=source, **base, **result.values, notes=notes,
                              uncertainty=Uncertainty(HYDRODYNAMIC_NAMES, cov))
    except CoefficientError as exc:
        raise CoefficientError(f"identify: the identified coefficients are not a valid set: {exc}") from None


def exciting_rollout(coefficients: Any = "hong2022", duration: float = 240.0, dt: float = 0.02, seed: int = 0,
                     perturbation: float | None = None) -> dict[str, np.ndarray]:
    """A free-running trajectory with multi-sine surge, heave and yaw excitation, logged from the env.

    Uses ``DepthHeading-v0`` with no disturbance, no current and no thruster lag (so the logged ``tau`` is what
    acted), a depth-keeping term in the heave input, and Schroeder-phased multi-sines of 0.02-0.5 Hz.
    """
    from auv_env.env import DepthHeadingEnv

    steps = round(duration / dt)
    env = DepthHeadingEnv(coefficients=coefficients, disturbance=None, current=None, thruster_lag=False, dt=dt,
                          time_limit=steps + 1, perturbation=perturbation, depth_range=(20.0, 20.0))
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
        rows.append(np.concatenate([[times[k]], state, env.tau]))
        if terminated or truncated:
            break
    data = np.array(rows)
    return {name: data[:, j] for j, name in enumerate(LOG_COLUMNS)}
