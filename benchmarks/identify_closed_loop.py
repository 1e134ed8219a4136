"""Closed-loop check of identification (issue 14): NMPC with an identified set vs NMPC with the true set.

A held-out random vehicle, a noisy 10-minute log (the study's: DVL 0.04 m/s, depth 0.1 m, heading 3 deg, gyro
0.01 rad/s, an unknown OU sway force 2 N / 5 s), output error from ``hong2022``; then NMPC with the identified set
and NMPC with the true set (the oracle) on the true plant, StationKeeping-v2, the same seeds. Prints mean return and
RMS distance of both and their relative differences (the slow test
``tests/test_identify.py::test_nmpc_with_the_identified_set_performs_like_the_oracle`` asserts <= 5 %).

    python benchmarks/identify_closed_loop.py [--episodes 3] [--design multisine|steps]
"""

from __future__ import annotations

import argparse
import sys

import gymnasium as gym
import numpy as np

import auv_env  # noqa: F401 - registers the ids
import coefficients
from agents.evaluate import run_episodes
from agents.mpc import MPCController
from auv_env import identification as idn


def main(argv: list[str] | None = None) -> int:
    """Identify, then compare the two NMPCs."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--design", choices=idn.DESIGNS, default="multisine", help="the log's manoeuvre")
    parser.add_argument("--seed", type=int, default=7, help="the vehicle (10000 + seed) and the log's noise")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        print("error: --episodes must be >= 1", file=sys.stderr)
        return 2
    truth = idn.random_vehicle(10_000 + args.seed)
    log = idn.exciting_rollout(truth, duration=600.0, dt=0.2, seed=args.seed, disturbance=idn.STUDY_DISTURBANCE,
                               substeps=4, design=args.design, **idn.STUDY_EXCITATION)
    noisy = idn.add_navigation_noise(log, np.random.default_rng(args.seed))
    result = idn.output_error(noisy, truth, start=coefficients.load("hong2022"))
    identified = idn.identified_set(result, truth, "identified", "noisy log")
    print("identified vs truth: " + ", ".join(f"{n} {result.values[n] / getattr(truth, n) - 1:+.1%}"
                                              for n in coefficients.HYDRODYNAMIC_NAMES))
    env = gym.make("auv_env/StationKeeping-v2", coefficients=truth)
    scores = {}
    for label, model in (("identified", identified), ("oracle", truth)):
        rows = run_episodes(MPCController(env, coefficients=model), env, episodes=args.episodes, seed=100)["rows"]
        scores[label] = (float(np.mean([r["return"] for r in rows])), float(np.mean([r["rms_distance"] for r in rows])))
        print(f"{label:10s} return {scores[label][0]:9.2f}  RMS distance {scores[label][1]:.4f} m")
    (ret_id, rms_id), (ret_or, rms_or) = scores["identified"], scores["oracle"]
    print(f"identified vs oracle: return {(ret_id - ret_or) / abs(ret_or):+.2%}, RMS distance "
          f"{(rms_id - rms_or) / rms_or:+.2%} ({args.episodes} episodes, seeds 100-{99 + args.episodes})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
