"""Nonlinear MPC on the shared model: one compiled stage function, coefficients and references as parameters.

Model. The prediction model is :func:`auv_env.physics.dynamics.rk4_step` evaluated symbolically - the plant's own
equations, no second copy - with the smooth ``|a| ~ sqrt(a^2 + eps^2)`` and ``Simulation.prediction_substeps`` RK4
sub-steps per control step (a fixed count meeting the plant's accuracy bound over the operating envelope). The thruster
model is the env's (pseudo-inverse allocation of the normalised wrench, exact first-order lag with thrust states, mean
thrust over a step; every thruster force is constrained to its limits: the thrust polytope). The model's 13
coefficients (:class:`auv_env.physics.dynamics.ModelParameters`), the disturbance estimates and the task reference
are CasADi *parameters*: one compiled problem per task, horizon and thruster layout serves every coefficient set -
the nominal one, the plant's (``oracle=True``) or an online estimate (``adaptive=True``) - with no recompilation.

State of the OCP: ``[x, y, z, psi, u, v, w, r, thrust per thruster (with lag), previous control (3)]``; keeping the
previous control in the state makes the control-rate penalty stage-wise, so the QP is a plain OCP-structured QP.

Cost. The task owns it (:meth:`auv_env.tasks.base.Task.control_residuals`, :meth:`~auv_env.tasks.base.Task.
control_reference`, default weights ``Task.control_weights``): every stage cost is a sum of squared residuals, so the
Gauss-Newton Hessian is exact in the residuals. This module adds only the generic terms: control effort, control rate
and the terminal factor (:data:`GENERIC_WEIGHTS`, which a task's ``control_weights`` may override: StationKeeping sets
its own terminal factor). A task without a control definition fails at construction.

Build. ONE stage function ``(x_k, u_k, p_k) -> (x_{k+1}, A_k, B_k, r_k, Jx_k, Ju_k)`` (the gaps use the exact
``prediction_substeps`` step, the linearisation a quarter of the sub-steps, see ``_build_stage_functions``) and one
terminal function are generated once and mapped over the horizon inside the function that assembles one QP; that
function is compiled to C with gcc and cached on disk (``$AUV_ENV_CACHE`` or ``~/.cache/auv_env/casadi``): the code
holds the stage once, not the horizon's Jacobian. Without a compiler CasADi's virtual machine runs the same functions
(slower, same results).

Solver routes (``solver=``):

* ``"rti"`` (default): real-time iterations of Gauss-Newton SQP on the multiple-shooting problem, warm-started from
  the shifted previous trajectory (``rti_iterations`` QPs per control step, by default the task's
  ``control_iterations``: 1 on every shipped task, the classic RTI; a step that raises the l1 merit is
  halved, down to :data:`RTI_MIN_STEP`: undamped full steps can oscillate between two plans; a full ``gn`` solve at
  an episode's first step, with a backtracking line search on the l1 merit). ``qp_solver="hpipm"`` (default) solves
  the OCP-structured QP (states and controls, ``x0`` eliminated) with HPIPM's Riccati-based interior point, called
  directly on blocks the compiled stage function writes in place (:class:`HpipmOcp`, :class:`BufferCall`;
  ``"hpipm-casadi"``: through CasADi's conic interface, the fallback where the library is missing;
  ``$AUV_ENV_HPIPM_DIR`` (:data:`HPIPM_DIR_VARIABLE`) names another HPIPM build to call, e.g. acados' with
  BLASFEO built for the CPU instead of the wheel's generic one: the same QP solution, 2.7x faster); a dense
  solver (``"daqp"``, ``"qpoases"``, ...) gets the QP condensed into the N x 3 controls, and the states follow from
  the exact rollout (single shooting);
* ``"gn"``: the same iterated to convergence;
* ``"ipopt"``: the multiple-shooting NLP (exact Hessian) with IPOPT, warm-started from the shifted primal and dual
  solution - the reference.

Robustness: a failed solve (non-finite or out-of-bounds step, solver status) or a late one (wall time above
``max_solve_time``) falls back to the shifted previous plan, then to a safe action (no thrust but buoyancy
compensation); every case is counted in :attr:`MPCController.stats`, logged, and never raises during an episode.

Offset-free tracking (``offset_free=True``): generalised disturbance forces estimated from the one-step prediction
error of the velocities (first-order filter), fed into the model as parameters. ``disturbance_axes`` picks the axes:
surge and sway by default (the sway force is the paper's model uncertainty ``d_Y``); adding heave and yaw also
estimates the unknown loads' buoyancy offset and yaw moment, which the depth and heading loops otherwise leave as an
offset. Delay compensation: with a known action delay the controller predicts through the already-sent, not yet
applied actions (``PlantView.pending_actions()``) before its first free control. Adaptive NMPC
(``adaptive=True``): :class:`RecursiveLeastSquares` on Eq. 3's equation-error regressors updates the model
parameters online from the measured trajectory.
"""

from __future__ import annotations

import ctypes
import hashlib
import logging
import math
import os
import shutil
import subprocess
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, ClassVar

import casadi as ca
import numpy as np

import coefficients as coefficient_sets
from agents.base import Controller, PlantView
from auv_env import ops as backend_ops
from auv_env.identification import equation_error_regressors
from auv_env.ops import FLOAT_OPS
from auv_env.physics import dynamics
from auv_env.physics.dynamics import ModelParameters, model_parameters
from auv_env.physics.thrusters import ThrusterModel
from coefficients.schema import HYDRODYNAMIC_NAMES

log = logging.getLogger(__name__)
SOLVERS = ("rti", "gn", "ipopt")
#: Axes of the offset-free disturbance estimate, in the order of the MPC's disturbance parameters: forces in surge,
#: sway and heave (N) and the yaw moment (N m), estimated from the errors of u, v, w and r.
DISTURBANCE_AXES = ("surge", "sway", "heave", "yaw")
#: QP solvers of the Gauss-Newton routes: ``hpipm`` gets the sparse OCP-structured QP (HPIPM called directly,
#: :class:`HpipmOcp`; ``hpipm-casadi``: the same QP through CasADi's conic interface), the others the condensed one.
QP_SOLVERS = ("hpipm", "hpipm-casadi", "daqp", "qpoases", "osqp", "qrqp", "proxqp")
#: Weights the MPC adds to every task's cost: control effort, control rate (per step) and the terminal factor.
GENERIC_WEIGHTS = {"effort": 0.5, "rate": 2.0, "terminal": 5.0}
#: Weight of the shooting gaps (l1) in the merit function of the Gauss-Newton line search.
MERIT_PENALTY = 1e3
#: Residual tolerances of the direct HPIPM route (stationarity, equality, inequality, complementarity). 1e-5 rather
#: than 1e-6: one interior-point iteration fewer on many steps (4-15 % of a step), controls within 1e-2 of 1e-6's
#: from the same warm start (median 0) and the closed-loop costs equal to 5 digits on all four tasks; the RTI's own
#: error against the converged optimum is larger (1e-4 had moved controls by 5e-2).
DIRECT_HPIPM_TOLERANCE = 1e-5
#: Stages per block of the direct HPIPM route's partial condensing (HPIPM's own): the Riccati recursion then runs on
#: ceil(N / 4) stages of 12 controls, closer to the 15 states (cheaper per IPM iteration: 1.1-1.5x measured).
DIRECT_HPIPM_BLOCK = 4
#: Environment variable naming an HPIPM build to call instead of the CasADi wheel's: a folder with ``lib/libhpipm.so``
#: (and its ``lib/libblasfeo.so``) and the HPIPM headers in ``include/hpipm/include`` or ``include`` - an acados
#: installation's layout. The wheel's BLASFEO is its generic C target; one built for the CPU makes the QP faster
#: (X64_INTEL_HASWELL: 2.7x, README). Either HPIPM API (:attr:`HpipmOcp.PROTOTYPES`) is bound.
HPIPM_DIR_VARIABLE = "AUV_ENV_HPIPM_DIR"
#: The linearisation's RK4 sub-steps are the prediction's divided by this (rounded up; see _build_stage_functions).
JACOBIAN_SUBSTEP_DIVISOR = 4
#: Smallest step of the real-time iteration's merit check (a full step that raises the merit is halved down to it).
RTI_MIN_STEP = 0.25
N_THETA = len(ModelParameters._fields)
#: The clock of the solve times (``stats["solve_times"]``, ``max_solve_time``): wall time. A benchmark on a shared
#: machine may set ``time.thread_time`` (CPU time of the solving thread: waiting for a core does not count).
SOLVE_CLOCK = time.perf_counter
#: The 12 hydrodynamic coefficients the adaptive MPC estimates (mass, I_z, W and B are known).
HYDRO_NAMES = HYDRODYNAMIC_NAMES


CASADI_OPS = backend_ops.casadi_ops()  # the tasks' generic code on CasADi symbols


@dataclass(frozen=True)
class MPCConfig:
    """NMPC settings.

    Attributes:
        horizon: Number of shooting intervals N (default 20).
        step: Prediction step (s); default: the env's control period.
        delay_compensation: Predict through the already-sent actions of a known delay (``pending_actions``).
        solver: One of :data:`SOLVERS` (``rti`` default, ``gn``, ``ipopt``).
        qp_solver: QP solver of the Gauss-Newton routes (:data:`QP_SOLVERS`; ``hpipm`` default).
        coefficients: The controller's model set (name, path or set); default: the env's nominal set.
        oracle: Use the plant's true coefficients each episode (``PlantView.coefficients()``): an oracle baseline.
        adaptive: Estimate the coefficients online (:class:`RecursiveLeastSquares`).
        smooth_abs: Epsilon of the smooth absolute value in the model.
        substeps: RK4 sub-steps of the prediction; default: ``Simulation.prediction_substeps``.
        weights: Overrides of the task's ``control_weights`` and of :data:`GENERIC_WEIGHTS`.
        max_iter: Iteration cap: IPOPT iterations, or Gauss-Newton iterations of ``gn`` (and of ``rti`` when it
            has no warm start, at the first step of an episode).
        rti_iterations: Gauss-Newton iterations per control step of ``rti`` (1 is the classic RTI); default: the
            task's ``Task.control_iterations``.
        rti_tolerance: ``rti`` takes no further iteration once a step changes no control by more than this.
        jit: Compile the stage function to C with gcc (cached on disk, see :func:`compiled`); falls back to the VM.
        max_solve_time: A solve slower than this (s) counts as late and its plan is not used; default: no limit.
        depth_bounds: Optional ``(min, max)`` depth constraint (m) on the predicted states.
        max_speed: Optional bound on ``|u|`` (m/s).
        offset_free: Estimate and compensate disturbance forces on ``disturbance_axes`` (module docstring).
        disturbance_axes: The axes the offset-free estimate covers, of :data:`DISTURBANCE_AXES`. The default
            (surge, sway) is what the published study parts 1-16 ran; all four axes is the full study's
            offset-free NMPC (on DepthHeading's ``hard`` level 69 % success against 2 %, README parts 18-19).
        estimator_gain: First-order filter gain of the disturbance estimate, in (0, 1].
        forgetting: Forgetting factor of the adaptive estimator, in (0, 1].
        solver_options: Extra options passed to the CasADi solver (IPOPT or the QP solver).
        filter_settings: Process-noise assumptions of the navigation filter the controller runs with
            ``navigation`` on (:class:`auv_env.sensing.FilterSettings` or a mapping of its fields; None: the
            defaults).
    """

    horizon: int = 20
    step: float | None = None
    delay_compensation: bool = True
    solver: str = "rti"
    qp_solver: str = "hpipm"
    coefficients: Any = None
    oracle: bool = False
    adaptive: bool = False
    smooth_abs: float = 1e-3
    substeps: int | None = None
    weights: dict[str, float] = field(default_factory=dict)
    max_iter: int = 100
    rti_iterations: int | None = None
    rti_tolerance: float = 1e-4
    jit: bool = True
    max_solve_time: float | None = None
    depth_bounds: tuple[float, float] | None = None
    max_speed: float | None = None
    offset_free: bool = False
    disturbance_axes: tuple[str, ...] = ("surge", "sway")
    estimator_gain: float = 0.3
    forgetting: float = 0.995
    solver_options: dict[str, Any] = field(default_factory=dict)
    filter_settings: Any = None

    def __post_init__(self) -> None:
        from auv_env.sensing.ekf import FilterSettings

        FilterSettings.resolve(self.filter_settings)  # a bad setting fails here, naming the field
        if isinstance(self.horizon, bool) or not (isinstance(self.horizon, int) and self.horizon >= 1):
            raise ValueError(f"horizon must be a positive integer, got {self.horizon!r}")
        if self.solver not in SOLVERS:
            raise ValueError(f"solver must be one of {list(SOLVERS)}, got {self.solver!r}")
        if self.qp_solver not in QP_SOLVERS:
            raise ValueError(f"qp_solver must be one of {list(QP_SOLVERS)}, got {self.qp_solver!r}")
        if self.step is not None and not self.step > 0:
            raise ValueError(f"step must be positive, got {self.step!r}")
        if self.substeps is not None and not (isinstance(self.substeps, int) and self.substeps >= 1):
            raise ValueError(f"substeps must be a positive integer, got {self.substeps!r}")
        if self.rti_iterations is not None and (isinstance(self.rti_iterations, bool) or not (
                isinstance(self.rti_iterations, int) and self.rti_iterations >= 1)):
            raise ValueError(f"rti_iterations must be a positive integer, got {self.rti_iterations!r}")
        if isinstance(self.rti_tolerance, bool) or not (isinstance(self.rti_tolerance, (int, float))
                                                         and self.rti_tolerance >= 0):
            raise ValueError(f"rti_tolerance must be a non-negative number, got {self.rti_tolerance!r}")
        axes = self.disturbance_axes
        if isinstance(axes, str) or not isinstance(axes, (list, tuple)) or not axes \
                or any(a not in DISTURBANCE_AXES for a in axes) or len(set(axes)) != len(axes):
            raise ValueError(f"disturbance_axes must be distinct names of {list(DISTURBANCE_AXES)}, got {axes!r}")
        object.__setattr__(self, "disturbance_axes", tuple(axes))  # a YAML list is accepted; hashable either way
        if not 0 < self.estimator_gain <= 1:
            raise ValueError(f"estimator_gain must lie in (0, 1], got {self.estimator_gain!r}")
        if not 0 < self.forgetting <= 1:
            raise ValueError(f"forgetting must lie in (0, 1], got {self.forgetting!r}")
        for name in ("oracle", "adaptive", "offset_free", "jit", "delay_compensation"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be True or False, got {getattr(self, name)!r}")
        if self.oracle and self.adaptive:
            raise ValueError("oracle and adaptive exclude each other (the oracle already knows the coefficients)")


def theta_of(coeffs: Any) -> np.ndarray:
    """The 13 model parameters (``ModelParameters`` order) of a coefficient set, as the MPC's parameter vector."""
    return np.array([float(v) for v in model_parameters(coeffs)], dtype=float)


class NMPC:
    """The optimal control problem and its solvers for one task, horizon and thruster layout (all sub-envs)."""

    def __init__(self, simulation: Any, config: MPCConfig) -> None:
        self.sim = simulation
        self.config = config
        self.task = simulation.task
        if self.task.control_weights is None or type(self.task).control_residuals is _task_base().control_residuals \
                or type(self.task).control_reference is _task_base().control_reference:
            raise ValueError(f"NMPC: task {self.task.name!r} defines no control cost: implement Task.control_weights, "
                             "Task.control_reference and Task.control_residuals (auv_env/tasks/base.py)")
        defaults = {**GENERIC_WEIGHTS, **self.task.control_weights}
        unknown = sorted(set(config.weights) - set(defaults))
        if unknown:
            raise ValueError(f"unknown weight(s) {unknown} for task {self.task.name}; known: {sorted(defaults)}")
        self.weights = {**defaults, **config.weights}
        self.rti_iterations = config.rti_iterations or self.task.control_iterations
        iterations = self.rti_iterations
        if isinstance(iterations, bool) or not (isinstance(iterations, int) and iterations >= 1):
            raise ValueError(f"task {self.task.name!r}: control_iterations must be a positive integer, got "
                             f"{self.task.control_iterations!r}")
        bad = [k for k, v in self.weights.items() if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0)]
        if bad:
            raise ValueError(f"weights {bad} must be non-negative numbers")
        self.N = config.horizon
        self.dt = float(config.step or simulation.dt)
        self.substeps = config.substeps or int(getattr(simulation, "prediction_substeps", simulation.substeps))
        layout = simulation.layout
        self.n_thr = layout.count
        self.lag = bool(simulation.thruster_lag)
        self.n_lag = self.n_thr if self.lag else 0
        self.nu = 3
        self.nx = 8 + self.n_lag + self.nu
        self.n_ref = len(self.task.control_reference_names)
        self.np = self.n_ref + N_THETA + len(DISTURBANCE_AXES)
        self.thrusters = ThrusterModel(layout, "wrench", self.dt, self.lag)  # the env's one thruster model
        self.D = layout.pseudo_inverse * layout.wrench_limits[0][None, :]  # commanded forces = D u
        self.f_min, self.f_max = layout.min_forces.astype(float), layout.max_forces.astype(float)
        lo, hi = np.full(self.nx, -np.inf), np.full(self.nx, np.inf)
        if config.depth_bounds is not None:
            lo[2], hi[2] = config.depth_bounds
        if config.max_speed is not None:
            lo[4], hi[4] = -config.max_speed, config.max_speed
        self.x_lb, self.x_ub = lo, hi
        start = time.perf_counter()
        self._build_stage_functions()
        if config.solver == "ipopt":
            self.solver = None  # the NLP is built at the first solve (a cost-only user never pays for it)
        elif config.qp_solver == "hpipm" and HpipmOcp.available():
            self._build_direct_hpipm()
        elif config.qp_solver in ("hpipm", "hpipm-casadi"):
            self._build_sparse_qp()
        else:
            self._build_condensed_qp()
        self.build_time = time.perf_counter() - start

    # -- model and cost of one stage ---------------------------------------------------------------------------
    def _split_p(self, p: Any) -> tuple[Any, Any, Any]:
        ref = p[: self.n_ref]
        theta = p[self.n_ref: self.n_ref + N_THETA]
        d = p[self.n_ref + N_THETA: self.n_ref + N_THETA + len(DISTURBANCE_AXES)]
        return ref, theta, d

    def _model(self, x: Any, u: Any, p: Any, substeps: int) -> Any:
        """One prediction step of the augmented state (symbolic): the env's thruster model, then RK4 sub-steps."""
        _, theta, d = self._split_p(p)
        tm, ops = self.thrusters, CASADI_OPS
        commanded, _ = tm.commanded_forces(ops, [u[i] for i in range(self.nu)], limit=False)
        forces = [x[8 + i] for i in range(self.n_lag)] if self.lag else commanded
        delivered, after = tm.respond(ops, forces, commanded)
        tau = tm.wrench(ops, delivered)
        tau = ca.vertcat(tau[0] + d[0], tau[1] + d[2], tau[2] + d[3])  # (X, Z, N); sway's d[1] is d_Y
        nxt = dynamics.rk4_step(x[:8], tau, ModelParameters(*[theta[i] for i in range(N_THETA)]), self.dt, d[1],
                                None, smooth_abs=self.config.smooth_abs, substeps=substeps)
        return ca.vertcat(nxt, *(after if self.lag else []), u)

    def _task_residuals(self, x: Any, u: Any, ref: Any) -> Any:
        res = self.task.control_residuals(CASADI_OPS, [x[i] for i in range(8)], [u[i] for i in range(3)],
                                          [ref[i] for i in range(self.n_ref)], self.weights)
        return ca.vertcat(*res)

    def stage_residuals(self, x: Any, u: Any, p: Any) -> Any:
        """Residuals of one stage: the task's, control effort and control rate (previous control in the state)."""
        ref, _, _ = self._split_p(p)
        effort, rate = math.sqrt(self.weights["effort"]), math.sqrt(self.weights["rate"])
        return ca.vertcat(self._task_residuals(x, u, ref), effort * u, rate * (u - x[self.nx - self.nu:]))

    def terminal_residuals(self, x: Any, p: Any) -> Any:
        """Residuals of the terminal stage: the task's at zero control, times ``sqrt(terminal)``."""
        ref, _, _ = self._split_p(p)
        return math.sqrt(self.weights["terminal"]) * self._task_residuals(x, ca.DM.zeros(self.nu), ref)

    def _build_stage_functions(self) -> None:
        x, u, p = ca.SX.sym("x", self.nx), ca.SX.sym("u", self.nu), ca.SX.sym("p", self.np)
        f = self._model(x, u, p, self.substeps)
        # The linearisation uses a quarter of the sub-steps: with prediction_substeps >= 2 (dt rho)^1.25 a sub-step
        # of the linearisation keeps h rho <= 2 (inside RK4's stability region), and an inexact Jacobian only slows
        # the SQP's contraction - the gaps use the exact prediction, so the fixed point is the NLP's solution.
        self.jacobian_substeps = max(1, math.ceil(self.substeps / JACOBIAN_SUBSTEP_DIVISOR))
        f_lin = f if self.jacobian_substeps == self.substeps else self._model(x, u, p, self.jacobian_substeps)
        r = self.stage_residuals(x, u, p)
        rt = self.terminal_residuals(x, p)
        self.F_sx = ca.Function("auv_mpc_f", [x, u, p], [f])
        self.R_sx = ca.Function("auv_mpc_r", [x, u, p], [r])
        self.RT_sx = ca.Function("auv_mpc_rt", [x, p], [rt])
        stage = ca.Function("auv_mpc_stage", [x, u, p],
                            [f, ca.jacobian(f_lin, x), ca.jacobian(f_lin, u), r, ca.jacobian(r, x), ca.jacobian(r, u)])
        terminal = ca.Function("auv_mpc_terminal", [x, p], [rt, ca.jacobian(rt, x)])
        self.stage, self.terminal = stage, terminal
        self.n_res, self.n_res_t = int(r.numel()), int(rt.numel())
        self.F = self.F_sx  # one numeric prediction step: F(x_aug, u, p_stage) (compiled with the QP data)
        self.rollout = self.F_sx.mapaccum("auv_mpc_rollout", self.N)

    def _merit_function(self) -> ca.Function:
        """The l1 merit ``(x0, X, U, P) -> cost + MERIT_PENALTY |gaps|_1`` alone (no Jacobians): the RTI's check."""
        N, nx, nu = self.N, self.nx, self.nu
        x, u, p, x_next = ca.SX.sym("x", nx), ca.SX.sym("u", nu), ca.SX.sym("p", self.np), ca.SX.sym("x_next", nx)
        # one SX stage (F and R inlined): a map of F_sx itself would, at N = 1, be F_sx and clash in the library
        stage = ca.Function("auv_mpc_stage_merit", [x, u, p, x_next], [
            ca.sumsqr(self.R_sx(x, u, p)) + MERIT_PENALTY * ca.sum1(ca.fabs(self.F_sx(x, u, p) - x_next))])
        x0, X, U, P = ca.MX.sym("x0", nx), ca.MX.sym("X", nx, N), ca.MX.sym("U", nu, N), ca.MX.sym("P", self.np, N + 1)
        Xs = ca.horzcat(x0, X[:, : N - 1]) if N > 1 else x0
        merit = ca.sum2(stage.map(N)(Xs, U, P[:, :N], X)) + ca.sumsqr(self.RT_sx(X[:, N - 1], P[:, N]))
        return ca.Function("auv_mpc_merit", [x0, X, U, P], [merit])

    def _compile(self, qp_data: ca.Function) -> Path | None:
        """Compile the QP-data function (stage code inside, mapped), the merit, one step and the rollout together.

        Returns the library (None: CasADi's virtual machine runs them).
        """
        functions = [qp_data, self._merit_function(), self.F_sx, self.rollout]
        unique = list({f.name(): f for f in functions}.values())  # at N = 1 CasADi's mapaccum is F itself
        library = compiled_library(unique) if self.config.jit else None
        if library is not None:
            external = {f.name(): ca.external(f.name(), str(library)) for f in unique}
            functions = [external[f.name()] for f in functions]
        self.qp_data, self.merit, self.F, self.rollout = functions
        return library

    def stage_cost(self, x_aug: np.ndarray, u: np.ndarray, p_stage: np.ndarray) -> float:
        """The stage cost ``l(x, u, p)`` (sum of squared residuals), for closed-loop cost accounting."""
        return float(ca.sumsqr(self.R_sx(x_aug, u, p_stage)))

    # -- QP of one Gauss-Newton iteration -------------------------------------------------------------------
    def _linearise(self, x0: ca.MX, X: ca.MX, U: ca.MX, P: ca.MX) -> tuple:
        N = self.N
        Xs = ca.horzcat(x0, X[:, : N - 1]) if N > 1 else x0
        f, A, B, r, Jx, Ju = self.stage.map(N)(Xs, U, P[:, :N])
        rt, Jxt = self.terminal(X[:, N - 1], P[:, N])
        gaps = f - X  # F(x_k, u_k) - x_{k+1}
        cost = ca.sumsqr(r) + ca.sumsqr(rt) + MERIT_PENALTY * ca.sum1(ca.sum2(ca.fabs(gaps)))  # l1 merit
        return A, B, r, Jx, Ju, rt, Jxt, gaps, cost

    def _build_direct_hpipm(self) -> None:
        """The OCP-structured QP for HPIPM called directly (:class:`HpipmOcp`).

        One mapped stage function returns every stage's blocks in HPIPM's layout (``A, B, b, Q, S, R, q, r`` and
        the bounds), packed column-major into one vector the solver reads in place; x0 is fixed, hence stage 0 has
        no state.
        """
        N, nx, nu, nd = self.N, self.nx, self.nu, self.n_thr
        x, u, p = ca.SX.sym("x", nx), ca.SX.sym("u", nu), ca.SX.sym("p", self.np)
        f, A, B, r, Jx, Ju = self.stage(x, u, p)
        reg = 1e-8  # as the sparse QP: keeps every Hessian block positive definite
        stage_qp = ca.Function("auv_mpc_stage_qp", [x, u, p], [
            f, A, B, ca.mtimes(Jx.T, Jx) + reg * ca.DM.eye(nx), ca.mtimes(Ju.T, Jx),
            ca.mtimes(Ju.T, Ju) + reg * ca.DM.eye(nu), ca.mtimes(Jx.T, r), ca.mtimes(Ju.T, r), ca.sumsqr(r)])
        rt, Jxt = self.terminal(x, p)
        terminal_qp = ca.Function("auv_mpc_terminal_qp", [x, p], [
            ca.mtimes(Jxt.T, Jxt) + reg * ca.DM.eye(nx), ca.mtimes(Jxt.T, rt), ca.sumsqr(rt)])
        x0, X, U, P = ca.MX.sym("x0", nx), ca.MX.sym("X", nx, N), ca.MX.sym("U", nu, N), ca.MX.sym("P", self.np, N + 1)
        Xs = ca.horzcat(x0, X[:, : N - 1]) if N > 1 else x0
        f, A, B, Q, S, R, q, rr, cost = stage_qp.map(N)(Xs, U, P[:, :N])
        Qt, qt, cost_t = terminal_qp(X[:, N - 1], P[:, N])
        gaps = f - X
        D = ca.DM(self.D)
        bounded = [i for i in range(nx) if np.isfinite(self.x_lb[i]) or np.isfinite(self.x_ub[i])]
        big = 1e8  # a one-sided state bound: the other side far away
        lbx = ca.fmax(ca.DM(self.x_lb[bounded]) - X[bounded, :], -big) if bounded else ca.MX(0, N)
        ubx = ca.fmin(ca.DM(self.x_ub[bounded]) - X[bounded, :], big) if bounded else ca.MX(0, N)
        blocks = {"A": A, "B": B, "b": gaps, "Q": ca.horzcat(Q, Qt), "S": S, "R": R, "q": ca.horzcat(q, qt), "r": rr,
                  "lbu": -1.0 - U, "ubu": 1.0 - U, "lg": ca.DM(self.f_min) - ca.mtimes(D, U),
                  "ug": ca.DM(self.f_max) - ca.mtimes(D, U), "lbx": lbx, "ubx": ubx}
        offsets, start = {}, 0
        for name, block in blocks.items():
            offsets[name] = start
            start += block.numel()
        merit = ca.sum2(cost) + cost_t + MERIT_PENALTY * ca.sum1(ca.sum2(ca.fabs(gaps)))
        packed = ca.vertcat(*[ca.vec(ca.densify(b)) for b in blocks.values()])
        self.hpipm_layout = (N, nx, nu, nd, bounded, offsets, start, self.D)  # another HpipmOcp on the same data
        self.hpipm = HpipmOcp(*self.hpipm_layout, self.config.solver_options)
        library = self._ocp_library = self._compile(ca.Function("auv_mpc_ocp_data", [x0, X, U, P], [packed, merit]))
        self._ocp_data, self.qp_data = self.qp_data, self._direct_data
        self._inputs = [np.zeros(nx), np.zeros((nx, N), order="F"), np.zeros((nu, N), order="F"),
                        np.zeros((self.np, N + 1), order="F")]
        self._merit_out, self._merit_only = np.zeros(1), np.zeros(1)
        self._bind_qp_data()
        if library is not None:  # the RTI's merit check on the same input buffers
            self._merit_call = BufferCall(library, "auv_mpc_merit", self._inputs, [self._merit_only])
            self.merit = self._direct_merit
        self.gn_step = self._direct_step

    def _bind_qp_data(self) -> None:
        """Point the compiled QP-data function at the current solver's data buffer."""
        library = self._ocp_library
        self._buffer_call = None if library is None else BufferCall(
            library, "auv_mpc_ocp_data", self._inputs, [self.hpipm.data, self._merit_out])

    def _direct_merit(self, x0: np.ndarray, X: np.ndarray, U: np.ndarray, P: np.ndarray) -> float:
        """The l1 merit through the buffer call (the compiled ``auv_mpc_merit``)."""
        for buffer, value in zip(self._inputs, (x0, X, U, P)):
            buffer[...] = value
        self._merit_call()
        return float(self._merit_only[0])

    def _direct_data(self, x0: np.ndarray, X: np.ndarray, U: np.ndarray, P: np.ndarray) -> tuple[float]:
        """Evaluate the QP data into the solver's buffer; returns ``(merit,)`` (the data stay in the buffer)."""
        if self._buffer_call is None:  # no compiler: CasADi's virtual machine, then a copy
            packed, merit = self._ocp_data(x0, X, U, P)
            self.hpipm.data[:] = packed.nonzeros()
            return (float(merit),)
        for buffer, value in zip(self._inputs, (x0, X, U, P)):
            buffer[...] = value
        self._buffer_call()
        return (float(self._merit_out[0]),)

    def _direct_step(self, data: tuple, X: np.ndarray, U: np.ndarray, x0: np.ndarray, P: np.ndarray) -> tuple:
        """The step ``(dX, dU)`` of the QP whose data :meth:`_direct_data` left in the solver's buffer."""
        if not self.hpipm.solve():
            # A failed solve can leave HPIPM's memory unusable: every later solve of the same workspace failed
            # (StationKeeping at hard: one bad episode made the oracle NMPC fail on every following episode of
            # the process). A new solver on the same layout costs about a millisecond, and only on a failure.
            self.hpipm = HpipmOcp(*self.hpipm_layout, self.config.solver_options)
            self._bind_qp_data()
            return np.full((self.nx, self.N), np.nan), np.full((self.nu, self.N), np.nan)
        return self.hpipm.dX.copy(), self.hpipm.dU.copy()

    def _build_sparse_qp(self) -> None:
        """The OCP-structured QP in ``[du0, dx1, du1, ..., dx_N]`` for HPIPM (x0 is fixed, hence eliminated)."""
        N, nx, nu = self.N, self.nx, self.nu
        x0, X, U, P = ca.MX.sym("x0", nx), ca.MX.sym("X", nx, N), ca.MX.sym("U", nu, N), ca.MX.sym("P", self.np, N + 1)
        A, B, r, Jx, Ju, rt, Jxt, gaps, cost = self._linearise(x0, X, U, P)
        reg = 1e-8
        D = ca.DM(self.D)
        nd = self.n_thr
        H_blocks, g_parts, rows, lba, uba, lbx, ubx = [], [], [], [], [], [], []
        n_var = nu + (N - 1) * (nx + nu) + nx
        col = 0  # first column of stage k's variables
        for k in range(N):
            Ak, Bk = A[:, k * nx:(k + 1) * nx], B[:, k * nu:(k + 1) * nu]
            Jxk, Juk, rk = Jx[:, k * nx:(k + 1) * nx], Ju[:, k * nu:(k + 1) * nu], r[:, k]
            uk = U[:, k]
            if k == 0:
                J = Juk
                width = nu
            else:
                J = ca.horzcat(Jxk, Juk)
                width = nx + nu
                lbx.append(ca.DM(self.x_lb) - X[:, k - 1])
                ubx.append(ca.DM(self.x_ub) - X[:, k - 1])
            lbx.append(-1.0 - uk)
            ubx.append(1.0 - uk)
            H_blocks.append(ca.mtimes(J.T, J) + reg * ca.DM.eye(width))
            g_parts.append(ca.mtimes(J.T, rk))
            # gap k: [A_k B_k] [dx_k; du_k] - dx_{k+1} = -gap_k, then the thrust polytope D du_k
            gap_row = ca.horzcat(Ak, Bk) if k > 0 else Bk
            rows.append(ca.horzcat(ca.MX(nx, col), gap_row, -ca.MX(ca.DM.eye(nx)), ca.MX(nx, n_var - col - width - nx)))
            lba.append(-gaps[:, k])
            uba.append(-gaps[:, k])
            rows.append(ca.horzcat(ca.MX(nd, col + width - nu), ca.MX(D), ca.MX(nd, n_var - col - width)))
            lba.append(ca.DM(self.f_min) - ca.mtimes(D, uk))
            uba.append(ca.DM(self.f_max) - ca.mtimes(D, uk))
            col += width
        H_blocks.append(ca.mtimes(Jxt.T, Jxt) + reg * ca.DM.eye(nx))
        g_parts.append(ca.mtimes(Jxt.T, rt))
        lbx.append(ca.DM(self.x_lb) - X[:, N - 1])
        ubx.append(ca.DM(self.x_ub) - X[:, N - 1])
        H, g, Amat = ca.diagcat(*H_blocks), ca.vertcat(*g_parts), ca.vertcat(*rows)
        opts: dict[str, Any] = {"error_on_fail": False, "print_problem": False, "N": N,
                                "nx": [0] + [nx] * N, "nu": [nu] * N + [0], "ng": [nd] * N + [0],
                                "hpipm": {"mode": "speed_abs", "iter_max": 30}}
        opts.update(self.config.solver_options)
        self.qp = ca.conic("auv_mpc_qp", "hpipm", {"h": H.sparsity(), "a": Amat.sparsity()}, opts)
        lbx_v, ubx_v = ca.vertcat(*lbx), ca.vertcat(*ubx)
        big = 1e8  # HPIPM wants finite bounds
        # The QP data come from one MX function; HPIPM is called on them directly (called inside an MX function,
        # CasADi 3.8's HPIPM interface crashes).
        self._compile(ca.Function("auv_mpc_qp_data", [x0, X, U, P], [
            H, g, Amat, ca.vertcat(*lba), ca.vertcat(*uba), ca.fmax(lbx_v, -big), ca.fmin(ubx_v, big), cost]))
        starts = [0] + [nu + (k - 1) * (nx + nu) + nx for k in range(1, N)]
        self._iu = np.concatenate([np.arange(s0, s0 + nu) for s0 in starts])
        self._ix = np.concatenate([np.arange(nu + k * (nx + nu), nu + k * (nx + nu) + nx) for k in range(N)])
        self.gn_step = self._sparse_step

    def _sparse_step(self, data: tuple, X: np.ndarray, U: np.ndarray, x0: np.ndarray, P: np.ndarray) -> tuple:
        """The step ``(dX, dU)`` of the QP whose data (from :attr:`qp_data`) are ``data``."""
        H, g, A, lba, uba, lbx, ubx, _ = data
        sol = self.qp(h=H, g=g, a=A, lba=lba, uba=uba, lbx=lbx, ubx=ubx)
        w = np.asarray(sol["x"]).ravel()
        if not self.qp.stats().get("success", True):
            w = w * np.nan  # reported as a failed step
        return w[self._ix].reshape(self.N, self.nx).T, w[self._iu].reshape(self.N, self.nu).T

    def _build_condensed_qp(self) -> None:
        """The QP in the N x 3 controls, condensing the multiple-shooting linearisation (dense QP solvers)."""
        N, nx, nu = self.N, self.nx, self.nu
        x0, X, U, P = ca.MX.sym("x0", nx), ca.MX.sym("X", nx, N), ca.MX.sym("U", nu, N), ca.MX.sym("P", self.np, N + 1)
        A, B, r, Jx, Ju, rt, Jxt, gaps, cost = self._linearise(x0, X, U, P)
        n_u = N * nu
        G = ca.MX(nx, n_u)  # d x_k / d U (x_0 fixed)
        h = ca.MX(nx, 1)  # d x_k at dU = 0 (the gaps propagated)
        J_rows, r_rows, dX_G, dX_h = [], [], [], []
        for k in range(N):
            sel = ca.horzcat(ca.MX(nu, k * nu), ca.MX(ca.DM.eye(nu)), ca.MX(nu, n_u - (k + 1) * nu))
            Jxk, Juk = Jx[:, k * nx:(k + 1) * nx], Ju[:, k * nu:(k + 1) * nu]
            J_rows.append(ca.mtimes(Jxk, G) + ca.mtimes(Juk, sel))
            r_rows.append(r[:, k] + ca.mtimes(Jxk, h))
            Ak, Bk = A[:, k * nx:(k + 1) * nx], B[:, k * nu:(k + 1) * nu]
            G = ca.mtimes(Ak, G) + ca.mtimes(Bk, sel)
            h = ca.mtimes(Ak, h) + gaps[:, k]
            dX_G.append(G)
            dX_h.append(h)
        J_rows.append(ca.mtimes(Jxt, G))
        r_rows.append(rt + ca.mtimes(Jxt, h))
        J, res = ca.vertcat(*J_rows), ca.vertcat(*r_rows)
        H = ca.mtimes(J.T, J) + 1e-8 * ca.DM.eye(n_u)
        g = ca.mtimes(J.T, res)
        D = ca.DM(np.kron(np.eye(N), self.D))
        Uv = ca.vec(U)
        a_rows, lba, uba = [D], [ca.DM(np.tile(self.f_min, N)) - ca.mtimes(D, Uv)], []
        uba.append(ca.DM(np.tile(self.f_max, N)) - ca.mtimes(D, Uv))
        bounded = [i for i in range(nx) if np.isfinite(self.x_lb[i]) or np.isfinite(self.x_ub[i])]
        for k in range(N):
            for i in bounded:
                a_rows.append(dX_G[k][i, :])
                base = X[i, k] + dX_h[k][i]
                lba.append(self.x_lb[i] - base)
                uba.append(self.x_ub[i] - base)
        Amat = ca.vertcat(*a_rows)
        opts: dict[str, Any] = {"error_on_fail": False, "print_problem": False}
        if self.config.qp_solver == "qpoases":
            opts.update(printLevel="none", sparse=False)
        opts.update(self.config.solver_options)
        self.qp = ca.conic("auv_mpc_qp", self.config.qp_solver,
                           {"h": ca.Sparsity.dense(n_u, n_u), "a": ca.Sparsity.dense(Amat.size1(), n_u)}, opts)
        self._compile(ca.Function("auv_mpc_qp_data_dense", [x0, X, U, P], [
            ca.densify(H), g, ca.densify(Amat), ca.vertcat(*lba), ca.vertcat(*uba), -1.0 - Uv, 1.0 - Uv, cost]))
        self.gn_step = self._condensed_step

    def _condensed_step(self, data: tuple, X: np.ndarray, U: np.ndarray, x0: np.ndarray, P: np.ndarray) -> tuple:
        """One condensed Gauss-Newton step; the new states come from the exact rollout (single shooting)."""
        H, g, A, lba, uba, lbx, ubx, _ = data
        sol = self.qp(h=H, g=g, a=A, lba=lba, uba=uba, lbx=lbx, ubx=ubx)
        dU = np.asarray(sol["x"]).reshape(self.N, self.nu).T
        if not np.all(np.isfinite(dU)):
            return dU, dU
        X_new = np.asarray(self.rollout(x0, np.clip(U + dU, -1.0, 1.0), P[:, : self.N]))
        return X_new - X, dU

    def _solve_gauss_newton(self, x0: np.ndarray, P: np.ndarray, warm: dict | None) -> tuple[dict, bool, int]:
        """Gauss-Newton SQP from ``warm`` (or a rollout under zero control).

        ``rti`` takes ``rti_iterations`` full steps (the real-time iteration); ``gn`` and an episode's first solve
        iterate up to ``max_iter`` times with a backtracking line search on the l1 merit function (cost plus
        :data:`MERIT_PENALTY` times the shooting gaps), since full steps can cycle far from a solution.
        """
        if warm is None:
            U = np.zeros((self.nu, self.N))
            X = np.asarray(self.rollout(x0, U, P[:, : self.N])).reshape(self.nx, self.N)
        else:
            X, U = warm["X"].copy(), warm["U"].copy()
        cold = warm is None or self.config.solver == "gn"
        iterations = self.config.max_iter if cold else self.rti_iterations
        ok, it = True, 0
        data = self.qp_data(x0, X, U, P)
        for it in range(iterations):
            dX, dU = self.gn_step(data, X, U, x0, P)
            step = float(np.abs(dU).max())  # NaN when any entry is NaN
            if not (math.isfinite(step) and np.isfinite(dX).all()) or step > 2.0 + 1e-6:
                ok = False  # an infeasible or failed QP returns no usable step
                break
            converged = step < (1e-4 if cold else self.config.rti_tolerance)
            merit, alpha = float(data[-1]), 1.0
            if not cold:  # real-time iteration: a step that raises the merit is halved (at most twice)
                last = converged or it + 1 == iterations
                while True:
                    X_new, U_new = X + alpha * dX, np.clip(U + alpha * dU, -1.0, 1.0)
                    if last:  # the last iterate needs only its merit, not a new QP
                        data_new, merit_new = None, float(self.merit(x0, X_new, U_new, P))
                    else:
                        data_new = self.qp_data(x0, X_new, U_new, P)
                        merit_new = float(data_new[-1])
                    if merit_new <= merit or alpha <= RTI_MIN_STEP:
                        break
                    alpha *= 0.5
                X, U, data = X_new, U_new, data_new
                if last:
                    break
                continue
            while True:
                X_new, U_new = X + alpha * dX, np.clip(U + alpha * dU, -1.0, 1.0)
                data_new = self.qp_data(x0, X_new, U_new, P)
                if float(data_new[-1]) <= merit or alpha < 0.1:
                    break
                alpha *= 0.5
            X, U, data = X_new, U_new, data_new
            if converged:
                break
        return {"X": X, "U": U}, ok, it + 1

    # -- IPOPT reference ---------------------------------------------------------------------------------------
    def _build_ipopt(self) -> None:
        N, nx, nu = self.N, self.nx, self.nu
        X = [ca.SX.sym(f"x{k}", nx) for k in range(N + 1)]
        U = [ca.SX.sym(f"u{k}", nu) for k in range(N)]
        x_init, P = ca.SX.sym("x_init", nx), ca.SX.sym("P", self.np, N + 1)
        w, g, lbg, ubg, lbw, ubw, cost = [], [], [], [], [], [], 0
        g.append(X[0] - x_init)
        lbg += [0.0] * nx
        ubg += [0.0] * nx
        for k in range(N):
            w += [X[k], U[k]]
            lbw += ([-ca.inf] * nx if k == 0 else self.x_lb.tolist()) + [-1.0] * nu
            ubw += ([ca.inf] * nx if k == 0 else self.x_ub.tolist()) + [1.0] * nu
            g.append(X[k + 1] - self.F_sx(X[k], U[k], P[:, k]))
            lbg += [0.0] * nx
            ubg += [0.0] * nx
            g.append(ca.mtimes(ca.DM(self.D), U[k]))
            lbg += self.f_min.tolist()
            ubg += self.f_max.tolist()
            cost += ca.sumsqr(self.R_sx(X[k], U[k], P[:, k]))
        w.append(X[N])
        lbw += self.x_lb.tolist()
        ubw += self.x_ub.tolist()
        cost += ca.sumsqr(self.RT_sx(X[N], P[:, N]))
        nlp = {"x": ca.vertcat(*w), "p": ca.vertcat(x_init, ca.vec(P)), "f": cost, "g": ca.vertcat(*g)}
        self.n_w = int(nlp["x"].numel())
        self.lbw, self.ubw = np.array(lbw, dtype=float), np.array(ubw, dtype=float)
        self.lbg, self.ubg = np.array(lbg, dtype=float), np.array(ubg, dtype=float)
        cfg = self.config
        opts: dict[str, Any] = {"print_time": False, "ipopt": {
            "print_level": 0, "sb": "yes", "max_iter": cfg.max_iter, "tol": 1e-6, "warm_start_init_point": "yes",
            "mu_init": 1e-3, "warm_start_bound_push": 1e-6, "warm_start_mult_bound_push": 1e-6}}
        opts.update(cfg.solver_options)
        self.solver = ca.nlpsol("auv_mpc_ipopt", "ipopt", nlp, opts)

    def _solve_ipopt(self, x0: np.ndarray, P: np.ndarray, warm: dict | None) -> tuple[dict, bool]:
        if self.solver is None:
            self._build_ipopt()
        args = {"p": np.concatenate([x0, P.T.reshape(-1)]), "lbx": self.lbw, "ubx": self.ubw, "lbg": self.lbg,
                "ubg": self.ubg}
        if warm is not None and "w" in warm:
            args.update(x0=warm["w"], lam_x0=warm["lam_x"], lam_g0=warm["lam_g"])
        else:
            U = np.zeros((self.nu, self.N)) if warm is None else warm["U"]
            X = np.asarray(self.rollout(x0, U, P[:, : self.N])).reshape(self.nx, self.N)
            args["x0"] = self._pack(x0, X, U)
        sol = self.solver(**args)
        ok = bool(self.solver.stats().get("success", False))
        out = {k: np.asarray(sol[k]).ravel() for k in ("x", "lam_x", "lam_g")}
        stride = self.nx + self.nu
        wv = out["x"]
        U = np.stack([wv[k * stride + self.nx:(k + 1) * stride] for k in range(self.N)], axis=1)
        X = np.stack([wv[(k + 1) * stride:(k + 1) * stride + self.nx] for k in range(self.N)], axis=1)
        return {"X": X, "U": U, "w": wv, "lam_x": out["lam_x"], "lam_g": out["lam_g"]}, ok and bool(
            np.all(np.isfinite(wv)))

    def _pack(self, x0: np.ndarray, X: np.ndarray, U: np.ndarray) -> np.ndarray:
        parts = [x0]
        for k in range(self.N):
            parts += [U[:, k], X[:, k]]
        return np.concatenate(parts)

    # -- solving -------------------------------------------------------------------------------------------------
    def parameters(self, refs: np.ndarray, theta: np.ndarray, dist: np.ndarray) -> np.ndarray:
        """The (np, N + 1) stage parameters: reference rows, model parameters and disturbance estimates."""
        refs = np.asarray(refs, dtype=float).reshape(self.N + 1, self.n_ref)
        shared = np.concatenate([theta, dist])
        return np.vstack([refs.T, np.repeat(shared[:, None], self.N + 1, axis=1)])

    def solve(self, x0: np.ndarray, P: np.ndarray, warm: dict | None) -> tuple[dict, bool, float]:
        """One solve from the augmented state ``x0``; returns (solution with ``U`` (3, N) and ``X``, ok, wall s)."""
        clock = SOLVE_CLOCK
        start = clock()
        try:
            if self.config.solver == "ipopt":
                sol, ok = self._solve_ipopt(x0, P, warm)
            else:
                sol, ok, _ = self._solve_gauss_newton(x0, P, warm)
        except RuntimeError as exc:  # a solver crash is reported as a failure; the caller falls back
            log.warning("MPC solver raised: %s", exc)
            return {}, False, clock() - start
        return sol, ok, clock() - start

    def shift(self, sol: dict) -> dict:
        """The solution shifted by one stage (last control and last state repeated): the next warm start."""
        X, U = sol["X"], sol["U"]
        U_next = np.concatenate([U[:, 1:], U[:, -1:]], axis=1)
        X_next = np.concatenate([X[:, 1:], X[:, -1:]], axis=1)
        out = {"X": X_next, "U": U_next}
        if "w" in sol:  # IPOPT: the shifted primal and dual vectors
            stride, nx = self.nx + self.nu, self.nx
            w = sol["w"]
            shifted = np.concatenate([w[stride:], w[-stride:]])[: self.n_w]
            shifted[-nx:] = w[-nx:]
            lam_x = np.concatenate([sol["lam_x"][stride:], sol["lam_x"][-stride:]])[: self.n_w]
            ng_stage = nx + self.n_thr
            lg = sol["lam_g"]
            out.update(w=shifted, lam_x=lam_x, lam_g=np.concatenate([lg[:nx], lg[nx + ng_stage:], lg[-ng_stage:]]))
        return out


class HpipmOcp:
    """HPIPM's OCP QP interior point, called directly through the library CasADi's wheel ships (``libhpipm.so``).

    Or another HPIPM build, ``$AUV_ENV_HPIPM_DIR`` (:data:`HPIPM_DIR_VARIABLE`): e.g. acados', whose BLASFEO is built
    for the CPU (X64_INTEL_HASWELL: the QP 2.7x faster than with the wheel's generic C BLASFEO, same steps); both
    HPIPM APIs (:attr:`PROTOTYPES`, :attr:`PROTOTYPES_ACADOS`) are bound, checked against that build's headers, and
    a BLASFEO that needs CPU features this processor lacks is refused (one clear error, not an illegal instruction).

    Why not ``casadi.conic("hpipm")``: that interface gives every state a box constraint (±1e8 where there is none:
    15 spurious two-sided bounds per stage here), allocates HPIPM's workspace on every call and copies the sparse
    QP into blocks. Here the dimensions and workspace are created once; the stage blocks come packed (column-major,
    one vector: ``data``, laid out by ``offsets``) from the compiled QP-data function and HPIPM reads them in place;
    only the controls and the bounded states carry box constraints. Stage 0 has no state (x0 is fixed).

    Args:
        N, nx, nu, ng: Horizon, state, control and general-constraint (thrust polytope) sizes.
        bounded: Indices of the states with a bound.
        offsets: Start of each block in ``data`` (``A, B, b, Q, S, R, q, r, lbu, ubu, lg, ug, lbx, ubx``).
        size: Length of ``data``.
        D: The thrust polytope's constant matrix (``ng x nu``): ``lg <= D du <= ug``.
        solver_options: ``{"hpipm": {...}}`` with ``mode`` (``speed_abs`` default, ``speed``, ``balance``,
            ``robust``), ``block_size`` (stages per partially condensed block, :data:`DIRECT_HPIPM_BLOCK`; 1: none)
            and any of :data:`HpipmOcp.OPTIONS`.
    """

    #: HPIPM's IPM arguments settable here and their C types.
    OPTIONS: ClassVar[dict[str, Any]] = {
        "iter_max": ctypes.c_int, "mu0": ctypes.c_double, "tol_stat": ctypes.c_double, "tol_eq": ctypes.c_double,
        "tol_ineq": ctypes.c_double, "tol_comp": ctypes.c_double, "alpha_min": ctypes.c_double,
        "reg_prim": ctypes.c_double, "warm_start": ctypes.c_int, "pred_corr": ctypes.c_int,
        "cond_pred_corr": ctypes.c_int, "ric_alg": ctypes.c_int, "split_step": ctypes.c_int}
    #: The C prototypes this binding is written for, per HPIPM API (checked against the headers next to the library:
    #: another HPIPM version falls back to CasADi's interface instead of passing arguments in the wrong places).
    #: ``casadi``: the HPIPM the CasADi 3.8 wheel ships.
    PROTOTYPES: ClassVar[tuple[tuple[str, str], ...]] = (
        ("hpipm_d_ocp_qp.h", "void d_ocp_qp_set_all(double **A, double **B, double **b, double **Q, double **S, "
        "double **R, double **q, double **r, int **idxbx, double **lbx, double **ubx, int **idxbu, double **lbu, "
        "double **ubu, double **C, double **D, double **lg, double **ug, double **Zl, double **Zu, double **zl, "
        "double **zu, int **idxs, int **idxs_rev, double **ls, double **us, struct d_ocp_qp *qp);"),
        ("hpipm_d_ocp_qp_dim.h", "void d_ocp_qp_dim_set_all(int *nx, int *nu, int *nbx, int *nbu, int *ng, int *ns, "
         "struct d_ocp_qp_dim *dim);"),
        ("hpipm_d_ocp_qp_sol.h", "void d_ocp_qp_sol_get_all(struct d_ocp_qp_sol *qp_sol, double **u, double **x, "
         "double **ls, double **us, double **pi, double **lam_lb, double **lam_ub, double **lam_lg, "
         "double **lam_ug, double **lam_ls, double **lam_us);"),
        ("hpipm_d_part_cond.h", "void d_part_cond_qp_ws_create(struct d_ocp_qp_dim *ocp_dim, int *block_size, "
         "struct d_ocp_qp_dim *part_dense_dim, struct d_part_cond_qp_arg *cond_arg, struct d_part_cond_qp_ws "
         "*cond_ws, void *mem);"),
        ("hpipm_d_part_cond.h", "void d_part_cond_qp_expand_sol(struct d_ocp_qp *ocp_qp, struct d_ocp_qp_sol "
         "*part_dense_qp_sol, struct d_ocp_qp_sol *ocp_qp_sol, struct d_part_cond_qp_arg *cond_arg, "
         "struct d_part_cond_qp_ws *cond_ws);"))
    #: ``acados``: later HPIPM, as acados builds it (soft constraints counted per kind, no ``idxs_rev``; the
    #: solution's expansion also reads the condensed QP).
    PROTOTYPES_ACADOS: ClassVar[tuple[tuple[str, str], ...]] = (
        ("hpipm_d_ocp_qp.h", "void d_ocp_qp_set_all(double **A, double **B, double **b, double **Q, double **S, "
         "double **R, double **q, double **r, int **idxbx, double **lbx, double **ubx, int **idxbu, double **lbu, "
         "double **ubu, double **C, double **D, double **lg, double **ug, double **Zl, double **Zu, double **zl, "
         "double **zu, int **idxs, double **ls, double **us, struct d_ocp_qp *qp);"),
        ("hpipm_d_ocp_qp_dim.h", "void d_ocp_qp_dim_set_all(int *nx, int *nu, int *nbx, int *nbu, int *ng, "
         "int *nsbx, int *nsbu, int *nsg, struct d_ocp_qp_dim *dim);"),
        PROTOTYPES[2], PROTOTYPES[3],
        ("hpipm_d_part_cond.h", "void d_part_cond_qp_expand_sol(struct d_ocp_qp *ocp_qp, struct d_ocp_qp "
         "*part_dense_qp, struct d_ocp_qp_sol *part_dense_qp_sol, struct d_ocp_qp_sol *ocp_qp_sol, "
         "struct d_part_cond_qp_arg *cond_arg, struct d_part_cond_qp_ws *cond_ws);"))
    MODES: ClassVar[dict[str, int]] = {"speed_abs": 0, "speed": 1, "balance": 2, "robust": 3}
    _lib: Any = None
    _api: str = "casadi"
    _origin: str = ""
    _blasfeo: Any = None
    _wheel: Any = None

    @classmethod
    def api_of(cls, include: Path) -> str:
        """The HPIPM API the headers in ``include`` declare (``casadi`` or ``acados``); OSError for neither."""
        for api, prototypes in (("casadi", cls.PROTOTYPES), ("acados", cls.PROTOTYPES_ACADOS)):
            if all(prototype in (include / header).read_text() for header, prototype in prototypes):
                return api
        raise OSError(f"the HPIPM headers in {include} declare neither API this binding is written for")

    @classmethod
    def library(cls) -> Any:
        """The HPIPM library (ctypes): ``$AUV_ENV_HPIPM_DIR``'s or CasADi's ``libhpipm.so``.

        None where CasADi's is missing or lacks the functions used here (:data:`HPIPM_DIR_VARIABLE`: a folder that
        does not hold a usable HPIPM is an error, not a silent fallback).
        """
        if cls._lib is None:
            folder = os.environ.get(HPIPM_DIR_VARIABLE)
            if folder:
                cls._lib = cls._load_folder(Path(folder).expanduser())
            else:
                here = Path(ca.__file__).parent
                try:
                    cls._lib = cls._bind(here / "libhpipm.so", here / "include")
                    cls._origin = "the CasADi wheel's (generic BLASFEO)"
                except (OSError, AttributeError) as exc:
                    log.warning("MPC: HPIPM cannot be called directly (%s); using CasADi's HPIPM interface", exc)
                    cls._lib = False
        return cls._lib or None

    @classmethod
    def _load_folder(cls, folder: Path) -> Any:
        """An HPIPM build in ``folder`` (see :data:`HPIPM_DIR_VARIABLE`); ValueError naming what is wrong."""
        where = f"{HPIPM_DIR_VARIABLE}={folder}"
        include = next((d for d in (folder / "include" / "hpipm" / "include", folder / "include")
                        if (d / "hpipm_d_ocp_qp.h").is_file()), None)
        if not (folder / "lib" / "libhpipm.so").is_file() or include is None:
            raise ValueError(f"{where}: expected lib/libhpipm.so and the HPIPM headers in include/hpipm/include "
                             "or include (an acados installation's layout)")
        try:
            wheel = Path(ca.__file__).parent / "libhpipm.so"
            if wheel.is_file():  # loaded first, it owns the soname libhpipm.so: CasADi's HPIPM plugin (hpipm-casadi),
                cls._wheel = ctypes.CDLL(str(wheel))  # loaded later, binds to it, not to this one (another API)
            blasfeo_path = folder / "lib" / "libblasfeo.so"
            if blasfeo_path.is_file():  # loaded first, locally: it satisfies libhpipm's dependency by its soname
                blasfeo = ctypes.CDLL(str(blasfeo_path))
                check = getattr(blasfeo, "blasfeo_processor_cpu_features", None)
                if check is not None and not check(ctypes.byref(ctypes.c_int())):
                    needed = ctypes.create_string_buffer(256)
                    blasfeo.blasfeo_processor_library_string(needed)
                    raise ValueError(f"{where}: its BLASFEO needs CPU features this processor lacks "
                                     f"({needed.value.decode(errors='replace').strip()})")
                cls._blasfeo = blasfeo
            lib = cls._bind(folder / "lib" / "libhpipm.so", include)
        except (OSError, AttributeError) as exc:
            raise ValueError(f"{where}: cannot use that HPIPM ({exc})") from exc
        cls._origin = f"{folder} ({cls._api} API)"
        return lib

    @classmethod
    def _bind(cls, path: Path, include: Path) -> Any:
        api = cls.api_of(include)
        lib = ctypes.CDLL(str(path))
        for name in ("dim", "", "sol", "ipm_arg", "ipm_ws"):
            stem = f"d_ocp_qp_{name}_" if name else "d_ocp_qp_"
            getattr(lib, stem + "strsize").restype = ctypes.c_size_t
            getattr(lib, stem + "memsize").restype = ctypes.c_size_t
        lib.d_part_cond_qp_arg_memsize.restype = ctypes.c_size_t
        lib.d_part_cond_qp_ws_memsize.restype = ctypes.c_size_t
        for name in ("d_ocp_qp_dim_set_all", "d_ocp_qp_set_all", "d_ocp_qp_ipm_solve", "d_ocp_qp_sol_get_all",
                     "d_ocp_qp_ipm_get_status", "d_ocp_qp_ipm_arg_set_default", "d_part_cond_qp_cond",
                     "d_part_cond_qp_expand_sol", "d_part_cond_qp_compute_dim"):
            getattr(lib, name)
        cls._api = api
        return lib

    @classmethod
    def origin(cls) -> str:
        """Which HPIPM the direct route calls (for benchmark output); empty where none."""
        return cls._origin if cls.library() is not None else ""

    @classmethod
    def available(cls) -> bool:
        """Whether the direct route works here."""
        return cls.library() is not None

    def __init__(self, N: int, nx: int, nu: int, ng: int, bounded: list[int], offsets: dict[str, int], size: int,
                 D: np.ndarray, solver_options: dict[str, Any]) -> None:
        lib = self.library()
        options = dict(solver_options)
        hp = dict(options.pop("hpipm", {}))
        if options:
            raise ValueError(f"solver_options for qp_solver='hpipm' take only 'hpipm': {{...}}, got {sorted(options)}")
        mode = hp.pop("mode", "speed_abs")
        block = hp.pop("block_size", DIRECT_HPIPM_BLOCK)
        if isinstance(block, bool) or not (isinstance(block, int) and block >= 1):
            raise ValueError(f"hpipm block_size must be a positive integer, got {block!r}")
        if mode not in self.MODES:
            raise ValueError(f"hpipm mode must be one of {list(self.MODES)}, got {mode!r}")
        hp.setdefault("iter_max", 30)
        for name in ("tol_stat", "tol_eq", "tol_ineq", "tol_comp"):  # HPIPM's 1e-8: ~20 % more iterations, no
            hp.setdefault(name, DIRECT_HPIPM_TOLERANCE)  # better closed loop (the RTI's own error is larger)
        unknown = sorted(set(hp) - set(self.OPTIONS))
        if unknown:
            raise ValueError(f"unknown hpipm option(s) {unknown}; known: {sorted(self.OPTIONS)}")
        nb = len(bounded)
        stages = N + 1
        self.N, self.nx, self.nu = N, nx, nu
        self._keep: list[Any] = []  # every buffer HPIPM holds a pointer to

        def ints(values: list[int]) -> Any:
            array = (ctypes.c_int * len(values))(*values)
            self._keep.append(array)
            return array

        def struct(kind: str, *args: Any) -> Any:
            stem = f"d_ocp_qp_{kind}_" if kind else "d_ocp_qp_"
            obj = ctypes.create_string_buffer(int(getattr(lib, stem + "strsize")()))
            mem = ctypes.create_string_buffer(int(getattr(lib, stem + "memsize")(*args)) + 64)
            self._keep += [obj, mem]
            getattr(lib, stem + "create")(*args, obj, mem)
            return obj

        dims = ([0] + [nx] * N, [nu] * N + [0], [0] + [nb] * N, [nu] * N + [0], [ng] * N + [0], [0] * stages)
        self.api = type(self)._api
        if self.api == "acados":  # soft constraints counted per kind (none here)
            dims = (*dims, [0] * stages, [0] * stages)
        self._dim = struct("dim", N)
        lib.d_ocp_qp_dim_set_all(*[ints(d) for d in dims], self._dim)
        self._qp, self._sol = struct("", self._dim), struct("sol", self._dim)
        blocks_n = -(-N // block)  # partial condensing: blocks of `block` stages become one stage
        self.condensed = blocks_n < N
        ipm_dim = self._dim
        if self.condensed:
            self._block = ints([0] * (blocks_n + 1))
            lib.d_part_cond_qp_compute_block_size(N, blocks_n, self._block)
            ipm_dim = self._pdim = struct("dim", blocks_n)
            lib.d_part_cond_qp_compute_dim(self._dim, self._block, self._pdim)
            # the condensing argument and workspace structs have no strsize function: two or three words each
            self._carg, self._cws = ctypes.create_string_buffer(64), ctypes.create_string_buffer(64)
            carg_mem = ctypes.create_string_buffer(int(lib.d_part_cond_qp_arg_memsize(blocks_n)) + 64)
            lib.d_part_cond_qp_arg_create(blocks_n, self._carg, carg_mem)
            lib.d_part_cond_qp_arg_set_default(self._carg)
            cws_mem = ctypes.create_string_buffer(int(lib.d_part_cond_qp_ws_memsize(
                self._dim, self._block, self._pdim, self._carg)) + 64)
            lib.d_part_cond_qp_ws_create(self._dim, self._block, self._pdim, self._carg, self._cws, cws_mem)
            self._keep += [self._carg, self._cws, carg_mem, cws_mem]
            self._pqp, self._psol = struct("", self._pdim), struct("sol", self._pdim)
        self._arg = struct("ipm_arg", ipm_dim)
        lib.d_ocp_qp_ipm_arg_set_default(self.MODES[mode], self._arg)
        for name, value in hp.items():
            getattr(lib, f"d_ocp_qp_ipm_arg_set_{name}")(ctypes.byref(self.OPTIONS[name](value)), self._arg)
        self._ws = struct("ipm_ws", ipm_dim, self._arg)
        self.data = np.zeros(size)
        scratch = np.zeros(2 * (nx + nu + nb + ng) + 8)  # blocks of size 0 and outputs not read
        D_col = np.asfortranarray(D, dtype=float).ravel(order="F")
        C_col = np.zeros(ng * nx + 1)
        self._keep += [self.data, scratch, D_col, C_col]

        def at(array: np.ndarray, offset: int = 0) -> Any:
            return ctypes.cast(array.ctypes.data + 8 * offset, ctypes.POINTER(ctypes.c_double))

        def table(pointers: list[Any], kind: Any = ctypes.c_double) -> Any:
            array = (ctypes.POINTER(kind) * stages)(*pointers)
            self._keep.append(array)
            return array

        none = at(scratch)

        def blocks(name: str, size_k: int, first: int, last: int, shift: int = 0) -> Any:
            # stage k in [first, last] at offsets[name] + (k - shift) * size_k; the others have size 0
            return table([at(self.data, offsets[name] + (k - shift) * size_k) if first <= k <= last else none
                          for k in range(stages)])

        idx_u = np.arange(nu, dtype=np.int32)
        idx_x = np.asarray([*bounded, 0], dtype=np.int32)
        idxs_rev = -np.ones(nx + nu + ng + 1, dtype=np.int32)
        idxs = np.zeros(1, dtype=np.int32)
        self._keep += [idx_u, idx_x, idxs_rev, idxs]
        int_ptr = ctypes.POINTER(ctypes.c_int)

        def int_table(array: np.ndarray) -> Any:
            return table([array.ctypes.data_as(int_ptr)] * stages, ctypes.c_int)

        zeros = table([none] * stages)
        self._set_all = (
            blocks("A", nx * nx, 1, N - 1), blocks("B", nx * nu, 0, N - 1), blocks("b", nx, 0, N - 1),
            blocks("Q", nx * nx, 1, N), blocks("S", nu * nx, 1, N - 1), blocks("R", nu * nu, 0, N - 1),
            blocks("q", nx, 1, N), blocks("r", nu, 0, N - 1),
            int_table(idx_x), blocks("lbx", nb, 1, N, 1), blocks("ubx", nb, 1, N, 1),
            int_table(idx_u), blocks("lbu", nu, 0, N - 1), blocks("ubu", nu, 0, N - 1),
            table([at(C_col)] * stages), table([at(D_col)] * stages), blocks("lg", ng, 0, N - 1),
            blocks("ug", ng, 0, N - 1), zeros, zeros, zeros, zeros, int_table(idxs),
            *([int_table(idxs_rev)] if self.api == "casadi" else []), zeros, zeros, self._qp)
        # the solution's expansion: the later API also reads the condensed QP
        self._expand = (self._qp, self._psol, self._sol, self._carg, self._cws) if self.condensed else ()
        if self.condensed and self.api == "acados":
            self._expand = (self._qp, self._pqp, self._psol, self._sol, self._carg, self._cws)
        self._dU = np.zeros(nu * N)
        self._dX = np.zeros(nx * N)
        out = np.zeros((stages, 2 * (nx + nu + nb + ng) + 8))
        self._keep += [self._dU, self._dX, out]
        self.dU = self._dU.reshape((nu, N), order="F")
        self.dX = self._dX.reshape((nx, N), order="F")
        rows = [table([at(out[k]) for k in range(stages)]) for _ in range(7)]
        self._get_all = (self._sol, table([at(self._dU, k * nu) if k < N else none for k in range(stages)]),
                         table([at(self._dX, (k - 1) * nx) if k > 0 else none for k in range(stages)]),
                         zeros, zeros, *rows[:5], zeros, zeros)
        self._status = ctypes.c_int()
        self.lib = lib

    def solve(self) -> bool:
        """Solve the QP in :attr:`data`; the step is in :attr:`dX` (nx, N) and :attr:`dU` (nu, N). Returns success."""
        lib = self.lib
        lib.d_ocp_qp_set_all(*self._set_all)
        if self.condensed:
            lib.d_part_cond_qp_cond(self._qp, self._pqp, self._carg, self._cws)
            lib.d_ocp_qp_ipm_solve(self._pqp, self._psol, self._arg, self._ws)
            lib.d_part_cond_qp_expand_sol(*self._expand)
        else:
            lib.d_ocp_qp_ipm_solve(self._qp, self._sol, self._arg, self._ws)
        lib.d_ocp_qp_sol_get_all(*self._get_all)
        lib.d_ocp_qp_ipm_get_status(self._ws, ctypes.byref(self._status))
        return self._status.value == 0

    def iterations(self) -> int:
        """IPM iterations of the last solve."""
        value = ctypes.c_int()
        self.lib.d_ocp_qp_ipm_get_iter(self._ws, ctypes.byref(value))
        return value.value


def _task_base() -> type:
    from auv_env.tasks.base import Task

    return Task


def compiled(functions: list[ca.Function], flags: str = "-O1") -> list[ca.Function]:
    """``functions`` compiled to C with gcc into one library, cached on disk by a hash of the generated code.

    Only the stage and terminal functions are compiled (small: seconds), never the horizon. Cache folder:
    ``$AUV_ENV_CACHE`` or ``~/.cache/auv_env/casadi``. Without a working compiler the interpreted functions are
    returned (with a warning): same results, slower.
    """
    library = compiled_library(functions, flags)
    return functions if library is None else [ca.external(f.name(), str(library)) for f in functions]


def compiled_library(functions: list[ca.Function], flags: str = "-O1") -> Path | None:
    """The cached shared library of ``functions`` (see :func:`compiled`), or None without a working compiler."""
    compiler = shutil.which("gcc") or shutil.which("cc")
    if compiler is None:
        log.warning("MPC: no C compiler found; using CasADi's virtual machine")
        return None
    name = functions[0].name()
    generator = ca.CodeGenerator(f"{name}.c", {"with_header": False})
    for function in functions:
        generator.add(function)
    code = generator.dump()
    digest = hashlib.sha256((code + flags + ca.__version__).encode()).hexdigest()[:20]
    cache = Path(os.environ.get("AUV_ENV_CACHE", Path.home() / ".cache" / "auv_env" / "casadi"))
    library = cache / f"{name}_{digest}.so"
    if not library.exists():
        cache.mkdir(parents=True, exist_ok=True)
        source = cache / f"{name}_{digest}_{os.getpid()}.c"
        partial = source.with_suffix(".so.part")
        source.write_text(code)
        try:
            subprocess.run([compiler, flags, "-shared", "-fPIC", str(source), "-o", str(partial), "-lm"],
                           check=True, capture_output=True, timeout=600)
            os.replace(partial, library)  # atomic: parallel builds of the same problem do not clash
        except (subprocess.SubprocessError, OSError) as exc:
            log.warning("MPC: compiling the model failed (%s); using CasADi's virtual machine", exc)
            return None
        finally:
            source.unlink(missing_ok=True)
            partial.unlink(missing_ok=True)
    return library


class BufferCall:
    """A compiled CasADi function called through ctypes on fixed numpy buffers: no conversion of inputs or outputs.

    CasADi's Python call turns every output into a DM and numpy conversion copies it element-wise (0.4-1.3 ms for
    the ~10^4 QP-data entries at N = 20, more than computing them); here the generated C function
    (``name(arg, res, iw, w, mem)``, CasADi's codegen calling convention) writes straight into ``outputs``.
    Inputs and outputs are dense, column-major, float64 and stay allocated as long as this object.
    """

    def __init__(self, library: Path, name: str, inputs: list[np.ndarray], outputs: list[np.ndarray]) -> None:
        lib = ctypes.CDLL(str(library))
        function, work = getattr(lib, name), getattr(lib, f"{name}_work")
        sizes = [ctypes.c_longlong() for _ in range(4)]  # casadi_int: long long in CasADi's codegen
        if work(*[ctypes.byref(v) for v in sizes]):
            raise RuntimeError(f"{name}_work failed")
        n_arg, n_res, n_iw, n_w = (int(v.value) for v in sizes)
        for array in inputs + outputs:
            if array.dtype != np.float64 or not array.flags.f_contiguous:
                raise ValueError("BufferCall buffers must be float64 and column-major contiguous")
        self._arg = (ctypes.c_void_p * max(n_arg, len(inputs)))(*[a.ctypes.data for a in inputs])
        self._res = (ctypes.c_void_p * max(n_res, len(outputs)))(*[a.ctypes.data for a in outputs])
        self._iw = np.zeros(max(n_iw, 1), dtype=np.int64)
        self._w = np.zeros(max(n_w, 1))
        self._keep = (lib, inputs, outputs)
        function.argtypes = [ctypes.c_void_p] * 4 + [ctypes.c_int]
        function.restype = ctypes.c_int
        if hasattr(lib, f"{name}_incref"):
            getattr(lib, f"{name}_incref")()
        self._call = function
        self._args = (self._arg, self._res, self._iw.ctypes.data, self._w.ctypes.data, 0)

    def __call__(self) -> None:
        """Evaluate: the inputs' current values into the outputs."""
        if self._call(*self._args):
            raise RuntimeError("compiled QP-data function failed")


class RecursiveLeastSquares:
    """Online estimate of the 12 hydrodynamic coefficients from Eq. 3's equation errors (adaptive NMPC).

    Regressors: :func:`equation_error_rows`, the identification module's (:mod:`auv_env.identification`):
    given mass, I_z, W and B, Eq. 3 is linear in the 12 coefficients. Between two control samples the acceleration
    is the velocity difference over the step and every velocity term its trapezoidal mean over the step (second
    order); the input is the delivered mean thrust of the step. Each equation is divided by its nominal inertia, so
    the four rows have comparable noise.

    Update: exponentially weighted RLS with forgetting ``lam`` (``P <- (P - K Phi P) / lam``), only when the step is
    exciting: the regressor rows' norm must exceed ``min_excitation`` (a step at rest carries no information, and
    forgetting without information winds the covariance up); the covariance trace is capped at its initial value.
    Bounds: every coefficient keeps its physical sign (added-mass derivatives and damping <= 0, effective inertias >
    10 % of the rigid-body value) and stays within a factor ``bound`` of the prior.

    Excitation check (per coefficient): a coefficient's estimate replaces the prior only once the information about
    it determines it: its relative standard error ``sigma sqrt(P_ii)`` is below ``max_relative_spread`` (P in units of
    the prior's magnitude, ``sigma`` the running RMS of the a-posteriori equation errors; a motion that never
    excites, e.g., sway keeps the prior sway coefficients). :attr:`excited` says all 12 are determined (the smallest
    eigenvalue of the normalised information gathered so far above ``min_information``).
    """

    def __init__(self, prior: Any, lam: float = 0.995, bound: float = 3.0, min_excitation: float = 1e-3,
                 min_information: float = 1e-2, max_relative_spread: float = 0.1) -> None:
        self.prior = prior
        self.max_relative_spread = max_relative_spread
        self.noise: float | None = None  # running mean square of the a-posteriori equation errors
        self.lam, self.bound = lam, bound
        self.min_excitation, self.min_information = min_excitation, min_information
        self.beta = np.array([float(getattr(prior, n)) for n in HYDRO_NAMES])
        self.scale = np.maximum(np.abs(self.beta), 1e-2)  # estimate in units of the prior's magnitude
        self.P = np.eye(len(HYDRO_NAMES)) * 10.0
        self.trace0 = float(np.trace(self.P))
        self.information = np.zeros((len(HYDRO_NAMES),) * 2)
        self.updates = 0
        self.row_scale = 1.0 / np.array(model_parameters(prior)[:4], dtype=float)

    @property
    def excited(self) -> bool:
        """Whether the gathered information determines all 12 coefficients (see the class docstring)."""
        return bool(np.linalg.eigvalsh(self.information).min() > self.min_information)

    def update(self, prev: np.ndarray, now: np.ndarray, tau: np.ndarray, dt: float) -> bool:
        """One step from state ``prev`` to ``now`` under the mean wrench ``tau``; returns whether it updated."""
        A, y = equation_error_rows(prev, now, tau, dt, self.prior)
        A = A * self.scale[None, :] * self.row_scale[:, None]
        y = y * self.row_scale
        if np.linalg.norm(A) < self.min_excitation or not (np.all(np.isfinite(A)) and np.all(np.isfinite(y))):
            return False
        z = self.beta / self.scale
        S = self.lam * np.eye(len(y)) + A @ self.P @ A.T
        K = np.linalg.solve(S, A @ self.P).T
        z = z + K @ (y - A @ z)
        self.P = (self.P - K @ A @ self.P) / self.lam
        self.P = 0.5 * (self.P + self.P.T)
        trace = float(np.trace(self.P))
        if trace > self.trace0:
            self.P *= self.trace0 / trace
        self.information = self.lam * self.information + A.T @ A
        residual = float(np.mean((y - A @ z) ** 2))
        self.noise = residual if self.noise is None else 0.99 * self.noise + 0.01 * residual
        self.beta = self._bounded(z * self.scale)
        self.updates += 1
        return True

    def _bounded(self, beta: np.ndarray) -> np.ndarray:
        prior = np.array([float(getattr(self.prior, n)) for n in HYDRO_NAMES])
        lo = np.where(prior < 0, prior * self.bound, -self.bound * self.scale)
        hi = np.where(prior < 0, prior / self.bound, 0.0)
        beta = np.clip(beta, lo, hi)
        # effective inertias stay above 10 % of the rigid-body value (m - X_udot > 0.1 m, ...)
        m, iz = float(self.prior.mass), float(self.prior.I_z)
        caps = np.array([0.9 * m, 0.9 * m, 0.9 * m, 0.9 * iz])
        beta[:4] = np.minimum(beta[:4], caps)
        return beta

    @property
    def determined(self) -> np.ndarray:
        """Which coefficients the data determine (the per-coefficient excitation check)."""
        if self.noise is None:
            return np.zeros(len(HYDRO_NAMES), dtype=bool)
        return np.sqrt(self.noise * np.maximum(np.diag(self.P), 0.0)) < self.max_relative_spread

    def coefficients(self) -> Any:
        """The current estimate as a coefficient set: determined coefficients estimated, the others the prior's."""
        use = self.determined
        if not use.any():
            return self.prior
        return self.prior.with_values(**{n: float(b) for n, b, ok in zip(HYDRO_NAMES, self.beta, use) if ok})

    def theta(self) -> np.ndarray:
        """The current estimate as the MPC's model parameters."""
        return theta_of(self.coefficients())


def equation_error_rows(prev: np.ndarray, now: np.ndarray, tau: np.ndarray, dt: float,
                        vehicle: Any, sway_disturbance: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 3's equation-error regressors over one step: ``A beta = y`` with ``beta`` the :data:`HYDRO_NAMES`.

    The rows (surge, sway, heave, yaw) are :func:`auv_env.identification.equation_error_regressors`, discretised
    over the step by the trapezoid: the acceleration is ``(now - prev) / dt`` and every velocity term the mean of
    its values at both ends (the mean of the rows at both ends). ``tau`` is the mean wrench ``[tau_X, tau_Z,
    tau_N]`` over the step.
    """
    ends = np.stack([prev[4:8], now[4:8]])
    A, y = equation_error_regressors(ends, (ends[1] - ends[0]) / dt, tau, vehicle, sway_disturbance)
    return A.mean(axis=0), y.mean(axis=0)


class MPCController(Controller):
    """NMPC as an SB3-style policy (see the module docstring). One solve per sub-environment and step.

    Args:
        env: The env it drives (single, this package's vector env, or an SB3 DummyVecEnv of them).
        config: An :class:`MPCConfig`; keyword arguments override its fields (``MPCController(env, solver="ipopt")``,
            ``MPCController(env, oracle=True)``).
    """

    def __init__(self, env: Any, config: MPCConfig | None = None, **overrides: Any) -> None:
        config = replace(config or MPCConfig(), **overrides)
        self.config = config
        self.oracle = config.oracle
        self.stats: dict[str, Any] = {"solves": 0, "failures": 0, "late": 0, "fallback_plan": 0,
                                      "fallback_safe": 0, "solve_times": [], "parameter_updates": 0}
        self._memory: dict[int, dict[str, Any]] = {}
        self.nmpc: NMPC | None = None
        super().__init__(env, oracle=config.oracle, filter_settings=config.filter_settings)
        self.model = coefficient_sets.resolve(config.coefficients) if config.coefficients is not None else \
            self.nominal
        self.nmpc = NMPC(self.simulation, config)
        self.theta = theta_of(self.model)
        #: 1 on the axes the offset-free estimate covers, 0 elsewhere (their estimates stay zero)
        self._estimated = np.array([float(a in config.disturbance_axes) for a in DISTURBANCE_AXES])
        for i in range(self.num_envs):
            self.reset_memory(i)

    @property
    def build_time(self) -> float:
        """Seconds the problem took to build (generate, compile or load from the cache)."""
        return self.nmpc.build_time

    def reset_memory(self, index: int) -> None:
        """Drop warm start, plan, progress, disturbance and coefficient estimates of sub-environment ``index``."""
        if self.nmpc is None:
            return  # the base class calls this before the problem exists; __init__ calls it again
        theta = None if self.config.oracle else self.theta  # the oracle reads the plant's set at its first step
        rls = None
        if self.config.adaptive:
            rls = RecursiveLeastSquares(self.model, lam=self.config.forgetting)
        self._memory[index] = {"warm": None, "plan": None, "plan_index": 0, "dist": np.zeros(len(DISTURBANCE_AXES)),
                               "u_prev": np.zeros(3), "x_prev": None, "progress": None, "theta": theta, "rls": rls,
                               "tau_prev": None}

    def solve_time_summary(self) -> dict[str, float]:
        """Median, p90 and max solve time (s) so far."""
        times = np.asarray(self.stats["solve_times"])
        if times.size == 0:
            return {"median": math.nan, "p90": math.nan, "max": math.nan}
        return {"median": float(np.median(times)), "p90": float(np.quantile(times, 0.9)), "max": float(times.max())}

    def set_coefficients(self, index: int, coeffs: Any) -> None:
        """Replace sub-environment ``index``'s model coefficients (a parameter update: no recompilation)."""
        self._memory[index]["theta"] = theta_of(coefficient_sets.resolve(coeffs))
        self.stats["parameter_updates"] += 1

    # -- references ----------------------------------------------------------------------------------------
    def stage_references(self, index: int, view: PlantView, state: np.ndarray) -> np.ndarray:
        """The task's control reference at each of the N + 1 prediction stages, shape (N + 1, n_ref)."""
        mem, task, ref = self._memory[index], self.simulation.task, view.reference()
        if mem["progress"] is None:
            mem["progress"] = dict(task.init_progress(ref, state))
        rows = task.control_reference(FLOAT_OPS, ref, mem["progress"], state.tolist(), view.time(), self.nmpc.N,
                                      self.nmpc.dt, self.nmpc.weights)
        return np.asarray(rows, dtype=float)

    # -- control ------------------------------------------------------------------------------------------
    def augmented_state(self, index: int, view: PlantView, state: np.ndarray) -> np.ndarray:
        """The OCP state: navigation state, thrust per thruster (with lag) and the previous control."""
        parts = [state]
        if self.nmpc.lag:
            parts.append(np.asarray(view.thruster_forces(), dtype=float))
        parts.append(self._memory[index]["u_prev"])
        return np.concatenate(parts)

    def _pending_controls(self, view: PlantView) -> np.ndarray:
        """Already-sent actions not yet applied (known delay), as the model's normalised wrenches (k, 3)."""
        pending = getattr(view, "pending_actions", None)
        if pending is None:
            return np.zeros((0, 3))
        actions = np.asarray(pending(), dtype=float).reshape(-1, self.simulation.action_dim)
        if self.simulation.action_mode == "wrench":
            return actions
        env_model = self.simulation.thruster_model
        tau = [env_model.wrench(FLOAT_OPS, env_model.commanded_forces(FLOAT_OPS, a.tolist())[0]) for a in actions]
        return np.asarray(tau, dtype=float).reshape(-1, 3) / self.simulation.layout.wrench_limits[0][None, :]

    def _adapt(self, mem: dict, state: np.ndarray) -> None:
        rls: RecursiveLeastSquares = mem["rls"]
        if mem["x_prev"] is None or mem["tau_prev"] is None:
            return
        if rls.update(mem["x_prev"][:8], state, mem["tau_prev"], self.nmpc.dt):
            theta = rls.theta()
            if not np.array_equal(theta, mem["theta"]):
                mem["theta"] = theta
                self.stats["parameter_updates"] += 1

    def _mean_wrench(self, x_aug: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The mean delivered wrench over a step from ``x_aug`` under control ``u`` (for the estimator)."""
        tm = self.nmpc.thrusters
        commanded, _ = tm.commanded_forces(FLOAT_OPS, u.tolist())
        forces = x_aug[8: 8 + self.nmpc.n_thr].tolist() if self.nmpc.lag else commanded
        return np.asarray(tm.wrench(FLOAT_OPS, tm.respond(FLOAT_OPS, forces, commanded)[0]), dtype=float)

    def _fallback_level(self) -> int:
        """The log level of a fallback: WARNING for the first (since ``stats`` were reset), DEBUG after it.

        Every fallback is counted in ``stats``; a hard scenario can fail thousands of solves, and a line each
        drowned the output.
        """
        first = self.stats["fallback_plan"] + self.stats["fallback_safe"] == 1
        if first:
            log.warning("MPC: a solve failed or was late; falling back (counted in controller.stats; later "
                        "fallbacks are logged at DEBUG)")
        return logging.WARNING if first else logging.DEBUG

    def wrench(self, index: int, view: PlantView) -> np.ndarray:
        """Solve the OCP from the current state; return the first planned wrench (or a fallback)."""
        nmpc, mem = self.nmpc, self._memory[index]
        if mem["theta"] is None:  # oracle: this episode's plant, as parameters (no recompilation)
            mem["theta"] = theta_of(view.coefficients())
            self.stats["parameter_updates"] += 1
        state = np.asarray(view.state(), dtype=float)
        if mem["rls"] is not None:
            self._adapt(mem, state)
        x_aug = self.augmented_state(index, view, state)
        if self.config.offset_free and mem["x_prev"] is not None:
            p = nmpc.parameters(np.zeros((nmpc.N + 1, nmpc.n_ref)), mem["theta"], mem["dist"])[:, 0]
            predicted = np.asarray(nmpc.F(mem["x_prev"], mem["u_prev"], p)).ravel()
            innovation = state[4:8] - predicted[4:8]  # u, v, w, r: one per axis of DISTURBANCE_AXES
            m = model_parameters(ModelParameters(*mem["theta"]))
            gain, dt = self.config.estimator_gain, nmpc.dt
            step = gain * np.array([m.m11, m.m22, m.m33, m.m44]) * innovation / dt * self._estimated
            mem["dist"] = np.clip(mem["dist"] + step, -20.0, 20.0)
        refs = self.stage_references(index, view, state)
        P = nmpc.parameters(refs, mem["theta"], mem["dist"])
        x0 = x_aug
        pending = self._pending_controls(view) if self.config.delay_compensation else np.zeros((0, 3))
        for a in pending:  # known delay: predict through what is already on its way
            x0 = np.asarray(nmpc.F(x0, a, P[:, 0])).ravel()
        sol, ok, elapsed = nmpc.solve(x0, P, mem["warm"])
        self.stats["solves"] += 1
        self.stats["solve_times"].append(elapsed)
        late = self.config.max_solve_time is not None and elapsed > self.config.max_solve_time
        if ok and not late:
            plan = sol["U"].T
            mem["plan"], mem["plan_index"] = plan, 0
            mem["warm"] = nmpc.shift(sol)
            u = plan[0]
        else:
            self.stats["failures" if not ok else "late"] += 1
            # keep a warm start: the failed iterate when it is finite, else none (a fresh rollout next time)
            finite = "U" in sol and np.all(np.isfinite(sol["U"])) and np.all(np.isfinite(sol["X"]))
            mem["warm"] = nmpc.shift(sol) if finite else None
            if mem["plan"] is not None and mem["plan_index"] + 1 < len(mem["plan"]):
                mem["plan_index"] += 1
                u = mem["plan"][mem["plan_index"]]
                self.stats["fallback_plan"] += 1
                log.log(self._fallback_level(), "MPC solve %s (%.1f ms): using the shifted previous plan",
                        "failed" if not ok else "late", elapsed * 1e3)
            else:
                c = ModelParameters(*mem["theta"])
                u = np.array([0.0, -c.net_weight / float(self.simulation.layout.wrench_limits[0][1]), 0.0])
                self.stats["fallback_safe"] += 1
                log.log(self._fallback_level(), "MPC solve %s and no plan left: safe action",
                        "failed" if not ok else "late")
        u = np.clip(u, -1.0, 1.0)
        mem["tau_prev"] = self._mean_wrench(x_aug, u) if mem["rls"] is not None else None
        mem["u_prev"] = u
        mem["x_prev"] = x_aug
        pos, neg = self.simulation.layout.wrench_limits
        return np.where(u >= 0, u * pos, u * neg)  # the thruster model's scaling: the env gets the action u back
