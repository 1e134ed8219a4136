"""Episode counts of the MPC-vs-RL study's parts: every stored episode, and those that repeat an earlier part's.

    python studies/episode_counts.py [--parts 1-55] [--tolerance 1e-6]

The README gives the study's size as episodes in all and distinct episodes. A part often reruns episodes an earlier
part stored: policies beside their newer twins, retrained policies that reproduce their predecessors, deterministic
baselines (LOS/PID, the NMPC) under unchanged settings. An episode counts as a repeat when an earlier part (lower
number) stored the same controller, env, cell (scenario, stressor, value) and episode index with the same success
and a return within ``--tolerance`` (relative; absolute below a return of 1). The databases are read only. Prints a
markdown table of the parts with repeats (how many, and from which earlier parts) and the totals.
"""

from __future__ import annotations

import argparse
import sqlite3
import sys
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from robustness_curves import RESULTS, committed_parts, parse_parts

Key = tuple[str, str, str, str, str, int]  # controller, env, scenario, stressor, value, episode


@dataclass
class Counts:
    """Episodes per part, and per part the repeated episodes by the earlier part they repeat."""

    episodes: dict[int, int] = field(default_factory=dict)
    repeats: dict[int, Counter] = field(default_factory=dict)

    @property
    def total(self) -> int:
        """Every stored episode of the counted parts."""
        return sum(self.episodes.values())

    @property
    def distinct(self) -> int:
        """The episodes that repeat no earlier part's."""
        return self.total - sum(sum(c.values()) for c in self.repeats.values())


def count_episodes(parts: list[int], tolerance: float = 1e-6, results: Path = RESULTS) -> Counts:
    """Count the episodes of ``parts`` (ascending) and those that repeat an earlier part's, as the module says."""
    missing = [p for p in parts if not (results / f"mpc_vs_rl_part{p}" / "results.sqlite").is_file()]
    if missing:
        raise FileNotFoundError(f"no database for part(s) {', '.join(map(str, missing))} under {results}")
    earlier: dict[Key, list[tuple[int, float, float]]] = {}
    counts = Counts()
    for part in parts:
        uri = f"file:{results / f'mpc_vs_rl_part{part}' / 'results.sqlite'}?mode=ro"
        with sqlite3.connect(uri, uri=True) as conn:
            rows = conn.execute('SELECT controller, env, scenario, stressor, value, episode, success, "return" '
                                "FROM episodes").fetchall()
        counts.episodes[part] = len(rows)
        repeated: Counter = Counter()
        for *key, success, ret in rows:
            for source, prev_success, prev_return in earlier.get(tuple(key), ()):
                if prev_success == success and abs(prev_return - ret) <= tolerance * max(1.0, abs(prev_return)):
                    repeated[source] += 1
                    break
        # this part's rows join the earlier ones only after the part is counted: a part never repeats itself
        for *key, success, ret in rows:
            earlier.setdefault(tuple(key), []).append((part, success, ret))
        if repeated:
            counts.repeats[part] = repeated
    return counts


def markdown(counts: Counts) -> str:
    """The parts with repeats and the totals, as markdown."""
    lines = ["| part | episodes | repeats | of parts |", "| --- | --- | --- | --- |"]
    for part, repeated in sorted(counts.repeats.items()):
        sources = ", ".join(f"{src} ({n:,})" for src, n in sorted(repeated.items()))
        lines.append(f"| {part} | {counts.episodes[part]:,} | {sum(repeated.values()):,} | {sources} |")
    lines += ["", f"{len(counts.episodes)} parts, {counts.total:,} episodes in all, {counts.distinct:,} distinct"]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Command line: the table on stdout; a mistake is one line on stderr and exit status 2."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--parts", help="part numbers, e.g. 1-55 or 10,12,20-25 (default: every committed part)")
    parser.add_argument("--tolerance", type=float, default=1e-6,
                        help="relative return tolerance of a repeat (default 1e-6)")
    args = parser.parse_args(argv)
    if not args.tolerance >= 0:
        parser.error(f"--tolerance: expected a number >= 0, got {args.tolerance}")
    try:
        parts = parse_parts(args.parts) if args.parts else committed_parts(1)
        print(markdown(count_episodes(parts, args.tolerance)))
    except (ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
