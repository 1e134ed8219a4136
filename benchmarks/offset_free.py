"""What the MPC's estimators buy: offset-free MPC on StationKeeping, adaptive (RLS) MPC on a mismatch sweep.

    python benchmarks/offset_free.py [--episodes 10] [--mismatch-episodes 4] [--skip-offset-free] [--skip-mismatch]

Offset-free: RMS distance and heading with and without the disturbance estimate, under the default disturbance and
current and under a strong constant sway force. Mismatch sweep (DepthHeading, plants randomised by +/- p on all 12
hydrodynamic coefficients, no disturbance): the nominal NMPC, the adaptive NMPC (``adaptive=True``) and the oracle
NMPC (the plant's true coefficients, ``oracle=True``) on the same seeds. Every run goes through
``agents.evaluate.evaluate`` (i.e. ``run_episodes``).
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

from agents.evaluate import evaluate


def offset_free(episodes: int) -> None:
    """Print the offset-free comparison."""
    cases = {"default (OU sway 2 N, Gauss-Markov current 0.15 m/s)": {},
             "constant sway force 6 N, no current": {"disturbance": {"kind": "constant", "low": 6.0, "high": 6.0},
                                                     "current": None}}
    print("| case | offset-free | success | RMS distance (m) | RMS heading (rad) |")
    print("| --- | --- | --- | --- | --- |")
    for name, kwargs in cases.items():
        for flag in (False, True):
            r = evaluate("mpc", "auv_env/StationKeeping-v2", episodes, 10_000, None, kwargs, {"offset_free": flag})
            rows = r["rows"]
            distance = np.mean([x["rms_distance"] for x in rows])
            heading = np.mean([x["rms_heading"] for x in rows])
            print(f"| {name} | {flag} | {r['success_rate']:.0%} | {distance:.2f} | {heading:.2f} |", flush=True)


def mismatch(episodes: int, levels: list[float]) -> None:
    """Print the mismatch sweep: nominal vs adaptive vs oracle NMPC."""
    print("| mismatch p | NMPC | success | RMS depth (m) | RMS heading (rad) | RMS speed (m/s) | return |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    variants = {"nominal": {}, "adaptive (RLS)": {"adaptive": True}, "oracle (true set)": {"oracle": True}}
    for p in levels:
        for name, options in variants.items():
            r = evaluate("mpc", "auv_env/DepthHeading-v3", episodes, 20_000, p, {"disturbance": None}, options,
                         max_episode_steps=300)
            rows = r["rows"]
            cells = [np.mean([x[k] for x in rows]) for k in ("rms_depth", "rms_heading", "rms_speed", "return")]
            print(f"| {p:.1f} | {name} | {r['success_rate']:.0%} | {cells[0]:.3f} | {cells[1]:.3f} | {cells[2]:.3f} "
                  f"| {cells[3]:.1f} |", flush=True)


def main() -> None:
    """Run the selected tables."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--mismatch-episodes", type=int, default=4)
    parser.add_argument("--levels", type=float, nargs="+", default=[0.2, 0.4])
    parser.add_argument("--skip-offset-free", action="store_true")
    parser.add_argument("--skip-mismatch", action="store_true")
    args = parser.parse_args()
    if not args.skip_offset_free:
        offset_free(args.episodes)
    if not args.skip_mismatch:
        mismatch(args.mismatch_episodes, args.levels)


if __name__ == "__main__":
    main()
