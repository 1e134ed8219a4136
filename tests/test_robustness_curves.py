"""studies/robustness_curves.py: part ranges, the latest part winning, the bands' closed forms, and the committed table
being the script's current output; mistakes are one line."""

import sqlite3
from pathlib import Path

import pytest

from agents.study.report import wilson
from tests.helpers import load_script

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "studies" / "robustness_curves.py"
RESULTS = ROOT / "studies" / "results"


def _script():
    return load_script(SCRIPT)


@pytest.mark.parametrize(("text", "parts"), [("10-12", [10, 11, 12]), ("12,10", [10, 12]), ("3, 5-6,5", [3, 5, 6])])
def test_part_ranges(text, parts):
    assert _script().parse_parts(text) == parts


@pytest.mark.parametrize("text", ["x", "12-10", "1-", ""])
def test_bad_part_ranges_name_the_piece(text):
    with pytest.raises(ValueError, match="--parts: "):
        _script().parse_parts(text)


def _stored(part, controller, stressor, value):
    with sqlite3.connect(f"file:{RESULTS / f'mpc_vs_rl_part{part}' / 'results.sqlite'}?mode=ro", uri=True) as conn:
        return dict(conn.execute("SELECT episode, success FROM episodes WHERE controller = ? AND stressor = ? AND "
                                 "value = ?", (controller, stressor, value)))


def test_the_default_parts_are_every_committed_part_from_10():
    parts = _script().committed_parts(10)
    assert parts[0] == 10 and parts == list(range(10, parts[-1] + 1)) and parts[-1] >= 60


def test_the_latest_part_wins():
    # part 32 continued part 29's SAC runs and reran their cells under the same names
    outcomes = _script().load_outcomes([29, 32])
    name = "sac-moderate.PathFollowing.s0"
    newer, older = (_stored(part, name, "current.mean_speed", "0.8") for part in (32, 29))
    assert newer != older  # the test means something: the two parts differ in this cell
    assert {e: outcomes[(name, "PathFollowing", "current.mean_speed", 0.8, e)] for e in newer} == newer


def test_bands_are_wilson_for_one_controller_and_the_seed_range_for_a_family():
    # nmpc: 3 of 4 at k = 2 and 4 of 4 at nominal; a family of two seeds at k = 2: 1/2 and 2/2
    outcomes = {("nmpc", "Waypoint", "mismatch", 2.0, e): s for e, s in enumerate([1, 1, 1, 0])}
    outcomes |= {("nmpc", "Waypoint", "", None, e): 1 for e in range(4)}
    outcomes |= {("ppo-x.Waypoint.s0", "Waypoint", "mismatch", 2.0, e): s for e, s in enumerate([1, 0])}
    outcomes |= {("ppo-x.Waypoint.s1", "Waypoint", "mismatch", 2.0, e): 1 for e in range(2)}
    outcomes |= {("ppo-x.Waypoint.s0", "Waypoint", "", None, e): 1 for e in range(2)}
    data = _script().curves(outcomes, min_episodes=2)
    nmpc = dict(data[("Waypoint", "mismatch")]["nmpc"])
    assert nmpc[2.0]["success"] == 0.75 and (nmpc[2.0]["low"], nmpc[2.0]["high"]) == pytest.approx(wilson(3, 4))
    assert nmpc[1.0]["success"] == 1.0  # the nominal level is k = 1
    family = dict(data[("Waypoint", "mismatch")]["ppo-x"])
    assert family[2.0] == {"success": 0.75, "low": 0.5, "high": 1.0, "seeds": 2}
    assert ("Waypoint", "current.mean_speed") not in data  # no current cell: the nominal level is no current point
    assert _script().curves(outcomes, min_episodes=5) == {}


def test_the_committed_table_is_the_scripts_current_output(tmp_path, capsys):
    assert _script().main(["--out", str(tmp_path / "curves.png")]) == 0
    out = capsys.readouterr().out
    assert (tmp_path / "curves.png").stat().st_size > 10_000
    assert out == (RESULTS / "robustness_curves.md").read_text(), (
        "regenerate: python studies/robustness_curves.py > studies/results/robustness_curves.md")


@pytest.mark.parametrize(("args", "message"), [
    (["--parts", "999"], "error: --parts: part 999 has no database"),
    (["--parts", "x"], "error: --parts: 'x' is not a part number"),
    (["--min-episodes", "0"], "error: --min-episodes must be at least 1"),
    (["--out", "nowhere/x.png"], "error: --out nowhere/x.png: needs a .png path"),
    (["--parts", "2", "--min-episodes", "100"], "error: --parts 2: no sweep cell with 100 episodes"),
])
def test_mistakes_are_one_line_and_exit_2(capsys, args, message):
    assert _script().main(args) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(message) and "\n" not in err
