"""Virtual captive tests: a full campaign generated from any coefficient set with the model's own load equations.

The loads are exactly the hydrodynamic terms of Eq. 3 for the imposed motion (the estimators' contract):
towing ``F = C_lin U + C_quad U|U|`` in both directions on each axis, rotating arm
``N = N_r r + N_rr r|r|`` at several radii and speeds, PMM ``F = C_acc a(t) + C_lin v(t) + C_quad v|v|`` at
several frequencies and two amplitudes per mode, over whole periods. Optional Gaussian noise has a standard
deviation of ``noise`` times the RMS load of each entry or run (a load cell's relative accuracy).
"""

from __future__ import annotations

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
from coefficients.schema import CoefficientSet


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


def _noisy(load: np.ndarray, noise: float, rng: np.random.Generator) -> np.ndarray:
    if noise <= 0:
        return load
    return load + noise * float(np.sqrt(np.mean(load * load))) * rng.standard_normal(load.shape)


def synthesize(coeffs: CoefficientSet, noise: float = 0.0, seed: int | None = 0,
               design: CampaignDesign | None = None) -> Campaign:
    """A campaign whose loads follow ``coeffs`` exactly (plus optional relative Gaussian noise)."""
    if noise < 0:
        raise ValueError(f"noise must be >= 0, got {noise!r}")
    design = design or CampaignDesign()
    rng = np.random.default_rng(seed)
    vehicle = {"name": coeffs.name, "mass": coeffs.mass, "I_z": coeffs.I_z, "length": coeffs.length,
               "weight": coeffs.weight, "buoyancy": coeffs.buoyancy, "width": coeffs.width, "height": coeffs.height}
    campaign = Campaign(Path("."), vehicle, coeffs.density)
    for axis, speeds in design.towing_speeds.items():
        lin, quad = (getattr(coeffs, n) for n in TOWING_COEFFICIENTS[axis])
        for sign, direction in ((1.0, "+"), (-1.0, "-")):
            u = sign * np.asarray(speeds, dtype=float)
            force = _noisy(lin * u + quad * u * np.abs(u), noise, rng)
            campaign.towing.append(TowingTest(axis, f"towing_{axis}{'pos' if sign > 0 else 'neg'}.csv", u, force,
                                              direction))
    radius, speed = np.meshgrid(np.asarray(design.arm_radii), np.asarray(design.arm_speeds))
    radius, speed = radius.ravel(), speed.ravel()
    r = speed / radius
    moment = _noisy(coeffs.N_r * r + coeffs.N_rr * r * np.abs(r), noise, rng)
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
                              noise, rng)
                campaign.pmm.append(PMMRun(mode, amplitude, frequency, design.pmm_speed, run.file, time, load))
                k += 1
    return campaign


def synthesize_to_folder(coeffs: CoefficientSet, folder: str | os.PathLike[str], noise: float = 0.0,
                         seed: int | None = 0) -> Path:
    """Generate and write a campaign folder."""
    campaign = synthesize(coeffs, noise, seed)
    campaign.folder = Path(folder)
    return write_campaign(campaign, folder)
