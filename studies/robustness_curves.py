"""Robustness curves of the MPC-vs-RL study across its parts: each family's success over each numeric sweep, per task.

    python studies/robustness_curves.py [--parts 10-47] [--out studies/results/robustness_curves.png] \
        > studies/results/robustness_curves.md

The study ran in parts (README), so one curve needs cells from several of them. This reads the committed databases of
the parts ``--parts`` names (read only) and keeps each (controller, task, cell, episode) from the latest part that ran
it: retrained policies and continued runs replace older rows under the same name, and older parts fill the cells the
newer ones did not run, as in the README's tables. Only cells with at least ``--min-episodes`` episodes of a
controller count. For every task and numeric sweep (current speed, coefficient mismatch k, unknown loads; the
``nominal`` level is k = 1 and loads 0, while the current curve has only the swept speeds, ``nominal`` having
StationKeeping's default current) it plots each controller family's success over the values: a model-based
controller with its 95 % Wilson band, a learned family as the rate pooled over its training seeds with the range of
the seeds' own rates as the band (the seeds play the same episodes, so pooled episodes are no independent draws). It
writes the figure to ``--out`` and prints the plotted numbers as markdown tables (pooled success, the seeds' range
in brackets).
"""

from __future__ import annotations

import argparse
import re
import sqlite3
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "studies" / "results"
TASKS = ("StationKeeping", "PathFollowing", "Waypoint", "DepthHeading")
#: (stressor in the store, axis label, the level cell that is the sweep's zero point or None)
SWEEPS = (("current.mean_speed", "current speed (m/s)", None), ("mismatch", "mismatch k", 1.0),
          ("loads", "unknown load (fraction of authority)", 0.0))
MODEL_BASED = ("nmpc", "nmpc-offset-free", "nmpc-offset-free-4dof", "nmpc-oracle", "los-pid")
#: fixed colours, so that a family looks the same in every panel and every run of the script (others: tab20)
COLOURS = {"los-pid": "black", "nmpc": "tab:blue", "nmpc-offset-free": "tab:cyan", "nmpc-offset-free-4dof": "navy",
           "nmpc-oracle": "tab:gray", "ppo-nominal": "tab:orange", "ppo-rand": "tab:purple", "ppo-moderate": "tab:red",
           "ppo-stack": "tab:pink", "ppo-memory": "tab:green", "sac": "tab:brown", "sac-moderate": "tab:olive",
           "sac-curriculum": "gold"}


def parse_parts(text: str) -> list[int]:
    """``10-46`` or ``10,12,20-25`` -> ascending part numbers; ValueError naming the bad piece."""
    parts: set[int] = set()
    for piece in text.split(","):
        match = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", piece)
        if not match or (match.group(2) and int(match.group(2)) < int(match.group(1))):
            raise ValueError(f"--parts: {piece.strip()!r} is not a part number or an ascending range like 10-46")
        low = int(match.group(1))
        parts.update(range(low, int(match.group(2) or low) + 1))
    return sorted(parts)


def committed_parts(first: int, results: Path = RESULTS) -> list[int]:
    """The part numbers >= ``first`` that have a committed database, ascending."""
    databases = results.glob("mpc_vs_rl_part*/results.sqlite")
    found = (re.fullmatch(r"mpc_vs_rl_part(\d+)", p.parent.name) for p in databases)
    return sorted(k for m in found if m and (k := int(m.group(1))) >= first)


def load_outcomes(parts: list[int], results: Path = RESULTS) -> dict[tuple, float]:
    """(controller, task, stressor, value, episode) -> success, the latest part winning.

    Levels other than ``nominal`` and non-numeric sweeps (navigation presets) are left out.
    """
    outcomes: dict[tuple, float] = {}
    for part in parts:
        database = results / f"mpc_vs_rl_part{part}" / "results.sqlite"
        if not database.is_file():
            raise ValueError(f"--parts: part {part} has no database ({database})")
        with sqlite3.connect(f"file:{database}?mode=ro", uri=True) as conn:
            for controller, env, stressor, value, episode, success in conn.execute(
                    "SELECT controller, env, stressor, value_num, episode, success FROM episodes "
                    "WHERE scenario = 'nominal' AND (stressor = '' OR value_num IS NOT NULL)"):
                task = env.split("-v")[0]
                outcomes[(controller, task, stressor, value, episode)] = success
    return outcomes


def curves(outcomes: dict[tuple, float], min_episodes: int) -> dict[tuple, dict[str, list[tuple[float, dict]]]]:
    """(task, stressor) -> family -> [(value, {"success", "low", "high", "seeds"})] over the values with data."""
    from agents.study.report import family, wilson

    cells: dict[tuple, list[float]] = defaultdict(list)
    for (controller, task, stressor, value, _), success in outcomes.items():
        cells[(controller, task, stressor, value)].append(success)
    out: dict[tuple, dict[str, list]] = defaultdict(dict)
    for stressor, _, zero in SWEEPS:
        for task in TASKS:
            grouped: dict[str, dict[float, dict[str, list[float]]]] = defaultdict(lambda: defaultdict(dict))
            for (controller, cell_task, cell_stressor, value), successes in cells.items():
                if cell_task != task or len(successes) < min_episodes:
                    continue
                if cell_stressor == stressor:
                    x = float(value)
                elif cell_stressor == "" and zero is not None:
                    x = zero
                else:
                    continue
                grouped[family(controller)][x][controller] = successes
            for name, by_value in grouped.items():
                points = []
                for x in sorted(by_value):
                    members = by_value[x]
                    pooled = [s for successes in members.values() for s in successes]
                    rate = sum(pooled) / len(pooled)
                    seeds = [sum(s) / len(s) for s in members.values()]
                    if len(members) == 1:
                        low, high = wilson(int(sum(pooled)), len(pooled))
                    else:
                        low, high = min(seeds), max(seeds)
                    points.append((x, {"success": rate, "low": low, "high": high, "seeds": len(members)}))
                # a curve needs a swept value (not only the nominal level's zero point) and two points for a line
                if len([x for x, _ in points if x != zero]) >= 1 and len(points) >= 2:
                    out[(task, stressor)][name] = points
    return out


def markdown(data: dict[tuple, dict[str, list]]) -> str:
    """One table per (task, stressor): families x values, pooled success (the seeds' range)."""
    lines = []
    for stressor, label, _ in SWEEPS:
        for task in TASKS:
            families = data.get((task, stressor))
            if not families:
                continue
            values = sorted({x for points in families.values() for x, _ in points})
            lines += [f"{task}, {label}:", "", "| family | " + " | ".join(f"{v:g}" for v in values) + " |",
                      "| --- |" + " --- |" * len(values)]
            for name in sorted(families, key=lambda n: (n not in MODEL_BASED, n)):
                by_x = dict(families[name])
                cells = []
                for v in values:
                    point = by_x.get(v)
                    if point is None:
                        cells.append("-")
                    elif point["seeds"] > 1 and round(point["low"] * 100) != round(point["high"] * 100):
                        cells.append(f"{point['success']:.0%} ({point['low']:.0%}-{point['high']:.0%})")
                    else:
                        cells.append(f"{point['success']:.0%}")
                lines.append(f"| {name} | " + " | ".join(cells) + " |")
            lines.append("")
    return "\n".join(lines)


def plot(data: dict[tuple, dict[str, list]], path: Path) -> None:
    """Tasks in rows, sweeps in columns; one colour per family throughout."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = sorted({n for families in data.values() for n in families}, key=lambda n: (n not in MODEL_BASED, n))
    cmap = plt.get_cmap("tab20")
    colours = {n: COLOURS.get(n, cmap(i % cmap.N)) for i, n in enumerate(names)}
    tasks = [t for t in TASKS if any(k[0] == t for k in data)]
    fig, axes = plt.subplots(len(tasks), len(SWEEPS), figsize=(15, 3.4 * len(tasks)), squeeze=False)
    for row, task in enumerate(tasks):
        for col, (stressor, label, _) in enumerate(SWEEPS):
            ax = axes[row][col]
            families = data.get((task, stressor), {})
            for name in names:
                if name not in families:
                    continue
                x = [p[0] for p in families[name]]
                stats: list[dict[str, Any]] = [p[1] for p in families[name]]
                dashed = name in MODEL_BASED
                ax.plot(x, [s["success"] for s in stats], marker="o", ms=3, lw=1.4, color=colours[name],
                        ls="--" if dashed else "-", label=name)
                ax.fill_between(x, [s["low"] for s in stats], [s["high"] for s in stats], color=colours[name],
                                alpha=0.15 if dashed else 0.07)
            ax.set(ylim=(-0.03, 1.03), xlabel=label, ylabel="success" if col == 0 else None)
            ax.set_title(f"{task}" if families else f"{task}: not run at 100 episodes", fontsize=10)
            ax.grid(alpha=0.3)
    handles = {}
    for ax in axes.flat:
        for handle, name in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(name, handle)
    fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=6, fontsize=9)
    fig.suptitle("MPC-vs-RL study: success over each one-stressor sweep from `nominal` (dashed: model-based; bands: "
                 "95 % Wilson, or the training seeds' range)", fontsize=11)
    fig.tight_layout(rect=(0, 0.06, 1, 0.97))
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    """Read the parts, print the tables, write the figure."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--parts", default=None,
                        help="part numbers, e.g. 10-46 or 10,12,20-25 (default: every committed part from 10 on, the "
                             "parts at 100 episodes per cell)")
    parser.add_argument("--out", default=str(RESULTS / "robustness_curves.png"), help="the figure (PNG)")
    parser.add_argument("--min-episodes", type=int, default=100, help="episodes a cell needs (default 100)")
    args = parser.parse_args(argv)
    try:
        if args.min_episodes < 1:
            raise ValueError(f"--min-episodes must be at least 1, got {args.min_episodes}")
        out = Path(args.out)
        if out.suffix.lower() != ".png" or not out.parent.is_dir():
            raise ValueError(f"--out {args.out}: needs a .png path in an existing folder")
        parts = parse_parts(args.parts) if args.parts is not None else committed_parts(10)
        data = curves(load_outcomes(parts), args.min_episodes)
        if not data:
            raise ValueError(f"--parts {args.parts}: no sweep cell with {args.min_episodes} episodes in those parts")
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(markdown(data))
    plot(data, out)
    print(f"wrote {out} ({', '.join(sorted({k[0] for k in data}))})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
