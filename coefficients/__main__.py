"""Command line: ``python -m coefficients {estimate, synthesize, reproduce, identify, show} ...``.

Examples::

    python -m coefficients synthesize --set hong2022 -o my_campaign --noise 0.02 --seed 1
    python -m coefficients estimate my_campaign -o my_vehicle.toml --plots my_plots
    python -m coefficients show my_vehicle.toml --speed 0.5
    python -m coefficients identify --rollout --set hong2022 -o identified.toml
    python -m coefficients reproduce -o reproduce_output
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import coefficients
from coefficients import prime
from coefficients.schema import HYDRODYNAMIC_NAMES, UNITS, CoefficientError, CoefficientSet


def _table(rows: list[list[str]]) -> str:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths)) for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def show_text(c: CoefficientSet, speed: float) -> str:
    """The set as a table: dimensional, standard error, primed (rho, L of the set, U = ``speed``)."""
    std = c.std_errors
    rows = [["coefficient", "value", "std error", "unit", f"primed (U = {speed:g} m/s)"]]
    for n in ("mass", "I_z", *HYDRODYNAMIC_NAMES):
        v = getattr(c, n)
        rows.append([n, f"{v:.6g}", f"{std[n]:.3g}" if n in std else "-", UNITS[n],
                     f"{prime.to_prime(v, n, c.density, c.length, speed):.5f}"])
    head = [f"set {c.name}: {c.source}",
            f"rho = {c.density} kg/m^3, L = {c.length} m, W = {c.weight} N, B = {c.buoyancy} N; "
            f"m11..m44 = {c.m11:.4g}, {c.m22:.4g}, {c.m33:.4g}, {c.m44:.4g}"]
    notes = [f"  {k}: {v}" for k, v in c.notes.items()]
    return "\n".join(head + ["", _table(rows)] + (["", "notes:", *notes] if notes else []))


def _estimate(args: argparse.Namespace) -> int:
    from coefficients.campaign import load_campaign
    from coefficients.estimation import estimate

    campaign = load_campaign(args.campaign)
    prior = coefficients.load(args.prior) if args.prior else None
    result, report = estimate(campaign, prior=prior, method=args.method, name=args.name)
    out = Path(args.output)
    result.to_toml(out)
    summary = report.summary()
    out.with_suffix(".json").write_text(json.dumps(summary, indent=2), encoding="utf-8")
    rows = [["coefficient", "estimate", "std error", "from"]]
    std = result.std_errors
    for n in HYDRODYNAMIC_NAMES:
        rows.append([n, f"{getattr(result, n):.5g}", f"{std[n]:.3g}" if n in std else "-", report.chosen[n]])
    print(_table(rows))
    print("\nfits (R², residual RMS):")
    for label, fit in report.fits.items():
        print(f"  {label}: R² = {fit.r2:.5f}, RMS = {fit.residual_rms:.4g}, n = {fit.n}")
    if args.plots:
        from coefficients.plots import plot_estimate

        files = plot_estimate(campaign, report, result, args.plots)
        print(f"\n{len(files)} plot(s) written to {args.plots}")
    print(f"\nwrote {out} (and {out.with_suffix('.json')})")
    return 0


def _synthesize(args: argparse.Namespace) -> int:
    from coefficients.synthesize import synthesize_to_folder

    c = coefficients.load(args.set)
    folder = synthesize_to_folder(c, args.output, noise=args.noise, seed=args.seed)
    print(f"wrote a virtual captive-test campaign of {c.name!r} (noise {args.noise:g}) to {folder}")
    return 0


def _reproduce(args: argparse.Namespace) -> int:
    from coefficients.reproduce import reproduce

    report = reproduce(args.output)
    print(f"wrote {report}")
    return 0


def _identify(args: argparse.Namespace) -> int:
    from coefficients.identify import exciting_rollout, identified_set, identify, load_log, save_log

    vehicle = coefficients.load(args.set)
    if args.rollout:
        log = exciting_rollout(vehicle, duration=args.duration, dt=args.dt, seed=args.seed)
        if args.save_log:
            save_log(log, args.save_log)
            print(f"wrote the exciting rollout to {args.save_log}")
        source = f"identified from an exciting rollout of {vehicle.name} (multi-sine, {args.duration:g} s)"
    else:
        if not args.log:
            raise CoefficientError("identify: give a LOG file or --rollout")
        log = load_log(args.log)
        source = f"identified from trajectory log {args.log}"
    result = identify(log, vehicle)
    c = identified_set(result, vehicle, args.name or f"{vehicle.name}_identified", source)
    c.to_toml(args.output)
    ok = result.identifiable()
    rows = [["coefficient", "identified", "std error", "relative", "identifiable"]]
    for n in HYDRODYNAMIC_NAMES:
        rel = result.std[n] / max(abs(result.values[n]), 1e-12)
        rows.append([n, f"{result.values[n]:.5g}", f"{result.std[n]:.3g}", f"{rel:.2%}", "yes" if ok[n] else "NO"])
    print(_table(rows))
    print(f"\n{result.samples} samples; condition number of the normalised design {result.condition_number:.3g}; "
          "R² " + ", ".join(f"{k} {v:.6f}" for k, v in result.r2.items()))
    print(f"wrote {args.output}")
    return 0


def _show(args: argparse.Namespace) -> int:
    print(show_text(coefficients.load(args.set), args.speed))
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (subcommands)."""
    parser = argparse.ArgumentParser(prog="python -m coefficients", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("estimate", help="captive-test campaign -> coefficient set")
    p.add_argument("campaign", help="campaign folder (campaign.toml + CSV files)")
    p.add_argument("-o", "--output", required=True, help="output TOML (a JSON report is written beside it)")
    p.add_argument("--prior", help="set supplying coefficients no test determines")
    p.add_argument("--plots", help="folder for fit plots")
    p.add_argument("--method", choices=("combined", "paper"), default="combined")
    p.add_argument("--name", help="name of the new set (default: the campaign's vehicle name)")
    p.set_defaults(func=_estimate)
    p = sub.add_parser("synthesize", help="virtual captive tests from a coefficient set")
    p.add_argument("--set", required=True, help="set name or TOML path")
    p.add_argument("-o", "--output", required=True, help="campaign folder to write")
    p.add_argument("--noise", type=float, default=0.0, help="relative Gaussian noise (0.02 = 2 %% of RMS load)")
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=_synthesize)
    p = sub.add_parser("reproduce", help="report: the seed paper's tables re-estimated and compared")
    p.add_argument("-o", "--output", default="reproduce_output")
    p.set_defaults(func=_reproduce)
    p = sub.add_parser("identify", help="equation-error identification from a trajectory log")
    p.add_argument("log", nargs="?", help="CSV log (time, x..r, tau_X, tau_Z, tau_N[, sway_disturbance])")
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--set", default="hong2022", help="vehicle data (mass, I_z, W, B, size) and rollout plant")
    p.add_argument("--rollout", action="store_true", help="generate an exciting multi-sine rollout from the env")
    p.add_argument("--duration", type=float, default=240.0)
    p.add_argument("--dt", type=float, default=0.02)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--save-log", help="write the generated rollout log here")
    p.add_argument("--name")
    p.set_defaults(func=_identify)
    p = sub.add_parser("show", help="a set as a table, dimensional and primed")
    p.add_argument("set", help="set name or TOML path")
    p.add_argument("--speed", type=float, default=1.0, help="reference speed U of the prime system (m/s)")
    p.set_defaults(func=_show)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (2 on a clear input error)."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except CoefficientError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
