"""Nonlinear MPC on the shared model: multiple shooting, built once per controller with CasADi.

The prediction model is :func:`auv_env.physics.dynamics.rk4_step` evaluated symbolically - the plant's own equations,
no second copy - with the controller's *own* coefficient set (default: the env's nominal set) and the smooth
``|a| ~ sqrt(a^2 + eps^2)`` option. The thruster model is the env's: the normalised wrench is allocated with
the pseudo-inverse, the first-order lag is propagated exactly (thrust states, mean thrust over a step), and
every thruster force is constrained to its limits (the thrust polytope). With the plant's coefficients and no
disturbance the one-step prediction equals the env's next state to rounding (a test checks it).

Decision variables are ordered stage-wise ``[x0, u0, x1, u1, ..., xN]`` and constraints as initial value, then
per stage the shooting gap and the thrust polytope, so structure-exploiting solvers see the OCP structure.

Solver routes (``solver=``):

* ``"ipopt"``: the multiple-shooting NLP solved by plain IPOPT, warm-started from the shifted previous primal and
  dual solution - the reference;
* ``"gn"``: Gauss-Newton SQP on the same cost (every stage cost is a sum of squared residuals) in single-shooting
  form: the states are eliminated, each iteration is one dense QP in the N x 3 controls (DAQP by default),
  iterated to convergence;
* ``"rti"`` (default): the real-time iteration of ``gn`` - one Gauss-Newton QP per control step from the shifted
  previous plan (a full ``gn`` solve when there is no plan, at an episode's first step).

CasADi's fatrop and ``sqpmethod``+``qrqp`` were tried on this problem and did not converge reliably; they are not
offered.

Robustness: a failed solve (solver status) or a late one (wall time above ``max_solve_time``) falls back to the
shifted previous plan, then to a safe action (no thrust but buoyancy compensation); every case is counted in
:attr:`MPCController.stats`, logged, and never raises during an episode.

Offset-free tracking (``offset_free=True``): a surge and a sway disturbance force are estimated from the one-step
prediction error of the body velocities (first-order filter), and fed into the model (surge: added to tau_X;
sway: the model's ``sway_disturbance``), held constant over the horizon.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field, replace
from typing import Any

import casadi as ca
import numpy as np

import coefficients as coefficient_sets
from agents.base import Controller, PlantView
from auv_env.ops import FLOAT_OPS, wrap_angle
from auv_env.physics import dynamics

log = logging.getLogger(__name__)
SOLVERS = ("rti", "gn", "ipopt")
QP_SOLVERS = ("daqp", "qpoases", "osqp", "qrqp", "proxqp")

DEFAULT_WEIGHTS: dict[str, dict[str, float]] = {
    "waypoint": {"position": 2.0, "depth": 2.0, "bearing": 20.0, "sway": 2.0, "yaw_rate": 2.0, "effort": 0.5,
                 "rate": 2.0, "terminal": 5.0, "huber": 5.0},
    "path_following": {"position": 1.0, "depth": 2.0, "course": 10.0, "speed": 5.0, "yaw_rate": 2.0,
                       "effort": 0.5, "rate": 2.0, "terminal": 5.0, "cruise_speed": 0.9, "lead": 1.0},
    "depth_heading": {"depth": 4.0, "heading": 40.0, "speed": 60.0, "yaw_rate": 1.0, "effort": 0.5, "rate": 2.0,
                      "terminal": 5.0},
    "station_keeping": {"position": 4.0, "depth": 4.0, "heading": 2.0, "velocity": 4.0, "yaw_rate": 2.0,
                        "effort": 0.5, "rate": 2.0, "terminal": 5.0, "huber": 3.0},
}


@dataclass(frozen=True)
class MPCConfig:
    """NMPC settings.

    Attributes:
        horizon: Number of shooting intervals N (default 20).
        step: Prediction step (s); default: the env's control period.
        solver: One of :data:`SOLVERS` (``rti`` default, ``gn``, ``ipopt``).
        coefficients: The controller's model set (name, path or set); default: the env's nominal set.
        smooth_abs: Epsilon of the smooth absolute value in the model.
        weights: Overrides of :data:`DEFAULT_WEIGHTS` for the env's task.
        qp_solver: QP solver of the Gauss-Newton routes (a CasADi ``conic`` plugin).
        max_iter: Iteration cap: IPOPT iterations, or Gauss-Newton iterations of ``gn`` (and of ``rti`` when it
            has no warm start, at the first step of an episode).
        rti_iterations: Gauss-Newton iterations per control step of ``rti`` (1 is the classic RTI).
        jit: Compile the Gauss-Newton residual/Jacobian function to C with the system compiler (gcc), about ten
            times faster than CasADi's virtual machine; cached on disk (see :func:`compiled`), so only the first
            build of a given problem pays the compilation (about 20 s); falls back to the virtual machine.
        max_solve_time: A solve slower than this (s) counts as late and its plan is not used; default: no limit.
        depth_bounds: Optional ``(min, max)`` depth constraint (m) on the predicted states.
        max_speed: Optional bound on ``|u|`` (m/s).
        offset_free: Estimate and compensate surge/sway disturbance forces (module docstring).
        estimator_gain: First-order filter gain of the disturbance estimate, in (0, 1].
        solver_options: Extra options passed to the CasADi solver.
    """

    horizon: int = 20
    step: float | None = None
    solver: str = "rti"
    qp_solver: str = "daqp"
    coefficients: Any = None
    smooth_abs: float = 1e-3
    weights: dict[str, float] = field(default_factory=dict)
    max_iter: int = 100
    rti_iterations: int = 4
    jit: bool = True
    max_solve_time: float | None = None
    depth_bounds: tuple[float, float] | None = None
    max_speed: float | None = None
    offset_free: bool = False
    estimator_gain: float = 0.3
    solver_options: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not (isinstance(self.horizon, int) and self.horizon >= 1):
            raise ValueError(f"horizon must be a positive integer, got {self.horizon!r}")
        if self.solver not in SOLVERS:
            raise ValueError(f"solver must be one of {list(SOLVERS)}, got {self.solver!r}")
        if self.qp_solver not in QP_SOLVERS:
            raise ValueError(f"qp_solver must be one of {list(QP_SOLVERS)}, got {self.qp_solver!r}")
        if self.step is not None and not self.step > 0:
            raise ValueError(f"step must be positive, got {self.step!r}")
        if not 0 < self.estimator_gain <= 1:
            raise ValueError(f"estimator_gain must lie in (0, 1], got {self.estimator_gain!r}")


class NMPC:
    """The optimal control problem and its solver for one task (shared by all sub-environments)."""

    def __init__(self, simulation: Any, model: coefficient_sets.CoefficientSet, config: MPCConfig) -> None:
        self.sim = simulation
        self.model = model
        self.config = config
        self.task = simulation.task.name
        if self.task not in DEFAULT_WEIGHTS:
            raise ValueError(f"NMPC has no cost for task {self.task!r}")
        unknown = sorted(set(config.weights) - set(DEFAULT_WEIGHTS[self.task]))
        if unknown:
            known = sorted(DEFAULT_WEIGHTS[self.task])
            raise ValueError(f"unknown weight(s) {unknown} for task {self.task}; known: {known}")
        self.weights = {**DEFAULT_WEIGHTS[self.task], **config.weights}
        self.N = config.horizon
        self.dt = config.step or simulation.dt
        layout = simulation.layout
        self.n_thr = layout.count
        self.lag = simulation.thruster_lag
        self.nx = 8 + (self.n_thr if self.lag else 0)
        self.nu = 3
        self.n_ref = {"waypoint": 3, "path_following": 4, "depth_heading": 3, "station_keeping": 4}[self.task]
        self._build()

    # -- model -------------------------------------------------------------------------------------------
    def _lag_factors(self) -> tuple[list[float], list[float]]:
        decay, mean = [], []
        for T in self.sim.layout.time_constants.tolist():
            a = math.exp(-self.dt / T) if T > 0 else 0.0
            decay.append(a)
            mean.append(T / self.dt * (1.0 - a) if T > 0 else 0.0)
        return decay, mean

    def step_function(self) -> ca.Function:
        """``F(x_aug, u, d) -> x_aug_next``: one prediction step (d = [surge, sway] disturbance forces)."""
        x = ca.SX.sym("x", self.nx)
        u = ca.SX.sym("u", self.nu)
        d = ca.SX.sym("d", 2)
        pos, _ = self.sim.layout.wrench_limits
        pinv = self.sim.layout.pseudo_inverse
        B = self.sim.layout.allocation_matrix
        tau_cmd = ca.vertcat(*[u[j] * float(pos[j]) for j in range(3)])
        commanded = ca.mtimes(ca.DM(pinv), tau_cmd)
        if self.lag:
            decay, mean = self._lag_factors()
            forces = x[8:]
            delivered = ca.vertcat(*[commanded[i] + (forces[i] - commanded[i]) * mean[i] for i in range(self.n_thr)])
            forces_next = ca.vertcat(*[commanded[i] + (forces[i] - commanded[i]) * decay[i]
                                       for i in range(self.n_thr)])
        else:
            delivered = commanded
        tau = ca.mtimes(ca.DM(B), delivered) + ca.vertcat(d[0], 0.0, 0.0)
        nxt = dynamics.rk4_step(x[:8], tau, self.model, self.dt, d[1], None, smooth_abs=self.config.smooth_abs,
                                substeps=self.sim.substeps)
        out = ca.vertcat(nxt, forces_next) if self.lag else nxt
        return ca.Function("F", [x, u, d], [out])

    # -- costs: every stage cost is a sum of squared residuals (Gauss-Newton friendly) ------------------------
    def residuals(self, x: ca.SX, u: ca.SX, ref: ca.SX) -> ca.SX:
        """Weighted residuals of one stage; the stage cost is their sum of squares.

        Heading-type terms use the pair ``(1 - cos e, sin e)``, whose squares add to ``2 (1 - cos e)``: smooth,
        periodic, and quadratic near ``e = 0``. Position terms far from their target grow linearly
        (``q / sqrt(1 + q / D^2)`` with ``q`` the squared distance), so a distant goal does not swamp the rest.
        """
        w = {k: math.sqrt(v) if k not in ("cruise_speed", "lead", "huber", "terminal") else v
             for k, v in self.weights.items()}
        px, py, pz, psi, uu, vv, _, r = (x[i] for i in range(8))
        res = [w["effort"] * u]
        if self.task == "waypoint":
            dx, dy, dz = ref[0] - px, ref[1] - py, ref[2] - pz
            q = dx * dx + dy * dy
            scale = w["position"] / (1 + q / w["huber"] ** 2) ** 0.25
            norm = ca.sqrt(q + 1.0)
            cos_b = (ca.cos(psi) * dx + ca.sin(psi) * dy) / norm
            sin_b = (ca.cos(psi) * dy - ca.sin(psi) * dx) / norm
            fade = ca.sqrt(q / (q + 4.0)) * w["bearing"]  # the bearing terms fade inside ~2 m: heading is free there
            res += [scale * dx, scale * dy, w["depth"] * dz, fade * (1 - cos_b), fade * sin_b, w["sway"] * vv,
                    w["yaw_rate"] * r]
        elif self.task == "path_following":
            e = psi - ref[3]
            res += [w["position"] * (px - ref[0]), w["position"] * (py - ref[1]), w["depth"] * (pz - ref[2]),
                    w["course"] * (1 - ca.cos(e)), w["course"] * ca.sin(e), w["speed"] * (uu - self.weights[
                        "cruise_speed"]), w["yaw_rate"] * r]
        elif self.task == "depth_heading":
            e = psi - ref[1]
            res += [w["depth"] * (pz - ref[0]), w["heading"] * (1 - ca.cos(e)), w["heading"] * ca.sin(e),
                    w["speed"] * (uu - ref[2]), w["yaw_rate"] * r]
        else:
            dx, dy, dz = ref[0] - px, ref[1] - py, ref[2] - pz
            q = dx * dx + dy * dy
            scale = w["position"] / (1 + q / w["huber"] ** 2) ** 0.25
            e = psi - ref[3]
            res += [scale * dx, scale * dy, w["depth"] * dz, w["heading"] * (1 - ca.cos(e)), w["heading"] * ca.sin(e),
                    w["velocity"] * uu, w["velocity"] * vv, w["yaw_rate"] * r]
        return ca.vertcat(*res)

    def stage_cost_function(self) -> ca.Function:
        """``l(x, u, ref)``: the stage cost (for closed-loop cost accounting)."""
        x, u, ref = ca.SX.sym("x", self.nx), ca.SX.sym("u", self.nu), ca.SX.sym("ref", self.n_ref)
        return ca.Function("l", [x, u, ref], [ca.sumsqr(self.residuals(x, u, ref))])

    # -- problem -----------------------------------------------------------------------------------------
    def _build(self) -> None:
        N, nx, nu, nr = self.N, self.nx, self.nu, self.n_ref
        F = self.step_function()
        self.F = F
        if self.config.solver != "ipopt":
            self._build_gauss_newton()
            return
        X = [ca.SX.sym(f"x{k}", nx) for k in range(N + 1)]
        U = [ca.SX.sym(f"u{k}", nu) for k in range(N)]
        x_init = ca.SX.sym("x_init", nx)
        refs = ca.SX.sym("refs", nr, N + 1)
        dist = ca.SX.sym("dist", 2)
        u_prev = ca.SX.sym("u_prev", nu)
        pinv_scaled = self.sim.layout.pseudo_inverse * self.sim.layout.wrench_limits[0][None, :]
        f_min, f_max = self.sim.layout.min_forces, self.sim.layout.max_forces
        w = []
        g, lbg, ubg = [], [], []
        lbw, ubw = [], []
        state_lb = [-ca.inf] * nx
        state_ub = [ca.inf] * nx
        if self.config.depth_bounds is not None:
            state_lb[2], state_ub[2] = self.config.depth_bounds
        if self.config.max_speed is not None:
            state_lb[4], state_ub[4] = -self.config.max_speed, self.config.max_speed
        cost = 0
        g.append(X[0] - x_init)
        lbg += [0.0] * nx
        ubg += [0.0] * nx
        for k in range(N):
            w += [X[k], U[k]]
            lbw += (state_lb if k > 0 else [-ca.inf] * nx) + [-1.0] * nu
            ubw += (state_ub if k > 0 else [ca.inf] * nx) + [1.0] * nu
            g.append(X[k + 1] - F(X[k], U[k], dist))
            lbg += [0.0] * nx
            ubg += [0.0] * nx
            g.append(ca.mtimes(ca.DM(pinv_scaled), U[k]))  # thrust polytope
            lbg += f_min.tolist()
            ubg += f_max.tolist()
            du = U[k] - (u_prev if k == 0 else U[k - 1])
            cost += ca.sumsqr(self.residuals(X[k], U[k], refs[:, k])) + self.weights["rate"] * ca.sumsqr(du)
        w.append(X[N])
        lbw += state_lb
        ubw += state_ub
        cost += self.weights["terminal"] * ca.sumsqr(self.residuals(X[N], ca.DM.zeros(nu), refs[:, N]))
        params = ca.vertcat(x_init, ca.vec(refs), dist, u_prev)
        nlp = {"x": ca.vertcat(*w), "p": params, "f": cost, "g": ca.vertcat(*g)}
        self.n_w = int(nlp["x"].numel())
        self.lbw, self.ubw = np.array(lbw, dtype=float), np.array(ubw, dtype=float)
        self.lbg, self.ubg = np.array(lbg, dtype=float), np.array(ubg, dtype=float)
        self.solver = self._make_solver(nlp)

    def _make_solver(self, nlp: dict) -> ca.Function:
        cfg = self.config
        opts: dict[str, Any] = {"print_time": False, "ipopt": {
            "print_level": 0, "sb": "yes", "max_iter": cfg.max_iter, "tol": 1e-6, "warm_start_init_point": "yes",
            "mu_init": 1e-3, "warm_start_bound_push": 1e-6, "warm_start_mult_bound_push": 1e-6}}
        opts.update(cfg.solver_options)
        return ca.nlpsol("mpc", "ipopt", nlp, opts)

    # -- Gauss-Newton route: single shooting, condensed dense QP ------------------------------------------------
    def _build_gauss_newton(self) -> None:
        N, nx, nu, nr = self.N, self.nx, self.nu, self.n_ref
        F = self.F
        U = ca.SX.sym("U", nu, N)
        x_init = ca.SX.sym("x_init", nx)
        refs = ca.SX.sym("refs", nr, N + 1)
        dist = ca.SX.sym("dist", 2)
        u_prev = ca.SX.sym("u_prev", nu)
        rate, terminal = math.sqrt(self.weights["rate"]), math.sqrt(self.weights["terminal"])
        x, res, bounded = x_init, [], []
        for k in range(N):
            res.append(self.residuals(x, U[:, k], refs[:, k]))
            res.append(rate * (U[:, k] - (u_prev if k == 0 else U[:, k - 1])))
            x = F(x, U[:, k], dist)
            bounded += [x[2], x[4]]
        res.append(terminal * self.residuals(x, ca.DM.zeros(nu), refs[:, N]))
        r = ca.vertcat(*res)
        u_vec = ca.vec(U)  # stage-major: u0, u1, ...
        z = ca.vertcat(*bounded)
        params = ca.vertcat(x_init, ca.vec(refs), dist, u_prev)
        outputs = [r, ca.jacobian(r, u_vec), z, ca.jacobian(z, u_vec)]
        self.gn = ca.Function("auv_mpc_gn", [u_vec, params], outputs)
        if self.config.jit:
            self.gn = compiled(self.gn)
        pinv_scaled = self.sim.layout.pseudo_inverse * self.sim.layout.wrench_limits[0][None, :]
        self.A_poly = np.kron(np.eye(N), pinv_scaled)
        self.poly_lb = np.tile(self.sim.layout.min_forces, N)
        self.poly_ub = np.tile(self.sim.layout.max_forces, N)
        lo, hi = np.full(2 * N, -np.inf), np.full(2 * N, np.inf)
        if self.config.depth_bounds is not None:
            lo[0::2], hi[0::2] = self.config.depth_bounds
        if self.config.max_speed is not None:
            lo[1::2], hi[1::2] = -self.config.max_speed, self.config.max_speed
        self.z_rows = np.flatnonzero(np.isfinite(lo) | np.isfinite(hi))
        self.z_lb, self.z_ub = lo[self.z_rows], hi[self.z_rows]
        n_u, n_a = N * nu, self.A_poly.shape[0] + len(self.z_rows)
        qp_opts: dict[str, Any] = {"error_on_fail": False, "print_problem": False}
        if self.config.qp_solver == "qpoases":
            qp_opts.update(printLevel="none", sparse=False)
        qp_opts.update(self.config.solver_options)
        self.qp = ca.conic("gn_qp", self.config.qp_solver, {"h": ca.Sparsity.dense(n_u, n_u),
                                                              "a": ca.Sparsity.dense(n_a, n_u)}, qp_opts)
        # One Gauss-Newton step as a single CasADi function (Jacobian, Hessian, QP), so that only the N x 3 step
        # crosses into Python: converting the 270 x 60 Jacobian to numpy would cost more than the QP.
        Um, Pm = ca.MX.sym("U", n_u), ca.MX.sym("p", params.numel())
        rm, Jm, zm, Jzm = self.gn(Um, Pm)
        H = ca.mtimes(Jm.T, Jm) + 1e-6 * ca.DM.eye(n_u)
        g = ca.mtimes(Jm.T, rm)
        A = ca.DM(self.A_poly)
        lba, uba = ca.DM(self.poly_lb) - ca.mtimes(A, Um), ca.DM(self.poly_ub) - ca.mtimes(A, Um)
        if len(self.z_rows):
            rows = self.z_rows.tolist()
            A = ca.vertcat(A, Jzm[rows, :])
            lba = ca.vertcat(lba, ca.DM(self.z_lb) - zm[rows])
            uba = ca.vertcat(uba, ca.DM(self.z_ub) - zm[rows])
        sol = self.qp(h=H, g=g, a=A, lba=lba, uba=uba, lbx=-1.0 - Um, ubx=1.0 - Um)
        self.gn_step = ca.Function("gn_step", [Um, Pm], [sol["x"], ca.sumsqr(rm)])

    def _solve_gauss_newton(self, p: np.ndarray, warm: dict[str, np.ndarray] | None) -> tuple[dict, bool, int]:
        U = np.zeros(self.N * self.nu) if warm is None else warm["U"].copy()
        cold = warm is None or self.config.solver == "gn"
        iterations = self.config.max_iter if cold else self.config.rti_iterations
        ok = True
        it = 0
        for it in range(iterations):  # noqa: B007 - the count is returned
            step = self.gn_step(U, p)[0].full().ravel()
            if not np.all(np.isfinite(step)) or np.max(np.abs(step)) > 2.0 + 1e-9:
                ok = False  # an infeasible or failed QP returns no usable step
                break
            U = np.clip(U + step, -1.0, 1.0)
            if np.max(np.abs(step)) < 1e-4:
                break
        return {"U": U}, ok, it + 1

    # -- solving -------------------------------------------------------------------------------------------------
    def solve(self, x_init: np.ndarray, refs: np.ndarray, dist: np.ndarray, u_prev: np.ndarray,
              warm: dict[str, np.ndarray] | None) -> tuple[dict[str, np.ndarray], bool, float]:
        """One solve; returns (solution, success flag, wall time in s). ``solution["U"]`` is the (N*3,) plan."""
        p = np.concatenate([x_init, np.asarray(refs, dtype=float).reshape(-1), dist, u_prev])  # stage-major = vec
        start = time.perf_counter()
        try:
            if self.config.solver != "ipopt":
                out, ok, _ = self._solve_gauss_newton(p, warm)
                return out, ok, time.perf_counter() - start
            args = {"p": p, "lbx": self.lbw, "ubx": self.ubw, "lbg": self.lbg, "ubg": self.ubg}
            if warm is not None:
                args.update(x0=warm["x"], lam_x0=warm["lam_x"], lam_g0=warm["lam_g"])
            else:
                args["x0"] = self.initial_guess(x_init)
            sol = self.solver(**args)
            ok = bool(self.solver.stats().get("success", False))
        except RuntimeError as exc:  # a solver crash is reported as a failure; the caller falls back
            log.warning("MPC solver raised: %s", exc)
            return {}, False, time.perf_counter() - start
        elapsed = time.perf_counter() - start
        out = {k: np.asarray(sol[k]).ravel() for k in ("x", "lam_x", "lam_g")}
        out["U"] = self.controls_ms(out["x"]).reshape(-1)
        ok = ok and bool(np.all(np.isfinite(out["x"])))
        return out, ok, elapsed

    def initial_guess(self, x_init: np.ndarray, controls: np.ndarray | None = None) -> np.ndarray:
        """A dynamically consistent guess: the model rolled out from ``x_init`` under ``controls`` (default 0)."""
        controls = np.zeros((self.N, self.nu)) if controls is None else controls
        w, x = [], np.asarray(x_init, dtype=float)
        for k in range(self.N):
            w += [x, controls[k]]
            x = np.asarray(self.F(x, controls[k], np.zeros(2))).ravel()
        w.append(x)
        return np.concatenate(w)

    def controls_ms(self, w: np.ndarray) -> np.ndarray:
        """The (N, 3) control plan of a multiple-shooting solution vector."""
        stride = self.nx + self.nu
        return np.stack([w[k * stride + self.nx:(k + 1) * stride] for k in range(self.N)])

    def shift(self, sol: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """The solution shifted by one stage (last stage repeated): the next warm start."""
        U = sol["U"].reshape(self.N, self.nu)
        out = {"U": np.concatenate([U[1:], U[-1:]]).reshape(-1)}
        if "x" not in sol:
            return out
        stride, nx = self.nx + self.nu, self.nx
        w = sol["x"]
        shifted = np.concatenate([w[stride:], w[-stride:]])[: self.n_w]
        shifted[-nx:] = w[-nx:]
        lam_x = np.concatenate([sol["lam_x"][stride:], sol["lam_x"][-stride:]])[: self.n_w]
        ng_stage = nx + self.n_thr
        lg = sol["lam_g"]
        out.update(x=shifted, lam_x=lam_x, lam_g=np.concatenate([lg[:nx], lg[nx + ng_stage:], lg[-ng_stage:]]))
        return out


def compiled(function: ca.Function, flags: str = "-O1") -> ca.Function:
    """``function`` compiled to C with gcc, cached on disk by a hash of its generated code.

    The first build of a problem takes seconds (the Gauss-Newton Jacobian is large); later builds of the same
    problem load the cached library. Cache folder: ``$AUV_ENV_CACHE`` or ``~/.cache/auv_env/casadi``. Without a
    working compiler the interpreted function is returned (with a warning).
    """
    import hashlib
    import os
    import shutil
    import subprocess
    from pathlib import Path

    compiler = shutil.which("gcc") or shutil.which("cc")
    if compiler is None:
        log.warning("MPC: no C compiler found; using CasADi's virtual machine")
        return function
    generator = ca.CodeGenerator(f"{function.name()}.c", {"with_header": False})
    generator.add(function)
    code = generator.dump()
    digest = hashlib.sha256((code + flags + ca.__version__).encode()).hexdigest()[:20]
    cache = Path(os.environ.get("AUV_ENV_CACHE", Path.home() / ".cache" / "auv_env" / "casadi"))
    library = cache / f"{function.name()}_{digest}.so"
    if not library.exists():
        cache.mkdir(parents=True, exist_ok=True)
        source = cache / f"{function.name()}_{digest}_{os.getpid()}.c"
        partial = source.with_suffix(".so.part")
        source.write_text(code)
        try:
            subprocess.run([compiler, flags, "-shared", "-fPIC", str(source), "-o", str(partial), "-lm"],
                           check=True, capture_output=True, timeout=600)
            os.replace(partial, library)  # atomic: parallel builds of the same problem do not clash
        except (subprocess.SubprocessError, OSError) as exc:
            log.warning("MPC: compiling the model failed (%s); using CasADi's virtual machine", exc)
            return function
        finally:
            source.unlink(missing_ok=True)
            partial.unlink(missing_ok=True)
    return ca.external(function.name(), str(library))


class MPCController(Controller):
    """NMPC as an SB3-style policy (see the module docstring). One solve per sub-environment and step.

    Args:
        env: The env it drives (single, this package's vector env, or an SB3 DummyVecEnv of them).
        config: An :class:`MPCConfig`; keyword arguments override its fields (``MPCController(env, solver="ipopt")``).
    """

    def __init__(self, env: Any, config: MPCConfig | None = None, **overrides: Any) -> None:
        config = replace(config or MPCConfig(), **overrides)
        self.config = config
        self.stats: dict[str, Any] = {"solves": 0, "failures": 0, "late": 0, "fallback_plan": 0,
                                      "fallback_safe": 0, "solve_times": []}
        self._memory: dict[int, dict[str, Any]] = {}
        super().__init__(env)
        model = coefficient_sets.resolve(config.coefficients) if config.coefficients is not None else self.nominal
        self.nmpc = NMPC(self.simulation, model, config)

    def reset_memory(self, index: int) -> None:
        """Drop warm start, plan and disturbance estimate of sub-environment ``index``."""
        self._memory[index] = {"warm": None, "plan": None, "plan_index": 0, "dist": np.zeros(2),
                               "u_prev": np.zeros(3), "x_prev": None, "segment": 0}

    def solve_time_summary(self) -> dict[str, float]:
        """Median, p90 and max solve time (s) so far."""
        times = np.asarray(self.stats["solve_times"])
        if times.size == 0:
            return {"median": math.nan, "p90": math.nan, "max": math.nan}
        return {"median": float(np.median(times)), "p90": float(np.quantile(times, 0.9)), "max": float(times.max())}

    # -- references ----------------------------------------------------------------------------------------
    def stage_references(self, index: int, view: PlantView, state: np.ndarray) -> np.ndarray:
        """The task reference at each of the N + 1 prediction stages, shape (N + 1, n_ref)."""
        nmpc, ref, N, dt = self.nmpc, view.reference(), self.nmpc.N, self.nmpc.dt
        task = nmpc.task
        if task == "waypoint":
            return np.tile([ref["goal_x"], ref["goal_y"], ref["goal_z"]], (N + 1, 1))
        if task == "station_keeping":
            psi_t = state[3] + wrap_angle(ref["target_psi"] - state[3])
            return np.tile([ref["target_x"], ref["target_y"], ref["target_z"], psi_t], (N + 1, 1))
        if task == "depth_heading":
            t0 = view.time()
            rows, psi_prev = [], state[3]
            for k in range(N + 1):
                z_r, psi_r, u_r = self.simulation.task.references(FLOAT_OPS, ref, t0 + k * dt)
                psi_prev = psi_prev + wrap_angle(psi_r - psi_prev)  # unwrap next to the vehicle's heading
                rows.append((z_r, psi_prev, u_r))
            return np.array(rows)
        return self._path_references(index, ref, state)

    def _path_references(self, index: int, ref: dict, state: np.ndarray) -> np.ndarray:
        w = self.nmpc.weights
        wx, wy, wz = (np.asarray(ref[k]) for k in ("wx", "wy", "wz"))
        lengths = np.hypot(np.diff(wx), np.diff(wy))
        cum = np.concatenate([[0.0], np.cumsum(lengths)])
        mem = self._memory[index]
        k = mem["segment"]
        while True:  # own segment bookkeeping, the same rule as the task's: advance past the segment's end
            tx, ty = wx[k + 1] - wx[k], wy[k + 1] - wy[k]
            along = ((state[0] - wx[k]) * tx + (state[1] - wy[k]) * ty) / lengths[k]
            if along >= lengths[k] and k < len(lengths) - 1:
                k += 1
                continue
            break
        mem["segment"] = k
        s0 = cum[k] + min(max(along, 0.0), lengths[k]) + w["lead"]
        s = s0 + w["cruise_speed"] * self.nmpc.dt * np.arange(self.nmpc.N + 1)
        s = np.clip(s, 0.0, cum[-1] + 10.0)
        seg = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(lengths) - 1)
        frac = (s - cum[seg]) / lengths[seg]
        x = wx[seg] + frac * (wx[seg + 1] - wx[seg])
        y = wy[seg] + frac * (wy[seg + 1] - wy[seg])
        z = wz[seg] + np.clip(frac, 0, 1) * (wz[seg + 1] - wz[seg])
        course = np.arctan2(wy[seg + 1] - wy[seg], wx[seg + 1] - wx[seg])
        course = state[3] + np.array([wrap_angle(c - state[3]) for c in course])
        return np.column_stack([x, y, z, course])

    # -- control ------------------------------------------------------------------------------------------
    def _augmented_state(self, view: PlantView, state: np.ndarray) -> np.ndarray:
        return np.concatenate([state, view.thruster_forces()]) if self.nmpc.lag else state.copy()

    def wrench(self, index: int, view: PlantView) -> np.ndarray:
        """Solve the OCP from the current state; return the first planned wrench (or a fallback)."""
        mem = self._memory[index]
        state = view.state()
        x_aug = self._augmented_state(view, state)
        if self.config.offset_free and mem["x_prev"] is not None:
            predicted = np.asarray(self.nmpc.F(mem["x_prev"], mem["u_prev"], mem["dist"])).ravel()
            innovation = state[4:6] - predicted[4:6]
            gain, dt, c = self.config.estimator_gain, self.nmpc.dt, self.nmpc.model
            mem["dist"] = np.clip(mem["dist"] + gain * np.array([c.m11, c.m22]) * innovation / dt, -20.0, 20.0)
        refs = self.stage_references(index, view, state)
        sol, ok, elapsed = self.nmpc.solve(x_aug, refs, mem["dist"], mem["u_prev"], mem["warm"])
        self.stats["solves"] += 1
        self.stats["solve_times"].append(elapsed)
        late = self.config.max_solve_time is not None and elapsed > self.config.max_solve_time
        if ok and not late:
            plan = sol["U"].reshape(self.nmpc.N, 3)
            mem["plan"], mem["plan_index"] = plan, 0
            mem["warm"] = self.nmpc.shift(sol)
            u = plan[0]
        else:
            self.stats["failures" if not ok else "late"] += 1
            # keep a warm start: the failed iterate when it is finite, else none (a fresh rollout next time)
            mem["warm"] = self.nmpc.shift(sol) if "U" in sol and np.all(np.isfinite(sol["U"])) else None
            if mem["plan"] is not None and mem["plan_index"] + 1 < len(mem["plan"]):
                mem["plan_index"] += 1
                u = mem["plan"][mem["plan_index"]]
                self.stats["fallback_plan"] += 1
                log.warning("MPC solve %s (%.1f ms): using the shifted previous plan",
                            "failed" if not ok else "late", elapsed * 1e3)
            else:
                c = self.nmpc.model
                u = np.array([0.0, (c.buoyancy - c.weight) / float(self.simulation.layout.wrench_limits[0][1]), 0.0])
                self.stats["fallback_safe"] += 1
                log.warning("MPC solve %s and no plan left: safe action", "failed" if not ok else "late")
        u = np.clip(u, -1.0, 1.0)
        mem["u_prev"] = u
        mem["x_prev"] = x_aug
        return u * self.simulation.layout.wrench_limits[0]  # the model's scaling of the normalised wrench
