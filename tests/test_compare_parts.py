"""studies/compare_parts.py: the latest part wins, McNemar counts and P(closer) by hand, Mann-Whitney over the seeds
against scipy, a metric a part lacks, and mistakes as one line with exit status 2."""

import sqlite3
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from tests.helpers import load_script

ROOT = Path(__file__).resolve().parents[1]
script = load_script(ROOT / "studies" / "compare_parts.py")


def _part(results: Path, part: int, rows: list[tuple], metric: bool = True) -> None:
    """A part's database: (controller, scenario, stressor, value, episode, success[, rms_cross_track]) rows."""
    folder = results / f"mpc_vs_rl_part{part}"
    folder.mkdir(parents=True)
    extra = ", rms_cross_track REAL" if metric else ""
    with sqlite3.connect(folder / "results.sqlite") as conn:
        conn.execute("CREATE TABLE episodes (controller TEXT, env TEXT, scenario TEXT, stressor TEXT, value TEXT, "
                     f"episode INTEGER, success REAL{extra})")
        marks = ", ?" * (len(rows[0]) - 1)
        conn.executemany(f"INSERT INTO episodes VALUES (?, 'PathFollowing-v1'{marks})", rows)


def test_the_latest_part_wins_and_a_missing_metric_reads_as_none(tmp_path):
    _part(tmp_path, 10, [("nmpc", "nominal", "", "", 0, 1.0, 0.5), ("nmpc", "hard", "", "", 0, 0.0, 2.0)])
    _part(tmp_path, 11, [("nmpc", "nominal", "", "", 0, 0.0, 0.7)])
    _part(tmp_path, 12, [("nmpc", "nominal", "loads", "0.3", 0, 1.0)], metric=False)
    rows = script.load_rows([10, 11, 12], "PathFollowing", "rms_cross_track", tmp_path)
    assert rows == {("nmpc", "nominal"): {0: (0.0, 0.7)}, ("nmpc", "hard"): {0: (0.0, 2.0)},
                    ("nmpc", "nominal/loads=0.3"): {0: (1.0, None)}}
    with pytest.raises(ValueError, match="part 13 has no database"):
        script.load_rows([13], "PathFollowing", "rms_cross_track", tmp_path)


def test_mcnemar_and_closer_count_the_shared_episodes():
    a = {0: (1.0, 0.1), 1: (1.0, 0.5), 2: (0.0, 0.3), 3: (1.0, None), 4: (1.0, 0.2)}
    b = {0: (0.0, 0.2), 1: (1.0, 0.5), 2: (1.0, 0.1), 3: (0.0, 0.4)}  # episode 4 only A ran: not shared
    only_a, only_b, p = script.mcnemar(a, b)
    assert (only_a, only_b) == (2, 1) and p == pytest.approx(stats.binomtest(2, 3).pvalue)
    # episodes 0 (A lower), 1 (tie), 2 (A higher); 3 lacks A's metric
    assert script.closer(a, b).tolist() == [1.0, 0.5, 0.0]
    assert script.mcnemar({0: (1.0, 0.0)}, {0: (1.0, 0.0)})[2] == 1.0


def test_family_comparison_pairs_the_same_seed_and_tests_the_seeds_rates(tmp_path):
    rows = []
    rates = {("sac", 0): 0.9, ("sac", 1): 0.8, ("sac", 2): 0.7, ("ppo", 0): 0.2, ("ppo", 1): 0.3, ("ppo", 2): 0.1}
    for (name, seed), rate in rates.items():
        successes = round(10 * rate)
        rows += [(f"{name}.PathFollowing.s{seed}", "hard", "", "", e, float(e < successes), 1.0) for e in range(10)]
    _part(tmp_path, 10, rows)
    loaded = script.load_rows([10], "PathFollowing", "rms_cross_track", tmp_path)
    text = script.compare_families(loaded, ["hard"], "sac", "ppo")
    mw = stats.mannwhitneyu([0.9, 0.8, 0.7], [0.2, 0.3, 0.1], alternative="two-sided").pvalue
    line = text.splitlines()[2]
    assert line.startswith(f"| hard | {mw:.2g} |")
    # seed 0: sac succeeds on episodes 0-8, ppo on 0-1, so 7 episodes only sac; equal metrics are ties
    assert f"90 / 20 %, 7:0 ({stats.binomtest(7, 7).pvalue:.2g}), 0.50" in line
    with pytest.raises(ValueError, match="share no training seed"):
        script.compare_families(loaded, ["hard"], "sac", "nmpc")


def test_family_table_pools_the_seeds_and_shows_their_range(tmp_path):
    _part(tmp_path, 10, [("sac.PathFollowing.s0", "hard", "", "", e, float(e < 1), 0.1 * e) for e in range(4)]
          + [("sac.PathFollowing.s1", "hard", "", "", e, float(e < 3), 1.0) for e in range(4)])
    table = script.family_table(script.load_rows([10], "PathFollowing", "rms_cross_track", tmp_path), ["hard"])
    # 4 of 8 pooled; seeds 25 % and 75 %; median of 0, 0.1, 0.2, 0.3 and four 1.0 is 0.65
    assert table.splitlines()[2] == "| sac | 50% (25–75) / 0.65 |"


def test_controller_comparison_has_a_bootstrap_interval_around_the_share(tmp_path):
    rng = np.random.default_rng(1)
    rows = [(name, "nominal", "", "", e, 1.0, float(rng.normal(0.3 if name == "a" else 0.5, 0.1)))
            for name in ("a", "b") for e in range(40)]
    _part(tmp_path, 10, rows)
    loaded = script.load_rows([10], "PathFollowing", "rms_cross_track", tmp_path)
    share = script.closer(loaded[("a", "nominal")], loaded[("b", "nominal")])
    low, high = script.bootstrap_interval(share)
    assert low < share.mean() < high and share.mean() > 0.8
    line = script.compare_controllers(loaded, ["nominal"], "a", "b").splitlines()[2]
    assert line.startswith("| nominal | 100 / 100 % | 0:0 | 1 |") and f"{share.mean():.2f} ({low:.2f}" in line


@pytest.mark.parametrize(("argv", "message"), [
    (["table", "x", "--env", "PathFollowing", "--metric", "rms_cross_track"], "error: table takes no names"),
    (["families", "sac", "--env", "PathFollowing", "--metric", "rms_cross_track"], "error: families takes two"),
    (["table", "--env", "PathFollowing", "--metric", "x; DROP", "--parts", "10"], "error: --metric: 'x; DROP'"),
    (["table", "--env", "PathFollowing", "--metric", "rms_cross_track", "--parts", "9-3"], "error: --parts: '9-3'"),
    (["controllers", "sac.PathFollowing.s0", "nope", "--env", "PathFollowing", "--metric", "rms_cross_track",
      "--parts", "58"],
     "error: controllers: 'nope' not in these parts' PathFollowing rows"),
    (["table", "--env", "Nowhere", "--metric", "rms_cross_track", "--parts", "58"], "error: --env: no episodes"),
])
def test_a_mistake_is_one_line_and_status_2(capsys, argv, message):
    assert script.main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(message) and err.count("\n") == 1
