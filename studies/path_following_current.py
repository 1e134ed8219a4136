"""Which PathFollowing paths a strong current lets a controller finish (study parts 30 and 42): the current's direction.

    python studies/path_following_current.py [--study studies/mpc_vs_rl_part42.yaml] [--value 0.9]
        [--results studies/results/mpc_vs_rl_part42] [--controllers nmpc,los-pid,...]

Past 0.8 m/s every controller finishes the same few paths at every current speed (part 42). This script asks why:
for the study's PathFollowing current cell at ``--value`` (m/s) it resets the cell's env on each episode's seed
(``seed, seed + 1, ...``, the episodes the study ran) and measures the cosine between the episode's initial current
and the path's start-to-end direction (truth: the plant's ``current_value`` and the episode's ``reference``, for
analysis only; +1: the current runs along the path, -1: against it). The episodes' outcomes come from the study's
committed database (``--results``, read only): no controller is run, so no run folder is needed. Per controller it
prints, in three bins of that cosine (against: < 0, across: 0-0.5, along: > 0.5), the paths finished and the paths
lost (the episode ended on the task's failure, not out of time), and last Spearman's rank correlation (scipy) of
the cosine with success for each controller.
"""

from __future__ import annotations

import argparse
import math
import sqlite3
import sys
from pathlib import Path
from typing import Any

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
BINS = (("against", -1.0, 0.0), ("across", 0.0, 0.5), ("along", 0.5, 1.0))


def along_path_cosine(current_north: float, current_east: float, reference: dict[str, Any]) -> float:
    """Cosine between a current (V_N, V_E) and the path's start-to-end direction; NaN for a calm current."""
    speed = math.hypot(current_north, current_east)
    dx, dy = reference["wx"][-1] - reference["wx"][0], reference["wy"][-1] - reference["wy"][0]
    length = math.hypot(dx, dy)
    if speed < 1e-9 or length < 1e-9:
        return math.nan
    return (current_north * dx + current_east * dy) / (speed * length)


def bin_of(cosine: float) -> str:
    """The name of the bin a cosine falls in (the upper edge belongs to the bin above; 1.0 to ``along``)."""
    for name, low, high in BINS:
        if low <= cosine < high:
            return name
    return BINS[-1][0] if cosine >= BINS[-1][1] else BINS[0][0]


def main(argv: list[str] | None = None) -> int:
    """Measure each episode's current direction, join the stored outcomes and print the table."""
    from scipy import stats

    from agents.evaluate import UsageError, make_env
    from agents.study.spec import StudyError, study_from_dict

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--study", default=str(ROOT / "studies" / "mpc_vs_rl_part42.yaml"))
    parser.add_argument("--value", type=float, default=0.9, help="the current-speed cell (m/s; default 0.9)")
    parser.add_argument("--results", default=None, help="the study's results folder (default studies/results/<name>)")
    parser.add_argument("--controllers", default=None, help="comma-separated study controller names (default: all)")
    args = parser.parse_args(argv)
    try:
        path = Path(args.study)
        try:
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
        except (OSError, yaml.YAMLError) as exc:
            raise UsageError(f"--study {args.study}: cannot read it ({' '.join(str(exc).split())})") from None
        if not isinstance(data, dict) or not isinstance(data.get("controllers"), list):
            raise UsageError(f"--study {args.study}: not a study file (no controllers list)")
        # the cells' plants do not depend on the controllers: keep only LOS/PID, so no run folder is needed
        data = {**data, "controllers": [{"name": "los-pid", "type": "pid"}], "compare": []}
        data.pop("oracle", None)
        study = study_from_dict(data, str(path), path.parent)
        cells = [c for c in study.cells() if c.env.id.split("/")[-1].startswith("PathFollowing")
                 and c.stressor == "current.mean_speed" and float(c.value) == args.value]
        if not cells:
            raise UsageError(f"--value {args.value:g}: {args.study} has no PathFollowing current-speed cell at it")
        cell = cells[0]
        results = Path(args.results) if args.results else ROOT / "studies" / "results" / study.name
        database = results / "results.sqlite"
        if not database.is_file():
            raise UsageError(f"--results {results}: no results.sqlite there")
        with sqlite3.connect(f"file:{database}?mode=ro", uri=True) as conn:
            outcomes: dict[str, dict[int, tuple[float, float]]] = {}
            for name, episode, success, failed in conn.execute(
                    "SELECT controller, episode, success, failed FROM episodes WHERE env = ? AND scenario = ? AND "
                    "stressor = ? AND value = ?", (cell.env.name, cell.scenario, cell.stressor, cell.value)):
                outcomes.setdefault(name, {})[episode] = (success, failed)
        names = list(outcomes)
        if args.controllers is not None:
            picked = [n for n in args.controllers.split(",") if n]
            unknown = [n for n in picked if n not in outcomes]
            if unknown or not picked:
                raise UsageError(f"--controllers: {', '.join(unknown) or 'none given'}: not in {database} at this "
                                 f"cell (it has {', '.join(names) or 'none'})")
            names = picked
        if not names:
            raise UsageError(f"--results {results}: no episodes stored for the {args.value:g} m/s cell")
        env = make_env(cell.env.id, cell.env_kwargs, cell.env.max_episode_steps)
    except (UsageError, StudyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2

    episodes = sorted({e for rows in outcomes.values() for e in rows})
    cosine = {}
    for episode in episodes:
        env.reset(seed=study.seed + episode)
        plant = env.unwrapped
        cosine[episode] = along_path_cosine(float(plant.current_value[0]), float(plant.current_value[1]),
                                            plant.reference)
    env.close()
    counts = {name: sum(1 for e in episodes if bin_of(cosine[e]) == name) for name, _, _ in BINS}
    print(f"{study.name}, {cell.env.name}, current {args.value:g} m/s: {len(episodes)} episodes; current along the "
          "path's start-to-end direction: " + ", ".join(f"{n} {counts[n]}" for n, _, _ in BINS))
    print(f"{'controller':32s} " + " ".join(f"{n + ' finished / lost':>24s}" for n, _, _ in BINS) + "  Spearman")
    for name in names:
        rows = outcomes[name]
        cols = []
        for bin_name, _, _ in BINS:
            members = [rows[e] for e in rows if bin_of(cosine[e]) == bin_name]
            cols.append(f"{sum(s for s, _ in members):>4.0f} / {sum(f for _, f in members):3.0f} of {len(members):3d}")
        x = np.array([cosine[e] for e in rows])
        y = np.array([rows[e][0] for e in rows])
        rho = stats.spearmanr(x, y) if np.ptp(y) > 0.0 else None
        correlation = f"{rho.statistic:5.2f} (p = {rho.pvalue:.1g})" if rho else "undefined"
        print(f"{name:32s} " + " ".join(f"{c:>24s}" for c in cols) + f"  {correlation}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
