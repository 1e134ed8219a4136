"""Virtual captive tests: a full campaign generated from any coefficient set with the model's own load equations.

The loads are exactly the hydrodynamic terms of Eq. 3 for the imposed motion (the estimators' contract):
towing ``F = C_lin U + C_quad U|U|`` in both directions on each axis, rotating arm
``N = N_r r + N_rr r|r|`` at several radii and speeds, PMM ``F = C_acc a(t) + C_lin v(t) + C_quad v|v|`` at
several frequencies and two amplitudes per mode, over whole periods. Optional Gaussian noise has a standard
deviation of ``noise`` times the RMS load of each entry or run (a load cell's relative accuracy); it can be
correlated within a run (AR(1), ``correlation``) and carry a constant bias per run (``run_bias``), as real tanks
produce.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from coefficients.campaign import (
    PMM_COEFFICIENTS,
    TOWING_COEFFICIENTS,
    Campaign,
    PMMRun,
    RotatingArmTest,
    TowingTest,
    write_campaign,
)
from coefficients.schema import CoefficientError, CoefficientSet


@dataclass(frozen=True)
class CampaignDesign:
    """What to test. Defaults follow the paper's ranges (Tables 5-8), extended where an estimate needs it."""

    towing_speeds: dict[str, tuple[float, ...]] = None  # type: ignore[assignment]
    arm_radii: tuple[float, ...] = (1.0, 1.5, 2.2, 3.3, 4.4, 5.5, 6.6)
    arm_speeds: tuple[float, ...] = (0.3, 0.5, 1.0)
    pmm_frequencies: tuple[float, ...] = (0.2, 0.4, 0.6, 0.8, 1.0)
    pmm_amplitudes: dict[str, tuple[float, ...]] = None  # type: ignore[assignment]
    pmm_speed: float = 0.5
    samples_per_period: int = 100
    periods: int = 4

    def __post_init__(self) -> None:
        if self.towing_speeds is None:
            object.__setattr__(self, "towing_speeds", {
                "x": tuple(np.round(np.arange(0.2, 1.21, 0.1), 3)),
                "y": tuple(np.round(np.arange(0.1, 0.61, 0.05), 3)),
                "z": tuple(np.round(np.arange(0.1, 0.61, 0.05), 3)),
            })
        if self.pmm_amplitudes is None:
            object.__setattr__(self, "pmm_amplitudes", {
                "surge": (0.02, 0.04), "sway": (0.02, 0.04), "heave": (0.02, 0.04), "yaw": (0.1, 0.2)})


def _noisy(load: np.ndarray, noise: float, rng: np.random.Generator, correlation: float = 0.0,
           run_bias: float = 0.0, one_run: bool = True) -> np.ndarray:
    """``load`` plus relative noise: white or stationary AR(1), plus a constant bias per run.

    ``noise`` and ``run_bias`` are standard deviations relative to the RMS load; ``one_run`` False makes every
    point its own run (towing, rotating arm).
    """
    rms = float(np.sqrt(np.mean(load * load)))
    out = load
    if noise > 0:
        e = rng.standard_normal(load.shape)
        if correlation > 0 and one_run:  # AR(1) within the run, unit stationary variance
            for k in range(1, len(e)):
                e[k] = correlation * e[k - 1] + math.sqrt(1.0 - correlation * correlation) * e[k]
        out = out + noise * rms * e
    if run_bias > 0:
        out = out + run_bias * rms * (rng.standard_normal() if one_run else rng.standard_normal(load.shape))
    return out


def check_noise(noise: float, correlation: float = 0.0, run_bias: float = 0.0) -> None:
    """Validate the noise model (raises :class:`CoefficientError` naming the argument)."""
    for name, value, ok in (("noise", noise, lambda x: x >= 0), ("correlation", correlation, lambda x: 0 <= x < 1),
                            ("run_bias", run_bias, lambda x: x >= 0)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or not ok(value):
            bound = "in [0, 1)" if name == "correlation" else ">= 0"
            raise CoefficientError(f"{name} must be a finite number {bound}, got {value!r}")


def synthesize(coeffs: CoefficientSet, noise: float = 0.0, seed: int | None = 0,
               design: CampaignDesign | None = None, correlation: float = 0.0, run_bias: float = 0.0) -> Campaign:
    """A campaign whose loads follow ``coeffs`` exactly, plus optional noise.

    Args:
        coeffs: The truth.
        noise: Standard deviation of the load noise relative to each entry's or run's RMS load.
        seed: Seed of the noise.
        design: What to test (default :class:`CampaignDesign`).
        correlation: AR(1) coefficient of the noise between consecutive samples of a PMM run (e.g. a carriage
            vibration); 0 = white. Towing and rotating-arm points are separate runs.
        run_bias: Standard deviation of a constant load offset per run (each PMM run; each towing or arm point),
            relative to the RMS load.
    """
    check_noise(noise, correlation, run_bias)
    design = design or CampaignDesign()
    rng = np.random.default_rng(seed)
    vehicle = {"name": coeffs.name, "mass": coeffs.mass, "I_z": coeffs.I_z, "length": coeffs.length,
               "weight": coeffs.weight, "buoyancy": coeffs.buoyancy, "width": coeffs.width, "height": coeffs.height}
    campaign = Campaign(Path("."), vehicle, coeffs.density)
    for axis, speeds in design.towing_speeds.items():
        lin, quad = (getattr(coeffs, n) for n in TOWING_COEFFICIENTS[axis])
        for sign, direction in ((1.0, "+"), (-1.0, "-")):
            u = sign * np.asarray(speeds, dtype=float)
            force = _noisy(lin * u + quad * u * np.abs(u), noise, rng, correlation, run_bias, one_run=False)
            campaign.towing.append(TowingTest(axis, f"towing_{axis}{'pos' if sign > 0 else 'neg'}.csv", u, force,
                                              direction))
    radius, speed = np.meshgrid(np.asarray(design.arm_radii), np.asarray(design.arm_speeds))
    radius, speed = radius.ravel(), speed.ravel()
    r = speed / radius
    moment = _noisy(coeffs.N_r * r + coeffs.N_rr * r * np.abs(r), noise, rng, correlation, run_bias, one_run=False)
    campaign.rotating_arm.append(RotatingArmTest("rotating_arm.csv", radius, speed, moment))
    for mode, (acc_name, lin_name, quad_name) in PMM_COEFFICIENTS.items():
        c_acc, c_lin, c_quad = (getattr(coeffs, n) for n in (acc_name, lin_name, quad_name))
        k = 0
        for amplitude in design.pmm_amplitudes[mode]:
            for frequency in design.pmm_frequencies:
                n = design.samples_per_period * design.periods
                time = np.arange(n) / (design.samples_per_period * frequency)
                run = PMMRun(mode, amplitude, frequency, design.pmm_speed, f"pmm_{mode}_{k}.csv", time, time)
                velocity, acceleration = run.motion()
                load = _noisy(c_acc * acceleration + c_lin * velocity + c_quad * velocity * np.abs(velocity),
                              noise, rng, correlation, run_bias)
                campaign.pmm.append(PMMRun(mode, amplitude, frequency, design.pmm_speed, run.file, time, load))
                k += 1
    return campaign


def synthesize_to_folder(coeffs: CoefficientSet, folder: str | os.PathLike[str], noise: float = 0.0,
                         seed: int | None = 0, correlation: float = 0.0, run_bias: float = 0.0) -> Path:
    """Generate and write a campaign folder (see :func:`synthesize`)."""
    campaign = synthesize(coeffs, noise, seed, correlation=correlation, run_bias=run_bias)
    campaign.folder = Path(folder)
    return write_campaign(campaign, folder)
