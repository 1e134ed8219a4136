"""studies/path_following_current.py: the along-path cosine against closed forms, the table against the committed part
42 database; mistakes are one line."""

import math
import re
import sqlite3
from pathlib import Path

import pytest

import auv_env
from tests.helpers import load_script

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "studies" / "path_following_current.py"
PART42 = ROOT / "studies" / "results" / "mpc_vs_rl_part42" / "results.sqlite"


def _script():
    return load_script(SCRIPT)


# a path from (0, 0) to (30, 40) (north, east), bent on the way: only its start-to-end direction counts
REFERENCE = {"wx": (0.0, 20.0, 30.0), "wy": (0.0, 5.0, 40.0)}


@pytest.mark.parametrize(("north", "east", "expected"), [
    (0.6, 0.8, 1.0),          # along the path
    (-0.3, -0.4, -1.0),       # against it
    (0.8, -0.6, 0.0),         # square across it
    (1.0, 0.0, 0.6),          # due north: cos of the path's bearing atan2(40, 30)
])
def test_the_along_path_cosine_matches_closed_forms(north, east, expected):
    assert _script().along_path_cosine(north, east, REFERENCE) == pytest.approx(expected, abs=1e-12)


def test_a_calm_current_has_no_direction():
    assert math.isnan(_script().along_path_cosine(0.0, 0.0, REFERENCE))


@pytest.mark.parametrize(("cosine", "name"), [(-1.0, "against"), (-1e-9, "against"), (0.0, "across"),
                                              (0.49, "across"), (0.5, "along"), (1.0, "along")])
def test_the_bins_cover_minus_one_to_one(cosine, name):
    assert _script().bin_of(cosine) == name


def test_the_table_splits_the_stored_outcomes_of_part_42(capsys):
    assert _script().main(["--controllers", "nmpc,los-pid"]) == 0
    lines = capsys.readouterr().out.splitlines()
    counts = dict(part.split() for part in lines[0].split(": ")[-1].split(", "))
    assert sum(int(v) for v in counts.values()) == 100 and "100 episodes" in lines[0]
    with sqlite3.connect(f"file:{PART42}?mode=ro", uri=True) as conn:
        for line in lines[2:]:
            name = line.split()[0]
            # "finished / lost of n" per bin: the bins add up to the controller's stored totals at 0.9 m/s
            bins = [tuple(map(int, m)) for m in re.findall(r"(\d+) / +(\d+) of +(\d+)", line)]
            success, failed = conn.execute(
                "SELECT SUM(success), SUM(failed) FROM episodes WHERE controller = ? AND value = '0.9'",
                (name,)).fetchone()
            assert len(bins) == 3 and sum(b[0] for b in bins) == success and sum(b[1] for b in bins) == failed
            assert [b[2] for b in bins] == [int(counts[n]) for n in ("against", "across", "along")]
    assert [line.split()[0] for line in lines[2:]] == ["nmpc", "los-pid"]
    # the bins' sizes from the plant built by hand (part 42's cell: episode i on seed i), not from the study's cells
    env = auv_env.make("auv_env/PathFollowing-v1", current={"kind": "gauss_markov", "speed_bounds": [0.0, 1.0],
                                                            "mean_speed": 0.9})
    by_hand = {"against": 0, "across": 0, "along": 0}
    for seed in range(100):
        env.reset(seed=seed)
        plant = env.unwrapped
        by_hand[_script().bin_of(_script().along_path_cosine(*plant.current_value[:2], plant.reference))] += 1
    assert by_hand == {name: int(n) for name, n in counts.items()}


@pytest.mark.parametrize(("args", "message"), [
    (["--value", "0.7"], "error: --value 0.7:"),
    (["--controllers", "sac"], "error: --controllers: sac: not in"),
    (["--study", "no-such-study.yaml"], "error: --study no-such-study.yaml: cannot read it"),
    (["--results", "no-such-folder"], "error: --results no-such-folder: no results.sqlite there"),
])
def test_mistakes_are_one_line_and_exit_2(capsys, args, message):
    assert _script().main(args) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(message) and "\n" not in err
