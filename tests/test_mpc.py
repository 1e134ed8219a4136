"""NMPC: prediction accuracy, route agreement with IPOPT, parameters without recompilation, task contract, RLS."""

import time

import casadi as ca
import gymnasium as gym
import numpy as np
import pytest

import auv_env
import coefficients
from agents.mpc import DISTURBANCE_AXES, HYDRO_NAMES, MPCController, RecursiveLeastSquares, theta_of
from auv_env.identification import exciting_rollout
from auv_env.ops import FLOAT_OPS
from auv_env.tasks import WaypointTask

NO_DISTURBANCE = np.zeros(len(DISTURBANCE_AXES))  # the MPC's disturbance parameters, all zero


def _run(env, controller, seed, steps=None):
    obs, _ = env.reset(seed=seed)
    start, k = True, 0
    while True:
        action, _ = controller.predict(obs, episode_start=np.array([start]))
        start = False
        obs, _, terminated, truncated, info = env.step(action)
        k += 1
        if terminated or truncated or (steps is not None and k >= steps):
            return info


def test_one_step_prediction_matches_the_adaptive_plant():
    """With the plant's coefficients the MPC's step (prediction_substeps fixed RK4 sub-steps, smooth |.|) agrees with
    the env's adaptive, accurate step: both are within 1e-3 of the exact flow, so within 2e-3 of each other
    (relative, floor 0.01); measured: positions <= 2e-6, velocities <= 1e-3 (yaw rate), thrust exact."""
    env = gym.make("auv_env/Waypoint-v1", disturbance=None, perturbation=0.3)
    env.reset(seed=4)
    mpc = MPCController(env, coefficients=env.unwrapped.coefficients, jit=False)
    nmpc = mpc.nmpc
    assert nmpc.substeps == env.unwrapped.simulation.prediction_substeps
    rng = np.random.default_rng(0)
    p = nmpc.parameters(np.zeros((nmpc.N + 1, nmpc.n_ref)), mpc.theta, NO_DISTURBANCE)[:, 0]
    worst = np.zeros(12)
    for _ in range(25):
        x = mpc.augmented_state(0, mpc.views[0], np.asarray(env.unwrapped.state))
        u = rng.uniform(-0.45, 0.45, 3)  # inside the thrust polytope (|a_X| + |a_N| <= 1)
        predicted = np.asarray(nmpc.F(x, u, p)).ravel()
        env.step(u)
        actual = np.concatenate([env.unwrapped.state, env.unwrapped.thruster_forces])
        worst = np.maximum(worst, np.abs(predicted[:12] - actual) / np.maximum(np.abs(actual), 1e-2))
        np.testing.assert_array_equal(predicted[12:], u)  # the previous-control state
    assert worst.max() < 2e-3
    assert worst[:4].max() < 1e-4 and worst[8:].max() < 1e-9


@pytest.fixture(scope="module")
def warm_problems():
    """States along an IPOPT closed loop (Waypoint, N = 10) with IPOPT's warm-started solutions there."""
    env = gym.make("auv_env/Waypoint-v1", disturbance=None)
    ipopt = MPCController(env, horizon=10, solver="ipopt")
    obs, _ = env.reset(seed=7)
    problems = []
    for k in range(12):
        u_prev = ipopt._memory[0]["u_prev"].copy()
        action, _ = ipopt.predict(obs, episode_start=np.array([k == 0]))
        if k % 3 == 2:
            problems.append((env.unwrapped.state.copy(), env.unwrapped.thruster_forces.copy(), u_prev,
                             env.unwrapped.time, action.copy()))
        obs, *_ = env.step(action)
    return env, problems


@pytest.mark.parametrize("qp_solver", ["hpipm", "hpipm-casadi", "daqp"])
def test_gauss_newton_routes_agree_with_ipopt(warm_problems, qp_solver):
    """Converged Gauss-Newton (``gn``) on any QP (HPIPM direct or through CasADi's conic, condensed DAQP) reaches
    IPOPT's first control within 1e-3 (the same KKT point; IPOPT's tolerance 1e-6), and two warm-started real-time
    iterations within 0.05."""
    env, problems = warm_problems
    gn = MPCController(env, horizon=10, solver="gn", qp_solver=qp_solver, max_iter=50)
    rti = MPCController(env, horizon=10, solver="rti", qp_solver=qp_solver)
    for state, forces, u_prev, t, ipopt_action in problems:
        for mpc, tol in ((gn, 1e-3), (rti, 0.05)):
            nmpc, mem = mpc.nmpc, mpc._memory[0]
            mem["u_prev"] = u_prev
            x0 = np.concatenate([state, forces, u_prev])
            refs = np.asarray(env.unwrapped.simulation.task.control_reference(
                FLOAT_OPS, env.unwrapped.reference, {}, state.tolist(), t, nmpc.N, nmpc.dt, nmpc.weights))
            P = nmpc.parameters(refs, mpc.theta, NO_DISTURBANCE)
            warm, ok, _ = nmpc.solve(x0, P, None)  # a converged start, then the RTI from its shift
            assert ok
            sol, ok, _ = nmpc.solve(x0, P, warm if mpc is rti else None)
            assert ok
            np.testing.assert_allclose(sol["U"][:, 0], ipopt_action, atol=tol)


def test_default_qp_tolerance_keeps_the_real_time_step(warm_problems):
    """A warm-started RTI step with the direct HPIPM route's default tolerance (``DIRECT_HPIPM_TOLERANCE``, 1e-5)
    equals the same step solved to 1e-10 within 1e-3 in the normalised controls, far inside the RTI's own 0.05 from
    the converged optimum (measured on these problems: 8e-5; at tolerance 1e-3 3e-4, at 1e-2 4e-3, which fails)."""
    env, problems = warm_problems
    tight = {"hpipm": {f"tol_{k}": 1e-10 for k in ("stat", "eq", "ineq", "comp")}}
    default, exact = (MPCController(env, horizon=10, solver="rti", solver_options=o) for o in ({}, tight))
    worst = 0.0
    for state, forces, u_prev, t, _ in problems:
        steps = []
        for mpc in (default, exact):
            nmpc = mpc.nmpc
            x0 = np.concatenate([state, forces, u_prev])
            refs = np.asarray(env.unwrapped.simulation.task.control_reference(
                FLOAT_OPS, env.unwrapped.reference, {}, state.tolist(), t, nmpc.N, nmpc.dt, nmpc.weights))
            P = nmpc.parameters(refs, mpc.theta, NO_DISTURBANCE)
            warm, ok, _ = exact.nmpc.solve(x0, P, None)  # the same converged start for both
            assert ok
            sol, ok, _ = nmpc.solve(x0, P, warm)
            assert ok
            steps.append(sol["U"][:, 0])
        worst = max(worst, float(np.abs(steps[0] - steps[1]).max()))
    assert worst < 1e-3, worst


def test_coefficients_are_parameters_no_recompilation(tmp_path, monkeypatch):
    """Switching the coefficient set (oracle on randomised plants, or explicitly) changes the plan, not the build:
    no new compiled library appears, and a switch plus a solve costs a small fraction of the (cached) build."""
    monkeypatch.setenv("AUV_ENV_CACHE", str(tmp_path))
    env = gym.make("auv_env/Waypoint-v1", perturbation=0.4)
    start = time.perf_counter()
    oracle = MPCController(env, oracle=True, horizon=10)
    first_build = time.perf_counter() - start
    libraries = sorted(tmp_path.glob("*.so"))
    assert len(libraries) == 1
    assert oracle.oracle and oracle.stats["oracle"]
    for seed in (3, 4, 5):  # a new plant each episode: its coefficients enter as parameters
        obs, _ = env.reset(seed=seed)
        oracle.predict(obs, episode_start=np.array([True]))
        np.testing.assert_array_equal(oracle._memory[0]["theta"], theta_of(env.unwrapped.coefficients))
        obs, *_ = env.step(oracle.predict(obs)[0])
    assert sorted(tmp_path.glob("*.so")) == libraries
    view = oracle.views[0]
    oracle.wrench(0, view)
    t0 = time.perf_counter()
    u_true = oracle.wrench(0, view)
    warm_solve = time.perf_counter() - t0
    t0 = time.perf_counter()  # within an episode: another set, the next solve uses it
    oracle.set_coefficients(0, coefficients.load("hong2022").with_values(X_u=-60.0, X_uu=-50.0, N_r=-6.0))
    u_other = oracle.wrench(0, view)
    switch = time.perf_counter() - t0
    assert not np.allclose(u_other, u_true, atol=1e-3)
    assert switch < 0.05 * first_build and warm_solve < 0.05 * first_build


def test_a_task_without_control_definition_fails_clearly():
    class BareTask(WaypointTask):
        control_weights = None

    env = gym.make("auv_env/Waypoint-v1")
    env.unwrapped.simulation.task = BareTask()
    with pytest.raises(ValueError, match="defines no control cost"):
        MPCController(env, jit=False)


def test_a_task_with_a_bad_iteration_count_fails_clearly():
    class BadTask(WaypointTask):
        control_iterations = 0

    env = gym.make("auv_env/Waypoint-v1")
    env.unwrapped.simulation.task = BadTask()
    with pytest.raises(ValueError, match="control_iterations must be a positive integer"):
        MPCController(env, jit=False)


def test_unknown_options_fail_at_construction():
    env = gym.make("auv_env/Waypoint-v1")
    with pytest.raises(ValueError, match="qp_solver"):
        MPCController(env, qp_solver="bogus")
    with pytest.raises(ValueError, match="unknown weight"):
        MPCController(env, weights={"nonsense": 1.0}, jit=False)
    with pytest.raises(ValueError, match="oracle and adaptive"):
        MPCController(env, oracle=True, adaptive=True)
    with pytest.raises(ValueError, match="rti_tolerance"):
        MPCController(env, rti_tolerance=-1.0)
    for bad in (0, True, 1.5):
        with pytest.raises(ValueError, match="rti_iterations"):
            MPCController(env, rti_iterations=bad)


@pytest.mark.parametrize(("task_iterations", "override", "qps"), [(None, None, 1), (3, None, 3), (3, 2, 2)])
def test_real_time_iterations_default_to_the_tasks(task_iterations, override, qps):
    """A warm-started ``rti`` step takes the task's ``control_iterations`` QPs (default 1) unless the config names
    a count (tolerance 0: no early stop)."""
    env = gym.make("auv_env/Waypoint-v1")
    if task_iterations is not None:
        class SlowTask(WaypointTask):
            control_iterations = task_iterations

        env.unwrapped.simulation.task = SlowTask()
    env.reset(seed=3)
    controller = MPCController(env, rti_iterations=override, rti_tolerance=0.0)
    assert controller.nmpc.rti_iterations == qps
    view = controller.views[0]
    controller.wrench(0, view)  # the episode's first solve: converged Gauss-Newton
    calls = []
    step = controller.nmpc.gn_step
    controller.nmpc.gn_step = lambda *args: calls.append(1) or step(*args)
    controller.wrench(0, view)
    assert len(calls) == qps


def test_rls_converges_to_the_plant_on_an_exciting_trajectory():
    """From the nominal prior, RLS (forgetting 0.999) on a 240 s multi-sine rollout of a plant with every
    coefficient off by up to 30 % recovers all 12 within 1 % (measured: 0.2 %)."""
    nominal = coefficients.load("hong2022")
    factors = np.random.default_rng(1).uniform(0.7, 1.3, len(HYDRO_NAMES))
    plant = nominal.with_values(**{n: getattr(nominal, n) * f for n, f in zip(HYDRO_NAMES, factors)})
    log = exciting_rollout(plant, duration=240.0, dt=0.02, seed=0)
    states = np.column_stack([log[k] for k in ("x", "y", "z", "psi", "u", "v", "w", "r")])
    tau = np.column_stack([log[k] for k in ("tau_X", "tau_Z", "tau_N")])
    rls = RecursiveLeastSquares(nominal, lam=0.999)
    assert not rls.excited
    for k in range(len(states) - 1):
        rls.update(states[k], states[k + 1], tau[k], 0.02)
    assert rls.excited
    estimate = rls.coefficients()
    for name in HYDRO_NAMES:
        assert getattr(estimate, name) == pytest.approx(getattr(plant, name), rel=0.01), name


def test_rls_rows_are_the_identification_regressors_trapezoided():
    # one regressor for Eq. 3 (auv_env.identification); the RLS only discretises it over a step
    from agents.mpc import equation_error_rows
    from auv_env.identification import equation_error_regressors

    hong = coefficients.load("hong2022")
    prev, now = np.r_[0, 0, 5, 0, 1.2, -0.1, 0.2, 0.05], np.r_[0, 0, 5, 0, 1.0, 0.1, -0.1, -0.02]
    tau, dt = np.array([30.0, -5.0, 2.0]), 0.2
    A, y = equation_error_rows(prev, now, tau, dt, hong, sway_disturbance=1.5)
    acc = (now[4:8] - prev[4:8]) / dt
    ends = [equation_error_regressors(x[4:8], acc, tau, hong, 1.5) for x in (prev, now)]
    assert np.allclose(A, 0.5 * (ends[0][0] + ends[1][0]), rtol=1e-14, atol=0)
    assert np.allclose(y, 0.5 * (ends[0][1] + ends[1][1]), rtol=1e-14, atol=1e-12)
    # |u|u: the mean of the term over the step (1.22), not the term of the mean speed (1.21)
    assert A[0, HYDRO_NAMES.index("X_uu")] == pytest.approx(-0.5 * (1.2 ** 2 + 1.0 ** 2))


def test_rls_skips_steps_without_excitation():
    rls = RecursiveLeastSquares(coefficients.load("hong2022"))
    rest = np.zeros(8)
    assert not rls.update(rest, rest, np.zeros(3), 0.2)
    assert rls.updates == 0 and rls.coefficients() is rls.prior


def test_delay_compensation_predicts_through_pending_actions():
    """With a 3-step action delay, predicting through the pending actions tracks depth and heading better."""
    env = auv_env.make("auv_env/DepthHeading-v2", delay=3, disturbance=None, max_episode_steps=200)
    scores = {}
    for compensate in (True, False):
        mpc = MPCController(env, delay_compensation=compensate)
        info = _run(env, mpc, seed=2)
        scores[compensate] = info["episode_metrics"]["rms_heading"]
    assert scores[True] < scores[False]


def test_adaptive_mpc_runs_and_updates_parameters():
    env = auv_env.make("auv_env/DepthHeading-v2", perturbation=0.3, disturbance=None, max_episode_steps=150)
    mpc = MPCController(env, adaptive=True)
    _run(env, mpc, seed=0)
    assert mpc.stats["failures"] == 0
    assert mpc._memory[0]["rls"].updates > 100


def test_without_a_c_compiler_the_virtual_machine_runs_the_same_problem(monkeypatch, tmp_path):
    import agents.mpc as mpc_module

    monkeypatch.setenv("AUV_ENV_CACHE", str(tmp_path))
    monkeypatch.setattr(mpc_module.shutil, "which", lambda name: None)
    env = gym.make("auv_env/Waypoint-v1")
    mpc = MPCController(env, horizon=5)
    assert not list(tmp_path.glob("*.so"))
    obs, _ = env.reset(seed=0)
    for k in range(3):
        action, _ = mpc.predict(obs, episode_start=np.array([k == 0]))
        obs, *_ = env.step(action)
    assert mpc.stats["failures"] == 0 and mpc.stats["solves"] == 3


def _closed_loop_cost(env, mpc, seed, steps):
    """The task's stage cost (the MPC's own residuals, nominal model) summed over a closed loop on the truth."""
    obs, _ = env.reset(seed=seed)
    nmpc, view, total = mpc.nmpc, mpc.views[0], 0.0
    for k in range(steps):
        truth = np.asarray(env.unwrapped.state, dtype=float)
        x_aug = mpc.augmented_state(0, view, truth)
        p = nmpc.parameters(mpc.stage_references(0, view, truth), mpc.theta, NO_DISTURBANCE)
        action, _ = mpc.predict(obs, episode_start=np.array([k == 0]))
        total += nmpc.stage_cost(x_aug, mpc._memory[0]["u_prev"], p[:, 0])
        obs, *_ = env.step(action)
    return total


def test_rti_closed_loop_cost_matches_ipopt_on_path_following():
    """PathFollowing, N = 40, 40 steps: two real-time iterations with full steps oscillated (the second step raised
    the l1 merit; closed-loop cost +6.7 % vs IPOPT here); with the merit check (a step that raises the merit is
    halved) the RTI's closed-loop cost is within 3 % of IPOPT's (measured: within 0.1 %). ~12 s: 40 IPOPT solves
    at N = 40 (the oscillation needs the long horizon and ~30 steps to show)."""
    env = auv_env.make("auv_env/PathFollowing-v1", max_episode_steps=300)
    costs = {solver: _closed_loop_cost(env, MPCController(env, horizon=40, solver=solver), 1000, 40)
             for solver in ("ipopt", "rti")}
    assert costs["rti"] < 1.03 * costs["ipopt"], costs


def test_one_qp_a_step_matches_ipopt_on_station_keeping():
    """StationKeeping, N = 20, 60 steps, one QP a step: with the task's terminal factor (20) the RTI's closed-loop
    cost is within 3 % of IPOPT's (measured +1.6 %); with the MPC's generic factor (5) it was +5.2 % here, so the
    terminal factor is what lets station keeping take one QP a step (checked too). ~12 s."""
    env = auv_env.make("auv_env/StationKeeping-v2", max_episode_steps=300)
    controllers = {solver: MPCController(env, horizon=20, solver=solver) for solver in ("ipopt", "rti")}
    assert controllers["rti"].nmpc.rti_iterations == 1
    assert controllers["rti"].nmpc.weights["terminal"] == env.unwrapped.simulation.task.control_weights["terminal"]
    costs = {solver: _closed_loop_cost(env, mpc, 1000, 60) for solver, mpc in controllers.items()}
    assert costs["rti"] < 1.03 * costs["ipopt"], costs
    generic = {solver: _closed_loop_cost(env, MPCController(env, horizon=20, solver=solver, weights={"terminal": 5.0}),
                                         1000, 60) for solver in ("ipopt", "rti")}
    assert generic["rti"] > 1.03 * generic["ipopt"], generic  # the negative control: the factor is what matters


def test_direct_hpipm_data_and_step_match_references():
    """The packed QP data through the ctypes buffer call equal CasADi's own evaluation of the same compiled function
    (to rounding), and the direct HPIPM step (only controls and bounded states boxed; tolerance 1e-10) equals the
    exact solution of the same QP by an active-set solver (CasADi's qrqp on the sparse QP of the hpipm-casadi
    route) within 1e-5 (states: relative, thrusts are in N), with a depth bound that binds. Measured: 1.7e-6
    (1.7e-5 at HPIPM's 1e-8, CasADi's HPIPM interface 6e-5, 4e-4 at 1e-6; the default is 1e-5)."""
    env = gym.make("auv_env/Waypoint-v1", disturbance=None)
    env.reset(seed=3)
    z = float(env.unwrapped.state[2])
    tight = {"hpipm": {f"tol_{k}": 1e-10 for k in ("stat", "eq", "ineq", "comp")}}
    direct, sparse = (MPCController(env, horizon=8, qp_solver=q, depth_bounds=(z - 0.05, z + 0.05),
                                    solver_options=tight if q == "hpipm" else {}) for q in ("hpipm", "hpipm-casadi"))
    nmpc = direct.nmpc
    assert hasattr(nmpc, "hpipm") and nmpc._buffer_call is not None
    state = np.asarray(env.unwrapped.state, dtype=float)
    x0 = direct.augmented_state(0, direct.views[0], state)
    P = nmpc.parameters(direct.stage_references(0, direct.views[0], state), direct.theta, NO_DISTURBANCE)
    rng = np.random.default_rng(0)
    U = rng.uniform(-0.3, 0.3, (3, nmpc.N))
    X = np.asarray(nmpc.rollout(x0, U, P[:, : nmpc.N])) + rng.normal(0, 1e-3, (nmpc.nx, nmpc.N))  # with gaps
    (merit,) = nmpc.qp_data(x0, X, U, P)
    packed, merit_casadi = nmpc._ocp_data(x0, X, U, P)
    np.testing.assert_allclose(nmpc.hpipm.data, np.asarray(packed).ravel(), rtol=1e-12, atol=1e-12)
    assert merit == pytest.approx(float(merit_casadi), rel=1e-12)
    dX, dU = nmpc.gn_step((merit,), X, U, x0, P)
    H, g, A, lba, uba, lbx, ubx, _ = sparse.nmpc.qp_data(x0, X, U, P)
    exact = ca.conic("exact", "qrqp", {"h": H.sparsity(), "a": A.sparsity()},
                     {"print_iter": False, "print_header": False, "error_on_fail": True})
    w = np.asarray(exact(h=H, g=g, a=A, lba=lba, uba=uba, lbx=lbx, ubx=ubx)["x"]).ravel()
    assert np.abs(dU).max() > 0.5  # a real step, with active bounds
    np.testing.assert_allclose(dU, w[sparse.nmpc._iu].reshape(nmpc.N, 3).T, atol=1e-5)
    np.testing.assert_allclose(dX, w[sparse.nmpc._ix].reshape(nmpc.N, nmpc.nx).T, rtol=1e-5, atol=1e-5)  # N
    depth = X[2] + dX[2]
    assert depth.min() > z - 0.05 - 1e-6 and depth.max() < z + 0.05 + 1e-6
    assert depth.min() < z - 0.05 + 1e-4 or depth.max() > z + 0.05 - 1e-4  # the bound binds


def test_direct_hpipm_options_are_checked():
    env = gym.make("auv_env/Waypoint-v1")
    with pytest.raises(ValueError, match="unknown hpipm option"):
        MPCController(env, horizon=5, solver_options={"hpipm": {"bogus": 1}})
    with pytest.raises(ValueError, match="hpipm mode"):
        MPCController(env, horizon=5, solver_options={"hpipm": {"mode": "fast"}})


def test_without_the_hpipm_library_casadis_interface_solves(monkeypatch):
    """Where CasADi's libhpipm.so cannot be called directly (here: its headers declare another HPIPM API than the
    binding's), qp_solver='hpipm' falls back to CasADi's conic interface to the same solver (same first control
    within the QP tolerances)."""
    from agents.mpc import HPIPM_DIR_VARIABLE, HpipmOcp

    env = gym.make("auv_env/Waypoint-v1", disturbance=None)
    direct = MPCController(env, horizon=5, solver="gn")
    for name in ("_api", "_origin"):
        monkeypatch.setattr(HpipmOcp, name, getattr(HpipmOcp, name))
    monkeypatch.setattr(HpipmOcp, "_lib", None)
    monkeypatch.delenv(HPIPM_DIR_VARIABLE, raising=False)  # the CasADi wheel's library, whatever the machine has
    monkeypatch.setattr(HpipmOcp, "PROTOTYPES", (("hpipm_d_ocp_qp.h", "void d_ocp_qp_set_all(double **A);"),))
    fallback = MPCController(env, horizon=5, solver="gn")
    assert hasattr(direct.nmpc, "hpipm") and not hasattr(fallback.nmpc, "hpipm")
    obs, _ = env.reset(seed=1)
    a_direct, _ = direct.predict(obs, episode_start=np.array([True]))
    a_fallback, _ = fallback.predict(obs, episode_start=np.array([True]))
    np.testing.assert_allclose(a_direct, a_fallback, atol=1e-3 * np.abs(a_fallback).max())


def test_partial_condensing_gives_the_same_step():
    """HPIPM's partial condensing (blocks of 4 stages, N = 10: uneven blocks) solves the same QP: the step equals the
    uncondensed one within 1e-5, the accuracy of HPIPM against an exact solver above (measured: 1.1e-6, with many
    controls at their bounds)."""
    env = gym.make("auv_env/Waypoint-v1", disturbance=None)
    env.reset(seed=5)
    tight = {f"tol_{k}": 1e-10 for k in ("stat", "eq", "ineq", "comp")}
    mpcs = [MPCController(env, horizon=10, solver_options={"hpipm": {**tight, "block_size": b}}) for b in (1, 4)]
    assert [m.nmpc.hpipm.condensed for m in mpcs] == [False, True]
    nmpc, state = mpcs[0].nmpc, np.asarray(env.unwrapped.state, dtype=float)
    x0 = mpcs[0].augmented_state(0, mpcs[0].views[0], state)
    P = nmpc.parameters(mpcs[0].stage_references(0, mpcs[0].views[0], state), mpcs[0].theta, NO_DISTURBANCE)
    U = np.random.default_rng(1).uniform(-0.5, 0.5, (3, nmpc.N))
    X = np.asarray(nmpc.rollout(x0, U, P[:, : nmpc.N]))
    steps = [m.nmpc.gn_step(m.nmpc.qp_data(x0, X, U, P), X, U, x0, P) for m in mpcs]
    assert np.abs(steps[0][1]).max() > 0.1
    np.testing.assert_allclose(steps[1][1], steps[0][1], atol=1e-5)
    np.testing.assert_allclose(steps[1][0], steps[0][0], rtol=1e-5, atol=1e-5)


def test_horizon_one_compiles(tmp_path, monkeypatch):
    """At N = 1 CasADi's mapaccum returns the step function itself; it is compiled once (the duplicate definition
    made gcc fail and the MPC fall back to the virtual machine)."""
    monkeypatch.setenv("AUV_ENV_CACHE", str(tmp_path))
    env = gym.make("auv_env/Waypoint-v1", disturbance=None)
    mpc = MPCController(env, horizon=1)
    assert len(list(tmp_path.glob("*.so"))) == 1 and mpc.nmpc.F.class_name() == "External"
    obs, _ = env.reset(seed=0)
    mpc.predict(obs, episode_start=np.array([True]))
    assert mpc.stats["failures"] == 0


def test_a_failed_qp_leaves_the_next_solves_as_a_fresh_solver_would():
    # StationKeeping at hard: after one failed HPIPM solve every later solve of the same workspace failed, so the
    # oracle NMPC failed whole episodes after the first bad one. A QP with NaN data is such a failure.
    def actions(poison: bool) -> list[np.ndarray]:
        env = auv_env.make("auv_env/Waypoint-v1")
        controller = MPCController(env)
        nmpc = controller.nmpc
        if poison:
            nmpc.hpipm.data[:] = np.nan
            dX, dU = nmpc._direct_step(None, None, None, None, None)
            assert not np.isfinite(dU).any()
        obs, _ = env.reset(seed=3)
        out = []
        for k in range(5):
            a, _ = controller.predict(obs, episode_start=np.array([k == 0]), deterministic=True)
            obs, *_ = env.step(a)
            out.append(a)
        assert controller.stats["failures"] == 0
        return out

    np.testing.assert_array_equal(actions(True), actions(False))
