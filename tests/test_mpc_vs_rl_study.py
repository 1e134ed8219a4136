"""The MPC-vs-RL study files and their training script (studies/train_rl_variants.py)."""

import json
import os
import shlex
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml

from agents.study.spec import load_study, study_from_dict
from tests.helpers import load_script

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ROOT / "studies"
ENV_IDS = ("auv_env/Waypoint-v1", "auv_env/PathFollowing-v1", "auv_env/DepthHeading-v3", "auv_env/StationKeeping-v2")
MODEL_BASED = {"nmpc": {}, "nmpc-offset-free-4dof": {"offset_free": True,
                                                     "disturbance_axes": ["surge", "sway", "heave", "yaw"]},
               "nmpc-oracle": {"oracle": True}, "los-pid": {}}


def _load_script():
    return load_script(STUDIES / "train_rl_variants.py")


script = _load_script()


def _stub_runs(root):
    """Every run folder the script plans, as validation sees one (config.yaml + a model file; nothing trained)."""
    for variant in script.ALL_VARIANTS.values():
        for env_id in ENV_IDS:
            for seed in script.SEEDS:
                folder = script.run_folder(root, variant.name, env_id, seed)
                folder.mkdir(parents=True)
                config = {"algorithm": variant.algo, "env_id": env_id, "seed": seed,
                          "hyperparameters": {"env_kwargs": variant.env_overrides}}
                (folder / "config.yaml").write_text(yaml.safe_dump(config))
                (folder / "best_model.zip").write_bytes(b"")


def test_full_study_validates_on_the_scripts_run_folders(tmp_path):
    (tmp_path / "studies").mkdir()
    shutil.copy(STUDIES / "mpc_vs_rl.yaml", tmp_path / "studies")
    _stub_runs(tmp_path / "runs" / "mpc_vs_rl")
    study = load_study(tmp_path / "studies" / "mpc_vs_rl.yaml")

    assert [e.id for e in study.envs] == list(ENV_IDS)
    assert [s.name for s in study.scenarios] == ["nominal", "moderate", "hard", "extreme"]
    assert study.episodes >= 100 and study.oracle == "nmpc-oracle"
    by_name = {c.name: c for c in study.controllers}
    for name, options in MODEL_BASED.items():
        assert by_name[name].kind == ("pid" if name == "los-pid" else "mpc") and by_name[name].options == options
    assert by_name["nmpc-oracle"].is_oracle and not by_name["nmpc"].is_oracle
    # one entry per run folder, bound to its run's task, named <variant>.<task>.s<seed>
    policies = [c for c in study.controllers if c.kind == "policy"]
    expected = {str(script.run_folder(tmp_path / "runs" / "mpc_vs_rl", v, e, s).resolve()):
                (script.controller_name(v, e, s), e) for v in script.VARIANTS for e in ENV_IDS for s in script.SEEDS}
    assert len(policies) == len(expected) == 7 * 4 * 5
    for c in policies:
        name, env_id = expected[c.path]
        assert c.name == name and c.envs == (env_id.split("/")[-1],)
    # the sweeps of the issue, with env keywords that exist
    assert {s.stressor for s in study.sweeps} == {"current.mean_speed", "mismatch", "loads", "navigation"}
    for sweep in study.sweeps:
        assert sweep.scenario == "nominal" and len(sweep.values) >= 4
    # compare: same task and training seed
    pairs = set(study.compare)
    for a, b in script.COMPARE:
        for env_id in ENV_IDS:
            for seed in script.SEEDS:
                assert (script.controller_name(a, env_id, seed), script.controller_name(b, env_id, seed)) in pairs
    # the file's RL part is what --print-study generates
    generated = yaml.safe_load(script.study_entries(tuple(script.VARIANTS), ENV_IDS, script.SEEDS,
                                                    script.DEFAULT_ROOT, STUDIES))
    shipped = yaml.safe_load((STUDIES / "mpc_vs_rl.yaml").read_text())
    assert [c for c in shipped["controllers"] if "path" in c] == generated["controllers"]
    assert all(pair in shipped["compare"] for pair in generated["compare"])
    # every cell gets each task's 4 model-based controllers and 35 policies (7 variants x 5 seeds)
    cells = study.cells()
    assert len(cells) == 4 * (4 + sum(len(s.values) for s in study.sweeps)) * (4 + 35)


PARTS = sorted(p.stem for p in STUDIES.glob("mpc_vs_rl_*.yaml") if p.stem != "mpc_vs_rl_quick")
PUBLISHED = [name for name in PARTS if (STUDIES / "results" / name / "results.sqlite").exists()]
# follow-up studies whose results are committed beside the parts (e.g. filter_velocity_noise)
FOLLOW_UPS = sorted(p.stem for p in STUDIES.glob("*.yaml")
                    if p.stem not in PARTS and (STUDIES / "results" / p.stem / "results.sqlite").exists())


@pytest.fixture(scope="module")
def stubbed_studies(tmp_path_factory):
    """The study files beside stub run folders of every policy they name (the models are not committed)."""
    root = tmp_path_factory.mktemp("parts")
    (root / "studies").mkdir()
    for name in PARTS + FOLLOW_UPS:
        shutil.copy(STUDIES / f"{name}.yaml", root / "studies")
    _stub_runs(root / "runs" / "mpc_vs_rl")
    return root / "studies"


def test_every_part_file_validates(stubbed_studies):
    assert {f"mpc_vs_rl_part{k}" for k in range(1, 61)} <= set(PARTS) and len(PUBLISHED) >= 60
    assert "filter_velocity_noise" in FOLLOW_UPS
    for name in PARTS:
        study = load_study(stubbed_studies / f"{name}.yaml")
        assert study.name == name and study.episodes in (20, 100), name


@pytest.mark.parametrize("name", PUBLISHED + FOLLOW_UPS)
def test_a_published_part_is_its_study_file_complete(stubbed_studies, name):
    # the committed database was produced by the committed file (same hash: `--resume` continues it, and the
    # README's commands reproduce it) and holds every episode the file asks for
    import sqlite3

    study = load_study(stubbed_studies / f"{name}.yaml")
    with sqlite3.connect(f"file:{STUDIES / 'results' / name / 'results.sqlite'}?mode=ro", uri=True) as conn:
        meta = dict(conn.execute("SELECT key, value FROM study"))
        keys = set(conn.execute("SELECT controller, env, scenario, stressor, value, episode FROM episodes"))
    assert meta["hash"] == study.hash and meta["name"] == name
    assert keys == {tuple(t["key"]) for t in study.tasks()}


# the sweeps' zero points that leave the plant as `nominal` has it: the same episodes, not new cells
NOMINAL_ZERO_POINTS = {("mismatch", "1.0"), ("loads", "0.0"), ("navigation", '"perfect"')}


def _episode_rows(name):
    import sqlite3

    with sqlite3.connect(f"file:{STUDIES / 'results' / name / 'results.sqlite'}?mode=ro", uri=True) as conn:
        return {row[:6]: row[6:] for row in conn.execute(
            "SELECT controller, env, scenario, stressor, value, episode, success, return FROM episodes")}


def test_sweep_zero_points_repeat_nominal_except_the_current_at_0_m_s():
    # parts 1-9 ran both `nominal` and the zero points: k = 1, no load and perfect navigation give nominal's
    # episodes exactly; a Gauss-Markov current of mean speed 0 m/s, its speed clipped at 0, still runs at a few
    # cm/s, so it is a cell of its own
    same, differ = {}, {}
    for name in (f"mpc_vs_rl_part{k}" for k in range(1, 10)):
        rows = _episode_rows(name)
        for (ctrl, env, scenario, stressor, value, episode), (success, ret) in rows.items():
            nominal = rows.get((ctrl, env, scenario, "", "", episode))
            if stressor and nominal is not None:
                equal = nominal[0] == success and abs(nominal[1] - ret) <= 1e-6 * max(abs(nominal[1]), 1.0)
                (same if equal else differ).setdefault((stressor, value), 0)
                (same if equal else differ)[(stressor, value)] += 1
    for point in NOMINAL_ZERO_POINTS:
        assert same.get(point, 0) >= 500 and point not in differ, point
    zero_current = ("current.mean_speed", "0.0")
    assert differ.get(zero_current, 0) >= 1000 and zero_current not in same


def test_every_cell_of_the_full_study_ran_at_100_episodes(stubbed_studies):
    # the README's claim: the parts together cover every (controller, task, cell, episode) of the full grid
    shutil.copy(STUDIES / "mpc_vs_rl.yaml", stubbed_studies)
    full = load_study(stubbed_studies / "mpc_vs_rl.yaml")
    wanted = set()
    for task in full.tasks():
        ctrl, env, scenario, stressor, value, episode = task["key"]
        if (stressor, value) in NOMINAL_ZERO_POINTS:
            stressor = value = ""
        wanted.add((ctrl, env, scenario, stressor, value, episode))
    ran = set()
    for name in PUBLISHED:
        if load_study(stubbed_studies / f"{name}.yaml").episodes == 100:
            ran |= _episode_rows(name).keys()
    missing = wanted - ran
    assert not missing, f"{len(missing)} episodes of the full study never ran at 100 episodes, e.g. {min(missing)}"


def test_full_study_names_the_missing_run_folder():
    with pytest.raises(ValueError, match=r"controllers\[4\]\.path.*ppo_nominal/Waypoint-v1/seed0"):
        study_from_dict(yaml.safe_load((STUDIES / "mpc_vs_rl.yaml").read_text()), "mpc_vs_rl.yaml",
                        STUDIES / "nowhere")


def test_quick_study_has_the_full_structure_at_ci_size():
    quick, full = (yaml.safe_load((STUDIES / n).read_text()) for n in ("mpc_vs_rl_quick.yaml", "mpc_vs_rl.yaml"))
    study = load_study(STUDIES / "mpc_vs_rl_quick.yaml")
    assert [c["name"] for c in quick["controllers"]] == [c["name"] for c in full["controllers"] if "path" not in c]
    assert [s["stressor"] for s in quick["sweeps"]] == [s["stressor"] for s in full["sweeps"]]
    assert set(quick["scenarios"]) < set(full["scenarios"]) and {e.name for e in study.envs} == {
        "StationKeeping-v2", "PathFollowing-v1"}
    assert study.oracle == "nmpc-oracle" and len(study.tasks()) <= 200
    assert quick["batch_episodes"] > 1 and full["batch_episodes"] > 1  # the policies' batched path runs in CI


def _run_script(args, capsys):
    code = script.main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_dry_run_lists_every_training_command(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = _run_script(["--dry-run", "--root", "r"], capsys)
    assert code == 0 and err == ""
    lines = out.splitlines()
    assert len(lines) == 7 * 4 * 5
    seen = set()
    for line in lines:
        argv = shlex.split(line)
        assert argv[:2] == ["python", str(ROOT / "train.py")] and "--no-progress" in argv
        opt = dict(zip(argv[2::2], argv[3::2]))
        variant = Path(opt["--run-dir"]).parts[1]
        v = script.VARIANTS[variant]
        assert opt["--algo"] == v.algo and opt["--timesteps"] == str(2_000_000 if v.algo != "sac" else 300_000)
        assert opt["--run-dir"] == f"r/{variant}/{opt['--env'].split('/')[-1]}/seed{opt['--seed']}"
        assert " ".join(v.env_args) in line
        seen.add((variant, opt["--env"], int(opt["--seed"])))
    assert seen == {(v, e, s) for v in script.VARIANTS for e in ENV_IDS for s in range(5)}
    assert not (tmp_path / "r").exists()  # a dry run writes nothing

    code, out, _ = _run_script(["--dry-run", "--root", "r", "--variants", "sac,ppo_memory", "--envs",
                                "DepthHeading,auv_env/Waypoint-v1", "--seeds", "1-2", "--timesteps", "1000"], capsys)
    argv = [shlex.split(line) for line in out.splitlines()]
    assert code == 0 and len(argv) == 2 * 2 * 2
    assert [a[a.index("--algo") + 1] for a in argv] == ["sac"] * 4 + ["recurrent_ppo"] * 4
    assert {a[a.index("--timesteps") + 1] for a in argv} == {"1000"}
    assert {a[a.index("--seed") + 1] for a in argv} == {"1", "2"}


def test_follow_up_variants_run_only_when_named(tmp_path, capsys, monkeypatch):
    # sac_curriculum trains for its own part; the default and the full study are the study's seven variants
    assert set(script.FOLLOW_UP_VARIANTS).isdisjoint(script.VARIANTS)
    assert set(script.ALL_VARIANTS) == set(script.VARIANTS) | set(script.FOLLOW_UP_VARIANTS)
    monkeypatch.chdir(tmp_path)
    code, out, _ = _run_script(["--dry-run", "--root", "r"], capsys)
    assert code == 0 and "sac_curriculum" not in out
    code, out, err = _run_script(["--dry-run", "--root", "r", "--variants", "sac_curriculum", "--envs",
                                  "PathFollowing"], capsys)
    assert code == 0, err
    lines = [shlex.split(line) for line in out.splitlines()]
    assert len(lines) == 5 and not (tmp_path / "r").exists()
    for seed, argv in enumerate(lines):
        opt = dict(zip(argv[2::2], argv[3::2]))
        assert opt["--algo"] == "sac" and opt["--timesteps"] == "300000" and opt["--randomization"] == "null"
        assert opt["--run-dir"] == f"r/sac_curriculum/PathFollowing-v1/seed{seed}"
        # the --hp text train.py parses is the curriculum plan_run checked
        key, _, value = opt["--hp"].partition("=")
        assert key == "curriculum" and yaml.safe_load(value) == script.FOLLOW_UP_VARIANTS[
            "sac_curriculum"].overrides["curriculum"]
    stages = script.FOLLOW_UP_VARIANTS["sac_curriculum"].overrides["curriculum"]
    assert stages[0] == {"env_kwargs": {"perturbation": 0.2}, "until": 50_000} and stages[-1] == {"level": "moderate"}
    code, out, _ = _run_script(["--print-study", "--root", "r", "--variants", "sac_curriculum", "--envs",
                                "PathFollowing", "--seeds", "3"], capsys)
    entries = yaml.safe_load(out)
    assert code == 0 and [c["name"] for c in entries["controllers"]] == ["sac-curriculum.PathFollowing.s3"]


def test_a_curriculum_run_evaluates_on_its_last_stage(tmp_path):
    # the study scores a curriculum run on the level it was trained towards (moderate), not on its first stage
    from agents.runs import run_environment

    folder = tmp_path / "run"
    folder.mkdir()
    variant = script.FOLLOW_UP_VARIANTS["sac_curriculum"]
    hyper = {"env_kwargs": dict(variant.env_overrides), **variant.overrides}
    (folder / "config.yaml").write_text(yaml.safe_dump({"algorithm": "sac", "env_id": "auv_env/PathFollowing-v1",
                                                        "seed": 0, "hyperparameters": hyper}))
    env_id, kwargs = run_environment(folder)
    assert env_id == "auv_env/PathFollowing-v1"
    assert kwargs == {"randomization": None, "perturbation": None, "scenario": "moderate"}


@pytest.mark.parametrize("args, named", [
    (["--variants", "ppo_nominal,dqn"], "--variants"),
    (["--variants", "sac,sac"], "--variants"),
    (["--envs", "Pendulum"], "--envs"),
    (["--seeds", "x"], "--seeds"),
    (["--seeds", "3-1"], "--seeds"),
    (["--seeds", "0,0"], "--seeds"),
    (["--seeds", "-1"], "--seeds"),
    (["--timesteps", "0"], "--timesteps"),
    (["--timesteps", "1e6"], "--timesteps"),
    (["--jobs", "0"], "--jobs"),
    (["--eval-episodes", "-2"], "--eval-episodes"),
    (["--baselines", "lqr"], "--baselines"),
    (["--bogus"], "--bogus"),
])
def test_bad_arguments_are_one_line_and_exit_2(args, named, tmp_path, capsys):
    code, out, err = _run_script([*args, "--root", tmp_path / "r", "--dry-run"], capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("error: ") and named in err
    assert not (tmp_path / "r").exists()


def test_command_line_exit_status(tmp_path):
    proc = subprocess.run([sys.executable, str(STUDIES / "train_rl_variants.py"), "--seeds", "a", "--root",
                           str(tmp_path)], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 2 and proc.stderr.startswith("error: --seeds") and "Traceback" not in proc.stderr


def test_unfinished_or_foreign_folders_are_refused(tmp_path, capsys):
    args = ["--variants", "ppo_rand", "--envs", "Waypoint", "--seeds", "0", "--root", tmp_path, "--dry-run"]
    folder = script.run_folder(tmp_path, "ppo_rand", "auv_env/Waypoint-v1", 0)
    folder.mkdir(parents=True)
    (folder / "notes.txt").write_text("mine")
    code, _, err = _run_script(args, capsys)
    assert code == 2 and "no readable meta.json" in err
    (folder / "notes.txt").unlink()
    (folder / "meta.json").write_text(json.dumps({"status": "interrupted", "timesteps": 5000}))
    (folder / "config.yaml").write_text(yaml.safe_dump({"algorithm": "ppo", "env_id": "auv_env/Waypoint-v1", "seed": 0,
                                                        "hyperparameters": {"n_timesteps": 2_000_000}}))
    code, _, err = _run_script(args, capsys)
    assert code == 2 and "5000 of 2000000" in err and "--resume" in err
    code, _, err = _run_script([*args, "--resume"], capsys)  # nothing saved to resume from
    assert code == 2 and "no model or checkpoint" in err
    assert sorted(p.name for p in folder.iterdir()) == ["config.yaml", "meta.json"]


@pytest.mark.slow  # the issue's CI check: trains a 4096-step PPO through the script and runs the whole quick
# study (160 + 20 episodes, NMPC builds) and its report: 133-280 s measured on 2 shared cores (load 4-8)
def test_quick_study_end_to_end_with_a_policy_trained_by_the_script(tmp_path, capsys, monkeypatch):
    from agents.study.__main__ import main as study_main
    from agents.study.store import Store

    monkeypatch.chdir(tmp_path)
    root = tmp_path / "runs"
    one = ["--variants", "ppo_nominal", "--envs", "StationKeeping", "--seeds", "0", "--root", root]
    code, out, err = _run_script([*one, "--timesteps", 4096, "--eval-episodes", 1], capsys)
    assert code == 0, err
    run = script.run_folder(root, "ppo_nominal", "auv_env/StationKeeping-v2", 0)
    config = yaml.safe_load((run / "config.yaml").read_text())
    assert config["algorithm"] == "ppo" and config["seed"] == 0
    env_kwargs = config["hyperparameters"]["env_kwargs"]
    assert env_kwargs.get("randomization") is None and env_kwargs.get("perturbation") is None  # the nominal plant
    assert json.loads((run / "meta.json").read_text())["status"] == "complete"
    # finished: skipped; more steps: only with --resume
    code, out, _ = _run_script([*one, "--timesteps", 4096, "--dry-run"], capsys)
    assert code == 0 and out.startswith("# finished (4096 steps)")
    code, _, err = _run_script([*one, "--timesteps", 8192, "--dry-run"], capsys)
    assert code == 2 and "--resume" in err
    code, out, _ = _run_script([*one, "--timesteps", 8192, "--dry-run", "--resume"], capsys)
    assert code == 0 and f"--resume {run.relative_to(tmp_path)} --timesteps 8192" in out

    data = yaml.safe_load((STUDIES / "mpc_vs_rl_quick.yaml").read_text())
    data["controllers"].append({"name": "ppo-nominal.StationKeeping.s0", "path": str(run)})
    data["compare"].append(["ppo-nominal.StationKeeping.s0", "nmpc"])
    study_file = tmp_path / "quick.yaml"
    study_file.write_text(yaml.safe_dump(data))
    total = len(study_from_dict(data).tasks())
    out_dir = tmp_path / "study"
    assert study_main([str(study_file), "--out", str(out_dir), "--workers", "2", "--no-progress"]) == 0
    assert study_main(["report", str(out_dir), "--bootstrap", "200"]) == 0
    store = Store(out_dir)
    try:
        rows = store.rows()
    finally:
        store.close()
    assert len(rows) == total
    assert {r["env"] for r in rows if r["controller"].startswith("ppo")} == {"StationKeeping-v2"}
    report = (out_dir / "report.md").read_text()
    for text in ("## StationKeeping-v2", "## PathFollowing-v1", "normalised to the oracle `nmpc-oracle`",
                 "Sweep `navigation-noise`", "| ppo-nominal.StationKeeping.s0 | nmpc |"):
        assert text in report


@pytest.mark.slow  # ~15 s: starts a local Ray
def test_ray_backend_runs_each_command_as_a_task(tmp_path, capsys, monkeypatch):
    # the planned runs, each "trained" by a stand-in command that writes its folder (or fails for seed 1)
    def stand_in(run):
        code = f"import pathlib; pathlib.Path({str(run.folder)!r}).mkdir(parents=True); print('trained', {run.seed})"
        return [sys.executable, "-c", code + ("; raise SystemExit(3)" if run.seed == 1 else "")]

    monkeypatch.setattr(script, "command", stand_in)
    code, out, err = _run_script(["--variants", "sac", "--envs", "Waypoint", "--seeds", "0-2", "--root", tmp_path,
                                  "--backend", "ray", "--jobs", "2"], capsys)
    assert code == 1 and "1 run(s) failed" in err and out.count("done  ") == 2 and "FAILED (exit 3)" in out
    for seed in range(3):
        assert script.run_folder(tmp_path, "sac", "auv_env/Waypoint-v1", seed).is_dir()
        log = (tmp_path / "logs" / f"sac_Waypoint-v1_seed{seed}.log").read_text()
        assert f"--seed {seed}" in log and f"trained {seed}" in log


def test_a_run_another_process_started_after_planning_is_skipped(tmp_path, capsys, monkeypatch):
    # seed 0's stand-in starts seed 1's folder, as a second launcher would while this one waits for a free job
    taken = script.run_folder(tmp_path, "sac", "auv_env/Waypoint-v1", 1)

    def stand_in(run):
        code = (f"import pathlib; p = pathlib.Path({str(taken)!r}); p.mkdir(parents=True); "
                "(p / 'meta.json').write_text('theirs')")
        return [sys.executable, "-c", code if run.seed == 0 else "raise SystemExit(3)"]

    monkeypatch.setattr(script, "command", stand_in)
    code, out, err = _run_script(["--variants", "sac", "--envs", "Waypoint", "--seeds", "0-1", "--root", tmp_path,
                                  "--jobs", "1"], capsys)
    assert code == 0 and not err, err
    assert out.count("start ") == 1 and f"skip   {script._display(taken)}" in out
    assert (taken / "meta.json").read_text() == "theirs"  # the other process's run is untouched
    assert not (tmp_path / "logs" / "sac_Waypoint-v1_seed1.log").exists()  # nothing was started for it


def test_an_interrupt_reaches_each_run_once(tmp_path, capsys, monkeypatch):
    # stand-in runs that note their session and every SIGINT, and exit (as train.py does, after saving) on the first
    def stand_in(run):
        note = tmp_path / f"seed{run.seed}.txt"
        code = ("import os, signal, sys, time\n"
                f"note = open({str(note)!r}, 'a', buffering=1)\n"
                "note.write(f'session {os.getsid(0)}\\n')\n"
                "def stop(signum, frame):\n"
                "    note.write('SIGINT\\n'); time.sleep(0.5); sys.exit(130)\n"
                "signal.signal(signal.SIGINT, stop)\n"
                "time.sleep(60)\n")
        return [sys.executable, "-c", code]

    monkeypatch.setattr(script, "command", stand_in)

    def interrupt_when_both_started():
        deadline = time.time() + 30
        while time.time() < deadline and not all((tmp_path / f"seed{k}.txt").exists() for k in (0, 1)):
            time.sleep(0.05)
        time.sleep(0.2)
        os.kill(os.getpid(), signal.SIGTERM)  # as a scheduler would; the launcher treats it as Ctrl-C

    before = signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)
    threading.Thread(target=interrupt_when_both_started, daemon=True).start()
    started = time.time()
    code, out, err = _run_script(["--variants", "sac", "--envs", "Waypoint", "--seeds", "0-2", "--root",
                                  tmp_path / "runs", "--jobs", "2"], capsys)
    assert code == 130 and "--resume" in err and time.time() - started < 30
    assert out.count("start ") == 2  # seed 2 never started
    for seed in (0, 1):
        lines = (tmp_path / f"seed{seed}.txt").read_text().splitlines()
        assert lines[0] != f"session {os.getsid(0)}"  # its own session: a terminal's Ctrl-C reaches the launcher only
        assert lines[1:] == ["SIGINT"]  # exactly one signal, from the launcher
    assert (signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)) == before  # restored


def test_summary_reports_success_per_seed_and_steps_to_90_percent(tmp_path, capsys):
    import numpy as np

    env_id = "auv_env/StationKeeping-v2"
    histories = {0: [0.0, 0.5, 0.9, 1.0], 1: [0.0, 0.2, 0.4, 0.6]}
    for seed, success in histories.items():
        folder = script.run_folder(tmp_path, "ppo_nominal", env_id, seed)
        folder.mkdir(parents=True)
        (folder / "meta.json").write_text(json.dumps({"status": "complete", "timesteps": 400_000,
                                                      "learn_seconds": 200.0}))
        np.savez(folder / "evaluations.npz", timesteps=np.array([100_000, 200_000, 300_000, 400_000]),
                 successes=np.repeat(np.array(success)[:, None], 2, axis=1),
                 results=np.zeros((4, 2)))
    first = script.run_result(script.run_folder(tmp_path, "ppo_nominal", env_id, 0))
    assert first["to_solved"] == 300_000 and first["seconds_to_solved"] == pytest.approx(150.0)
    assert first["final"] == 1.0 and first["best"] == 1.0
    assert script.run_result(script.run_folder(tmp_path, "ppo_nominal", env_id, 1))["to_solved"] is None
    assert script.run_result(script.run_folder(tmp_path, "ppo_nominal", env_id, 2)) is None
    # a resumed run: its learning time is every segment's (the meta's learn_seconds is the last one's)
    meta_path = script.run_folder(tmp_path, "ppo_nominal", env_id, 0) / "meta.json"
    meta = json.loads(meta_path.read_text())
    meta_path.write_text(json.dumps({**meta, "learn_seconds": 50.0, "history": [{"learn_seconds": 150.0}]}))
    assert script.run_result(meta_path.parent)["seconds_to_solved"] == pytest.approx(150.0)
    assert script.main(["--summary", "--variants", "ppo_nominal", "--envs", "StationKeeping", "--root",
                        str(tmp_path)]) == 0
    row = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| ppo_nominal")]
    assert row == ["| ppo_nominal | StationKeeping-v2 | 2 (400,000 steps) | s0 100 %, s1 60 % | 80 % (60 %-100 %) | "
                   "1/2 | 300,000 | 150 s |"]
