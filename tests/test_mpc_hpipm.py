"""The direct HPIPM binding: which HPIPM it calls (the CasADi wheel's or ``$AUV_ENV_HPIPM_DIR``'s, either API) and
that another build solves the same QP."""

import os
from pathlib import Path

import casadi as ca
import gymnasium as gym
import numpy as np
import pytest

from agents.mpc import DISTURBANCE_AXES, HPIPM_DIR_VARIABLE, HpipmOcp, MPCController

USER_HPIPM = os.environ.get(HPIPM_DIR_VARIABLE)


@pytest.fixture
def fresh_binding(monkeypatch):
    """The class-level binding state, restored after the test (the next MPC binds again)."""
    for name in ("_lib", "_api", "_origin", "_blasfeo"):
        monkeypatch.setattr(HpipmOcp, name, getattr(HpipmOcp, name))
    monkeypatch.setattr(HpipmOcp, "_lib", None)
    return monkeypatch


def test_the_binding_recognises_both_hpipm_apis(tmp_path):
    """The CasADi wheel's headers declare the ``casadi`` API; headers with the later prototypes (acados' HPIPM) the
    ``acados`` one; anything else neither (then the direct route is not used with that library)."""
    assert HpipmOcp.api_of(Path(ca.__file__).parent / "include") == "casadi"
    for header, prototype in HpipmOcp.PROTOTYPES_ACADOS:
        with open(tmp_path / header, "a", encoding="utf-8") as handle:
            handle.write(f"// {header}\n{prototype}\n")
    assert HpipmOcp.api_of(tmp_path) == "acados"
    (tmp_path / "hpipm_d_ocp_qp_dim.h").write_text("void d_ocp_qp_dim_set_all(int *nx, struct d_ocp_qp_dim *dim);")
    with pytest.raises(OSError, match="neither API"):
        HpipmOcp.api_of(tmp_path)


def test_a_bad_hpipm_folder_is_one_clear_error(tmp_path, fresh_binding):
    """``$AUV_ENV_HPIPM_DIR`` set to a folder without a usable HPIPM fails at construction with a line naming the
    variable (not a silent fallback to the slower library), and the benchmark CLI says it as ``error:``, status 2."""
    fresh_binding.setenv(HPIPM_DIR_VARIABLE, str(tmp_path))
    env = gym.make("auv_env/Waypoint-v1")
    with pytest.raises(ValueError, match=f"{HPIPM_DIR_VARIABLE}=.*expected lib/libhpipm.so"):
        MPCController(env, horizon=3)
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "libhpipm.so").symlink_to(Path(ca.__file__).parent / "libhpipm.so")
    (tmp_path / "include").mkdir()
    (tmp_path / "include" / "hpipm_d_ocp_qp.h").write_text("/* another HPIPM */\n")
    with pytest.raises(ValueError, match=f"{HPIPM_DIR_VARIABLE}=.*cannot use that HPIPM.*neither API"):
        HpipmOcp.library()


def test_the_benchmark_reports_a_bad_hpipm_folder(tmp_path, fresh_binding, capsys):
    from benchmarks.mpc_speed import main

    fresh_binding.setenv(HPIPM_DIR_VARIABLE, str(tmp_path))
    assert main(["--tasks", "DepthHeading", "--horizons", "3", "--episodes", "1", "--steps", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"error: {HPIPM_DIR_VARIABLE}=")


def test_compare_hpipm_without_a_user_hpipm_is_a_usage_error(fresh_binding, capsys):
    from benchmarks.mpc_speed import main

    fresh_binding.delenv(HPIPM_DIR_VARIABLE, raising=False)
    assert main(["--compare-hpipm"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: --compare-hpipm needs")


@pytest.mark.skipif(not USER_HPIPM, reason=f"set {HPIPM_DIR_VARIABLE} to an HPIPM build (README) to compare it")
def test_a_user_hpipm_solves_the_same_qp_as_the_wheels(fresh_binding):
    """``$AUV_ENV_HPIPM_DIR``'s HPIPM (e.g. acados' with BLASFEO for the CPU) and the CasADi wheel's solve the same
    RTI QP (tolerance 1e-10, controls at their bounds) to the same step within 1e-5, the accuracy of HPIPM against an
    exact solver (tests/test_mpc.py; measured with acados' HPIPM of comma-deps-acados 0.2.2.post92: 8e-7)."""

    class Wheel(HpipmOcp):  # a second binding, to the wheel's library
        _lib = None

    env = gym.make("auv_env/Waypoint-v1", disturbance=None)
    env.reset(seed=5)
    tight = {"hpipm": {f"tol_{k}": 1e-10 for k in ("stat", "eq", "ineq", "comp")}}
    mpc = MPCController(env, horizon=10, solver_options=tight)
    nmpc = mpc.nmpc
    assert HpipmOcp.origin().startswith(USER_HPIPM.rstrip("/"))
    fresh_binding.delenv(HPIPM_DIR_VARIABLE)
    assert Wheel.library() is not None and Wheel._api == "casadi"
    wheel = Wheel(*nmpc.hpipm_layout, tight)
    state = np.asarray(env.unwrapped.state, dtype=float)
    x0 = mpc.augmented_state(0, mpc.views[0], state)
    P = nmpc.parameters(mpc.stage_references(0, mpc.views[0], state), mpc.theta, np.zeros(len(DISTURBANCE_AXES)))
    U = np.random.default_rng(1).uniform(-0.5, 0.5, (3, nmpc.N))
    X = np.asarray(nmpc.rollout(x0, U, P[:, : nmpc.N]))
    nmpc.qp_data(x0, X, U, P)
    wheel.data[:] = nmpc.hpipm.data
    assert nmpc.hpipm.solve() and wheel.solve()
    assert np.abs(wheel.dU).max() > 0.1
    np.testing.assert_allclose(nmpc.hpipm.dU, wheel.dU, atol=1e-5)
    np.testing.assert_allclose(nmpc.hpipm.dX, wheel.dX, rtol=1e-5, atol=1e-5)  # thrusts in N


@pytest.mark.skipif(not USER_HPIPM, reason=f"set {HPIPM_DIR_VARIABLE} to an HPIPM build (README) to compare it")
def test_casadis_hpipm_interface_still_works_beside_a_user_hpipm():
    """Both libraries are called libhpipm.so: the binding loads the wheel's first, so CasADi's HPIPM plugin (the
    ``hpipm-casadi`` route, loaded later) binds to the API it was built for, not to the user's (it crashed)."""
    env = gym.make("auv_env/Waypoint-v1", disturbance=None)
    direct = MPCController(env, horizon=5, solver="gn")
    assert HpipmOcp.origin().startswith(USER_HPIPM.rstrip("/"))
    conic = MPCController(env, horizon=5, solver="gn", qp_solver="hpipm-casadi")
    obs, _ = env.reset(seed=1)
    a_direct, _ = direct.predict(obs, episode_start=np.array([True]))
    a_conic, _ = conic.predict(obs, episode_start=np.array([True]))
    np.testing.assert_allclose(a_direct, a_conic, atol=1e-3 * np.abs(a_conic).max())
