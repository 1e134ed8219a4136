"""The navigation filter of model-based controllers: an extended Kalman filter on the shared model.

State (15): the vehicle ``[x, y, z, psi, u, v, w, r]``, unknown generalised loads ``[d_X, d_Y, d_Z, d_N]``
(N, N, N, N m: surge/heave/yaw loads add to the commanded wrench, ``d_Y`` is the model's sway disturbance
slot), the heading bias ``b_psi`` (rad), the gyro bias ``b_r`` (rad/s) and the DVL scale-factor error ``s``.

Prediction: the environments' integrator (:func:`auv_env.physics.dynamics.integrate`, RK4 with sub-steps from
the stiffness; no second copy of Eq. 3) with the controller's *nominal* coefficients, the wrench the thrusters
deliver for the action the controller sent (it knows what it commanded and the thruster model) plus the
estimated loads; its Jacobian is CasADi's exact derivative of :func:`auv_env.physics.dynamics.rk4_step` with
the sub-step count the integrator picks at the estimate. Loads ``d_X, d_Z, d_N`` are random walks, ``d_Y`` an
OU process (the default matches the env's default sway disturbance, std 2 N, 5 s), biases and scale are
constants; white process noise on the velocities stands for the model error (plant coefficients, current).

Update: every valid measurement of :mod:`auv_env.sensing.navigation` - DVL ``(1 + s) [u, v, w]``, depth
``z``, heading ``psi + b_psi`` (innovation wrapped), gyro ``r + b_r``, USBL ``[x, y]`` - with the noise of the
navigation data sheet (which a controller may know: it is the sensors' specification), in one Joseph-form
update. Invalid readings (``dvl_valid`` / ``fix_valid`` = 0) are skipped.

The filter only ever reads measurements, the actions it was told about and its own settings.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from auv_env.ops import FLOAT_OPS, wrap_angle
from auv_env.physics import dynamics
from auv_env.sensing.navigation import Navigation

STATE_NAMES: tuple[str, ...] = ("x", "y", "z", "psi", "u", "v", "w", "r", "d_X", "d_Y", "d_Z", "d_N",
                                "heading_bias", "gyro_bias", "dvl_scale_error")
DIM = len(STATE_NAMES)
_LOADS = slice(8, 12)
_BPSI, _BR, _SCALE = 12, 13, 14
_MIN_STD = 1e-4  # floor of measurement noise: a perfect sensor still gets a well-conditioned update


@dataclass(frozen=True)
class FilterSettings:
    """Process-noise assumptions of the navigation filter (the controller designer's choice, not the plant's).

    Args:
        velocity_noise: Spectral densities of white accelerations on ``u, v, w, r`` ((m/s)^2/s, (rad/s)^2/s):
            the model error left after the load states (coefficient mismatch, current variations).
        position_noise: Spectral density on ``x, y, z`` (m^2/s) and ``psi`` (rad^2/s): integration error.
        load_walk: Random-walk densities of ``d_X, d_Z, d_N`` (N^2/s, N^2/s, (N m)^2/s).
        load_std: Prior standard deviations of ``d_X, d_Z, d_N`` at a reset (N, N, N m).
        sway_std: Stationary std of the sway disturbance ``d_Y`` (N); its prior too.
        sway_time: Correlation time of ``d_Y`` (s).
    """

    velocity_noise: tuple[float, float, float, float] = (2e-3, 2e-3, 1e-3, 2e-3)
    position_noise: tuple[float, float] = (1e-4, 1e-6)
    load_walk: tuple[float, float, float] = (0.5, 0.5, 0.02)
    load_std: tuple[float, float, float] = (3.0, 3.0, 0.5)
    sway_std: float = 2.0
    sway_time: float = 5.0

    def __post_init__(self) -> None:
        for key, size in (("velocity_noise", 4), ("position_noise", 2), ("load_walk", 3), ("load_std", 3)):
            values = getattr(self, key)
            if isinstance(values, (str, bytes)) or not isinstance(values, Sequence) or len(values) != size:
                raise ValueError(f"filter settings: {key} must be {size} numbers, got {values!r}")
            if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v >= 0
                       for v in values):
                raise ValueError(f"filter settings: {key} must be non-negative finite numbers, got {values!r}")
            object.__setattr__(self, key, tuple(float(v) for v in values))  # a YAML list is accepted
        for key in ("sway_std", "sway_time"):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"filter settings: {key} must be a positive number, got {value!r}")

    @classmethod
    def resolve(cls, spec: Any) -> FilterSettings:
        """Settings from None (the defaults), an instance, or a mapping of field names (e.g. a study's options).

        Raises:
            ValueError: an unknown key (the message lists the known ones) or a bad value (naming the field).
        """
        if spec is None:
            return cls()
        if isinstance(spec, cls):
            return spec
        if not isinstance(spec, Mapping):
            raise ValueError(f"filter settings: expected a mapping of {[f.name for f in fields(cls)]}, got {spec!r}")
        known = [f.name for f in fields(cls)]
        unknown = [k for k in spec if k not in known]
        if unknown:
            raise ValueError(f"filter settings: unknown key {unknown[0]!r}; known: {known}")
        return cls(**spec)


_SUBSTEPS: dict[tuple, Any] = {}


def _substep_function(coefficients: Any) -> Any:
    """CasADi ``(X, tau, h) -> (X after one RK4 sub-step of h s, its Jacobian dX'/dX)``, built once per model.

    The loads are held over the sub-step (the sway load's decay is applied once per control step), so the Jacobian
    of ``n`` sub-steps is the product of ``n`` of these - the chain rule, exact - built in milliseconds for every
    sub-step count the stiffness asks for (the symbolic Jacobian of n expanded sub-steps took ~0.1 s per count).
    """
    key = tuple(float(v) for v in dynamics.model_parameters(coefficients))
    if key not in _SUBSTEPS:
        import casadi

        X = casadi.SX.sym("X", DIM)
        tau = casadi.SX.sym("tau", 3)
        h = casadi.SX.sym("h")
        loads = X[8], X[9], X[10], X[11]
        wrench = casadi.vertcat(tau[0] + loads[0], tau[1] + loads[2], tau[2] + loads[3])
        vehicle = dynamics.rk4_step(X[:8], wrench, coefficients, h, sway_disturbance=loads[1])
        nxt = casadi.vertcat(vehicle, X[8:])
        _SUBSTEPS[key] = casadi.Function("ekf_substep", [X, tau, h], [nxt, casadi.jacobian(nxt, X)])
    return _SUBSTEPS[key]


_CHAINS: dict[tuple, Any] = {}


def _step_jacobian(coefficients: Any, substeps: int) -> Any:
    """CasADi ``(X, tau, h) -> dX/dX0`` over ``substeps`` sub-steps of h: the product of the sub-step Jacobians.

    A graph of ``substeps`` calls of :func:`_substep_function` (milliseconds to build, one call to evaluate).
    """
    key = (tuple(float(v) for v in dynamics.model_parameters(coefficients)), substeps)
    if key not in _CHAINS:
        import casadi

        substep = _substep_function(coefficients)
        X, tau, h = casadi.MX.sym("X", DIM), casadi.MX.sym("tau", 3), casadi.MX.sym("h")
        xk, F = substep(X, tau, h)
        for _ in range(substeps - 1):
            xk, J = substep(xk, tau, h)
            F = casadi.mtimes(J, F)
        _CHAINS[key] = casadi.Function("ekf_jacobian", [X, tau, h], [F])
    return _CHAINS[key]


class NavigationFilter:
    """EKF over :data:`STATE_NAMES` for one vehicle (numpy; one instance per sub-environment).

    Args:
        navigation: The sensors' data sheet (noise levels and bias priors).
        coefficients: The controller's model (its nominal set), a :class:`coefficients.CoefficientSet`.
        dt: Prediction step (the env's control period, s).
        substeps: Minimum RK4 sub-steps of the prediction (more where the state is stiff, as in the env).
        settings: Process-noise assumptions.
    """

    def __init__(self, navigation: Navigation, coefficients: Any, dt: float, substeps: int = 1,
                 settings: FilterSettings | None = None) -> None:
        self.navigation = navigation
        self.coefficients = coefficients
        self.dt = float(dt)
        self.settings = s = settings or FilterSettings()
        self._sway_decay = a = math.exp(-self.dt / s.sway_time)
        self._params = dynamics.model_parameters(coefficients)
        self.min_substeps = int(substeps)
        q = np.zeros(DIM)
        q[0:3] = s.position_noise[0] * self.dt
        q[3] = s.position_noise[1] * self.dt
        q[4:8] = np.asarray(s.velocity_noise) * self.dt
        q[[8, 10, 11]] = np.asarray(s.load_walk) * self.dt
        q[9] = s.sway_std ** 2 * (1.0 - a * a)
        q[12:] = 1e-12  # constants, kept positive definite
        self.Q = np.diag(q)
        self._prepare_measurement_models()
        self.x = np.zeros(DIM)
        self.P = np.eye(DIM)

    # -- episode ----------------------------------------------------------------------------------------
    def reset(self, measurements: Mapping[str, Any], estimate: Any = None) -> None:
        """Initialise from the first readings of an episode (and the launch fix), with the data sheet's errors.

        Args:
            measurements: The measurement dict at the reset (every sensor read once, the launch fix valid).
            estimate: Optional onboard estimate to take missing readings from (e.g. no launch fix).
        """
        nav, st = self.navigation, self.settings
        m = {k: float(v) for k, v in measurements.items()}
        est = None if estimate is None else np.asarray(estimate, dtype=float)
        x = np.zeros(DIM)
        P = np.zeros((DIM, DIM))
        if m.get("fix_valid", 0.0) > 0.5:
            x[0], x[1] = m["fix_x"], m["fix_y"]
        elif est is not None:
            x[0], x[1] = est[0], est[1]
        P[0, 0] = P[1, 1] = max(nav.position_init_std, nav.usbl_std, _MIN_STD) ** 2
        x[2], P[2, 2] = m["depth"], max(nav.depth_std, _MIN_STD) ** 2
        # heading = psi + b + n: psi0 = heading, error -(b + n), correlated with the bias state
        x[3] = m["heading"]
        P[3, 3] = max(nav.heading_std, _MIN_STD) ** 2 + nav.heading_bias ** 2
        P[3, _BPSI] = P[_BPSI, 3] = -nav.heading_bias ** 2
        P[_BPSI, _BPSI] = max(nav.heading_bias, _MIN_STD) ** 2
        dvl = np.array([m["dvl_u"], m["dvl_v"], m["dvl_w"]])
        if m.get("dvl_valid", 1.0) < 0.5:
            dvl = est[4:7] if est is not None else np.zeros(3)
            var = np.full(3, 0.25)  # no reading: a loose prior (m/s)^2
        else:
            var = np.full(3, max(nav.dvl_std, _MIN_STD) ** 2)
        # dvl = (1 + s) nu + n: nu0 = dvl, error -(s dvl + n)
        x[4:7] = dvl
        P[4:7, 4:7] = np.diag(var) + np.outer(dvl, dvl) * nav.dvl_scale ** 2
        P[4:7, _SCALE] = P[_SCALE, 4:7] = -dvl * nav.dvl_scale ** 2
        P[_SCALE, _SCALE] = max(nav.dvl_scale, _MIN_STD) ** 2
        x[7] = m["yaw_rate"]
        P[7, 7] = max(nav.gyro_std, _MIN_STD) ** 2 + nav.gyro_bias ** 2
        P[7, _BR] = P[_BR, 7] = -nav.gyro_bias ** 2
        P[_BR, _BR] = max(nav.gyro_bias, _MIN_STD) ** 2
        # loads start at zero: the model already holds the nominal net weight, d_Z is the unknown part
        P[8, 8], P[10, 10], P[11, 11] = (v * v for v in st.load_std)
        P[9, 9] = st.sway_std ** 2
        self.x, self.P = x, P

    # -- steps ------------------------------------------------------------------------------------------
    def predict(self, tau: Any) -> None:
        """Propagate one step under the delivered wrench ``tau = [tau_X, tau_Z, tau_N]`` (N, N, N m).

        The mean goes through the environments' integrator (:func:`auv_env.physics.dynamics.integrate`: RK4 with
        sub-steps from the stiffness); the Jacobian is CasADi's exact derivative of RK4 with the sub-step count
        that integrator picks at the current estimate (a product of one-sub-step Jacobians: the chain rule).
        """
        x = self.x
        t = [float(v) for v in tau]
        loads = x[_LOADS]
        wrench = (t[0] + loads[0], t[1] + loads[2], t[2] + loads[3])
        vehicle = dynamics.integrate(x[:8], wrench, self.coefficients, self.dt, sway_disturbance=loads[1],
                                     min_substeps=self.min_substeps)
        F = self.transition_jacobian(x, t)
        nxt = x.copy()
        nxt[:8] = vehicle
        nxt[9] = self._sway_decay * loads[1]
        self.x = nxt
        self.P = F @ self.P @ F.T + self.Q

    def transition_jacobian(self, x: np.ndarray, tau: Sequence[float]) -> np.ndarray:
        """``dX_next/dX`` of one step from ``x`` under ``tau``, with the sub-step count the integrator picks there."""
        n = dynamics.substeps_for(float(dynamics.stiffness_bound(FLOAT_OPS, x[:8].tolist(), self._params, None)),
                                  self.dt, self.min_substeps)
        F = np.array(_step_jacobian(self.coefficients, n)(x, tau, self.dt / n))
        F[9] *= self._sway_decay  # the sway load decays once per step
        return F

    def update(self, measurements: Mapping[str, Any]) -> None:
        """Fuse the valid readings of one step (see the module docstring)."""
        x, m = self.x, measurements
        dvl = float(m["dvl_valid"]) > 0.5
        fix = float(m["fix_valid"]) > 0.5
        rows = self._rows[(dvl, fix)]
        H = self._H[(dvl, fix)].copy()
        R = self._R[(dvl, fix)]
        y = np.empty(len(rows))
        # always present: depth, heading (+ bias, wrapped innovation), gyro (+ bias)
        y[0] = float(m["depth"]) - x[2]
        y[1] = float(wrap_angle(float(m["heading"]) - (x[3] + x[_BPSI])))
        y[2] = float(m["yaw_rate"]) - (x[7] + x[_BR])
        j = 3
        if dvl:  # (1 + s) [u, v, w]
            k = 1.0 + x[_SCALE]
            for i, key in zip((4, 5, 6), ("dvl_u", "dvl_v", "dvl_w")):
                H[j, i], H[j, _SCALE] = k, x[i]
                y[j] = float(m[key]) - k * x[i]
                j += 1
        if fix:
            y[j] = float(m["fix_x"]) - x[0]
            y[j + 1] = float(m["fix_y"]) - x[1]
        PHt = self.P @ H.T
        S = H @ PHt + R
        K = np.linalg.solve(S, PHt.T).T
        self.x = x + K @ y
        A = self._eye - K @ H
        P = A @ self.P @ A.T + (K * np.diag(R)) @ K.T  # Joseph form: stays symmetric positive definite
        self.P = 0.5 * (P + P.T)

    def _prepare_measurement_models(self) -> None:
        """Constant parts of H and R for each pattern of valid readings (DVL lock, fix)."""
        nav = self.navigation
        floor = _MIN_STD ** 2
        base = [(2, {2: 1.0}, nav.depth_std), (3, {3: 1.0, _BPSI: 1.0}, nav.heading_std),
                (7, {7: 1.0, _BR: 1.0}, nav.gyro_std)]
        dvl = [(i, {i: 1.0}, nav.dvl_std) for i in (4, 5, 6)]  # gains set per update
        fix = [(0, {0: 1.0}, nav.usbl_std), (1, {1: 1.0}, nav.usbl_std)]
        self._rows, self._H, self._R = {}, {}, {}
        for has_dvl in (False, True):
            for has_fix in (False, True):
                rows = base + (dvl if has_dvl else []) + (fix if has_fix else [])
                H = np.zeros((len(rows), DIM))
                for r, (_, entries, _) in enumerate(rows):
                    for c, v in entries.items():
                        H[r, c] = v
                key = (has_dvl, has_fix)
                self._rows[key] = rows
                self._H[key] = H
                self._R[key] = np.diag([max(std * std, floor) for _, _, std in rows])
        self._eye = np.eye(DIM)

    # -- outputs ----------------------------------------------------------------------------------------
    @property
    def estimate(self) -> np.ndarray:
        """Vehicle state estimate ``[x, y, z, psi, u, v, w, r]`` (a copy)."""
        return self.x[:8].copy()

    @property
    def covariance(self) -> np.ndarray:
        """Covariance of the vehicle state estimate, (8, 8) (a copy)."""
        return self.P[:8, :8].copy()

    @property
    def loads(self) -> np.ndarray:
        """Estimated loads ``[d_X, d_Y, d_Z, d_N]`` (N, N, N, N m)."""
        return self.x[_LOADS].copy()

    def nees(self, true_state: Any) -> float:
        """Normalised estimation error squared of the vehicle state (chi-square with 8 dof if consistent)."""
        err = np.asarray(true_state, dtype=float) - self.x[:8]
        err[3] = float(wrap_angle(err[3]))
        return float(err @ np.linalg.solve(self.P[:8, :8], err))
