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
from scipy import optimize, stats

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
ERROR_MODELS = ("runs", "independent")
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
                  sigma: np.ndarray | None = None, groups: np.ndarray | None = None) -> Fit:
    """(Weighted) linear least squares with a covariance from the reduced chi-square or per-run residual blocks.

    Args:
        A: Design matrix (n, p).
        y: Observations (n,).
        names: Column names.
        source: Label for reports.
        sigma: Optional per-row noise standard deviations (relative weights).
        groups: Optional run label per row. Rows of one run may share correlated noise (a carriage vibration,
            a per-run bias); the covariance is then the cluster-robust sandwich over runs
            ``(A'WA)^-1 (sum_g A_g'W e_g e_g'W A_g) (A'WA)^-1`` with each run's residuals corrected for its
            leverage (CR2, Bell & McCaffrey 2002: few runs carry much of the information), which needs no model
            of the correlation within a run. Without
            ``groups`` every row is independent with the weighted noise level and the covariance is
            ``(A'WA)^-1`` times the reduced chi-square.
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
    bread = np.linalg.inv(Aw.T @ Aw)
    labels = None if groups is None else np.unique(np.asarray(groups), return_inverse=True)[1]
    if labels is not None and labels.max() + 1 > p + 1:
        G = int(labels.max()) + 1
        root = np.linalg.cholesky(bread)
        scores = np.zeros((G, p))
        for g in range(G):
            rows = labels == g
            Ag, eg = Aw[rows], resid_w[rows]
            # CR2 (Bell & McCaffrey): undo the shrinkage of a run's residuals by its own leverage,
            # e_g <- (I - H_gg)^(-1/2) e_g with H_gg = A_g (A'A)^-1 A_g' (rank <= p, done in its eigenbasis)
            U, S, _ = np.linalg.svd(Ag @ root, full_matrices=False)
            lev = np.clip(S * S, 0.0, 1.0 - 1e-12)
            eg = eg + U @ ((1.0 / np.sqrt(1.0 - lev) - 1.0) * (U.T @ eg))
            scores[g] = Ag.T @ eg
        covariance = bread @ (scores.T @ scores) @ bread
    else:
        covariance = bread * float(resid_w @ resid_w) / dof
    resid = y - A @ beta
    total = float(y @ y)
    r2 = 1.0 - float(resid @ resid) / total if total > 0 else 1.0
    return Fit(tuple(names), beta, covariance, r2, float(np.sqrt(np.mean(resid * resid))), n, source)


def ar1_reml(X: np.ndarray, y: np.ndarray, max_rho: float = 0.99) -> tuple[float, float]:
    """AR(1) noise of one time series ``y = X beta + e``, ``e_t = rho e_{t-1} + a_t``: ``(rho, std of a)``.

    Restricted maximum likelihood (REML) over ``rho`` in ``[0, max_rho]``, with ``beta`` and the innovation
    variance profiled out. The lag-one autocorrelation of least-squares residuals is biased low by about
    ``(1 + 3 rho) / n`` plus what smooth regressors absorb (0.886 for rho = 0.9 over a 400-sample PMM run), which
    understates the noise at low frequencies - where a PMM run's signal is - by ``((1 - 0.886) / 0.1)^2 = 1.3``;
    REML accounts for the regressors (Cheang & Reinsel 2000) and leaves a bias of about ``2 rho / n``.
    Every ``rho`` costs one small matrix: the Prais-Winsten transform's Gram matrix follows from the lag-0 and
    lag-1 cross-products of ``[X y]``. Returns ``(0, nan)`` when ``X`` does not have full column rank.
    """
    M = np.column_stack([X, y])
    n, q = X.shape
    if n <= q + 1:
        return 0.0, math.nan
    S0, L = M.T @ M, M[1:].T @ M[:-1]
    L = L + L.T
    ends = np.outer(M[0], M[0]) + np.outer(M[-1], M[-1])

    def parts(rho: float) -> tuple[float, float]:
        G = (1.0 + rho * rho) * S0 - rho * rho * ends - rho * L  # (P M)'(P M), P the Prais-Winsten transform
        try:
            chol = np.linalg.cholesky(G[:q, :q])
        except np.linalg.LinAlgError:
            return 1e300, math.nan  # finite: the bounded search's parabolic steps stay defined
        g = np.linalg.solve(chol, G[:q, q])
        rss = max(float(G[q, q] - g @ g), 1e-30 * float(G[q, q]), 1e-300)  # noise-free data: rounding level
        logdet = 2.0 * float(np.sum(np.log(np.diag(chol))))
        return 0.5 * ((n - q) * math.log(rss) - math.log(1.0 - rho * rho) + logdet), rss

    res = optimize.minimize_scalar(lambda r: parts(r)[0], bounds=(0.0, max_rho), method="bounded",
                                   options={"xatol": 1e-4})
    rho = float(res.x)
    _, rss = parts(rho)
    if not math.isfinite(rss):
        return 0.0, math.nan
    return rho, math.sqrt(rss / (n - q))


def run_blocks_fit(blocks: Sequence[tuple[np.ndarray, np.ndarray, float, bool]], names: Sequence[str],
                   source: str, error_model: str = "runs") -> Fit:
    """Weighted least squares over blocks of rows, with the error model of a real tank.

    Each block is ``(A, y, sigma, is_run)``. Steady-test points (``is_run`` False) are independent with noise
    ``sigma``. A time-series run (``is_run`` True, a PMM run) gets its own offset (a per-run bias: tare drift,
    a zero error) as a nuisance column, and its noise may be correlated in time (a carriage vibration): each
    run's AR(1) coefficient ``rho`` and innovation level are estimated by restricted maximum likelihood on the
    run's own regression (:func:`ar1_reml`), and the run is prewhitened (Prais-Winsten, ``x_t - rho x_{t-1}``)
    and reweighted by its innovation level before the joint fit. With white noise ``rho`` is ~0 and this is the
    plain weighted fit. Covariance: reduced chi-square.
    ``error_model="independent"`` treats every row as independent (no offsets, no prewhitening): the model
    before issue 14, kept for comparison.
    """
    if error_model not in ERROR_MODELS:
        raise CoefficientError(f"unknown error model {error_model!r}; choose from {list(ERROR_MODELS)}")
    if error_model == "independent":
        blocks = [(A, y, s, False) for A, y, s, _ in blocks]
    p = len(names)
    runs = [i for i, b in enumerate(blocks) if b[3]]
    offset_col = {i: p + k for k, i in enumerate(runs)}
    width = p + len(runs)

    def stack(rhos: dict[int, float], sig: dict[int, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        As, ys, ss = [], [], []
        for i, (A, y, sigma, is_run) in enumerate(blocks):
            full = np.zeros((len(y), width))
            full[:, :p] = A
            if is_run:
                full[:, offset_col[i]] = 1.0
                rho = rhos.get(i, 0.0)
                if rho:
                    tr = full.copy()
                    tr[1:] -= rho * full[:-1]
                    tr[0] *= math.sqrt(1.0 - rho * rho)
                    yt = np.asarray(y, dtype=float).copy()
                    yt[1:] -= rho * y[:-1]
                    yt[0] *= math.sqrt(1.0 - rho * rho)
                    full, y = tr, yt
            As.append(full)
            ys.append(y)
            ss.append(np.full(len(y), sig.get(i, sigma)))
        return np.vstack(As), np.concatenate(ys), np.concatenate(ss)

    rhos, sig = {}, {}
    for i in runs:
        Ab, yb, s0, _ = blocks[i]
        rho, innovation = ar1_reml(np.column_stack([Ab, np.ones(len(yb))]), yb)
        rhos[i] = rho
        sig[i] = _floor(innovation, yb) if math.isfinite(innovation) else s0
    A, y, sigma = stack(rhos, sig)
    fit = least_squares(A, y, tuple(names) + tuple(f"offset {i}" for i in runs), source, sigma)
    # report the coefficients only, with the R^2 and residual RMS of the untransformed data
    A0 = np.vstack([b[0] for b in blocks])
    y0 = np.concatenate([b[1] for b in blocks])
    off = np.concatenate([np.full(len(b[1]), fit.values[offset_col[i]] if b[3] else 0.0)
                          for i, b in enumerate(blocks)])
    resid = y0 - A0 @ fit.values[:p] - off
    total = float(y0 @ y0)
    r2 = 1.0 - float(resid @ resid) / total if total > 0 else 1.0
    return Fit(tuple(names), fit.values[:p], fit.covariance[:p, :p], r2, float(np.sqrt(np.mean(resid * resid))),
               len(y0), source)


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
    # runs are independent, but their noise differs (2 % of a larger load at higher frequency): weight each
    # run by its own Fourier standard error; the reduced chi-square over runs sets the scale
    s_fs = np.array([max(h.std[1], 1e-12 * max(abs(h.Fs), 1.0)) for h in harmonics])
    s_fc = np.array([max(h.std[2], 1e-12 * max(abs(h.Fc), 1.0)) for h in harmonics])
    added = least_squares(a_w2[:, None], fs, (acc_name,), f"pmm {mode} harmonic (in-phase)", s_fs)
    linear = least_squares(a_w[:, None], fc, (lin_name,), f"pmm {mode} harmonic (quadrature)", s_fc)
    return added, linear, harmonics


def pmm_regressors(run: PMMRun) -> np.ndarray:
    """Columns (acceleration, velocity, velocity |velocity|) of one run."""
    velocity, acceleration = run.motion()
    return np.column_stack([acceleration, velocity, velocity * np.abs(velocity)])


def fit_pmm_time_domain(runs: Sequence[PMMRun], error_model: str = "runs") -> Fit:
    """Least squares of the load time series on the motion regressors, over all runs of one mode."""
    mode = runs[0].mode
    blocks = [(pmm_regressors(r), r.load, _floor(harmonic_fit(r).noise_rms, r.load), True) for r in runs]
    return run_blocks_fit(blocks, PMM_COEFFICIENTS[mode], f"pmm {mode} time domain ({len(runs)} runs)", error_model)


def _floor(noise: float, signal: np.ndarray) -> float:
    # Noise-free synthetic data give residuals at rounding level; keep the weights finite and comparable.
    return max(noise, 1e-9 * float(np.sqrt(np.mean(signal * signal))) + 1e-15)


# -- combined per-axis fit ------------------------------------------------------------------------------
def combined_axis_fit(campaign: Campaign, axis: str, error_model: str = "runs") -> Fit | None:
    """Weighted least squares over every test on ``axis`` (``x``, ``y``, ``z`` or ``yaw``).

    Columns (acceleration, linear, quadratic). Columns no test excites (e.g. added mass with towing only)
    are left out; returns None when the axis has no test at all.
    """
    mode = AXIS_MODES[axis]
    names = PMM_COEFFICIENTS[mode]
    blocks: list[tuple[np.ndarray, np.ndarray, float, bool]] = []
    sources = []
    if axis == "yaw":
        for test in campaign.rotating_arm:
            fit = fit_rotating_arm(test)
            r = test.yaw_rate
            sigma = _floor(fit.residual_rms * math.sqrt(fit.n / (fit.n - 2)), test.moment)
            blocks.append((np.column_stack([np.zeros_like(r), r, r * np.abs(r)]), test.moment, sigma, False))
            sources.append(f"rotating arm ({test.file})")
    else:
        for test in campaign.towing:
            if test.axis != axis:
                continue
            fit = fit_towing(test)
            u = test.speed
            sigma = _floor(fit.residual_rms * math.sqrt(fit.n / (fit.n - 2)), test.force)
            blocks.append((np.column_stack([np.zeros_like(u), u, u * np.abs(u)]), test.force, sigma, False))
            sources.append(test.label)
    runs = [r for r in campaign.pmm if r.mode == mode]
    for run in runs:
        blocks.append((pmm_regressors(run), run.load, _floor(harmonic_fit(run).noise_rms, run.load), True))
    if runs:
        sources.append(f"pmm {mode} ({len(runs)} runs)")
    if not blocks:
        return None
    A = np.vstack([b[0] for b in blocks])
    keep = [j for j in range(3) if np.any(A[:, j] != 0.0)]
    return run_blocks_fit([(b[0][:, keep], b[1], b[2], b[3]) for b in blocks], tuple(names[j] for j in keep),
                          f"combined {axis}: " + ", ".join(sources), error_model)


# -- the whole estimate -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Finding:
    """One plausibility problem of an estimate.

    Attributes:
        name: The coefficient or fit it concerns.
        kind: ``"sign"``, ``"r2"``, ``"disagreement"`` or ``"non-finite"``.
        message: One line naming the culprit and the numbers.
    """

    name: str
    kind: str
    message: str


@dataclass
class EstimationReport:
    """Everything an estimate computed, for the CLI's report and plots."""

    method: str
    fits: dict[str, Fit] = field(default_factory=dict)           # by label
    harmonics: dict[str, list[Harmonics]] = field(default_factory=dict)  # by PMM mode
    chosen: dict[str, str] = field(default_factory=dict)         # coefficient -> label of the fit it came from
    from_prior: list[str] = field(default_factory=list)
    warnings: list[Finding] = field(default_factory=list)        # from :func:`plausibility`

    def summary(self) -> dict[str, Any]:
        """Plain-data summary."""
        return {"method": self.method, "fits": {k: f.summary() for k, f in self.fits.items()},
                "chosen": self.chosen, "from_prior": self.from_prior,
                "warnings": [{"name": w.name, "kind": w.kind, "message": w.message} for w in self.warnings]}


#: Fits whose estimates are biased by construction (the quadratic leak) or repeat other fits' data; they take no
#: part in the cross-source agreement check.
_NOT_COMPARED = ("harmonic (quadrature)", "combined", "steady")
#: Significance of a wrong sign and of a disagreement between sources, in standard errors.
SIGNIFICANCE = 3.0


def plausibility(result: CoefficientSet | None, report: EstimationReport) -> list[Finding]:
    """Physically implausible parts of an estimate, by name.

    * a damping derivative that is positive, or an added-mass derivative that is positive, in the result or
      (by more than :data:`SIGNIFICANCE` standard errors) in any single fit;
    * a fit whose R^2 is far below the others' (below ``min(0.9, median - 0.05)``);
    * two sources of one coefficient (towing per direction, rotating arm, PMM time domain, PMM in-phase
      harmonic) that disagree by more than :data:`SIGNIFICANCE` combined standard errors - more where a
      source has few points (Student t) or many pairs are compared (Bonferroni at 1 %);
    * a non-finite estimate or standard error.
    """
    found: list[Finding] = []
    for label, fit in report.fits.items():
        for name, value, std in zip(fit.names, fit.values, fit.std):
            if not (math.isfinite(value) and math.isfinite(std)):
                found.append(Finding(name, "non-finite", f"{label}: {name} = {value!r} +- {std!r} is not finite"))
            elif value > SIGNIFICANCE * std and value > 0:
                kind = "added-mass" if name.endswith("dot") else "damping"
                found.append(Finding(name, "sign", f"{label}: {name} = {value:+.4g} (std {std:.2g}) has the wrong "
                                                   f"sign for a {kind} derivative (expected <= 0)"))
    if result is not None:
        for name in HYDRODYNAMIC_NAMES:
            if name.endswith("dot") and getattr(result, name) > 0:
                found.append(Finding(name, "sign", f"result: {name} = {getattr(result, name):+.4g} > 0: negative "
                                                   "added mass is implausible for a submerged body"))
    r2 = {label: fit.r2 for label, fit in report.fits.items() if "quadrature" not in label}  # leak: by design
    if len(r2) >= 2:
        median = float(np.median(list(r2.values())))
        bound = min(0.9, median - 0.05)
        for label, value in r2.items():
            if not math.isfinite(value) or value < bound:
                found.append(Finding(label, "r2", f"{label}: R^2 = {value:.4f}, far below the other fits "
                                                  f"(median {median:.4f})"))
    sources: dict[str, list[tuple[str, float, float]]] = {}
    for label, fit in report.fits.items():
        if any(tag in label for tag in _NOT_COMPARED):
            continue
        for name, value, std in zip(fit.names, fit.values, fit.std):
            sources.setdefault(name, []).append((label, float(value), float(std)))
    pairs = [(name, entries[i], entries[j]) for name, entries in sources.items()
             for i in range(len(entries)) for j in range(i + 1, len(entries))]
    for name, (la, a, sa), (lb, b, sb) in pairs:
        # >= 3 standard errors, and more where the standard errors rest on few points (Student t) or many
        # pairs are compared (Bonferroni): an honest campaign is flagged in about 1 % of cases
        dof = max(min(report.fits[la].n, report.fits[lb].n) - len(report.fits[la].names), 1)
        bound = max(SIGNIFICANCE, float(stats.t.ppf(1.0 - 0.005 / len(pairs), dof)))
        gap = abs(a - b)
        if gap > bound * math.hypot(sa, sb) and gap > 1e-6 * max(abs(a), abs(b)):
            found.append(Finding(name, "disagreement",
                                 f"{name}: {la} gives {a:.4g} +- {sa:.2g} but {lb} gives {b:.4g} +- {sb:.2g} "
                                 f"({gap / math.hypot(sa, sb):.1f} standard errors apart, bound {bound:.1f})"))
    return found


def estimate(campaign: Campaign, prior: CoefficientSet | None = None, method: str = "combined",
             name: str | None = None, error_model: str = "runs") -> tuple[CoefficientSet, EstimationReport]:
    """Estimate a coefficient set from a campaign.

    Args:
        campaign: A parsed campaign (:func:`coefficients.campaign.load_campaign`).
        prior: Supplies coefficients no test determines (and width/height if the campaign lacks them).
        method: ``"combined"`` or ``"paper"`` (module docstring).
        name: Name of the new set (default: the campaign's vehicle name).
        error_model: ``"runs"`` (default: per-run offsets and AR(1) prewhitening, :func:`run_blocks_fit`) or
            ``"independent"`` (every sample independent; the model before issue 14, for comparison).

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
            report.fits[f"pmm {mode} time domain"] = fit_pmm_time_domain(runs, error_model)

    if method == "combined":
        for axis in AXIS_MODES:
            fit = combined_axis_fit(campaign, axis, error_model)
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
        report.warnings = plausibility(None, report)
        why = "; ".join(w.message for w in report.warnings[:3])
        raise CoefficientError(f"the estimate is not a valid coefficient set: {exc}" + (f" ({why})" if why else "")
                               ) from None
    report.warnings = plausibility(result, report)
    return result, report
