"""Estimators: captive-test data -> coefficients with standard errors and covariance.

* towing (steady straight-line): ``F = C_lin U + C_quad U|U|`` by least squares (Table 5 -> Table 9);
* rotating arm (steady turn, zero drift): ``N = N_r r + N_rr r|r|`` with ``r = U / R``;
* PMM, two methods:

  - ``harmonic`` (the paper's, Eq. 12 and Figure 15): a Fourier fit ``F0 + Fs sin wt + Fc cos wt`` of each run
    over whole periods, then across runs ``Fs = C_acc (-a w^2)`` (added mass) and ``Fc = C_lin (a w)``
    (linear damping). The quadratic term leaks into ``Fc`` (the first cosine harmonic of ``c|c|`` is
    ``8 / (3 pi)``), so this linear estimate is biased unless the quadratic term is negligible;
  - ``time_domain``: least squares of ``F(t)`` on the known motion regressors (acceleration, velocity,
    velocity |velocity|), unbiased by that leak;

* ``combined``: one weighted least-squares fit per axis over every test bearing on it (towing or rotating-arm
  rows and every PMM sample), each source weighted by its own noise level (estimated from its own fit
  residual), the covariance scaled by the reduced chi-square.

:func:`estimate` turns a campaign into a :class:`CoefficientSet`. ``method="combined"`` (default) takes each
axis's three coefficients from the combined fit; ``method="paper"`` follows Hong et al.: quadratic terms from
the steady tests, added mass and linear terms from the harmonic PMM analysis.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from coefficients.campaign import (
    PMM_COEFFICIENTS,
    TOWING_COEFFICIENTS,
    Campaign,
    PMMRun,
    RotatingArmTest,
    TowingTest,
)
from coefficients.schema import HYDRODYNAMIC_NAMES, CoefficientError, CoefficientSet, Uncertainty

METHODS = ("combined", "paper")
AXIS_MODES = {"x": "surge", "y": "sway", "z": "heave", "yaw": "yaw"}


@dataclass(frozen=True)
class Fit:
    """A linear least-squares fit ``y = A beta``.

    Attributes:
        names: Coefficient names, one per column.
        values: Estimates.
        covariance: Their covariance (squared units).
        r2: Coefficient of determination (uncentred when the model has no intercept).
        residual_rms: RMS of the (unweighted) residuals, in the units of y.
        n: Number of equations.
        source: What was fitted, e.g. ``"towing x+"``.
    """

    names: tuple[str, ...]
    values: np.ndarray
    covariance: np.ndarray
    r2: float
    residual_rms: float
    n: int
    source: str

    @property
    def std(self) -> np.ndarray:
        """Standard errors."""
        return np.sqrt(np.maximum(np.diag(self.covariance), 0.0))

    def value(self, name: str) -> float:
        """The estimate of ``name``."""
        return float(self.values[self.names.index(name)])

    def std_of(self, name: str) -> float:
        """The standard error of ``name``."""
        return float(self.std[self.names.index(name)])

    def summary(self) -> dict[str, Any]:
        """Plain-data summary."""
        return {"source": self.source, "n": self.n, "r2": self.r2, "residual_rms": self.residual_rms,
                "estimates": {n: {"value": float(v), "std": float(s)}
                              for n, v, s in zip(self.names, self.values, self.std)}}


def least_squares(A: np.ndarray, y: np.ndarray, names: Sequence[str], source: str,
                  sigma: np.ndarray | None = None) -> Fit:
    """(Weighted) linear least squares with a covariance from the reduced chi-square.

    Args:
        A: Design matrix (n, p).
        y: Observations (n,).
        names: Column names.
        source: Label for reports.
        sigma: Optional per-row noise standard deviations (relative weights).
    """
    A = np.asarray(A, dtype=float)
    y = np.asarray(y, dtype=float)
    n, p = A.shape
    if n <= p:
        raise CoefficientError(f"{source}: {n} equations cannot determine {p} coefficients {list(names)}")
    w = np.ones(n) if sigma is None else 1.0 / np.asarray(sigma, dtype=float)
    Aw, yw = A * w[:, None], y * w
    beta, _, rank, _ = np.linalg.lstsq(Aw, yw, rcond=None)
    if rank < p:
        raise CoefficientError(f"{source}: the data do not determine {list(names)} independently (rank {rank} < {p})")
    resid_w = yw - Aw @ beta
    dof = n - p
    scale = float(resid_w @ resid_w) / dof
    covariance = np.linalg.inv(Aw.T @ Aw) * scale
    resid = y - A @ beta
    total = float(y @ y)
    r2 = 1.0 - float(resid @ resid) / total if total > 0 else 1.0
    return Fit(tuple(names), beta, covariance, r2, float(np.sqrt(np.mean(resid * resid))), n, source)


# -- steady tests -------------------------------------------------------------------------------------
def fit_towing(test: TowingTest) -> Fit:
    """``F = C_lin U + C_quad U|U|`` for one towing entry."""
    lin, quad = TOWING_COEFFICIENTS[test.axis]
    A = np.column_stack([test.speed, test.speed * np.abs(test.speed)])
    return least_squares(A, test.force, (lin, quad), test.label)


def fit_rotating_arm(test: RotatingArmTest) -> Fit:
    """``N = N_r r + N_rr r|r|`` with ``r = U / R``."""
    r = test.yaw_rate
    return least_squares(np.column_stack([r, r * np.abs(r)]), test.moment, ("N_r", "N_rr"),
                         f"rotating arm ({test.file})")


# -- PMM --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Harmonics:
    """First-harmonic content of one PMM run: ``F0 + Fs sin wt + Fc cos wt`` (and the fit quality)."""

    run: PMMRun
    F0: float
    Fs: float
    Fc: float
    std: tuple[float, float, float]
    r2: float
    noise_rms: float  # residual RMS after a fit with several harmonics: the measurement noise level


def harmonic_fit(run: PMMRun, extra_harmonics: int = 6) -> Harmonics:
    """Fourier fit of a run over its whole periods; the noise level comes from a fit with more harmonics."""
    w, t = run.omega, run.time
    A1 = np.column_stack([np.ones_like(t), np.sin(w * t), np.cos(w * t)])
    first = least_squares(A1, run.load, ("F0", "Fs", "Fc"), f"pmm {run.mode} {run.file}")
    cols = [np.ones_like(t)]
    for k in range(1, 2 + extra_harmonics):
        cols += [np.sin(k * w * t), np.cos(k * w * t)]
    An = np.column_stack(cols)
    resid = run.load - An @ np.linalg.lstsq(An, run.load, rcond=None)[0]
    noise = float(np.sqrt(resid @ resid / max(len(t) - An.shape[1], 1)))
    return Harmonics(run, first.value("F0"), first.value("Fs"), first.value("Fc"), tuple(first.std.tolist()),
                     first.r2, noise)


def fit_pmm_harmonic(runs: Sequence[PMMRun]) -> tuple[Fit, Fit, list[Harmonics]]:
    """The paper's method: in-phase part on ``-a w^2`` (added mass), quadrature part on ``a w`` (linear)."""
    mode = runs[0].mode
    acc_name, lin_name, _ = PMM_COEFFICIENTS[mode]
    harmonics = [harmonic_fit(r) for r in runs]
    a_w2 = np.array([-h.run.amplitude * h.run.omega ** 2 for h in harmonics])
    a_w = np.array([h.run.amplitude * h.run.omega for h in harmonics])
    fs = np.array([h.Fs for h in harmonics])
    fc = np.array([h.Fc for h in harmonics])
    added = least_squares(a_w2[:, None], fs, (acc_name,), f"pmm {mode} harmonic (in-phase)")
    linear = least_squares(a_w[:, None], fc, (lin_name,), f"pmm {mode} harmonic (quadrature)")
    return added, linear, harmonics


def pmm_regressors(run: PMMRun) -> np.ndarray:
    """Columns (acceleration, velocity, velocity |velocity|) of one run."""
    velocity, acceleration = run.motion()
    return np.column_stack([acceleration, velocity, velocity * np.abs(velocity)])


def fit_pmm_time_domain(runs: Sequence[PMMRun]) -> Fit:
    """Least squares of the load time series on the motion regressors, over all runs of one mode."""
    mode = runs[0].mode
    A = np.vstack([pmm_regressors(r) for r in runs])
    y = np.concatenate([r.load for r in runs])
    sigma = np.concatenate([np.full(len(r.time), _floor(harmonic_fit(r).noise_rms, r.load)) for r in runs])
    return least_squares(A, y, PMM_COEFFICIENTS[mode], f"pmm {mode} time domain ({len(runs)} runs)", sigma)


def _floor(noise: float, signal: np.ndarray) -> float:
    # Noise-free synthetic data give residuals at rounding level; keep the weights finite and comparable.
    return max(noise, 1e-9 * float(np.sqrt(np.mean(signal * signal))) + 1e-15)


# -- combined per-axis fit ------------------------------------------------------------------------------
def combined_axis_fit(campaign: Campaign, axis: str) -> Fit | None:
    """Weighted least squares over every test on ``axis`` (``x``, ``y``, ``z`` or ``yaw``).

    Columns (acceleration, linear, quadratic). Columns no test excites (e.g. added mass with towing only)
    are left out; returns None when the axis has no test at all.
    """
    mode = AXIS_MODES[axis]
    names = PMM_COEFFICIENTS[mode]
    rows, ys, sigmas, sources = [], [], [], []
    if axis == "yaw":
        for test in campaign.rotating_arm:
            fit = fit_rotating_arm(test)
            r = test.yaw_rate
            rows.append(np.column_stack([np.zeros_like(r), r, r * np.abs(r)]))
            ys.append(test.moment)
            sigmas.append(np.full(len(r), _floor(fit.residual_rms * math.sqrt(fit.n / (fit.n - 2)), test.moment)))
            sources.append(f"rotating arm ({test.file})")
    else:
        for test in campaign.towing:
            if test.axis != axis:
                continue
            fit = fit_towing(test)
            u = test.speed
            rows.append(np.column_stack([np.zeros_like(u), u, u * np.abs(u)]))
            ys.append(test.force)
            sigmas.append(np.full(len(u), _floor(fit.residual_rms * math.sqrt(fit.n / (fit.n - 2)), test.force)))
            sources.append(test.label)
    runs = [r for r in campaign.pmm if r.mode == mode]
    for run in runs:
        rows.append(pmm_regressors(run))
        ys.append(run.load)
        sigmas.append(np.full(len(run.time), _floor(harmonic_fit(run).noise_rms, run.load)))
    if runs:
        sources.append(f"pmm {mode} ({len(runs)} runs)")
    if not rows:
        return None
    A, y, sigma = np.vstack(rows), np.concatenate(ys), np.concatenate(sigmas)
    keep = [j for j in range(3) if np.any(A[:, j] != 0.0)]
    return least_squares(A[:, keep], y, tuple(names[j] for j in keep), f"combined {axis}: " + ", ".join(sources),
                         sigma)


# -- the whole estimate -----------------------------------------------------------------------------------
@dataclass
class EstimationReport:
    """Everything an estimate computed, for the CLI's report and plots."""

    method: str
    fits: dict[str, Fit] = field(default_factory=dict)           # by label
    harmonics: dict[str, list[Harmonics]] = field(default_factory=dict)  # by PMM mode
    chosen: dict[str, str] = field(default_factory=dict)         # coefficient -> label of the fit it came from
    from_prior: list[str] = field(default_factory=list)

    def summary(self) -> dict[str, Any]:
        """Plain-data summary."""
        return {"method": self.method, "fits": {k: f.summary() for k, f in self.fits.items()},
                "chosen": self.chosen, "from_prior": self.from_prior}


def estimate(campaign: Campaign, prior: CoefficientSet | None = None, method: str = "combined",
             name: str | None = None) -> tuple[CoefficientSet, EstimationReport]:
    """Estimate a coefficient set from a campaign.

    Args:
        campaign: A parsed campaign (:func:`coefficients.campaign.load_campaign`).
        prior: Supplies coefficients no test determines (and width/height if the campaign lacks them).
        method: ``"combined"`` or ``"paper"`` (module docstring).
        name: Name of the new set (default: the campaign's vehicle name).

    Raises:
        CoefficientError: coefficients no test determines and no prior, or an invalid result.
    """
    if method not in METHODS:
        raise CoefficientError(f"unknown estimation method {method!r}; choose from {list(METHODS)}")
    report = EstimationReport(method)
    values: dict[str, float] = {}
    blocks: list[tuple[tuple[str, ...], np.ndarray]] = []

    def take(fit: Fit, names: Sequence[str]) -> None:
        idx = [fit.names.index(n) for n in names]
        for n in names:
            values[n] = fit.value(n)
            report.chosen[n] = fit.source
        blocks.append((tuple(names), fit.covariance[np.ix_(idx, idx)]))

    for test in campaign.towing:
        report.fits[test.label + f" ({test.file})"] = fit_towing(test)
    for test in campaign.rotating_arm:
        report.fits[f"rotating arm ({test.file})"] = fit_rotating_arm(test)
    for mode in AXIS_MODES.values():
        runs = [r for r in campaign.pmm if r.mode == mode]
        if runs:
            added, linear, harmonics = fit_pmm_harmonic(runs)
            report.harmonics[mode] = harmonics
            report.fits[added.source] = added
            report.fits[linear.source] = linear
            report.fits[f"pmm {mode} time domain"] = fit_pmm_time_domain(runs)

    if method == "combined":
        for axis in AXIS_MODES:
            fit = combined_axis_fit(campaign, axis)
            if fit is not None:
                report.fits[fit.source] = fit
                take(fit, fit.names)
    else:
        for axis, mode in AXIS_MODES.items():
            acc, lin, quad = PMM_COEFFICIENTS[mode]
            steady = ([t for t in campaign.rotating_arm] if axis == "yaw"
                      else [t for t in campaign.towing if t.axis == axis])
            if steady:  # all steady entries of the axis pooled
                if axis == "yaw":
                    r = np.concatenate([t.yaw_rate for t in steady])
                    y = np.concatenate([t.moment for t in steady])
                    A = np.column_stack([r, r * np.abs(r)])
                else:
                    u = np.concatenate([t.speed for t in steady])
                    y = np.concatenate([t.force for t in steady])
                    A = np.column_stack([u, u * np.abs(u)])
                fit = least_squares(A, y, (lin, quad), f"steady {axis} (pooled)")
                report.fits[fit.source] = fit
                take(fit, (quad,))
            if mode in report.harmonics:
                take(report.fits[f"pmm {mode} harmonic (in-phase)"], (acc,))
                take(report.fits[f"pmm {mode} harmonic (quadrature)"], (lin,))

    missing = [n for n in HYDRODYNAMIC_NAMES if n not in values]
    if missing:
        if prior is None:
            raise CoefficientError(f"no test determines {missing}; give --prior NAME_OR_PATH to supply them")
        for n in missing:
            values[n] = getattr(prior, n)
            report.chosen[n] = f"prior {prior.name}"
        report.from_prior = missing
    vehicle = dict(campaign.vehicle)
    vehicle_name = str(vehicle.pop("name"))
    for key in ("width", "height"):
        if key not in vehicle:
            vehicle[key] = getattr(prior, key) if prior is not None else (0.3 if key == "width" else 0.2) * vehicle[
                "length"]
    names = tuple(n for block, _ in blocks for n in block)
    cov = np.zeros((len(names), len(names)))
    k = 0
    for block, c in blocks:
        cov[k:k + len(block), k:k + len(block)] = c
        k += len(block)
    notes = {n: f"from {report.chosen[n]}" for n in HYDRODYNAMIC_NAMES}
    for key in ("width", "height"):
        if key not in campaign.vehicle:
            notes[key] = "not in the campaign: " + (f"from prior {prior.name}" if prior else "rough default")
    try:
        result = CoefficientSet(
            name=name or vehicle_name, source=f"estimated ({method}) from campaign {campaign.folder}",
            **vehicle, density=campaign.density,
            **values, notes=notes, uncertainty=Uncertainty(names, tuple(map(tuple, cov))) if names else None)
    except CoefficientError as exc:
        raise CoefficientError(f"the estimate is not a valid coefficient set: {exc}") from None
    return result, report
