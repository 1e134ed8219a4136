"""Fit plots for ``python -m coefficients estimate --plots DIR`` (data and fitted curves, cf. Figures 7, 10, 15)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from coefficients.campaign import PMM_COEFFICIENTS, TOWING_COEFFICIENTS, Campaign
from coefficients.estimation import EstimationReport, pmm_regressors
from coefficients.schema import CoefficientSet


def plot_estimate(campaign: Campaign, report: EstimationReport, result: CoefficientSet,
                  folder: str | os.PathLike[str]) -> list[Path]:
    """Write one PNG per test kind and axis; returns the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []

    def save(fig, name: str) -> None:
        fig.tight_layout()
        fig.savefig(out / name, dpi=100)
        plt.close(fig)
        files.append(out / name)

    for axis, (lin, quad) in TOWING_COEFFICIENTS.items():
        tests = [t for t in campaign.towing if t.axis == axis]
        if not tests:
            continue
        fig, ax = plt.subplots(figsize=(6, 4))
        for t in tests:
            ax.plot(t.speed, t.force, "o", ms=4, label=f"{t.label} ({t.file})")
        grid = np.linspace(min(t.speed.min() for t in tests), max(t.speed.max() for t in tests), 200)
        a, b = getattr(result, lin), getattr(result, quad)
        ax.plot(grid, a * grid + b * grid * np.abs(grid), "k-", label=f"estimate: {lin} = {a:.3g}, {quad} = {b:.3g}")
        ax.set(xlabel="speed (m/s)", ylabel="force (N)", title=f"towing, {axis} axis")
        ax.legend(fontsize=7)
        save(fig, f"towing_{axis}.png")
    if campaign.rotating_arm:
        fig, ax = plt.subplots(figsize=(6, 4))
        for t in campaign.rotating_arm:
            ax.plot(t.yaw_rate, t.moment, "o", ms=4, label=t.file)
        r = np.linspace(0, max(t.yaw_rate.max() for t in campaign.rotating_arm), 200)
        ax.plot(r, result.N_r * r + result.N_rr * r * np.abs(r), "k-",
                label=f"estimate: N_r = {result.N_r:.3g}, N_rr = {result.N_rr:.3g}")
        ax.set(xlabel="yaw rate r = U/R (rad/s)", ylabel="moment (N m)", title="rotating arm")
        ax.legend(fontsize=7)
        save(fig, "rotating_arm.png")
    for mode, harmonics in report.harmonics.items():
        acc, lin, _ = PMM_COEFFICIENTS[mode]
        fig, axes = plt.subplots(1, 3, figsize=(14, 4))
        x1 = np.array([-h.run.amplitude * h.run.omega ** 2 for h in harmonics])
        x2 = np.array([h.run.amplitude * h.run.omega for h in harmonics])
        axes[0].plot(x1, [h.Fs for h in harmonics], "o", label="in-phase amplitude")
        axes[0].plot(x1, getattr(result, acc) * x1, "k-", label=f"{acc} = {getattr(result, acc):.4g}")
        axes[0].set(xlabel="-a ω²", ylabel="F_s", title=f"PMM {mode}: added mass")
        coeffs = np.array([getattr(result, n) for n in PMM_COEFFICIENTS[mode]])
        model_fc = []
        for h in harmonics:  # first cosine harmonic of the estimated model, quadratic leak included
            w, t = h.run.omega, h.run.time
            basis = np.column_stack([np.ones_like(t), np.sin(w * t), np.cos(w * t)])
            model_fc.append(np.linalg.lstsq(basis, pmm_regressors(h.run) @ coeffs, rcond=None)[0][2])
        order = np.argsort(x2)
        axes[1].plot(x2, [h.Fc for h in harmonics], "o", label="quadrature amplitude (data)")
        axes[1].plot(x2[order], np.array(model_fc)[order], "kx--", label="estimated model (with quadratic leak)")
        axes[1].plot(x2[order], getattr(result, lin) * x2[order], "k:", label=f"{lin} a ω alone, {lin} = "
                     f"{getattr(result, lin):.4g}")
        axes[1].set(xlabel="a ω", ylabel="F_c", title=f"PMM {mode}: linear damping")
        run = max((h.run for h in harmonics), key=lambda r: r.amplitude * r.omega)
        model = pmm_regressors(run) @ np.array([getattr(result, n) for n in PMM_COEFFICIENTS[mode]])
        axes[2].plot(run.time, run.load, ".", ms=2, label=f"{run.file}")
        axes[2].plot(run.time, model, "k-", lw=1, label="estimated model")
        axes[2].set(xlabel="time (s)", ylabel="load", title=f"{run.frequency:g} Hz, a = {run.amplitude:g}")
        for ax in axes:
            ax.legend(fontsize=7)
        save(fig, f"pmm_{mode}.png")
    return files
