"""Calibration of the captive-test estimators' 95 % intervals (issue 14): random vehicles, synthesized campaigns.

The spec (>= 90 % coverage) is checked over 100 campaigns per case (the sampling error of a coverage measured over
12 draws is about 3 points, over 100 about 1.5); ``python -m coefficients.calibration --draws 100`` prints the table.
"""

import numpy as np
import pytest

from coefficients.calibration import coverage_study
from coefficients.estimation import ar1_reml

CASES = {"white": {}, "AR(1) 0.9 within runs": {"correlation": 0.9}, "bias per run 2 %": {"run_bias": 0.02}}


@pytest.mark.slow
@pytest.mark.parametrize("method", ["combined", "paper"])
@pytest.mark.parametrize("case", list(CASES))
def test_95_percent_intervals_cover_the_truth(method, case):
    # about 15 s each: 100 random vehicles and campaigns
    study = coverage_study(method, draws=100, noise=0.02, seed=0, **CASES[case])
    assert study["overall"] >= 0.90, study
    assert all(v >= 0.85 for v in study["by_coefficient"].values()), study["by_coefficient"]
    assert all(v <= 1.5 for v in study["z_rms"].values()), study["z_rms"]


def test_coverage_smoke_under_correlated_noise():
    # 12 draws (a few seconds): a looser bound for the larger sampling error
    study = coverage_study("combined", draws=12, noise=0.02, seed=0, correlation=0.9)
    assert study["overall"] >= 0.85, study


def test_the_old_error_model_fails_under_correlated_noise():
    # the reduced chi-square of independent rows (the error model before issue 14) under AR(1) noise
    study = coverage_study("combined", draws=6, noise=0.02, seed=0, correlation=0.9, error_model="independent")
    assert study["overall"] < 0.6
    assert np.median(list(study["z_rms"].values())) > 2.5


def test_ar1_reml_is_less_biased_than_the_residual_autocorrelation():
    # 200 series of a PMM run's length and regressors, AR(1) 0.9: REML's mean is within 0.01 of the truth (its
    # bias is about 2 rho / n = 0.0045), the least-squares residuals' lag-one autocorrelation is ~0.02 low
    rng = np.random.default_rng(0)
    n, rho = 400, 0.9
    t = np.arange(n) / 100.0
    c = np.cos(2 * np.pi * t)
    X = np.column_stack([np.ones(n), np.sin(2 * np.pi * t), c, np.abs(c) * c])
    reml, naive, innov = [], [], []
    for _ in range(200):
        a = rng.standard_normal(n) * 0.3
        e = np.empty(n)
        e[0] = a[0] / np.sqrt(1 - rho * rho)
        for k in range(1, n):
            e[k] = rho * e[k - 1] + a[k]
        y = X @ [1.0, 2.0, 3.0, 4.0] + e
        r, s = ar1_reml(X, y)
        res = y - X @ np.linalg.lstsq(X, y, rcond=None)[0]
        reml.append(r)
        innov.append(s)
        naive.append(res[1:] @ res[:-1] / (res @ res))
    assert abs(np.mean(reml) - rho) < 0.01
    assert np.mean(naive) < rho - 0.015
    assert np.mean(innov) == pytest.approx(0.3, rel=0.02)
    flat = ar1_reml(np.ones((50, 1)), rng.standard_normal(50))
    assert 0.0 <= flat[0] < 0.3 and flat[1] == pytest.approx(1.0, rel=0.3)
