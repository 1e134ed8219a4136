"""Trajectory identification (auv_env.identification): log format, equation and output error, identifiability."""

import numpy as np
import pytest

import coefficients
from auv_env import identification as idn
from auv_env.physics.thrusters import ThrusterLayout
from coefficients.__main__ import main as cli

HYDRO = coefficients.HYDRODYNAMIC_NAMES


@pytest.fixture(scope="module")
def clean_log():
    truth = idn.random_vehicle(3)
    return truth, idn.exciting_rollout(truth, duration=60.0, dt=0.2, seed=2, substeps=4, **idn.STUDY_EXCITATION)


def test_equation_error_regressors_are_eq3_of_the_shared_model():
    # with the true coefficients, A beta = y holds wherever the accelerations are the model's own (random states)
    from auv_env.physics import dynamics

    truth = idn.random_vehicle(1)
    rng = np.random.default_rng(0)
    states = np.column_stack([rng.normal(size=(50, 4)), rng.normal(0.0, [1.0, 0.3, 0.3, 0.3], (50, 4))])
    tau, dist = rng.normal(0.0, [20.0, 20.0, 5.0], (50, 3)), rng.normal(0.0, 3.0, 50)
    acc = np.asarray(dynamics.state_derivative(states, tau, truth, sway_disturbance=dist))[:, 4:8]
    A, y = idn.equation_error_regressors(states[:, 4:8], acc, tau, truth, dist)
    beta = np.array([getattr(truth, n) for n in HYDRO])
    assert A.shape == (50, 4, 12) and y.shape == (50, 4)
    assert np.allclose(A @ beta, y, rtol=1e-12, atol=1e-9 * np.abs(y).max())
    wrong = beta * np.where(np.arange(12) == 6, 1.1, 1.0)  # Z_ww 10 % off: heave rows only
    assert np.allclose((A @ wrong - y)[:, [0, 1, 3]], 0.0, atol=1e-9 * np.abs(y).max())
    assert np.abs((A @ wrong - y)[:, 2]).max() > 1e-3


def test_output_error_recovers_a_noise_free_log(clean_log):
    truth, log = clean_log
    result = idn.output_error(log, truth, start=coefficients.load("hong2022"), disturbance=None)
    for n in HYDRO:
        assert result.values[n] == pytest.approx(getattr(truth, n), rel=1e-3), n
    assert result.method == "output-error" and result.extra["solver"] == "gauss-newton"


@pytest.mark.slow
def test_gauss_newton_equals_ipopt():
    # the fast route (Schur-complement Gauss-Newton) and IPOPT solve the same problem (about 25 s)
    truth = idn.random_vehicle(3)
    log = idn.exciting_rollout(truth, duration=60.0, dt=0.2, seed=2, substeps=4, disturbance=idn.STUDY_DISTURBANCE,
                               **idn.STUDY_EXCITATION)
    noisy = idn.add_navigation_noise(log, np.random.default_rng(1))
    a = idn.output_error(noisy, truth, disturbance="segment")
    b = idn.output_error(noisy, truth, disturbance="segment", solver="ipopt")
    for n in HYDRO:
        assert a.values[n] == pytest.approx(b.values[n], rel=1e-3), n
        assert a.std[n] == pytest.approx(b.std[n], rel=1e-2), n


def test_log_round_trip_irregular_steps_missing_samples_and_thrusters(tmp_path):
    truth = coefficients.load("hong2022")
    log = idn.exciting_rollout(truth, duration=120.0, dt=0.02, seed=0)
    rng = np.random.default_rng(0)
    keep = np.sort(np.concatenate([[0], 1 + np.flatnonzero(rng.random(len(log["time"]) - 1) > 0.1)]))
    gappy = {k: v[keep].copy() for k, v in log.items()}  # 10 % of the rows missing: irregular steps
    for k in list(gappy):
        if k.startswith("tau"):
            gappy[k] = log[k][keep]  # inputs act until the next logged row: hold them over the dropped rows
    gappy["v"][rng.choice(len(keep), 30, replace=False)] = np.nan  # blank cells
    idn.save_log(gappy, tmp_path / "log.csv")
    back = idn.load_log(tmp_path / "log.csv")
    assert np.array_equal(np.isnan(back["v"]), np.isnan(gappy["v"]))
    assert np.allclose(back["time"], gappy["time"], rtol=0, atol=0)
    # per-thruster forces instead of the wrench
    layout = ThrusterLayout.default()
    forces = np.column_stack([gappy[c] for c in idn.TAU_COLUMNS]) @ np.linalg.pinv(layout.allocation_matrix).T
    header = ["time", *idn.MEASURED, *(f"thrust_{j}" for j in range(forces.shape[1]))]
    rows = np.column_stack([gappy["time"], *(gappy[c] for c in idn.MEASURED), forces])
    text = ",".join(header) + "\n" + "\n".join(",".join("" if np.isnan(x) else repr(float(x)) for x in r)
                                               for r in rows)
    (tmp_path / "thrust.csv").write_text(text + "\n")
    thrust = idn.load_log(tmp_path / "thrust.csv")
    for c in idn.TAU_COLUMNS:
        assert np.allclose(thrust[c], gappy[c], atol=1e-9)
    result = idn.equation_error(thrust, truth)
    for n in HYDRO:  # only samples with both neighbours present enter; the irregular steps are exact
        assert result.values[n] == pytest.approx(getattr(truth, n), rel=0.02), n
    with pytest.raises(idn.LogError, match="exists"):
        idn.save_log(gappy, tmp_path / "log.csv")


@pytest.mark.parametrize("edit,match", [
    (lambda lines: lines.__setitem__(5, ",".join(c if j != 5 else "abc" for j, c in enumerate(lines[5].split(",")))),
     r"log\.csv line 6 column 'u': expected a number, got 'abc'"),
    (lambda lines: lines.__setitem__(5, ",".join(c if j != 6 else "inf" for j, c in enumerate(lines[5].split(",")))),
     r"line 6 column 'v': non-finite"),
    (lambda lines: lines.__setitem__(5, "x," + lines[5].split(",", 1)[1]), r"log\.csv line 6 column 'time'"),
    (lambda lines: lines.__setitem__(7, lines[3]), r"line 8 column 'time': not increasing"),
    (lambda lines: lines.__setitem__(0, lines[0].replace("tau_Z", "tau_z")), r"no input columns"),
    (lambda lines: lines.__setitem__(0, lines[0].replace(",v,", ",vel,")), r"lacks column\(s\) \['v'\]"),
])
def test_log_errors_name_file_line_and_column(tmp_path, edit, match):
    log = idn.exciting_rollout("hong2022", duration=4.0, dt=0.2, seed=0)
    idn.save_log(log, tmp_path / "log.csv")
    lines = (tmp_path / "log.csv").read_text().splitlines()
    edit(lines)
    (tmp_path / "log.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(idn.LogError, match=match):
        idn.load_log(tmp_path / "log.csv")


def test_undetermined_coefficients_are_named(tmp_path, capsys):
    # No yaw excitation: the vehicle hardly turns, so the sway and yaw terms are not determined. The poorly excited
    # fit stops when its cost stalls (~50 + 7 steps, ~6 s; it used to creep along the flat valley to 2 x 100 steps)
    hong = coefficients.load("hong2022")
    flat = idn.add_navigation_noise(idn.exciting_rollout(hong, duration=60.0, dt=0.2, seed=0, substeps=4,
                                                         yaw_amplitude=0.0), np.random.default_rng(0))
    excited = idn.add_navigation_noise(idn.exciting_rollout(hong, duration=60.0, dt=0.2, seed=0, substeps=4,
                                                            **idn.STUDY_EXCITATION), np.random.default_rng(0))
    bad = idn.output_error(flat, hong, disturbance=None)
    good = idn.output_error(excited, hong, disturbance=None)
    assert [p["status"] for p in bad.extra["passes"]] == ["cost stalled"] * 2
    assert all(p["iterations"] < 100 for p in bad.extra["passes"])
    assert [p["status"] for p in good.extra["passes"]] == ["converged"] * 2
    assert {"Y_v", "Y_vv", "N_r"} <= set(bad.identifiability.undetermined())
    assert not {"Y_v", "Y_vv", "N_r"} & set(good.identifiability.undetermined())
    for n in ("Y_v", "Y_vv", "N_r", "N_rr"):  # an order of magnitude less information without turns
        assert bad.identifiability.relative_std[n] > 10 * good.identifiability.relative_std[n], n
    assert bad.condition_number > good.condition_number
    idn.save_log(flat, tmp_path / "flat.csv")
    args = ["identify", str(tmp_path / "flat.csv")]  # equation error (fast): on a noisy log it determines little
    assert cli([*args, "-o", str(tmp_path / "b.toml"), "--strict"]) == 2
    assert "does not determine" in capsys.readouterr().err and not (tmp_path / "b.toml").exists()


def test_ou_disturbance_prior(clean_log):
    # a log without disturbance: the prior's zero path is the truth, so the coefficients come back exactly (one pass
    # at the default noise levels: re-estimated from a clean log's residuals they fall to the floor, where the
    # integrator's error, not the prior, decides the disturbance path)
    truth, log = clean_log
    result = idn.output_error(log, truth, start=coefficients.load("hong2022"), disturbance="ou", passes=1)
    for n in HYDRO:
        assert result.values[n] == pytest.approx(getattr(truth, n), rel=1e-3), n
    # with an unknown OU sway force, knowing its statistics is worth more than free levels per segment, and less
    # than knowing the force itself (sway damping's information)
    truth = idn.random_vehicle(4)
    log = idn.exciting_rollout(truth, duration=90.0, dt=0.2, seed=3, substeps=4, disturbance=idn.STUDY_DISTURBANCE,
                               design="steps", **idn.STUDY_EXCITATION)
    noisy = idn.add_navigation_noise(log, np.random.default_rng(3))
    ramp = idn.output_error(noisy, truth, start=truth)
    ou = idn.output_error(noisy, truth, start=truth, disturbance="ou", segment_duration=6.0)
    known = idn.output_error(dict(noisy, sway_disturbance=log["sway_disturbance"]), truth, start=truth,
                             disturbance=None)
    for n in ("Y_v", "Y_vv"):
        assert known.std[n] < ou.std[n] < ramp.std[n], n
    with pytest.raises(ValueError, match="disturbance_prior"):
        idn.output_error(noisy, truth, disturbance="ou", disturbance_prior=(2.0, 0.0))
    with pytest.raises(ValueError, match="clusters per unknown"):  # 90 s: 6 clusters of 15 s for 12 coefficients
        idn.output_error(noisy, truth, covariance="sandwich")


def test_steps_design_excites_heave_and_turns():
    hong = coefficients.load("hong2022")
    multi = idn.exciting_rollout(hong, duration=120.0, dt=0.2, seed=0, substeps=4, **idn.STUDY_EXCITATION)
    steps = idn.exciting_rollout(hong, duration=120.0, dt=0.2, seed=0, substeps=4, design="steps",
                                 **idn.STUDY_EXCITATION)
    rms = {k: (np.sqrt(np.mean(multi[k] ** 2)), np.sqrt(np.mean(steps[k] ** 2))) for k in ("w", "r")}
    assert rms["w"][1] > 1.5 * rms["w"][0] and rms["r"][1] > 1.3 * rms["r"][0], rms
    with pytest.raises(ValueError, match="design"):
        idn.exciting_rollout(hong, duration=10.0, design="chirp")


def test_information_without_content_gives_infinite_variance():
    # a pseudo-inverse would call an unexcited coefficient perfectly determined (variance 0)
    F = np.diag([4.0, 0.0, 1.0, 1.0, 2.0])
    F[2, 3] = F[3, 2] = 1.0  # 2 and 3 always appear together: only their sum is determined
    cov = idn.covariance_from_information(F * 1e6)
    assert np.isinf(cov[1, 1]) and np.isinf(cov[2, 2]) and np.isinf(cov[3, 3])
    assert cov[0, 0] == pytest.approx(0.25e-6) and cov[4, 4] == pytest.approx(0.5e-6) and cov[0, 4] == 0.0
    good = np.array([[2.0, 1.0], [1.0, 2.0]])
    assert np.allclose(idn.covariance_from_information(good), np.linalg.inv(good))
    with pytest.raises(ValueError, match="not finite"):
        idn.covariance_from_information(np.array([[1.0, np.nan], [np.nan, 1.0]]))


def test_a_log_without_motion_is_named_not_a_linear_algebra_error(tmp_path, capsys):
    # 12 s at rest, no input, navigation noise: nothing is excited
    hong = coefficients.load("hong2022")
    n = 60
    rest = {"time": np.arange(n) * 0.2, "z": np.full(n, 5.0), **{c: np.zeros(n) for c in ("u", "v", "w", "r", "psi")},
            **{c: np.zeros(n) for c in idn.TAU_COLUMNS}}
    noisy = idn.add_navigation_noise(rest, np.random.default_rng(0))
    result = idn.output_error(noisy, hong)
    assert set(result.identifiability.undetermined()) == set(HYDRO)
    assert np.isinf(result.std["Y_v"]) and result.condition_number == np.inf
    assert all(p["status"] == "cost stalled" for p in result.extra["passes"])
    idn.save_log(noisy, tmp_path / "rest.csv")
    assert cli(["identify", str(tmp_path / "rest.csv"), "--method", "output-error", "--set", "hong2022",
                "-o", str(tmp_path / "r.toml")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and "does not determine" in err[0], err
    assert not (tmp_path / "r.toml").exists()


def test_cli_output_error_on_a_log(tmp_path, capsys):
    truth = idn.random_vehicle(5)
    log = idn.exciting_rollout(truth, duration=60.0, dt=0.2, seed=4, substeps=4, **idn.STUDY_EXCITATION)
    idn.save_log(log, tmp_path / "log.csv")
    truth.to_toml(tmp_path / "vehicle.toml")
    assert cli(["identify", str(tmp_path / "log.csv"), "--method", "output-error", "--disturbance", "none",
                "--set", str(tmp_path / "vehicle.toml"), "--start", "hong2022", "-o", str(tmp_path / "id.toml")]) == 0
    assert "method: output-error" in capsys.readouterr().out
    got = coefficients.load(tmp_path / "id.toml")
    assert got.uncertainty is not None
    for n in HYDRO:
        assert getattr(got, n) == pytest.approx(getattr(truth, n), rel=1e-3), n


@pytest.mark.slow
def test_noisy_ten_minute_logs_output_error_calibrated_equation_error_biased():
    # two draws of the study (python -m auv_env.identification --draws 20 runs all 20: 93.3 % covered; about 10 s
    # each here, plus ~20 s compiling the step once per process)
    draws = [idn.study_draw(i) for i in range(2)]
    z = np.array([[d["output-error"][n]["z"] for n in HYDRO] for d in draws])
    oe = np.array([[d["output-error"][n]["rel_error"] for n in HYDRO] for d in draws])
    ee = np.array([[d["equation-error"][n]["rel_error"] for n in HYDRO] for d in draws])
    assert np.mean(np.abs(z) <= 1.96) >= 0.9
    assert np.all(np.abs(z) < 4.0)
    # the cluster-robust sandwich (covariance="sandwich") agrees with the model-based errors within a factor 1.5
    ratio = np.array([[d["output-error"][n]["z"] / d["output-error"][n]["z_sandwich"] for n in HYDRO] for d in draws])
    assert 1 / 1.5 < np.median(ratio) < 1.5
    rel_std = np.array([[d["output-error"][n]["std"] / abs(d["truth"][n]) for n in HYDRO] for d in draws])
    assert np.all(np.abs(oe)[rel_std < 0.02] < 0.05)  # the well-determined coefficients within 5 %
    assert np.median(np.abs(ee)) > 5 * np.median(np.abs(oe))  # errors in variables bias equation error


@pytest.mark.slow
def test_nmpc_with_the_identified_set_performs_like_the_oracle():
    # identified from a noisy 10-minute log (output error), then NMPC on the true plant beside NMPC with the true
    # set, StationKeeping, same seeds (about 2.5 min: identification, two MPC builds, 2 x 3 episodes)
    import gymnasium as gym

    import auv_env  # noqa: F401 - registers the ids
    from agents.evaluate import run_episodes
    from agents.mpc import MPCController

    truth = idn.random_vehicle(10_007)
    log = idn.exciting_rollout(truth, duration=600.0, dt=0.2, seed=7, disturbance=idn.STUDY_DISTURBANCE, substeps=4,
                               **idn.STUDY_EXCITATION)
    noisy = idn.add_navigation_noise(log, np.random.default_rng(7))
    identified = idn.identified_set(idn.output_error(noisy, truth, start=coefficients.load("hong2022")), truth,
                                    "identified", "noisy log")
    env = gym.make("auv_env/StationKeeping-v2", coefficients=truth)
    scores = {}
    for label, model in (("identified", identified), ("oracle", truth)):
        rows = run_episodes(MPCController(env, coefficients=model), env, episodes=3, seed=100)["rows"]
        scores[label] = (np.mean([r["return"] for r in rows]), np.mean([r["rms_distance"] for r in rows]))
    (ret_id, rms_id), (ret_or, rms_or) = scores["identified"], scores["oracle"]
    assert abs(ret_id - ret_or) <= 0.05 * abs(ret_or), scores
    assert abs(rms_id - rms_or) <= 0.05 * rms_or, scores
