"""Compare controllers across the MPC-vs-RL study's parts: the README's cross-part tables and paired statistics.

    python studies/compare_parts.py table --env PathFollowing --metric rms_cross_track [--parts 10-60]
    python studies/compare_parts.py families sac sac-moderate --env PathFollowing --metric rms_cross_track
    python studies/compare_parts.py controllers sac.PathFollowing.s0 los-pid --env PathFollowing \
        --metric rms_cross_track

The study ran in parts (README), and a comparison often needs rows from several of them: a family retrained in one
part against model-based controllers that ran the same episodes in others (episode *i* of a cell is seed *i* in
every part). This reads the committed databases of ``--parts`` (read only; default every part from 10 on) and keeps
each (controller, task, cell, episode) from the latest part that ran it, the rule of
``studies/robustness_curves.py``. A cell is ``nominal``/``hard``/... for a level, ``nominal/<stressor>=<value>`` for
a sweep point. ``--cells`` keeps the cells whose label contains one of its comma-separated pieces.

* ``table``: per family and cell, success pooled over the training seeds (the seeds' own range in brackets) / the
  median of ``--metric`` over the episodes.
* ``families A B``: per cell, each training seed of A against the same seed of B on the same episodes — its success
  rates, McNemar's exact test (``n10:n01``: episodes only A / only B succeeds, two-sided binomial p) and P(closer)
  (the probability that A's metric is below B's on an episode, ties one half) — and Mann-Whitney's two-sided test
  of the seeds' success rates (the families as samples of seeds).
* ``controllers A B``: McNemar and P(closer) with a 95 % percentile-bootstrap interval over the episodes
  (``agents.study.report.bootstrap_ci``).

P(closer) uses the episodes where both controllers have the metric (the RMS errors are recorded for every episode,
a time to goal only for successes). Mann-Whitney over 5 seeds against 5 cannot go below p = 0.0079. A user mistake
prints one ``error:`` line and exits with status 2.
"""

from __future__ import annotations

import argparse
import re
import sqlite3
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
from scipy import stats

from agents.study.report import bootstrap_ci, family
from auv_env.scenarios.levels import LEVELS

sys.path.insert(0, str(Path(__file__).resolve().parent))
from robustness_curves import RESULTS, TASKS, committed_parts, parse_parts

N_RESAMPLES = 2000
#: (controller, cell) -> {episode: (success, metric or None)}
Rows = dict[tuple[str, str], dict[int, tuple[float, float | None]]]


def cell_label(scenario: str, stressor: str, value: str) -> str:
    """``hard`` for a level, ``nominal/mismatch=3.0`` for a sweep point."""
    return f"{scenario}/{stressor}={value}" if stressor else scenario


def _cell_order(cell: str) -> tuple:
    level, _, point = cell.partition("/")
    stressor, _, value = point.partition("=")
    try:
        number: float = float(value)
    except ValueError:  # a preset name: after the numbers, by name (NaN would not order)
        number = float("inf")
    return (bool(point), LEVELS.index(level) if level in LEVELS else len(LEVELS), stressor, number, value)


def load_rows(parts: list[int], env: str, metric: str, results: Path = RESULTS) -> Rows:
    """The episodes of task ``env`` (e.g. ``PathFollowing``, any version), the latest part winning.

    Raises:
        ValueError: ``env`` is not a task, a part has no database, or ``metric`` is a non-numeric column.
    """
    if env not in TASKS:
        raise ValueError(f"--env: {env!r} is not a task; choose from {', '.join(TASKS)}")
    rows: Rows = {}
    for part in parts:
        database = results / f"mpc_vs_rl_part{part}" / "results.sqlite"
        if not database.is_file():
            raise ValueError(f"--parts: part {part} has no database ({database})")
        with sqlite3.connect(f"file:{database}?mode=ro", uri=True) as conn:
            columns = {row[1]: row[2].upper() for row in conn.execute("PRAGMA table_info(episodes)")}
            if columns.get(metric, "REAL") not in ("REAL", "INTEGER"):
                raise ValueError(f"--metric: {metric!r} is a {columns[metric]} column, not a measure")
            # a metric another task records is absent from a part that ran only this one: read it as missing
            selected = f'"{metric}"' if metric in columns else "NULL"
            for controller, scenario, stressor, value, episode, success, measured in conn.execute(
                    f"SELECT controller, scenario, stressor, value, episode, success, {selected} "
                    "FROM episodes WHERE env LIKE ?", (f"{env}-v%",)):
                rows.setdefault((controller, cell_label(scenario, stressor, value)), {})[episode] = (success, measured)
    return rows


def _episodes(rows: Rows, controller: str, cell: str) -> dict[int, tuple[float, float | None]]:
    return rows.get((controller, cell), {})


def seed_of(controller: str) -> int | None:
    """The training seed of ``<variant>.<task>.s<seed>``; None for a model-based controller."""
    match = re.search(r"\.s(\d+)$", controller)
    return int(match.group(1)) if match else None


def mcnemar(a: dict, b: dict) -> tuple[int, int, float]:
    """(episodes only A succeeds, only B succeeds, exact two-sided p) on the episodes both ran."""
    shared = a.keys() & b.keys()
    only_a = sum(1 for e in shared if a[e][0] and not b[e][0])
    only_b = sum(1 for e in shared if b[e][0] and not a[e][0])
    p = stats.binomtest(only_a, only_a + only_b).pvalue if only_a + only_b else 1.0
    return only_a, only_b, float(p)


def closer(a: dict, b: dict) -> np.ndarray:
    """Per shared episode with both metrics: 1 where A's metric is lower, 0.5 on a tie, 0 where higher."""
    pairs = [(a[e][1], b[e][1]) for e in sorted(a.keys() & b.keys())
             if a[e][1] is not None and b[e][1] is not None]
    return np.array([1.0 if x < y else 0.5 if x == y else 0.0 for x, y in pairs])


def _rate(episodes: dict) -> float:
    return float(np.mean([v[0] for v in episodes.values()])) if episodes else float("nan")


def _median(episodes: dict) -> float:
    values = [v[1] for v in episodes.values() if v[1] is not None and np.isfinite(v[1])]
    return float(np.median(values)) if values else float("nan")


def _cells(rows: Rows, pieces: list[str]) -> list[str]:
    cells = {k for _, k in rows}
    return sorted((c for c in cells if not pieces or any(p in c for p in pieces)), key=_cell_order)


def family_table(rows: Rows, cells: list[str], digits: int = 2) -> str:
    """Markdown: success pooled over the seeds (their range) / median metric, per family and cell."""
    by_family: dict[str, set[str]] = defaultdict(set)
    for controller, _ in rows:
        by_family[family(controller)].add(controller)
    lines = ["| family | " + " | ".join(cells) + " |", "| --- " * (len(cells) + 1) + "|"]
    for name in sorted(by_family):
        entries = []
        for cell in cells:
            runs = [_episodes(rows, c, cell) for c in sorted(by_family[name])]
            runs = [r for r in runs if r]
            if not runs:
                entries.append("—")
                continue
            pooled = {(i, e): v for i, r in enumerate(runs) for e, v in r.items()}
            text = f"{100 * _rate(pooled):.0f}%"
            rates = [100 * _rate(r) for r in runs]
            if len(runs) > 1 and round(min(rates)) != round(max(rates)):
                text += f" ({min(rates):.0f}–{max(rates):.0f})"
            entries.append(f"{text} / {_median(pooled):.{digits}f}")
        lines.append(f"| {name} | " + " | ".join(entries) + " |")
    return "\n".join(lines)


def compare_families(rows: Rows, cells: list[str], a: str, b: str) -> str:
    """Markdown: per cell and training seed, A's seed against B's same seed; Mann-Whitney over the seeds."""
    runs = defaultdict(dict)
    for controller, _ in rows:
        if family(controller) in (a, b) and seed_of(controller) is not None:
            runs[family(controller)][seed_of(controller)] = controller
    seeds = sorted(runs[a].keys() & runs[b].keys())
    if not seeds:
        raise ValueError(f"families {a!r} and {b!r} share no training seed in these parts")
    lines = ["| cell | Mann-Whitney p | " + " | ".join(f"s{s}: A / B, n10:n01 (p), P(closer)" for s in seeds) + " |",
             "| --- " * (len(seeds) + 2) + "|"]
    for cell in cells:
        entries, rates_a, rates_b = [], [], []
        for s in seeds:
            ea, eb = _episodes(rows, runs[a][s], cell), _episodes(rows, runs[b][s], cell)
            if not ea or not eb:
                entries.append("—")
                continue
            rates_a.append(_rate(ea))
            rates_b.append(_rate(eb))
            n10, n01, p = mcnemar(ea, eb)
            share = closer(ea, eb)
            entries.append(f"{100 * rates_a[-1]:.0f} / {100 * rates_b[-1]:.0f} %, {n10}:{n01} ({p:.2g}), "
                           f"{share.mean() if share.size else float('nan'):.2f}")
        if not rates_a:
            continue
        mw = stats.mannwhitneyu(rates_a, rates_b, alternative="two-sided").pvalue if len(rates_a) > 1 else np.nan
        lines.append(f"| {cell} | {mw:.2g} | " + " | ".join(entries) + " |")
    return "\n".join(lines)


def compare_controllers(rows: Rows, cells: list[str], a: str, b: str) -> str:
    """Markdown: per cell, A against B on the same episodes."""
    lines = ["| cell | A / B success | n10:n01 | McNemar p | P(A closer) (95 % CI) |", "| --- " * 5 + "|"]
    for cell in cells:
        ea, eb = _episodes(rows, a, cell), _episodes(rows, b, cell)
        if not ea or not eb:
            continue
        n10, n01, p = mcnemar(ea, eb)
        share = closer(ea, eb)
        low, high = bootstrap_ci([share], np.mean, N_RESAMPLES)
        point = share.mean() if share.size else float("nan")
        lines.append(f"| {cell} | {100 * _rate(ea):.0f} / {100 * _rate(eb):.0f} % | {n10}:{n01} | {p:.2g} | "
                     f"{point:.2f} ({low:.2f}–{high:.2f}) |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Command line: markdown on stdout; a mistake is one line on stderr and exit status 2."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("mode", choices=("table", "families", "controllers"))
    parser.add_argument("names", nargs="*", help="two families (families) or two controllers (controllers)")
    parser.add_argument("--env", required=True, help=f"task, one of {', '.join(TASKS)}")
    parser.add_argument("--metric", required=True, help="an episode column, e.g. rms_cross_track or rms_distance")
    parser.add_argument("--parts", default=None, help="e.g. 10-59 or 12,13,58 (default: every part from 10)")
    parser.add_argument("--cells", default="", help="comma-separated pieces of cell labels to keep")
    args = parser.parse_args(argv)
    try:
        if args.mode == "table" and args.names:
            raise ValueError("table takes no names")
        if args.mode != "table" and len(args.names) != 2:
            raise ValueError(f"{args.mode} takes two names, got {len(args.names)}")
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", args.metric):
            raise ValueError(f"--metric: {args.metric!r} is not a column name")
        parts = parse_parts(args.parts) if args.parts is not None else committed_parts(10)
        if not parts:
            raise ValueError(f"no committed part databases under {RESULTS}")
        rows = load_rows(parts, args.env, args.metric)
        if not rows:
            raise ValueError(f"--env: no episodes of {args.env!r} in the parts given")
        if all(v[1] is None for episodes in rows.values() for v in episodes.values()):
            raise ValueError(f"--metric: {args.metric!r} is not recorded for {args.env!r} in these parts")
        known = {c for c, _ in rows}
        if args.mode == "families":
            missing = [n for n in args.names if n not in {family(c) for c in known}]
        else:
            missing = [n for n in args.names if n not in known]
        if missing:
            raise ValueError(f"{args.mode}: {', '.join(map(repr, missing))} not in these parts' {args.env} rows")
        cells = _cells(rows, [p for p in args.cells.split(",") if p])
        if args.mode == "table":
            print(family_table(rows, cells))
        elif args.mode == "families":
            print(compare_families(rows, cells, *args.names))
        else:
            print(compare_controllers(rows, cells, *args.names))
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
