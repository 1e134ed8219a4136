"""The study runner (local pool, Ray, kill -9 + resume), its store and the report's statistics."""

import json
import math
import os
import signal
import sqlite3
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml
from scipy import stats

import auv_env
from agents.evaluate import make_controller, run_episodes
from agents.study.__main__ import main
from agents.study.report import build_report, write_report
from agents.study.runner import run_study
from agents.study.spec import StudyError, load_study, study_from_dict
from agents.study.store import Store
from tests.test_evaluate_cli import make_run_folder

TIMING = {"id", "wall_time", "worker", "finished", "solve_time_mean", "solve_time_median", "solve_time_p90",
          "solve_time_max", "solve_times"}

SMALL = {  # 2 controllers x 1 task x 2 levels x 4 episodes
    "name": "small", "episodes": 4, "seed": 5, "max_episode_steps": 40,
    "controllers": ["pid", {"name": "pid-slow", "type": "pid", "options": {"cruise_speed": 0.5}}],
    "envs": ["auv_env/Waypoint-v1"],
    "scenarios": ["nominal", {"name": "mismatch", "kwargs": {"perturbation": 0.3}}],
    "sweeps": [{"stressor": "disturbance.std", "values": [1.0, 6.0], "base": {"disturbance": "ou"}}],
    "compare": [["pid-slow", "pid"]],
}


def _comparable(rows):
    return sorted(tuple(sorted((k, v) for k, v in r.items() if k not in TIMING
                               and not (isinstance(v, float) and math.isnan(v)))) for r in rows)


def _rows(folder):
    store = Store(folder)
    try:
        return store.rows()
    finally:
        store.close()


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("study") / "small"
    counts = run_study(study_from_dict(SMALL), out, workers=2, progress=False, log=lambda _: None)
    assert {k: counts[k] for k in ("total", "stored_before", "ran")} == {"total": 32, "stored_before": 0, "ran": 32}
    return out


def test_rows_are_run_episodes_on_the_same_seeds(small_run):
    rows = [r for r in _rows(small_run) if r["controller"] == "pid-slow" and r["scenario"] == "mismatch"]
    env = auv_env.make("auv_env/Waypoint-v1", max_episode_steps=40, perturbation=0.3)
    direct = run_episodes(make_controller("pid", env, cruise_speed=0.5), env, 4, 5)["rows"]
    assert [r["seed"] for r in rows] == [5, 6, 7, 8]
    for stored, ref in zip(rows, direct):
        for k, v in ref.items():
            if k != "wall_time":
                assert stored[k] == pytest.approx(v, nan_ok=True, rel=0, abs=0), k
    keys = [(r["controller"], r["env"], r["scenario"], r["stressor"], r["value"], r["episode"])
            for r in _rows(small_run)]
    assert len(keys) == len(set(keys)) == 32


@pytest.mark.slow  # ~15 s: starts a local Ray
def test_local_pool_equals_ray(small_run, tmp_path):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        run_study(study_from_dict(SMALL), tmp_path / "ray", backend="ray", workers=2, progress=False,
                  log=lambda _: None)
    finally:
        ray.shutdown()
    assert _comparable(_rows(tmp_path / "ray")) == _comparable(_rows(small_run))


@pytest.mark.slow  # ~20 s: three runs of the study, one killed
def test_sigkill_then_resume_loses_and_repeats_nothing(small_run, tmp_path):
    spec = dict(SMALL, max_episode_steps=300)  # longer episodes so the kill lands mid-study
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(spec))
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "agents.study", str(path), "--out", str(out), "--workers", "1", "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    db, count, deadline = out / "results.sqlite", 0, time.time() + 120
    try:
        while time.time() < deadline and proc.poll() is None:
            if db.exists():
                try:
                    with sqlite3.connect(db) as conn:
                        count = conn.execute("SELECT COUNT(*) FROM episodes").fetchone()[0]
                except sqlite3.OperationalError:
                    count = 0
                if count >= 3:
                    break
            time.sleep(0.01)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    stored = len(_rows(out))
    assert 3 <= stored < 32, "the kill should land mid-study"
    counts = run_study(load_study(path), out, resume=True, workers=2, progress=False, log=lambda _: None)
    assert counts["stored_before"] == stored and counts["ran"] == 32 - stored
    full = tmp_path / "full"
    run_study(load_study(path), full, workers=2, progress=False, log=lambda _: None)
    assert _comparable(_rows(out)) == _comparable(_rows(full))
    again = run_study(load_study(path), out, resume=True, progress=False, log=lambda _: None)
    assert again["ran"] == 0 and len(_rows(out)) == 32


def test_folder_refuses_another_study_and_a_rerun_without_resume(small_run, capsys):
    assert main([str(small_run / "nope.yaml"), "--out", str(small_run)]) == 2
    other = study_from_dict(dict(SMALL, episodes=5))
    with pytest.raises(ValueError, match="holds another study"):
        run_study(other, small_run, resume=True, progress=False)
    with pytest.raises(ValueError, match="add --resume"):
        run_study(study_from_dict(SMALL), small_run, progress=False)
    with pytest.raises(ValueError, match="not a study folder"):
        run_study(study_from_dict(SMALL), small_run / "..", progress=False)
    assert len(_rows(small_run)) == 32
    foreign = small_run.parent / "foreign"
    foreign.mkdir()
    sqlite3.connect(foreign / "results.sqlite").execute("CREATE TABLE mine (x)").connection.commit()
    before = (foreign / "results.sqlite").read_bytes()
    for args in (["report", str(foreign)], ["--controllers", "pid", "--envs", "auv_env/Waypoint-v1", "--out",
                                            str(foreign), "--resume"]):
        assert main(args) == 2
    assert (foreign / "results.sqlite").read_bytes() == before


@pytest.mark.parametrize("args", [
    ["--controllers", "pid,no/such/run", "--envs", "auv_env/Waypoint-v1"],
    ["--controllers", "pid", "--envs", "auv_env/Nope-v1"],
    ["--controllers", "pid", "--envs", "auv_env/Waypoint-v1", "--scenarios", "no-such-level"],
    ["--controllers", "pid", "--envs", "auv_env/Waypoint-v1", "--env-kwarg", "bogus=1"],
    ["--controllers", "pid", "--envs", "auv_env/Waypoint-v1", "--episodes", "0"],
])
def test_unknown_controller_or_env_fails_before_any_episode(args, tmp_path, capsys):
    out = tmp_path / "out"
    assert main([*args, "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ")
    assert not out.exists()


BAD = [
    ({"envs": ["auv_env/Waypoint-v1"]}, "controllers: missing"),
    ({"controllers": "pid", "envs": ["auv_env/Waypoint-v1"]}, "controllers: expected a non-empty list"),
    ({"controllers": [{"type": "lqr"}], "envs": ["auv_env/Waypoint-v1"]}, "controllers[0].type"),
    ({"controllers": [{"type": "pid", "options": {"gain": 1}}], "envs": ["auv_env/Waypoint-v1"]},
     "controllers[0].options.gain"),
    ({"controllers": [{"type": "mpc", "options": {"horizon": 0}}], "envs": ["auv_env/Waypoint-v1"]},
     "controllers[0].options"),
    ({"controllers": ["pid", "pid"], "envs": ["auv_env/Waypoint-v1"]}, "controllers[1]"),
    ({"controllers": ["pid", "./no_such_run"], "envs": ["auv_env/Waypoint-v1"]}, "controllers[1].path"),
    ({"controllers": ["pid"], "envs": ["auv_env/Nope-v1"]}, "envs[0].id"),
    ({"controllers": ["pid"], "envs": [{"id": "auv_env/Waypoint-v1", "kwarg": {}}]}, "envs[0].kwarg"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "episodes": 0}, "episodes"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "seed": -1}, "seed"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "episode": 3}, "episode: unknown key"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "scenarios": ["impossible"]}, "scenarios[0]"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "scenarios": [{"name": "x"}]},
     "scenarios[0].kwargs"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "sweeps": [{"stressor": "current..speed",
                                                                           "values": [1]}]}, "sweeps[0].stressor"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "sweeps": [{"stressor": "perturbation",
                                                                           "values": []}]}, "sweeps[0].values"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "sweeps": [{"stressor": "perturbation",
                                                                           "values": {"start": 0, "num": 3}}]},
     "sweeps[0].values.stop"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "sweeps": [  # the store could not tell them apart
        {"name": "low", "stressor": "perturbation", "values": [0.1]},
        {"name": "high", "stressor": "perturbation", "values": [0.3]}]}, "sweeps[1]: sweeps[0] already varies"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "compare": [["pid", "ppo"]]}, "compare[0]"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "deadline": -1}, "deadline"),
    ({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "oracle": "nmpc"}, "oracle"),
    ([1, 2], "study: expected a mapping"),
]


@pytest.mark.parametrize(("data", "key"), BAD, ids=[k for _, k in BAD])
def test_malformed_study_fails_naming_the_key(data, key, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(StudyError) as info:
        load_study(path)
    assert str(info.value).startswith(f"{path}: ") and key in str(info.value)


@pytest.mark.parametrize("content", [b"controllers: [pid\n", b"name: \xff\xfe\n"])
def test_unreadable_study_file_is_one_line(content, tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_bytes(content)
    assert main([str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"error: {path}")


def test_sweep_cells_and_seeds():
    study = study_from_dict({"controllers": ["pid"], "envs": ["auv_env/Waypoint-v1"], "episodes": 2, "seed": 7,
                             "sweeps": [{"stressor": "current.speed", "values": {"start": 0, "stop": 0.8, "num": 3},
                                         "base": {"current": "constant"}}]})
    cells = study.cells()
    assert [c.env_kwargs["current"] for c in cells] == [{"kind": "constant", "speed": v} for v in (0.0, 0.4, 0.8)]
    assert [t["seed"] for t in study.tasks()] == [7, 8] * 3
    assert len(study.hash) == 16 and study.hash != study_from_dict({**SMALL, "seed": 6}).hash


def _wilson(k, n):
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    return ci.low, ci.high


def test_report_intervals_equal_direct_scipy(small_run):
    rows = _rows(small_run)
    spec = json.loads(Store(small_run).study_info()["spec"])
    _, results = build_report(rows, spec, n_resamples=500)
    for (env, scenario, ctrl), cell in results["cells"].items():
        mine = [r for r in rows if (r["env"], r["scenario"], r["controller"], r["stressor"]) ==
                (env, scenario, ctrl, "")]
        k = sum(r["success"] for r in mine)
        assert cell["n"] == len(mine) == 4
        assert cell["success_ci"] == pytest.approx(_wilson(int(k), 4))
        x = np.array([r["rms_distance"] for r in mine])
        ref = stats.bootstrap((x,), lambda a, axis: stats.trim_mean(a, 0.25, axis=axis), n_resamples=500,
                              confidence_level=0.95, method="percentile", rng=np.random.default_rng(0))
        assert cell["rms_distance"] == pytest.approx((stats.trim_mean(x, 0.25), ref.confidence_interval.low,
                                                      ref.confidence_interval.high))
        assert cell["rms_distance_cvar"] == pytest.approx(x.max())  # worst 10 % of 4 episodes = the worst one
    for (a, b, scenario), (point, low, high) in results["improvement"].items():
        # Waypoint's comparison metric: time to goal, an episode that never reached it the worst
        xa, xb = (np.nan_to_num([r["time_to_goal"] for r in rows if (r["controller"], r["scenario"], r["stressor"])
                                 == (c, scenario, "")], nan=np.inf) for c in (a, b))
        direct = np.mean((xa[:, None] < xb[None, :]) + 0.5 * (xa[:, None] == xb[None, :]))
        assert point == pytest.approx(direct)
        assert low <= point <= high
    for (sweep, env, ctrl), entry in results["sweeps"].items():
        succ = [s["success"] for _, s in entry["curve"]]
        values = [json.loads(v) for v, _ in entry["curve"]]
        broken = [v for v, s in zip(values, succ) if s < 0.9]
        assert entry["break_point"] == (json.dumps(broken[0]) if broken else None)


def test_family_summary_pools_the_runs_of_a_family(small_run):
    from agents.study.report import family_summary

    rows = _rows(small_run)
    spec = json.loads(Store(small_run).study_info()["spec"])
    # the two controllers as two training seeds of one variant, and the same pair once more as single families
    renamed = {"pid": "x.s0", "pid-slow": "x.s1"}
    pooled_rows = [{**r, "controller": renamed[r["controller"]]} for r in rows]
    pooled_spec = {**spec, "controllers": [{**c, "name": renamed[c["name"]]} for c in spec["controllers"]]}
    lines, pooled = family_summary(pooled_rows, pooled_spec)
    _, single = family_summary(rows, spec)
    assert "| x (2 runs) |" in "\n".join(lines)
    columns = ["nominal", "mismatch", "disturbance.std 1.0", "disturbance.std 6.0"]
    assert {k[1] for k in pooled} == set(columns) and {k[2] for k in pooled} == {"x"}
    for label in columns:
        cell, a, b = pooled[("Waypoint-v1", label, "x")], *(single[("Waypoint-v1", label, c)] for c in renamed)
        assert cell["n"] == a["n"] + b["n"] == 8
        assert cell["member_success"] == {"x.s0": a["success"], "x.s1": b["success"]}
        assert cell["success"] == pytest.approx((a["success"] + b["success"]) / 2)
        scenario, stressor, value = ((label, "", "") if " " not in label else
                                     ("nominal", "disturbance.std", label.split()[1]))
        times = [r["time_to_goal"] for r in rows if (r["scenario"], r["stressor"], r["value"]) ==
                 (scenario, stressor, value) and np.isfinite(r["time_to_goal"])]
        assert cell["metric"] == "time_to_goal"  # Waypoint's comparison metric: median over the goals reached
        assert (cell["median"] == pytest.approx(np.median(times))) if times else math.isnan(cell["median"])
    # columns in the spec's order, sweep values ascending; a cell missing a run says so
    header = next(line for line in lines if line.startswith("| family |"))
    assert header == "| family | " + " | ".join(columns) + " |"
    partial = [r for r in pooled_rows if not (r["controller"] == "x.s1" and r["scenario"] == "mismatch")]
    lines, cells = family_summary(partial, pooled_spec)
    assert cells[("Waypoint-v1", "mismatch", "x")]["member_success"] == {"x.s0": single[("Waypoint-v1", "mismatch",
                                                                                        "pid")]["success"]}
    row = next(line for line in lines if line.startswith("| x (2 runs) |")).split(" | ")
    assert "[1 of 2 runs]" in row[2] and "runs]" not in row[1]


def test_sweep_values_are_in_plotting_order():
    from agents.study.report import sweep_values

    assert sweep_values({"values": [0.3, 0.0, 0.15]}) == [("0.0", 0.0), ("0.15", 0.15), ("0.3", 0.3)]
    assert sweep_values({"values": ["perfect", "hard", "moderate"]}) == [('"perfect"', "perfect"),
                                                                        ('"hard"', "hard"), ('"moderate"', "moderate")]


def test_probability_of_improvement_counts_a_missing_value_as_the_worst():
    from agents.study.report import comparison_metric, probability_of_improvement

    # A reached the goal in 2 of 3 episodes, B in none: 6 of 9 pairs A better, 3 ties (both missing) count one half
    a, b = np.array([10.0, 20.0, np.nan]), np.full(3, np.nan)
    assert probability_of_improvement([(a, b)], 200)[0] == pytest.approx((6 + 0.5 * 3) / 9)
    assert probability_of_improvement([(b, a)], 200)[0] == pytest.approx(0.5 * 3 / 9)
    row = {"time_to_goal": 1.0, "rms_distance": 2.0, "rms_cross_track": 3.0, "rms_vertical": 4.0}
    assert comparison_metric([{**row, "env_id": "auv_env/Waypoint-v1"}]) == "time_to_goal"
    assert comparison_metric([{**row, "env_id": "auv_env/PathFollowing-v1"}]) == "rms_cross_track"
    assert comparison_metric([{**row, "env_id": "not/Registered-v0"}]) == "rms_distance"  # the first error metric
    from auv_env.tasks.base import Task

    with pytest.raises(ValueError, match="neither a comparison_metric nor error_names"):
        Task().comparison_metric_name()


def test_oracle_normalised_scores_equal_direct_scipy(small_run):
    rows = [r for r in _rows(small_run) if r["stressor"] == ""]
    spec = dict(json.loads(Store(small_run).study_info()["spec"]), oracle="pid")  # pid plays the oracle here
    text, results = build_report(rows, spec, n_resamples=300)
    for (scenario, ctrl), (point, low, high) in results["normalised"].items():
        x = np.array([r["rms_distance"] for r in rows if (r["scenario"], r["controller"]) == (scenario, ctrl)])
        ref = np.array([r["rms_distance"] for r in rows if (r["scenario"], r["controller"]) == (scenario, "pid")])
        x = x / stats.trim_mean(ref, 0.25)
        boot = stats.bootstrap((x,), lambda a, axis: stats.trim_mean(a, 0.25, axis=axis), n_resamples=300,
                               confidence_level=0.95, method="percentile", rng=np.random.default_rng(0))
        assert (point, low, high) == pytest.approx((stats.trim_mean(x, 0.25), boot.confidence_interval.low,
                                                    boot.confidence_interval.high))
    assert results["normalised"][("nominal", "pid")][0] == pytest.approx(1.0)
    assert "normalised to the oracle `pid`" in text


def test_report_files(small_run):
    path = write_report(small_run, n_resamples=200)
    text = path.read_text()
    assert "## Waypoint-v1" in text and "Probability of improvement" in text and "Sweep" in text
    assert (small_run / "figures" / "summary_Waypoint-v1.png").stat().st_size > 0
    assert len((small_run / "episodes.csv").read_text().splitlines()) == 33


@pytest.mark.slow  # ~15 s on a busy machine: imports SB3/torch and loads a policy
def test_policies_run_on_their_task_and_the_file_less_form(tmp_path, capsys):
    run = make_run_folder(tmp_path / "ppo_wp")
    out = tmp_path / "cli"
    args = ["--controllers", f"pid,{run}", "--envs", "auv_env/Waypoint-v1,auv_env/StationKeeping-v2",
            "--sweep", "perturbation=0,0.3", "--episodes", "2", "--max-episode-steps", "10", "--no-progress"]
    assert main([*args, "--out", str(out), "--workers", "1"]) == 0
    rows = _rows(out)
    assert {(r["controller"], r["env"]) for r in rows} == {("pid", "Waypoint-v1"), ("pid", "StationKeeping-v2"),
                                                           ("ppo_wp", "Waypoint-v1")}
    assert sorted({r["value"] for r in rows}) == ["0", "0.3"] and len(rows) == 3 * 2 * 2
    capsys.readouterr()
    assert main([*args, "--out", str(out), "--resume"]) == 0
    assert "nothing to do" in capsys.readouterr().out and len(_rows(out)) == 12
    bad = {"controllers": [{"path": str(run), "envs": ["DepthHeading-v3"]}],  # 14 observations, not 15
           "envs": ["auv_env/Waypoint-v1", "auv_env/DepthHeading-v3"], "max_episode_steps": 5}
    with pytest.raises(StudyError, match="cannot act on this env"):
        run_study(study_from_dict(bad), tmp_path / "bad", progress=False)
    assert not (tmp_path / "bad").exists()


@pytest.mark.parametrize("name", ["quick.yaml", "scaling.yaml", "calibration.yaml"])
def test_shipped_study_files_are_valid(name):
    from pathlib import Path

    study = load_study(Path(__file__).resolve().parents[1] / "studies" / name)
    assert study.tasks()


def test_mpc_solve_times_per_episode_and_deadline_misses(tmp_path):
    data = {"name": "mpc", "episodes": 2, "max_episode_steps": 10, "deadline": 0.01, "envs": ["auv_env/Waypoint-v1"],
            "controllers": [{"name": "nmpc", "type": "mpc", "options": {"horizon": 5, "jit": False}}]}
    run_study(study_from_dict(data), tmp_path / "mpc", workers=1, progress=False, log=lambda _: None)
    rows = _rows(tmp_path / "mpc")
    times = [np.array(json.loads(r["solve_times"])) for r in rows]
    for row, t in zip(rows, times):
        assert row["solve_count"] == row["steps"] == t.size == 10
        assert np.array_equal(t, np.round(t, 7))  # stored to 1e-7 s; the row's statistics are from the full times
        assert row["solve_time_median"] == pytest.approx(np.median(t), rel=0, abs=0.5e-7)
        assert row["solve_time_max"] == pytest.approx(t.max(), rel=0, abs=0.5e-7)
        assert row["solver_solves"] == 10
    spec = json.loads(Store(tmp_path / "mpc").study_info()["spec"])
    _, results = build_report(rows, spec, n_resamples=100)
    assert results["solve_times"]["nmpc"]["misses"] == sum(int(np.sum(t > 0.01)) for t in times)
    assert results["solve_times"]["nmpc"]["n"] == 20


def test_controllers_are_built_once_per_worker():
    from agents.study import runner

    task = study_from_dict(SMALL).tasks()[0]
    runner._CACHE.clear()
    first = runner.run_task(task)
    env, controller = runner._CACHE[runner._cache_key(task)]
    second = runner.run_task(dict(task, episode=1, seed=task["seed"] + 1, key=(*task["key"][:5], 1)))
    assert len(runner._CACHE) == 1 and runner._CACHE[runner._cache_key(task)][1] is controller
    assert first["row"]["seed"] == task["seed"] and second["row"]["seed"] == task["seed"] + 1


@pytest.fixture(scope="module")
def batched_spec(tmp_path_factory):
    """A policy and the PID on two levels, 5 episodes a cell: chunks of 3 episodes split each policy cell 3 + 2."""
    run = make_run_folder(tmp_path_factory.mktemp("batched") / "ppo")
    return {"name": "batched", "episodes": 5, "seed": 3, "max_episode_steps": 40, "envs": ["auv_env/Waypoint-v1"],
            "controllers": ["pid", {"name": "ppo", "path": str(run)}], "scenarios": ["nominal", "hard"],
            "batch_episodes": 3}


def _by_key(rows):
    return {(r["controller"], r["scenario"], r["episode"]): r for r in rows}


@pytest.mark.slow  # ~10 s: imports SB3/torch, runs the study twice
def test_batched_policy_episodes_equal_one_env_per_episode(batched_spec, tmp_path):
    batched = study_from_dict(batched_spec)
    single = study_from_dict(dict(batched_spec, batch_episodes=1))
    assert batched.hash != single.hash  # batched float32 inference is another computation
    run_study(batched, tmp_path / "batched", workers=2, progress=False, log=lambda _: None)
    run_study(single, tmp_path / "single", workers=1, progress=False, log=lambda _: None)
    got, ref = _by_key(_rows(tmp_path / "batched")), _by_key(_rows(tmp_path / "single"))
    assert got.keys() == ref.keys() and len(got) == 2 * 2 * 5
    for key, row in ref.items():
        assert got[key]["seed"] == row["seed"] == 3 + key[2] and got[key]["steps"] == row["steps"], key
        for name, value in row.items():
            if name in TIMING or name in ("id", "worker") or not isinstance(value, float):
                continue
            if key[0] == "pid":  # one env per episode in both studies: identical
                assert got[key][name] == pytest.approx(value, rel=0, abs=0, nan_ok=True), (key, name)
            else:  # the same plant and seed; the policy's batched float32 forward pass differs in the last bits
                assert got[key][name] == pytest.approx(value, rel=1e-6, abs=1e-9, nan_ok=True), (key, name)


def test_work_units_chunk_policy_cells_and_rerun_a_partial_chunk_whole(batched_spec):
    from agents.study.runner import work_units

    tasks = study_from_dict(batched_spec).tasks()
    units = work_units(tasks, set(), 3)
    sizes = [(u[0]["controller"]["name"], [t["episode"] for t in u]) for u in units]
    assert sizes == [*[("pid", [i]) for i in range(5)], ("ppo", [0, 1, 2]), ("ppo", [3, 4])] * 2
    policy = [t for t in tasks if t["controller"]["name"] == "ppo"]
    done = {tuple(t["key"]) for t in policy[:4]} | {tuple(tasks[0]["key"])}  # ppo nominal 0-3 and pid nominal 0
    rerun = [[t["episode"] for t in u] for u in work_units(tasks, done, 3) if u[0]["controller"]["name"] == "ppo"]
    assert rerun == [[3, 4], [0, 1, 2], [3, 4]]  # nominal's chunk 0 is stored; its chunk 1 reruns whole
    assert len(work_units(tasks, done, 1)) == len(tasks) - len(done)
    assert work_units(tasks, {tuple(t["key"]) for t in tasks}, 3) == []


@pytest.mark.slow  # ~10 s: imports SB3/torch, runs the study twice
def test_a_resumed_batched_study_equals_an_uninterrupted_one_exactly(batched_spec, tmp_path):
    study = study_from_dict(batched_spec)
    run_study(study, tmp_path / "full", workers=1, progress=False, log=lambda _: None)
    run_study(study, tmp_path / "cut", workers=1, progress=False, log=lambda _: None)
    with sqlite3.connect(tmp_path / "cut" / "results.sqlite") as conn:  # as if killed inside chunks
        conn.execute("DELETE FROM episodes WHERE (controller = 'ppo' AND episode IN (1, 4)) OR episode = 2")
    left = len(_rows(tmp_path / "cut"))
    counts = run_study(study, tmp_path / "cut", resume=True, workers=2, progress=False, log=lambda _: None)
    assert counts["stored_before"] == left and counts["ran"] == 20 - left
    assert _comparable(_rows(tmp_path / "cut")) == _comparable(_rows(tmp_path / "full"))


def test_batch_episodes_keeps_the_published_hash_and_is_validated():
    # the hash of SMALL before batch_episodes existed: the committed study folders must still resume
    assert study_from_dict(SMALL).hash == study_from_dict(dict(SMALL, batch_episodes=1)).hash == "b2f4930ae468a1b9"
    for bad in (0, -2, 2.5, "4", True):
        with pytest.raises(StudyError, match="batch_episodes"):
            study_from_dict(dict(SMALL, batch_episodes=bad))


def test_a_vector_env_refuses_the_mpc():
    from agents.evaluate import UsageError, make_vector_env

    venv = make_vector_env("auv_env/Waypoint-v1", 2, max_episode_steps=5)
    with pytest.raises(UsageError, match="run the MPC on a single env"):
        run_episodes(make_controller("mpc", venv.unwrapped._template, horizon=5, jit=False), venv, 2, 0)


def test_a_copied_study_folder_resumes_from_another_checkout(tmp_path):
    """The hash uses policy paths relative to the study file, so a committed study resumes in a fresh clone."""
    import shutil

    first = tmp_path / "checkout_a"
    (first / "studies").mkdir(parents=True)
    (first / "runs").mkdir()
    make_run_folder(first / "runs" / "ppo")
    spec = {"name": "moved", "episodes": 1, "max_episode_steps": 5, "envs": ["auv_env/Waypoint-v1"],
            "controllers": ["pid", {"name": "ppo", "path": "../runs/ppo"}]}
    (first / "studies" / "moved.yaml").write_text(yaml.safe_dump(spec))
    study_a = load_study(first / "studies" / "moved.yaml")
    run_study(study_a, first / "out", workers=1, progress=False, log=lambda _: None)
    second = tmp_path / "checkout_b"
    shutil.copytree(first, second)
    study_b = load_study(second / "studies" / "moved.yaml")
    assert study_b.controllers[1].path.startswith(str(second)) and study_b.hash == study_a.hash
    counts = run_study(study_b, second / "out", workers=1, resume=True, progress=False, log=lambda _: None)
    assert counts["ran"] == 0 and counts["stored_before"] == 2
    # a checkout whose runs folder is a symbolic link to the first's (a git worktree sharing the trained runs)
    third = tmp_path / "worktree"
    (third / "studies").mkdir(parents=True)
    (third / "runs").symlink_to(first / "runs", target_is_directory=True)
    shutil.copy(first / "studies" / "moved.yaml", third / "studies" / "moved.yaml")
    study_c = load_study(third / "studies" / "moved.yaml")
    assert study_c.controllers[1].path.startswith(str(third)) and study_c.hash == study_a.hash
    spec["controllers"][1]["path"] = "../runs/ppo/model_final.zip"  # another policy is another study
    (second / "studies" / "moved.yaml").write_text(yaml.safe_dump(spec))
    assert load_study(second / "studies" / "moved.yaml").hash != study_a.hash


def test_controller_styles_group_training_seeds():
    from agents.study.report import controller_styles

    names = ["nmpc", "nmpc-oracle", "los-pid"] + [f"ppo-{v}.Waypoint.s{k}" for v in ("nominal", "rand", "moderate")
                                                  for k in range(5)]
    styles = controller_styles(names)
    assert len({styles[n][0] for n in names}) == 6  # one colour per family: 3 model-based, 3 RL variants
    assert {styles[f"ppo-rand.Waypoint.s{k}"][0] for k in range(5)} == {styles["ppo-rand.Waypoint.s0"][0]}
    labels = [styles[n][1] for n in names]
    assert labels[:3] == ["nmpc", "nmpc-oracle", "los-pid"]
    assert labels.count("_nolegend_") == 12 and "ppo-moderate (5 runs)" in labels
    many = controller_styles([f"c{i}" for i in range(14)])  # beyond tab10: still distinct
    assert len({c for c, _ in many.values()}) == 14


@pytest.mark.slow  # ~5 s: imports SB3/torch
def test_policy_batching_benchmark_reports_both_sides_and_their_agreement(tmp_path, capsys):
    from pathlib import Path

    from tests.helpers import load_script

    bench = load_script(Path(__file__).resolve().parents[1] / "benchmarks" / "policy_batching.py")
    run = make_run_folder(tmp_path / "ppo")
    assert bench.main([str(run), "--batch", "3", "--trials", "1", "--clock", "cpu"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["env_id"] == "auv_env/Waypoint-v1" and result["batch"] == 3
    assert set(result["episodes_per_s"]) == {"single", "batched"} and result["speedup"] > 0
    assert result["max_relative_return_difference"] < 1e-6
    assert bench.main([str(tmp_path / "nowhere")]) == 2
    assert capsys.readouterr().err.startswith("error: ")


@pytest.mark.slow  # ~5 s: imports SB3/torch
def test_run_episodes_on_a_vector_env_equals_single_envs_with_a_ragged_last_round(batched_spec):
    from agents.evaluate import load_user_policy, make_env, make_vector_env

    path = batched_spec["controllers"][1]["path"]
    env = make_env("auv_env/Waypoint-v1", {"scenario": "hard"}, 30)
    venv = make_vector_env("auv_env/Waypoint-v1", 2, {"scenario": "hard"}, 30)
    single = run_episodes(load_user_policy(path, env), env, 3, 7, record=True)
    batched = run_episodes(load_user_policy(path, venv), venv, 3, 7, record=True)
    assert [r["seed"] for r in batched["rows"]] == [7, 8, 9] and [r["episode"] for r in batched["rows"]] == [0, 1, 2]
    for got, ref in zip(batched["rows"], single["rows"]):
        assert got["steps"] == ref["steps"] and got["success"] == ref["success"]
        assert got["return"] == pytest.approx(ref["return"], rel=1e-6)
    assert batched["trajectory"].shape == single["trajectory"].shape
    np.testing.assert_allclose(batched["trajectory"], single["trajectory"], rtol=1e-6, atol=1e-8)
