import math

import gymnasium as gym
import numpy as np
import pytest

import auv_env
import coefficients
from auv_env.identification import exciting_rollout, identify
from coefficients import prime
from coefficients.__main__ import main as cli
from coefficients.campaign import CampaignError, load_campaign
from coefficients.estimation import estimate, fit_towing
from coefficients.reproduce import LENGTH, RHO, SPEED, reproduce, rotating_arm_fits, towing_fits
from coefficients.synthesize import synthesize_to_folder

HYDRO = coefficients.HYDRODYNAMIC_NAMES


def _random_set(seed):
    rng = np.random.default_rng(seed)
    base = coefficients.load("hong2022")
    return base.with_values(name=f"random{seed}", **{n: getattr(base, n) * rng.uniform(0.5, 1.5) for n in HYDRO})


SETS = [coefficients.load("hong2022"), _random_set(7)]


@pytest.mark.parametrize("truth", SETS, ids=lambda c: c.name)
def test_round_trip_noise_free(truth, tmp_path):
    synthesize_to_folder(truth, tmp_path / "c", noise=0.0)
    est, _ = estimate(load_campaign(tmp_path / "c"))
    for n in HYDRO:
        assert getattr(est, n) == pytest.approx(getattr(truth, n), rel=0.01), n


@pytest.mark.parametrize("truth", SETS, ids=lambda c: c.name)
def test_round_trip_with_two_percent_noise(truth, tmp_path):
    synthesize_to_folder(truth, tmp_path / "c", noise=0.02, seed=11)
    est, report = estimate(load_campaign(tmp_path / "c"))
    std = est.std_errors
    assert set(std) == set(HYDRO)
    for n in HYDRO:
        v, v0 = getattr(est, n), getattr(truth, n)
        assert v == pytest.approx(v0, rel=0.05), n
        assert abs(v - v0) <= 3 * std[n], (n, v, v0, std[n])
    assert all(f.r2 > 0.99 for label, f in report.fits.items() if label.startswith("combined"))


def test_paper_method_shows_the_quadratic_leak(tmp_path):
    truth = coefficients.load("hong2022")
    synthesize_to_folder(truth, tmp_path / "c", noise=0.0)
    est, _ = estimate(load_campaign(tmp_path / "c"), method="paper")
    # added mass and quadratic terms are unbiased; the harmonic linear estimates absorb the quadratic term
    for n in ("X_udot", "Y_vdot", "Z_wdot", "N_rdot", "X_uu", "Y_vv", "Z_ww", "N_rr"):
        assert getattr(est, n) == pytest.approx(getattr(truth, n), rel=1e-6), n
    # surge at carriage speed U (no flow reversal): first harmonic slope is X_u + 2 X_uu U
    assert est.X_u == pytest.approx(truth.X_u + 2 * truth.X_uu * 0.5, rel=1e-6)
    assert est.Y_v < truth.Y_v  # biased towards more damping


def test_identify_recovers_set_from_noise_free_rollout():
    truth = coefficients.load("hong2022")
    result = identify(exciting_rollout(truth, duration=240.0, dt=0.02, seed=0), truth)
    for n in HYDRO:
        assert result.values[n] == pytest.approx(getattr(truth, n), rel=0.02), n
    assert all(result.identifiable().values())
    assert result.condition_number < 1e3


def test_identify_on_randomised_plant():
    rollout = exciting_rollout("hong2022", duration=240.0, dt=0.02, seed=3, perturbation=0.3)
    # the rollout's plant differs from the nominal; identification must find the plant, not the nominal
    env = auv_env.env.DepthHeadingEnv(perturbation=0.3, disturbance=None, depth_range=(20.0, 20.0))
    env.reset(seed=3)
    plant = env.coefficients
    result = identify(rollout, coefficients.load("hong2022"))
    for n in HYDRO:
        assert result.values[n] == pytest.approx(getattr(plant, n), rel=0.02), n


def test_table5_towing_gives_table9_quadratic_term():
    fits = towing_fits()
    assert round(fits["x+"].value("X_uu"), 2) == -18.20


def test_table9_primed_values_follow_from_dimensional_ones():
    table = {"X_u": (-20.40, -0.1407), "Y_v": (-13.51, -0.0932), "Z_w": (-42.88, -0.2958), "N_r": (-1.55, -0.0184),
             "X_udot": (-6.48, -0.0294), "Y_vdot": (-19.27, -0.0873), "Z_wdot": (-26.39, -0.1196),
             "N_rdot": (-0.48, -0.0037), "X_uu": (-18.20, -0.0606), "Y_vv": (-34.25, -0.1181),
             "Z_ww": (-87.33, -0.3012), "N_rr": (-8.24, -0.0644)}
    assert (RHO, LENGTH, SPEED) == (998.2, 0.7615, 0.5)
    mismatched = []
    for n, (value, primed) in table.items():
        mine = prime.to_prime(value, n, RHO, LENGTH, SPEED)
        assert prime.from_prime(mine, n, RHO, LENGTH, SPEED) == pytest.approx(value)
        # printed to 4 decimals (N_rdot looks truncated): within one unit of the last digit or 1 %
        if not (abs(mine - primed) <= 0.0001 + 1e-12 or abs(mine / primed - 1) < 0.01):
            mismatched.append(n)
    assert mismatched == ["X_uu"]  # the one entry Table 9 gets wrong (-0.0629, not -0.0606)


def test_rotating_arm_table_does_not_give_table9():
    _, _, fits = rotating_arm_fits()
    assert abs(fits["N = N_rr r|r|"].value("N_rr") - (-8.24)) > 4.0


def test_reproduce_report(tmp_path):
    report = reproduce(tmp_path / "r").read_text()
    for text in ("-18.20", "Mismatch", "X_uu", "Table 10", "Z'_wdot", "0.6 Hz"):
        assert text in report
    assert (tmp_path / "r" / "towing_x.png").stat().st_size > 1000


# --- malformed campaigns ---------------------------------------------------------------------------------
@pytest.fixture
def campaign_dir(tmp_path):
    folder = tmp_path / "camp"
    synthesize_to_folder(coefficients.load("hong2022"), folder)
    return folder


def _edit(folder, old, new):
    p = folder / "campaign.toml"
    text = p.read_text()
    assert old in text
    p.write_text(text.replace(old, new, 1))


def test_missing_file(campaign_dir):
    (campaign_dir / "pmm_sway_3.csv").unlink()
    with pytest.raises(CampaignError, match=r"pmm\[\d+\].*pmm_sway_3\.csv does not exist"):
        load_campaign(campaign_dir)


def test_missing_column(campaign_dir):
    p = campaign_dir / "towing_xpos.csv"
    p.write_text(p.read_text().replace("speed,force", "speed,load"))
    with pytest.raises(CampaignError, match=r"towing\[0\].*towing_xpos\.csv lacks column.*force"):
        load_campaign(campaign_dir)


def test_unknown_mode_and_axis(campaign_dir):
    _edit(campaign_dir, 'mode = "sway"', 'mode = "roll"')
    with pytest.raises(CampaignError, match=r"pmm\[\d+\].*unknown mode 'roll'"):
        load_campaign(campaign_dir)
    _edit(campaign_dir, 'mode = "roll"', 'mode = "sway"')
    _edit(campaign_dir, 'axis = "y"', 'axis = "q"')
    with pytest.raises(CampaignError, match=r"towing\[2\].*unknown axis 'q'"):
        load_campaign(campaign_dir)


def test_too_few_points(campaign_dir):
    p = campaign_dir / "rotating_arm.csv"
    p.write_text("\n".join(p.read_text().splitlines()[:3]) + "\n")
    with pytest.raises(CampaignError, match=r"rotating_arm\[0\].*2 data point.*at least 3"):
        load_campaign(campaign_dir)


def test_non_increasing_time(campaign_dir):
    p = campaign_dir / "pmm_heave_0.csv"
    lines = p.read_text().splitlines()
    lines[5], lines[6] = lines[6], lines[5]
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(CampaignError, match=r"pmm\[\d+\].*pmm_heave_0\.csv.*time is not increasing"):
        load_campaign(campaign_dir)


def test_runs_not_covering_whole_periods(campaign_dir):
    p = campaign_dir / "pmm_yaw_2.csv"
    lines = p.read_text().splitlines()
    p.write_text("\n".join(lines[:-30]) + "\n")
    with pytest.raises(CampaignError, match=r"pmm\[\d+\].*pmm_yaw_2\.csv.*periods.*whole number"):
        load_campaign(campaign_dir)


def test_bad_number_names_line(campaign_dir):
    p = campaign_dir / "towing_zneg.csv"
    lines = p.read_text().splitlines()
    lines[3] = "abc,1.0"
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(CampaignError, match=r"towing_zneg\.csv line 4"):
        load_campaign(campaign_dir)


def test_missing_tests_need_a_prior(campaign_dir, tmp_path):
    text = (campaign_dir / "campaign.toml").read_text()
    kept = [block for block in text.split("\n\n") if "rotating_arm" not in block and 'mode = "yaw"' not in block]
    (campaign_dir / "campaign.toml").write_text("\n\n".join(kept))
    with pytest.raises(coefficients.CoefficientError, match=r"no test determines \['N_rdot', 'N_r', 'N_rr'\].*prior"):
        estimate(load_campaign(campaign_dir))
    est, report = estimate(load_campaign(campaign_dir), prior=coefficients.load("bluerov2_heavy"))
    assert est.N_rr == -1.5 and report.from_prior == ["N_rdot", "N_r", "N_rr"]
    assert est.X_uu == pytest.approx(-18.2)


# --- command line --------------------------------------------------------------------------------------
def test_cli_workflow(tmp_path, capsys):
    camp, out, plots = tmp_path / "camp", tmp_path / "est" / "mine.toml", tmp_path / "plots"
    assert cli(["synthesize", "--set", "hong2022", "-o", str(camp), "--noise", "0.02", "--seed", "2"]) == 0
    assert cli(["estimate", str(camp), "-o", str(out), "--plots", str(plots)]) == 0
    est = coefficients.load(out)
    assert est.uncertainty is not None and len(est.uncertainty.names) == 12
    assert len(list(plots.glob("*.png"))) == 8
    env = gym.make("auv_env/Waypoint-v1", coefficients=str(out), randomization={"covariance": {"scale": 2.0}})
    _, info = env.reset(seed=0)
    assert info["coefficients"] != est
    assert cli(["show", str(out), "--speed", "0.5"]) == 0
    shown = capsys.readouterr().out
    assert "primed (U = 0.5 m/s)" in shown and "X_uu" in shown
    assert cli(["identify", "--rollout", "--duration", "120", "-o", str(tmp_path / "id.toml"),
                "--save-log", str(tmp_path / "log.csv")]) == 0
    assert coefficients.load(tmp_path / "id.toml").X_u == pytest.approx(-20.4, rel=0.02)
    assert cli(["identify", str(tmp_path / "log.csv"), "-o", str(tmp_path / "id2.toml")]) == 0
    assert cli(["reproduce", "-o", str(tmp_path / "rep")]) == 0


def test_fit_standard_errors_are_calibrated():
    # Monte Carlo: the towing fit's standard error matches the spread of its estimates.
    from coefficients.campaign import TowingTest

    rng = np.random.default_rng(0)
    u = np.linspace(0.2, 1.2, 11)
    est, se = [], []
    for _ in range(400):
        f = -20.0 * u - 18.0 * u * u + 0.3 * rng.standard_normal(u.size)
        fit = fit_towing(TowingTest("x", "t.csv", u, f))
        est.append(fit.value("X_uu"))
        se.append(fit.std_of("X_uu"))
    assert np.std(est) == pytest.approx(np.mean(se), rel=0.15)
    # and the estimator is unbiased: the mean of 400 estimates within 3 of its standard errors of the truth
    assert abs(np.mean(est) - (-18.0)) < 3 * np.std(est) / math.sqrt(len(est))
