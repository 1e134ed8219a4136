"""Calibration of the captive-test estimators' 95 % intervals (issue 14): random vehicles, synthesized campaigns.

The full study (30 campaigns per case) is ``python -m coefficients.calibration``; these tests run 12 per case.
"""

import numpy as np
import pytest

from coefficients.calibration import coverage_study

CASES = {"white": {}, "AR(1) 0.9 within runs": {"correlation": 0.9}, "bias per run 2 %": {"run_bias": 0.02}}


@pytest.mark.parametrize("method", ["combined", "paper"])
@pytest.mark.parametrize("case", list(CASES))
def test_95_percent_intervals_cover_the_truth(method, case):
    study = coverage_study(method, draws=12, noise=0.02, seed=0, **CASES[case])
    assert study["overall"] >= 0.85, study
    assert all(v <= 2.0 for v in study["z_rms"].values()), study["z_rms"]


def test_the_old_error_model_fails_under_correlated_noise():
    # the reduced chi-square of independent rows (the error model before issue 14) under AR(1) noise
    study = coverage_study("combined", draws=6, noise=0.02, seed=0, correlation=0.9, error_model="independent")
    assert study["overall"] < 0.6
    assert np.median(list(study["z_rms"].values())) > 2.5
