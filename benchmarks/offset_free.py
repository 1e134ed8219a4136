"""What offset-free MPC buys on StationKeeping: RMS distance with and without the disturbance estimate.

    python benchmarks/offset_free.py [--episodes 10]
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

from agents.evaluate import evaluate


def main() -> None:
    """Print the comparison for the default disturbance/current and for a strong constant sway force."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--episodes", type=int, default=10)
    args = parser.parse_args()
    cases = {"default (OU sway 2 N, Gauss-Markov current 0.15 m/s)": {},
             "constant sway force 6 N, no current": {"disturbance": {"kind": "constant", "low": 6.0, "high": 6.0},
                                                     "current": None}}
    print("| case | offset-free | success | RMS distance (m) | RMS heading (rad) |")
    print("| --- | --- | --- | --- | --- |")
    for name, kwargs in cases.items():
        for offset_free in (False, True):
            r = evaluate("mpc", "auv_env/StationKeeping-v0", args.episodes, 10_000, None, kwargs,
                         {"offset_free": offset_free})
            rows = r["rows"]
            distance = np.mean([x["rms_distance"] for x in rows])
            heading = np.mean([x["rms_heading"] for x in rows])
            print(f"| {name} | {offset_free} | {r['success_rate']:.0%} | {distance:.2f} | {heading:.2f} |", flush=True)


if __name__ == "__main__":
    main()
