"""Robustness table: trained policies (and the baselines) evaluated at several plant perturbations.

    python benchmarks/robustness.py RUN_DIR [RUN_DIR ...] [--perturbations 0 0.2 0.4] [--episodes 20]
        [--baselines mpc pid]

Every controller meets the same seeds at each perturbation (``agents.evaluate``).
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

from agents.evaluate import evaluate
from agents.training import run_environment


def main() -> None:
    """Print a markdown table of success rate and return per controller and perturbation."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--perturbations", type=float, nargs="+", default=[0.0, 0.2, 0.4])
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--baselines", nargs="*", default=["mpc", "pid"])
    args = parser.parse_args()
    env_id, env_kwargs = run_environment(args.runs[0])
    env_kwargs = {k: v for k, v in env_kwargs.items() if k not in ("perturbation", "randomization")}
    header = " | ".join(f"p = {p:g}" for p in args.perturbations)
    print(f"{env_id}, success rate (mean return) over {args.episodes} fixed seeds\n")
    print(f"| controller | {header} |")
    print("| --- |" + " --- |" * len(args.perturbations))
    for spec in [*args.runs, *args.baselines]:
        cells = []
        for p in args.perturbations:
            result = evaluate(spec, env_id, args.episodes, 10_000, p or None, env_kwargs)
            cells.append(f"{result['success_rate']:.0%} ({result['summary']['return'][0]:.1f})")
        print(f"| {spec} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
