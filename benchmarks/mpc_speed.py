"""NMPC solve time and closed-loop quality per route, against warm-started IPOPT and do-mpc, on the same closed loops.

For each task (Waypoint, PathFollowing, DepthHeading, StationKeeping; episodes limited to ``--steps`` steps), each
horizon N and each route, the controller runs the same seeded episodes through ``agents.evaluate.run_episodes``
(episode i on seed ``--seed + i``). Routes: ``rti`` with HPIPM (sparse OCP-structured QP; ``rti-hpipm`` calls HPIPM
directly, the default, ``rti-hpipm-casadi`` through CasADi's conic interface) and with DAQP (condensed QP),
``ipopt`` (the multiple-shooting NLP, warm-started; the reference) and ``do-mpc`` (the same OCP - model, horizon,
cost, constraints - built with do-mpc and solved by its default IPOPT, warm-started by do-mpc). Reported: first
build time, median / p90 solve time, success rate, closed-loop cost (the task's stage cost, the MPC's own, summed over
the realised trajectory), all measured in this run, plus speed-up and cost relative to IPOPT. ``--profile`` instead
shows where one real-time step's time goes (:func:`profile`). ``--clock cpu`` times the solves (and the profile's
parts) in the solving thread's CPU time: on a shared machine waiting for a core then does not count. The HPIPM the
direct route calls (the CasADi wheel's, or ``$AUV_ENV_HPIPM_DIR``'s) is printed first; ``--compare-hpipm`` runs the
default route with both on the same closed loops (:func:`compare_hpipm`).

    python benchmarks/mpc_speed.py [--horizons 20 40] [--routes rti-hpipm rti-hpipm-casadi rti-daqp ipopt do-mpc]
        [--episodes 5] [--tasks Waypoint PathFollowing DepthHeading StationKeeping] [--steps 300] [--json out.json]
    python benchmarks/mpc_speed.py --profile --steps 100 [--routes rti-hpipm rti-hpipm-casadi] [--clock cpu]
    AUV_ENV_HPIPM_DIR=... python benchmarks/mpc_speed.py --compare-hpipm --episodes 5 --steps 100 [--clock cpu]

do-mpc is optional (``pip install -e ".[bench]"``); without it that route is skipped with a note.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
import warnings
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")

import casadi as ca
import numpy as np

import agents.mpc as mpc_module
import auv_env
from agents.base import Controller, PlantView
from agents.evaluate import run_episodes
from agents.mpc import DISTURBANCE_AXES, HpipmOcp, MPCController

TASKS = ("Waypoint", "PathFollowing", "DepthHeading", "StationKeeping")
ROUTES = {"rti-hpipm": {"solver": "rti", "qp_solver": "hpipm"},
          "rti-hpipm-casadi": {"solver": "rti", "qp_solver": "hpipm-casadi"},
          "rti-daqp": {"solver": "rti", "qp_solver": "daqp"}, "ipopt": {"solver": "ipopt"}, "do-mpc": None}


class DoMPCController(Controller):
    """The same OCP with do-mpc: the MPC's own model step, residuals and constraints, as a do-mpc discrete model."""

    def __init__(self, env: Any, horizon: int) -> None:
        import do_mpc

        self.stats: dict[str, Any] = {"solves": 0, "failures": 0, "solve_times": []}
        self.template = MPCController(env, horizon=horizon, solver="ipopt")  # the problem definition, not solved
        nmpc = self.template.nmpc
        self.nmpc = nmpc
        model = do_mpc.model.Model("discrete", "SX")
        x = model.set_variable("_x", "x", shape=(nmpc.nx, 1))
        u = model.set_variable("_u", "u", shape=(nmpc.nu, 1))
        p = model.set_variable("_tvp", "p", shape=(nmpc.np, 1))
        model.set_rhs("x", nmpc.F_sx(x, u, p))
        model.setup()
        mpc = do_mpc.controller.MPC(model)
        mpc.set_param(n_horizon=horizon, t_step=nmpc.dt, store_full_solution=False,
                      nlpsol_opts={"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": 0,
                                   "ipopt.max_iter": 100, "ipopt.tol": 1e-6})
        mpc.set_objective(lterm=ca.sumsqr(nmpc.R_sx(x, u, p)), mterm=ca.sumsqr(nmpc.RT_sx(x, p)))
        mpc.bounds["lower", "_u", "u"] = -np.ones(nmpc.nu)
        mpc.bounds["upper", "_u", "u"] = np.ones(nmpc.nu)
        for i in range(nmpc.nx):
            if np.isfinite(nmpc.x_lb[i]):
                mpc.bounds["lower", "_x", "x"][i] = nmpc.x_lb[i]
            if np.isfinite(nmpc.x_ub[i]):
                mpc.bounds["upper", "_x", "x"][i] = nmpc.x_ub[i]
        thrust = ca.mtimes(ca.DM(nmpc.D), u)
        mpc.set_nl_cons("thrust_max", thrust - ca.DM(nmpc.f_max), ub=0.0)
        mpc.set_nl_cons("thrust_min", ca.DM(nmpc.f_min) - thrust, ub=0.0)
        self._P = np.zeros((nmpc.np, horizon + 1))
        tvp = mpc.get_tvp_template()

        def tvp_fun(t_now: float) -> Any:
            for k in range(horizon + 1):
                tvp["_tvp", k, "p"] = self._P[:, k]
            return tvp

        mpc.set_tvp_fun(tvp_fun)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            mpc.setup()
        self.mpc = mpc
        super().__init__(env)

    def reset_memory(self, index: int) -> None:
        """A new episode: fresh progress, previous control and warm start."""
        self.template.reset_memory(index)
        if hasattr(self, "mpc"):
            self.mpc.reset_history()
            self._first = True

    def wrench(self, index: int, view: PlantView) -> np.ndarray:
        """One do-mpc step from the augmented state."""
        tmpl, nmpc = self.template, self.nmpc
        mem = tmpl._memory[index]
        state = np.asarray(view.state(), dtype=float)
        x0 = tmpl.augmented_state(index, view, state)
        self._P = nmpc.parameters(tmpl.stage_references(index, view, state), mem["theta"], mem["dist"])
        if self._first:
            self.mpc.x0 = x0
            self.mpc.set_initial_guess()
            self._first = False
        start = time.perf_counter()
        u = np.asarray(self.mpc.make_step(x0)).ravel()
        self.stats["solve_times"].append(time.perf_counter() - start)
        self.stats["solves"] += 1
        if not self.mpc.solver_stats.get("success", False):
            self.stats["failures"] += 1
        u = np.clip(u, -1.0, 1.0)
        mem["u_prev"] = u
        pos, neg = self.simulation.layout.wrench_limits
        return np.where(u >= 0, u * pos, u * neg)


class CostRecorder:
    """Wraps a controller: the same ``predict``, plus the closed-loop cost of what it applied (the task's stage cost
    on the true state, the applied control and the reference of the current stage)."""

    def __init__(self, controller: Any, scorer: MPCController) -> None:
        self.controller, self.scorer = controller, scorer
        self.costs: list[float] = []

    @property
    def stats(self) -> dict[str, Any]:
        """The wrapped controller's counters (run_episodes reads solve times from them)."""
        return self.controller.stats

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None, deterministic: bool = True):
        """The wrapped controller's action; accumulates the stage cost."""
        view = self.scorer.views[0]
        if episode_start is not None and bool(np.atleast_1d(episode_start)[0]):
            self.costs.append(0.0)
            self.scorer.reset_memory(0)
        mem = self.scorer._memory[0]
        truth = np.asarray(view._env.state, dtype=float)  # analysis only: the cost is scored on the truth
        x_aug = self.scorer.augmented_state(0, view, truth)
        refs = self.scorer.stage_references(0, view, truth)
        action, state = self.controller.predict(observation, state, episode_start, deterministic)
        u = np.asarray(action, dtype=float).ravel()[:3]
        p = self.scorer.nmpc.parameters(refs, self.scorer.theta, np.zeros(len(DISTURBANCE_AXES)))
        self.costs[-1] += self.scorer.nmpc.stage_cost(x_aug, u, p[:, 0])
        mem["u_prev"] = u
        return action, state



def _env_id(task: str) -> str:
    """The current id of a task (``Waypoint`` -> ``auv_env/Waypoint-v1``)."""
    return next(env_id for env_id in auv_env.ENV_IDS if env_id.split("/")[1].split("-v")[0] == task)

def closed_loop(task: str, steps: int, horizon: int, route: str, episodes: int, seed: int) -> dict[str, Any]:
    """Run the episodes of one task / horizon / route; timing, success and closed-loop cost."""
    env = auv_env.make(_env_id(task), max_episode_steps=steps)
    start = time.perf_counter()
    controller = DoMPCController(env, horizon) if route == "do-mpc" else MPCController(
        env, horizon=horizon, **ROUTES[route])
    build = time.perf_counter() - start
    scorer = MPCController(env, horizon=horizon, solver="ipopt")  # cost functions only (never solved)
    recorder = CostRecorder(controller, scorer)
    result = run_episodes(recorder, env, episodes, seed)
    times = np.asarray(controller.stats["solve_times"], dtype=float)
    rows = result["rows"]
    return {"build_s": build, "median_ms": float(np.median(times)) * 1e3,
            "p90_ms": float(np.quantile(times, 0.9)) * 1e3, "max_ms": float(times.max()) * 1e3,
            "success": float(np.mean([r["success"] for r in rows])), "cost": float(np.mean(recorder.costs)),
            "failures": int(controller.stats["failures"]), "solves": int(controller.stats["solves"])}


class PartTimer:
    """Wall time per named part of the controller's step, by wrapping the NMPC's bound methods (analysis only)."""

    def __init__(self) -> None:
        self.totals: dict[str, float] = {}
        self.calls: dict[str, int] = {}

    def wrap(self, owner: Any, attribute: str, part: str) -> None:
        """Time every call of ``owner.attribute`` as ``part``."""
        inner = getattr(owner, attribute)

        def timed(*args: Any, **kwargs: Any) -> Any:
            clock = mpc_module.SOLVE_CLOCK  # --clock
            start = clock()
            try:
                return inner(*args, **kwargs)
            finally:
                self.totals[part] = self.totals.get(part, 0.0) + clock() - start
                self.calls[part] = self.calls.get(part, 0) + 1

        setattr(owner, attribute, timed)


def profile(task: str, steps: int, horizon: int, route: str, seed: int) -> dict[str, Any]:
    """Where one control step's time goes: per-step medians (ms) of each part over one seeded closed loop.

    Parts: ``refs`` (the task's reference over the horizon) and ``params`` (packing the parameter matrix);
    ``qp_data`` (one compiled call: stage linearisation - exact step and Jacobians, mapped over the horizon - and
    the QP blocks; ``linearise`` times the mapped stage function alone, compiled alike, on the same inputs, as a
    share of it); ``qp`` (the QP solver); ``merit`` (the RTI's step check); ``other``: the rest of the step (Python
    bookkeeping: warm start, shift, fallbacks, conversions; the parts' medians need not add up to the step's).
    Also the mean QPs per step and IPM iterations per QP.
    The episode's first step (a converged cold solve) is left out.
    """
    import casadi as ca

    from agents.mpc import BufferCall, compiled_library

    env = auv_env.make(_env_id(task), max_episode_steps=steps)
    controller = MPCController(env, horizon=horizon, **ROUTES[route])
    nmpc, timer = controller.nmpc, PartTimer()
    for owner, attribute, part in ((controller, "stage_references", "refs"), (nmpc, "parameters", "params"),
                                   (nmpc, "qp_data", "qp_data"), (nmpc, "gn_step", "qp"), (nmpc, "merit", "merit"),
                                   (controller, "wrench", "step")):
        timer.wrap(owner, attribute, part)
    iterations: list[int] = []
    if hasattr(nmpc, "hpipm"):
        solve = nmpc.hpipm.solve

        def counted() -> bool:
            ok = solve()
            iterations.append(nmpc.hpipm.iterations())
            return ok

        nmpc.hpipm.solve = counted
    samples: list[tuple] = []
    qp_data = nmpc.qp_data

    def sampled(x0: Any, X: Any, U: Any, P: Any) -> Any:
        if len(samples) < 50:
            samples.append((np.array(x0), np.array(X), np.array(U), np.array(P)))
        return qp_data(x0, X, U, P)

    nmpc.qp_data = sampled
    obs, _ = env.reset(seed=seed)
    done, n, per_step = False, 0, []
    while not done and n < steps:
        timer.totals.clear()
        action, _ = controller.predict(obs, episode_start=np.array([n == 0]))
        obs, _, terminated, truncated, _ = env.step(action)
        done, n = terminated or truncated, n + 1
        if n == 1:  # the episode's first step is a converged cold solve: not an RTI step
            timer.calls.clear()
            iterations.clear()
        else:
            per_step.append(dict(timer.totals))
    N = horizon
    x0, X, U, P = (ca.MX.sym("x0", nmpc.nx), ca.MX.sym("X", nmpc.nx, N), ca.MX.sym("U", nmpc.nu, N),
                   ca.MX.sym("P", nmpc.np, N + 1))
    Xs = ca.horzcat(x0, X[:, : N - 1]) if N > 1 else x0
    outputs = [ca.densify(o) for o in nmpc.stage.map(N)(Xs, U, P[:, :N])]
    linearise = ca.Function("auv_mpc_profile_linearise", [x0, X, U, P], outputs)
    library = compiled_library([linearise]) if controller.config.jit else None
    per_call = float("nan")
    if library is not None and samples:  # called like the QP data (buffers, no conversion)
        inputs = [np.zeros(a.shape, order="F") for a in samples[0]]
        call = BufferCall(library, linearise.name(), inputs,
                          [np.zeros(o.shape, order="F") for o in outputs])
        clock = mpc_module.SOLVE_CLOCK
        start = clock()
        for sample in samples:
            for buffer, value in zip(inputs, sample):
                buffer[...] = value
            call()
        per_call = (clock() - start) / len(samples)
    parts = ("refs", "params", "qp_data", "qp", "merit")
    for row in per_step:
        row["other"] = row.get("step", 0.0) - sum(row.get(p, 0.0) for p in parts)
    ms = {part: float(np.median([row.get(part, 0.0) for row in per_step])) * 1e3
          for part in ("step", *parts, "other")}  # medians over the steps (load spikes on a shared machine)
    n = len(per_step)
    ms["linearise"] = per_call * 1e3 * timer.calls.get("qp_data", 0) / n
    ms["qps_per_step"] = timer.calls.get("qp", 0) / n
    ms["ipm_iterations"] = float(np.mean(iterations)) if iterations else float("nan")
    return ms


def compare_hpipm(task: str, steps: int, horizon: int, episodes: int, seed: int) -> dict[str, Any]:
    """The default route with ``$AUV_ENV_HPIPM_DIR``'s HPIPM and with the CasADi wheel's, on the same states.

    The user-HPIPM controller drives the seeded closed loops; at every step the wheel-HPIPM controller (its own
    warm starts) solves the same problem, the two alternating which solves first (the second finds warmer caches).
    Returns median / p90 solve ms of each, their ratio and the largest difference of the two first controls.
    """
    folder = os.environ.pop(mpc_module.HPIPM_DIR_VARIABLE)

    class WheelHpipm(HpipmOcp):  # a second binding: the wheel's library
        _lib = None

    try:
        WheelHpipm.library()
    finally:
        os.environ[mpc_module.HPIPM_DIR_VARIABLE] = folder
    env = auv_env.make(_env_id(task), max_episode_steps=steps)
    user, wheel = (MPCController(env, horizon=horizon) for _ in range(2))
    original, replacement = wheel.nmpc.hpipm, WheelHpipm(*wheel.nmpc.hpipm_layout, {})
    solve = replacement.solve

    def solve_copy() -> bool:
        replacement.data[:] = original.data  # the compiled QP-data function writes into the original's buffer
        return solve()

    replacement.solve = solve_copy
    wheel.nmpc.hpipm = replacement
    worst = 0.0
    for episode in range(episodes):
        obs, _ = env.reset(seed=seed + episode)
        wheel.reset_memory(0)
        for k in range(steps):
            if k % 2:
                action, _ = user.predict(obs, episode_start=np.array([k == 0]))
                wheel.wrench(0, wheel.views[0])
            else:
                wheel.wrench(0, wheel.views[0])
                action, _ = user.predict(obs, episode_start=np.array([k == 0]))
            u_user, u_wheel = user._memory[0]["u_prev"], wheel._memory[0]["u_prev"]  # the normalised controls
            worst = max(worst, float(np.max(np.abs(u_wheel - u_user))))
            wheel._memory[0]["u_prev"] = u_user.copy()  # what the plant got
            obs, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                break
    out: dict[str, Any] = {"max_action_difference": worst}
    for name, controller in (("user", user), ("wheel", wheel)):
        times = np.asarray(controller.stats["solve_times"], dtype=float) * 1e3
        out[name] = {"median_ms": float(np.median(times)), "p90_ms": float(np.quantile(times, 0.9)),
                     "failures": int(controller.stats["failures"]), "solves": int(controller.stats["solves"])}
    out["ratio"] = out["user"]["median_ms"] / out["wheel"]["median_ms"]
    return out


def main(argv: list[str] | None = None) -> int:
    """Run and print the table."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--horizons", type=int, nargs="+", default=[20, 40])
    parser.add_argument("--routes", nargs="+", default=list(ROUTES), choices=list(ROUTES))
    parser.add_argument("--tasks", nargs="+", default=list(TASKS), choices=list(TASKS))
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1000)
    parser.add_argument("--json")
    parser.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                        help="solve times as wall time (default) or as the solving thread's CPU time (a shared "
                             "machine: waiting for a core does not count; do-mpc's are always wall time)")
    parser.add_argument("--compare-hpipm", action="store_true",
                        help="instead of the comparison: the default route with $AUV_ENV_HPIPM_DIR's HPIPM against "
                             "the CasADi wheel's, interleaved on the same closed loops")
    parser.add_argument("--profile", action="store_true",
                        help="instead of the comparison: where one step's time goes (Gauss-Newton routes, 1 episode)")
    args = parser.parse_args(argv)
    if args.episodes < 1 or args.steps < 1 or min(args.horizons) < 1:
        print("error: --episodes, --steps and --horizons must be positive", file=sys.stderr)
        return 2
    if args.compare_hpipm and not os.environ.get(mpc_module.HPIPM_DIR_VARIABLE):
        print(f"error: --compare-hpipm needs ${mpc_module.HPIPM_DIR_VARIABLE} (an HPIPM build; README)",
              file=sys.stderr)
        return 2
    routes = list(args.routes)
    if args.clock == "cpu":
        mpc_module.SOLVE_CLOCK = time.thread_time
    try:
        origin = HpipmOcp.origin()
    except ValueError as exc:  # a bad $AUV_ENV_HPIPM_DIR
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"note: HPIPM: {origin or 'none called directly'}; solve times: {args.clock} clock", file=sys.stderr)
    if args.compare_hpipm:
        print("| task | N | wheel HPIPM median / p90 ms | user HPIPM median / p90 ms | user / wheel | max action "
              "difference | failures |")
        print("| --- | --- | --- | --- | --- | --- | --- |")
        results = {}
        for task in args.tasks:
            for horizon in args.horizons:
                r = compare_hpipm(task, args.steps, horizon, args.episodes, args.seed)
                results[f"{task} N={horizon}"] = r
                w, u = r["wheel"], r["user"]
                print(f"| {task} | {horizon} | {w['median_ms']:.2f} / {w['p90_ms']:.2f} | {u['median_ms']:.2f} / "
                      f"{u['p90_ms']:.2f} | {r['ratio']:.2f} | {r['max_action_difference']:.1e} | "
                      f"{w['failures']} / {u['failures']} |", flush=True)
        if args.json:
            with open(args.json, "w", encoding="utf-8") as handle:
                json.dump(results, handle, indent=2)
        return 0
    if args.profile:
        routes = [r for r in routes if r.startswith("rti")] or ["rti-hpipm"]
        parts = ("step", "refs", "params", "qp_data", "linearise", "qp", "merit", "other")
        print("| task | N | route | " + " | ".join(f"{p} ms" for p in parts) + " | QPs / step | IPM iterations |")
        print("| --- " * (len(parts) + 5) + "|")
        for task in args.tasks:
            for horizon in args.horizons:
                for route in routes:
                    ms = profile(task, args.steps, horizon, route, args.seed)
                    print(f"| {task} | {horizon} | {route} | " + " | ".join(f"{ms[p]:.3f}" for p in parts)
                          + f" | {ms['qps_per_step']:.2f} | {ms['ipm_iterations']:.1f} |", flush=True)
        return 0
    if "do-mpc" in routes:
        try:
            import do_mpc  # noqa: F401
        except ImportError:
            print("note: do-mpc is not installed (pip install -e '.[bench]'); skipping that route", file=sys.stderr)
            routes.remove("do-mpc")
    results: dict[str, Any] = {}
    print("| task | N | route | build s | median ms | p90 ms | success | closed-loop cost | vs IPOPT time "
          "| vs IPOPT cost | failures |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for task in args.tasks:
        for horizon in args.horizons:
            row = {r: closed_loop(task, args.steps, horizon, r, args.episodes, args.seed) for r in routes}
            results[f"{task} N={horizon}"] = row
            ref = row.get("ipopt")
            for route, r in row.items():
                speed = f"{ref['median_ms'] / r['median_ms']:.1f}x faster" if ref else "-"
                cost = f"{(r['cost'] / ref['cost'] - 1) * 100:+.1f} %" if ref else "-"
                print(f"| {task} | {horizon} | {route} | {r['build_s']:.1f} | {r['median_ms']:.2f} | {r['p90_ms']:.2f} "
                      f"| {r['success']:.0%} | {r['cost']:.0f} | {speed} | {cost} | {r['failures']}/{r['solves']} |",
                      flush=True)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(results, handle, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
