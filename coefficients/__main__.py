"""Command line: ``python -m coefficients {estimate, synthesize, reproduce, identify, show} ...``.

Examples::

    python -m coefficients synthesize --set hong2022 -o my_campaign --noise 0.02 --seed 1
    python -m coefficients estimate my_campaign -o my_vehicle.toml --plots my_plots
    python -m coefficients show my_vehicle.toml --speed 0.5
    python -m coefficients identify --rollout --set hong2022 -o identified.toml
    python -m coefficients identify LOG.csv --method output-error --set hong2022 -o identified.toml
    python -m coefficients reproduce -o reproduce_output

A user mistake (a bad path, a file where a folder is expected, a malformed file, a bad number, an output that
exists) prints one line ``error: ...`` on stderr and exits with status 2 before anything is written; outputs are
never overwritten. This module is an application entry point: it may import ``auv_env`` (trajectory
identification lives there), the library modules of ``coefficients`` never do.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path
from typing import Any, NoReturn

import coefficients
from coefficients import prime
from coefficients.schema import HYDRODYNAMIC_NAMES, UNITS, CoefficientError, CoefficientSet


class _UsageError(Exception):
    """An argparse usage error, reported as one line."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, no usage block
        raise _UsageError(message)


def _table(rows: list[list[str]]) -> str:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths)) for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


# -- argument checks (all run before any work or output) ------------------------------------------------------
def _number(option: str, low: float | None = None, low_open: bool = False, high: float | None = None,
            high_open: bool = False) -> Any:
    """An argparse type: a finite float within bounds; the message names the option."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{option} must be a number, got {text!r}") from None
        bad = not math.isfinite(value)
        bad |= low is not None and (value <= low if low_open else value < low)
        bad |= high is not None and (value >= high if high_open else value > high)
        if bad:
            lo = "" if low is None else f"{'>' if low_open else '>='} {low:g}"
            hi = "" if high is None else f"{'<' if high_open else '<='} {high:g}"
            bounds = " and ".join(x for x in (lo, hi) if x)
            raise argparse.ArgumentTypeError(f"{option} must be a finite number {bounds}, got {text!r}")
        return value
    return parse


def _new_path(path: str, option: str, suffix: str | None = None) -> Path:
    """An output path that does not exist yet and whose parent is not a file (nothing is ever overwritten)."""
    out = Path(path)
    if out.exists() or out.is_symlink():
        raise CoefficientError(f"{option}: {out} already exists; refusing to overwrite it (choose a new path)")
    if suffix is not None and out.suffix != suffix:
        raise CoefficientError(f"{option}: {out} must end in {suffix}")
    for parent in out.parents:
        if parent.exists():
            if not parent.is_dir():
                raise CoefficientError(f"{option}: {parent} is a file, not a folder")
            if not os.access(parent, os.W_OK):
                raise CoefficientError(f"{option}: cannot write into {parent} (permission denied)")
            break
    return out


def _existing_file(path: str, option: str) -> Path:
    p = Path(path)
    if not p.exists():
        raise CoefficientError(f"{option}: {p} does not exist")
    if not p.is_file():
        raise CoefficientError(f"{option}: {p} is a directory, expected a file")
    return p


def _distinct(*paths: Path | None) -> None:
    seen: dict[Path, int] = {}
    for p in paths:
        if p is None:
            continue
        key = p.resolve()
        if key in seen:
            raise CoefficientError(f"{p} is given twice as an output")
        seen[key] = 1


def _write_text_new(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("x", encoding="utf-8") as handle:  # exclusive: never overwrite
        handle.write(text)


# -- show -------------------------------------------------------------------------------------------------------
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


def _show(args: argparse.Namespace) -> int:
    print(show_text(coefficients.load(args.set), args.speed))
    return 0


# -- estimate ---------------------------------------------------------------------------------------------------
def _estimate(args: argparse.Namespace) -> int:
    from coefficients.campaign import load_campaign
    from coefficients.estimation import estimate

    out = _new_path(args.output, "-o/--output", ".toml")
    report_path = _new_path(str(out.with_suffix(".json")), "-o/--output (its JSON report)")
    plots = _new_path(args.plots, "--plots") if args.plots else None
    _distinct(out, report_path, plots)
    if args.name is not None and not args.name.strip():
        raise CoefficientError("--name must not be empty")
    prior = coefficients.load(args.prior) if args.prior else None
    campaign = load_campaign(args.campaign)
    result, report = estimate(campaign, prior=prior, method=args.method, name=args.name)
    if args.strict and report.warnings:
        raise CoefficientError("implausible estimate (--strict), nothing written: "
                               + "; ".join(w.message for w in report.warnings))
    rows = [["coefficient", "estimate", "std error", "from"]]
    std = result.std_errors
    for n in HYDRODYNAMIC_NAMES:
        rows.append([n, f"{getattr(result, n):.5g}", f"{std[n]:.3g}" if n in std else "-", report.chosen[n]])
    text = json.dumps(report.summary(), indent=2)
    _write_text_new(out, coefficients.to_toml_text(result))
    _write_text_new(report_path, text)
    print(_table(rows))
    print("\nfits (R², residual RMS):")
    for label, fit in report.fits.items():
        print(f"  {label}: R² = {fit.r2:.5f}, RMS = {fit.residual_rms:.4g}, n = {fit.n}")
    if report.warnings:
        print(f"\nWARNING: {len(report.warnings)} plausibility problem(s) (--strict makes them an error):")
        for w in report.warnings:
            print(f"  [{w.kind}] {w.message}")
    else:
        print("\nplausibility: no problem found (signs, R², agreement between sources)")
    if plots is not None:
        from coefficients.plots import plot_estimate

        files = plot_estimate(campaign, report, result, plots)
        print(f"\n{len(files)} plot(s) written to {plots}")
    print(f"\nwrote {out} (and {report_path})")
    return 0


# -- synthesize -------------------------------------------------------------------------------------------------
def _synthesize(args: argparse.Namespace) -> int:
    from coefficients.synthesize import synthesize_to_folder

    folder = _new_path(args.output, "-o/--output")
    c = coefficients.load(args.set)
    synthesize_to_folder(c, folder, noise=args.noise, seed=args.seed, correlation=args.ar1, run_bias=args.run_bias)
    print(f"wrote a virtual captive-test campaign of {c.name!r} (noise {args.noise:g}, AR(1) {args.ar1:g}, "
          f"run bias {args.run_bias:g}) to {folder}")
    return 0


# -- reproduce --------------------------------------------------------------------------------------------------
def _reproduce(args: argparse.Namespace) -> int:
    from coefficients.reproduce import reproduce

    folder = _new_path(args.output, "-o/--output")
    report = reproduce(folder)
    print(f"wrote {report}")
    return 0


# -- identify ---------------------------------------------------------------------------------------------------
def _identify(args: argparse.Namespace) -> int:
    from auv_env import identification as idn  # an application may use auv_env; the library may not

    out = _new_path(args.output, "-o/--output", ".toml")
    save = _new_path(args.save_log, "--save-log", ".csv") if args.save_log else None
    _distinct(out, save)
    if args.rollout and args.log:
        raise CoefficientError("identify: give either a LOG file or --rollout, not both")
    if not args.rollout and not args.log:
        raise CoefficientError("identify: give a LOG file or --rollout")
    if args.rollout and args.dt > args.duration:
        raise CoefficientError(f"--dt ({args.dt:g} s) must not exceed --duration ({args.duration:g} s)")
    if save is not None and not args.rollout:
        raise CoefficientError("--save-log needs --rollout")
    log_path = _existing_file(args.log, "LOG") if args.log else None
    if args.name is not None and not args.name.strip():
        raise CoefficientError("--name must not be empty")
    vehicle = coefficients.load(args.set)
    start = coefficients.load(args.start) if args.start not in (None, "equation-error") else None
    if args.rollout:
        log = idn.exciting_rollout(vehicle, duration=args.duration, dt=args.dt, seed=args.seed, design=args.design)
        source = f"identified ({args.method}) from an exciting rollout of {vehicle.name} ({args.design}, " \
                 f"{args.duration:g} s)"
    else:
        log = idn.load_log(log_path)
        source = f"identified ({args.method}) from trajectory log {log_path}"
    if args.method == "equation-error":
        result = idn.equation_error(log, vehicle)
    else:
        if start is None and args.start == "equation-error":
            ee = idn.equation_error(log, vehicle)
            try:
                start = idn.identified_set(ee, vehicle, "start", "equation-error start")
            except CoefficientError as exc:
                raise CoefficientError(f"--start equation-error: the equation-error estimate is not a valid "
                                       f"starting set ({exc}); give --start SET") from None
        result = idn.output_error(log, vehicle, start=start or vehicle, segment_duration=args.segment,
                                  disturbance=None if args.disturbance == "none" else args.disturbance,
                                  current=args.current)
    undetermined = result.identifiability.undetermined()
    if args.strict and undetermined:
        raise CoefficientError(f"identify (--strict): the log does not determine {undetermined} "
                               f"(relative std > {idn.MAX_RELATIVE_STD:.0%}), nothing written")
    c = idn.identified_set(result, vehicle, args.name or f"{vehicle.name}_identified", source)
    if save is not None:
        idn.save_log(log, save)
    _write_text_new(out, coefficients.to_toml_text(c))
    ok = result.identifiable()
    rows = [["coefficient", "identified", "std error", "relative", "determined"]]
    for n in HYDRODYNAMIC_NAMES:
        rel = result.identifiability.relative_std[n]
        rows.append([n, f"{result.values[n]:.5g}", f"{result.std[n]:.3g}", f"{rel:.2%}", "yes" if ok[n] else "NO"])
    print(f"method: {result.method}")
    print(_table(rows))
    print(f"\n{result.samples} samples; condition number of the correlation-scaled Fisher information "
          f"{result.condition_number:.3g}; R² " + ", ".join(f"{k} {v:.6f}" for k, v in result.fit.items()))
    if undetermined:
        print(f"WARNING: the log does not determine {undetermined} (relative std > {idn.MAX_RELATIVE_STD:.0%}); "
              "excite those motions more (identify --rollout shows a manoeuvre that does)")
    if save is not None:
        print(f"wrote the exciting rollout to {save}")
    print(f"wrote {out}")
    return 0


# -- parser -----------------------------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    """The argument parser (subcommands)."""
    parser = _Parser(prog="python -m coefficients", description=__doc__,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("estimate", help="captive-test campaign -> coefficient set")
    p.add_argument("campaign", help="campaign folder (campaign.toml + CSV files)")
    p.add_argument("-o", "--output", required=True, help="new output TOML (a JSON report is written beside it)")
    p.add_argument("--prior", help="set supplying coefficients no test determines")
    p.add_argument("--plots", help="new folder for fit plots")
    p.add_argument("--method", choices=("combined", "paper"), default="combined")
    p.add_argument("--name", help="name of the new set (default: the campaign's vehicle name)")
    p.add_argument("--strict", action="store_true", help="a plausibility problem is an error (exit 2)")
    p.set_defaults(func=_estimate)
    p = sub.add_parser("synthesize", help="virtual captive tests from a coefficient set")
    p.add_argument("--set", required=True, help="set name or TOML path")
    p.add_argument("-o", "--output", required=True, help="new campaign folder to write")
    p.add_argument("--noise", type=_number("--noise", 0.0), default=0.0,
                   help="relative Gaussian noise (0.02 = 2 %% of RMS load)")
    p.add_argument("--ar1", type=_number("--ar1", 0.0, high=1.0, high_open=True), default=0.0,
                   help="AR(1) coefficient of the noise within a PMM run (0 = white)")
    p.add_argument("--run-bias", type=_number("--run-bias", 0.0), default=0.0,
                   help="relative standard deviation of a constant load offset per run")
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=_synthesize)
    p = sub.add_parser("reproduce", help="report: the seed paper's tables re-estimated and compared")
    p.add_argument("-o", "--output", default="reproduce_output", help="new folder for the report")
    p.set_defaults(func=_reproduce)
    p = sub.add_parser("identify", help="identification from a trajectory log (format: auv_env.identification)")
    p.add_argument("log", nargs="?", help="CSV log (time, u, v, w, r, z, psi, tau_X, tau_Z, tau_N or thrust_*)")
    p.add_argument("-o", "--output", required=True, help="new output TOML")
    p.add_argument("--set", default="hong2022", help="vehicle data (mass, I_z, W, B, size) and rollout plant")
    p.add_argument("--method", choices=("equation-error", "output-error"), default="equation-error",
                   help="equation error: fast, exact on clean logs; output error: for noisy logs")
    p.add_argument("--start", default=None,
                   help="output error: starting set (name or TOML) or 'equation-error' (default: --set)")
    p.add_argument("--segment", type=_number("--segment", 0.0, low_open=True), default=3.0,
                   help="output error: shooting segment length (s)")
    p.add_argument("--disturbance", choices=("none", "constant", "segment", "ramp"), default="ramp",
                   help="output error: sway disturbance model (one constant, one per segment, or linear in time "
                        "within each segment)")
    p.add_argument("--current", action="store_true", help="output error: estimate a constant current")
    p.add_argument("--rollout", action="store_true", help="generate an exciting multi-sine rollout from the env")
    p.add_argument("--duration", type=_number("--duration", 0.0, low_open=True, high=86400.0), default=240.0)
    p.add_argument("--dt", type=_number("--dt", 0.0, low_open=True, high=10.0), default=0.02)
    p.add_argument("--design", choices=("multisine", "steps"), default="multisine",
                   help="--rollout manoeuvre: multi-sines, or random steps held 1.5-6 s (tighter turns, faster heave)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--save-log", help="write the generated rollout log here (new .csv)")
    p.add_argument("--name")
    p.add_argument("--strict", action="store_true", help="a coefficient the log does not determine is an error")
    p.set_defaults(func=_identify)
    p = sub.add_parser("show", help="a set as a table, dimensional and primed")
    p.add_argument("set", help="set name or TOML path")
    p.add_argument("--speed", type=_number("--speed", 0.0, low_open=True), default=1.0,
                   help="reference speed U of the prime system (m/s)")
    p.set_defaults(func=_show)
    return parser


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (2 on a user mistake, with one line on stderr)."""
    try:
        args = build_parser().parse_args(argv)
        return args.func(args)
    except _UsageError as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
    except CoefficientError as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
    except OSError as exc:  # e.g. a disk or permission problem while writing
        print(f"error: {_one_line(exc.strerror or exc)}" + (f": {exc.filename}" if exc.filename else ""),
              file=sys.stderr)
    return 2


if __name__ == "__main__":
    raise SystemExit(main())
