"""Calibration study of the captive-test estimators (issue 14): do the 95 % intervals cover the truth?

Random vehicles (every hydrodynamic coefficient of ``hong2022`` scaled by U(0.5, 1.5)), synthesized campaigns
with white noise, AR(1) noise within PMM runs and a bias per run; each estimate's z-scores against the truth.
For ``method="paper"`` the linear damping terms are left out: the harmonic method biases them by design (the
quadratic leak, see :mod:`coefficients.estimation`).

Run ``python -m coefficients.calibration [--draws 100]`` for the table (the coverage of 100 draws has a sampling
error of about 1.5 points; of 30, about 3).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import Any

import numpy as np

from coefficients import load
from coefficients.estimation import estimate
from coefficients.schema import HYDRODYNAMIC_NAMES, CoefficientSet
from coefficients.synthesize import synthesize

Z95 = 1.959964


def random_vehicle(seed: int, spread: float = 0.5) -> CoefficientSet:
    """``hong2022`` with every hydrodynamic coefficient scaled by U(1 - spread, 1 + spread)."""
    rng = np.random.default_rng(seed)
    base = load("hong2022")
    return base.with_values(name=f"random{seed}", **{n: getattr(base, n) * rng.uniform(1 - spread, 1 + spread)
                                                     for n in HYDRODYNAMIC_NAMES})


def coverage_study(method: str = "combined", draws: int = 30, noise: float = 0.02, seed: int = 0,
                   correlation: float = 0.0, run_bias: float = 0.0, error_model: str = "runs") -> dict[str, Any]:
    """Coverage of the 95 % intervals over ``draws`` random vehicles and campaigns.

    Returns ``overall`` (share of coefficient-draws covered), ``by_coefficient`` and ``z_rms`` (RMS z-score per
    coefficient; 1 when the standard errors are right).
    """
    names = [n for n in HYDRODYNAMIC_NAMES if not (method == "paper" and n in ("X_u", "Y_v", "Z_w", "N_r"))]
    z = np.zeros((draws, len(names)))
    for i in range(draws):
        truth = random_vehicle(1000 + seed + i)
        est, _ = estimate(synthesize(truth, noise=noise, seed=seed + i, correlation=correlation, run_bias=run_bias),
                          method=method, error_model=error_model)
        std = est.std_errors
        z[i] = [(getattr(est, n) - getattr(truth, n)) / std[n] for n in names]
    hit = np.abs(z) <= Z95
    return {"overall": float(hit.mean()), "by_coefficient": dict(zip(names, hit.mean(axis=0).tolist())),
            "z_rms": dict(zip(names, np.sqrt((z * z).mean(axis=0)).tolist())), "draws": draws}


def main(argv: Sequence[str] | None = None) -> int:
    """Print the coverage table."""
    parser = argparse.ArgumentParser(prog="python -m coefficients.calibration", description=__doc__)
    parser.add_argument("--draws", type=int, default=100)
    parser.add_argument("--noise", type=float, default=0.02)
    args = parser.parse_args(argv)
    if args.draws < 1 or not 0 < args.noise < 1:
        print("error: --draws must be >= 1 and --noise in (0, 1)", file=sys.stderr)
        return 2
    cases = {"white": {}, "AR(1) 0.9": {"correlation": 0.9}, "bias per run 2 %": {"run_bias": 0.02}}
    print(f"{args.draws} random vehicles per case, {args.noise:.0%} noise")
    print("| method | noise | error model | covered | lowest coefficient | z RMS range |")
    print("| --- | --- | --- | --- | --- | --- |")
    for method in ("combined", "paper"):
        for label, kw in cases.items():
            for model in ("runs", "independent"):
                s = coverage_study(method, args.draws, args.noise, **kw, error_model=model)
                low = min(s["by_coefficient"], key=s["by_coefficient"].get)
                zr = s["z_rms"].values()
                print(f"| {method} | {label} | {model} | {s['overall']:.1%} | {low} {s['by_coefficient'][low]:.0%} | "
                      f"{min(zr):.2f}-{max(zr):.2f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
