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


def _part(results: Path, part: int, rows: list[tuple], metric: bool = True, env: str = "PathFollowing-v1") -> None:
    """A part's database: (controller, scenario, stressor, value, episode, success[, rms_cross_track]) rows."""
    folder = results / f"mpc_vs_rl_part{part}"
    folder.mkdir(parents=True, exist_ok=True)
    extra = ", rms_cross_track REAL" if metric else ""
    with sqlite3.connect(folder / "results.sqlite") as conn:
        conn.execute("CREATE TABLE IF NOT EXISTS episodes (controller TEXT, env TEXT, scenario TEXT, stressor TEXT, "
                     f"value TEXT, episode INTEGER, success REAL{extra})")
        marks = ", ?" * (len(rows[0]) - 1)
        conn.executemany(f"INSERT INTO episodes VALUES (?, '{env}'{marks})", rows)


def test_the_latest_part_wins_and_a_missing_metric_reads_as_none(tmp_path):
    _part(tmp_path, 10, [("nmpc", "nominal", "", "", 0, 1.0, 0.5), ("nmpc", "hard", "", "", 0, 0.0, 2.0)])
    _part(tmp_path, 11, [("nmpc", "nominal", "", "", 0, 0.0, 0.7)])
    _part(tmp_path, 12, [("nmpc", "nominal", "loads", "0.3", 0, 1.0)], metric=False)
    rows = script.load_rows([10, 11, 12], "PathFollowing", "rms_cross_track", tmp_path)
    assert rows == {("nmpc", "nominal"): {0: (0.0, 0.7)}, ("nmpc", "hard"): {0: (0.0, 2.0)},
                    ("nmpc", "nominal/loads=0.3"): {0: (1.0, None)}}
    with pytest.raises(ValueError, match="part 13 has no database"):
        script.load_rows([13], "PathFollowing", "rms_cross_track", tmp_path)


def test_a_controller_that_ran_several_tasks_keeps_them_apart(tmp_path):
    _part(tmp_path, 10, [("nmpc", "nominal", "", "", 0, 1.0, 0.5)])
    _part(tmp_path, 10, [("nmpc", "nominal", "", "", 0, 0.0, 9.0)], env="PathFollowingX-v1")
    _part(tmp_path, 10, [("nmpc", "nominal", "", "", 0, 0.0, 7.0)], env="Waypoint-v1")
    def load(task):
        return script.load_rows([10], task, "rms_cross_track", tmp_path)

    assert load("PathFollowing") == {("nmpc", "nominal"): {0: (1.0, 0.5)}}
    assert load("Waypoint") == {("nmpc", "nominal"): {0: (0.0, 7.0)}}
    with pytest.raises(ValueError, match="'Path' is not a task"):
        script.load_rows([10], "Path", "rms_cross_track", tmp_path)
    with pytest.raises(ValueError, match="'controller' is a TEXT column"):
        script.load_rows([10], "PathFollowing", "controller", tmp_path)


def test_mcnemar_and_closer_count_the_shared_episodes():
    a = {0: (1.0, 0.1), 1: (1.0, 0.5), 2: (0.0, 0.3), 3: (1.0, None), 4: (1.0, 0.2)}
    b = {0: (0.0, 0.2), 1: (1.0, 0.5), 2: (1.0, 0.1), 3: (0.0, 0.4)}  # episode 4 only A ran: not shared
    only_a, only_b, p = script.mcnemar(a, b)
    assert (only_a, only_b) == (2, 1) and p == pytest.approx(1.0)  # 2 of 3 discordant: P(|X - 1.5| >= 0.5) = 1
    assert script.mcnemar({e: (1.0, 0.0) for e in range(6)}, {e: (0.0, 0.0) for e in range(6)})[2] == (
        pytest.approx(2 / 64))  # 6:0, two-sided: 2 * 0.5**6
    # episodes 0 (A lower), 1 (tie), 2 (A higher); 3 lacks A's metric
    assert script.closer(a, b).tolist() == [1.0, 0.5, 0.0]
    assert script.mcnemar({0: (1.0, 0.0)}, {0: (1.0, 0.0)})[2] == 1.0


def test_family_comparison_pairs_the_same_seed_and_tests_the_seeds_rates(tmp_path):
    rows = []
    rates = {("sac", 0): 0.9, ("sac", 1): 0.8, ("sac", 2): 0.7, ("ppo", 0): 0.2, ("ppo", 1): 0.3, ("ppo", 2): 0.1}
    for (name, seed), rate in rates.items():
        successes = round(10 * rate)
        # sac tracks closer on every episode: metric 1 against 2
        rows += [(f"{name}.PathFollowing.s{seed}", "hard", "", "", e, float(e < successes), 1.0 + (name == "ppo"))
                 for e in range(10)]
    _part(tmp_path, 10, rows)
    loaded = script.load_rows([10], "PathFollowing", "rms_cross_track", tmp_path)
    text = script.compare_families(loaded, ["hard"], "sac", "ppo")
    mw = stats.mannwhitneyu([0.9, 0.8, 0.7], [0.2, 0.3, 0.1], alternative="two-sided").pvalue
    line = text.splitlines()[2]
    assert line.startswith(f"| hard | {mw:.2g} |")
    # seed 0: sac succeeds on episodes 0-8, ppo on 0-1, so 7 episodes only sac (p = 2 * 0.5**7)
    assert f"90 / 20 %, 7:0 ({2 * 0.5**7:.2g}), 1.00" in line
    assert mw == pytest.approx(0.1)  # 3 seeds against 3, every sac rate above: the smallest two-sided p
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
    assert share.size == 40 and share.mean() > 0.8
    line = script.compare_controllers(loaded, ["nominal"], "a", "b").splitlines()[2]
    assert line.startswith(f"| nominal | 100 / 100 % | 0:0 | 1 | {share.mean():.2f} (")
    low, high = (float(x) for x in line.split("(")[1].rstrip(") |").split("–"))
    # the percentile interval of a share of 40 Bernoulli pairs: about ± 2 standard errors
    half = 2 * np.sqrt(share.mean() * (1 - share.mean()) / 40)
    assert low < share.mean() < high and abs((high - low) / 2 - half) < 0.05


def test_cells_filter_and_order(tmp_path):
    _part(tmp_path, 10, [("nmpc", cell[0], cell[1], cell[2], 0, 1.0, 0.1) for cell in (
        ("nominal", "mismatch", "3.0"), ("hard", "", ""), ("nominal", "mismatch", "1.25"), ("nominal", "", ""))])
    rows = script.load_rows([10], "PathFollowing", "rms_cross_track", tmp_path)
    assert script._cells(rows, []) == ["nominal", "hard", "nominal/mismatch=1.25", "nominal/mismatch=3.0"]
    assert script._cells(rows, ["mismatch=3", "hard"]) == ["hard", "nominal/mismatch=3.0"]


@pytest.mark.parametrize(("argv", "message"), [
    (["table", "x", "--env", "PathFollowing", "--metric", "rms_cross_track"], "error: table takes no names"),
    (["families", "sac", "--env", "PathFollowing", "--metric", "rms_cross_track"], "error: families takes two"),
    (["table", "--env", "PathFollowing", "--metric", "x; DROP", "--parts", "10"], "error: --metric: 'x; DROP'"),
    (["table", "--env", "PathFollowing", "--metric", "rms_cross_track", "--parts", "9-3"], "error: --parts: '9-3'"),
    (["controllers", "sac.PathFollowing.s0", "nope", "--env", "PathFollowing", "--metric", "rms_cross_track",
      "--parts", "58"],
     "error: controllers: 'nope' not in these parts' PathFollowing rows"),
    (["table", "--env", "Nowhere", "--metric", "rms_cross_track", "--parts", "58"], "error: --env: 'Nowhere' is not"),
    (["table", "--env", "Waypoint", "--metric", "rms_cross_track", "--parts", "58"], "error: --env: no episodes"),
    (["table", "--env", "PathFollowing", "--metric", "no_such", "--parts", "58"], "error: --metric: 'no_such' is not"),
    (["families", "sac", "nmpc", "--env", "PathFollowing", "--metric", "rms_cross_track", "--parts", "58"],
     "error: families: 'nmpc' not in"),
])
def test_a_mistake_is_one_line_and_status_2(capsys, argv, message):
    assert script.main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(message) and err.count("\n") == 1
