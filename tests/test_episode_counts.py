"""studies/episode_counts.py: repeats counted by hand on small databases, the tolerance's edges, and the README's
study size being the script's count of the committed parts; mistakes are one line."""

import re
import sqlite3
from pathlib import Path

import pytest

from tests.helpers import load_script

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "studies" / "episode_counts.py"


def _script():
    return load_script(SCRIPT)


def _part(results: Path, part: int, rows: list[tuple]) -> None:
    """A part's database with the columns the script reads: (controller, value, episode, success, return) rows."""
    folder = results / f"mpc_vs_rl_part{part}"
    folder.mkdir(parents=True)
    with sqlite3.connect(folder / "results.sqlite") as conn:
        conn.execute('CREATE TABLE episodes (controller TEXT, env TEXT, scenario TEXT, stressor TEXT, value TEXT, '
                     'episode INTEGER, success REAL, "return" REAL, '
                     "UNIQUE (controller, env, scenario, stressor, value, episode))")
        conn.executemany("INSERT INTO episodes VALUES (?, 'Waypoint-v1', 'nominal', 'loads', ?, ?, ?, ?)", rows)


def test_repeats_need_the_same_key_success_and_return(tmp_path):
    _part(tmp_path, 1, [("nmpc", "0.1", 0, 1.0, -50.0), ("nmpc", "0.1", 1, 1.0, -60.0), ("ppo.s0", "0.1", 0, 0.0, 5.0)])
    _part(tmp_path, 2, [
        ("nmpc", "0.1", 0, 1.0, -50.0),          # repeat of part 1
        ("nmpc", "0.1", 1, 0.0, -60.0),          # same return, other success: new
        ("ppo.s0", "0.1", 0, 0.0, 5.0 + 1e-3),   # return off by 2e-4 relative: new
        ("ppo.s0", "0.2", 0, 0.0, 5.0),          # other cell: new
        ("ppo.s1", "0.1", 0, 0.0, 5.0),          # other controller: new
    ])
    _part(tmp_path, 3, [("nmpc", "0.1", 1, 0.0, -60.0 * (1 + 5e-7)), ("nmpc", "0.1", 2, 1.0, 0.0)])
    counts = _script().count_episodes([1, 2, 3], 1e-6, tmp_path)
    assert counts.episodes == {1: 3, 2: 5, 3: 2}
    # part 3's first row repeats the row part 2 stored (within 1e-6), not part 1's of another success
    assert counts.repeats == {2: {1: 1}, 3: {2: 1}}
    assert (counts.total, counts.distinct) == (10, 8)
    loose = _script().count_episodes([1, 2, 3], 1e-3, tmp_path)
    assert loose.repeats == {2: {1: 2}, 3: {2: 1}} and loose.distinct == 7


def test_small_returns_compare_absolutely(tmp_path):
    _part(tmp_path, 1, [("pid", "0.1", 0, 1.0, 0.0), ("pid", "0.1", 1, 1.0, 1e-3)])
    _part(tmp_path, 2, [("pid", "0.1", 0, 1.0, 5e-7), ("pid", "0.1", 1, 1.0, 1e-3 + 2e-6)])
    assert _script().count_episodes([1, 2], 1e-6, tmp_path).repeats == {2: {1: 1}}


def test_the_readme_gives_the_committed_parts_size():
    script = _script()
    counts = script.count_episodes(script.committed_parts(1))
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    found = re.search(r"—\s+([\d,]+) episodes in all \(([\d,]+)\s+distinct", readme)
    assert found, "README: the study's size ('N episodes in all (M distinct') is missing"
    stated = int(found.group(1).replace(",", "")), int(found.group(2).replace(",", ""))
    assert stated == (counts.total, counts.distinct), (
        f"README's study size is stale: {counts.total:,} in all, {counts.distinct:,} distinct")


def test_mistakes_are_one_line(tmp_path, capsys):
    script = _script()
    assert script.main(["--parts", "3-1"]) == 2
    assert capsys.readouterr().err.startswith("error: --parts: '3-1'")
    assert script.main(["--parts", "999"]) == 2
    assert capsys.readouterr().err.strip().startswith("error: no database for part(s) 999")
    with pytest.raises(SystemExit) as exit_info:
        script.main(["--tolerance", "-1"])
    assert exit_info.value.code == 2
