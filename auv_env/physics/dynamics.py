"""The 4-DOF model of Hong et al. (2022), Eq. 3, written once for every backend.

Frames and layout
-----------------
* Earth-fixed NED frame (x north, y east, z down) and body frame (x forward, y starboard, z down),
  origin at the centre of mass, centre of buoyancy coincident (Section 2.2). Roll and pitch are zero.
* State ``[x, y, z, psi, u, v, w, r]`` in (m, m, m, rad, m/s, m/s, m/s, rad/s): NED position, heading,
  body-frame velocity over ground, yaw rate. See :data:`STATE_NAMES`.
* Generalised force ``tau = [tau_X, tau_Z, tau_N]`` in (N, N, N m): surge force, heave force, yaw
  moment. Sway is unactuated.

Equations (Eq. 3, with the paper's misprints corrected: m22 = m - Y_vdot, m33 = m - Z_wdot,
m44 = I_z - N_rdot), in terms of the velocity relative to the water ``nu_r = nu - nu_c``::

    x' = u cos psi - v sin psi            (= u_r cos psi - v_r sin psi + V_N)
    y' = u sin psi + v cos psi            (= u_r sin psi + v_r cos psi + V_E)
    z' = w,  psi' = r
    m11 u_r' =  m22 v_r r + X_u u_r + X_uu |u_r| u_r + tau_X
    m22 v_r' = -m11 u_r r + Y_v v_r + Y_vv |v_r| v_r + d_Y
    m33 w_r' = (W - B) + Z_w w_r + Z_ww |w_r| w_r + tau_Z
    m44 r'   = (m11 - m22) u_r v_r + N_r r + N_rr |r| r + tau_N

``d_Y`` (``sway_disturbance``, N) is the paper's sway-direction model uncertainty. The optional ocean
current ``V = (V_N, V_E, V_D)`` is constant and irrotational in NED; in the body frame
``nu_c = (V_N cos psi + V_E sin psi, -V_N sin psi + V_E cos psi, V_D)``, which turns with the vehicle:
``u_c' = r v_c``, ``v_c' = -r u_c``. Hence ``u' = u_r' + r v_c`` and ``v' = v_r' - r u_c`` (Fossen
2011, Sec. 10.3; for a constant irrotational current the rigid-body Coriolis terms depend on ``nu_r``
only). With ``current=None`` the equations are exactly Eq. 3.

Backends
--------
One function body (:func:`_equations_of_motion`) is evaluated on components; the
dispatcher picks the elementary operations from the input types:

* ``tuple``/``list`` of floats, or a 1-D ``numpy`` array of shape (8,): plain ``math`` on Python
  floats (no per-call numpy overhead); returns the same container kind;
* 2-D ``numpy`` array of shape (N, 8): vectorised over N; ``tau`` may be (N, 3) or (3,), the
  disturbance a scalar or (N,), the current (3,) or (N, 3), and coefficients scalars or
  :class:`coefficients.CoefficientBatch` arrays of shape (N,);
* CasADi ``SX``/``MX``/``DM`` (any input): symbolic, for the NMPC; returns an (8, 1) column.

``smooth_abs=eps`` replaces ``|a|`` by ``sqrt(a^2 + eps^2)`` (differentiable everywhere, error at most
``eps``); it is meant for the symbolic path (MPC) and is off by default so simulation is exact.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np

from coefficients.schema import effective_inertias

STATE_NAMES: tuple[str, ...] = ("x", "y", "z", "psi", "u", "v", "w", "r")
STATE_UNITS: tuple[str, ...] = ("m", "m", "m", "rad", "m/s", "m/s", "m/s", "rad/s")
TAU_NAMES: tuple[str, ...] = ("tau_X", "tau_Z", "tau_N")
TAU_UNITS: tuple[str, ...] = ("N", "N", "N m")
STATE_DIM = 8
TAU_DIM = 3
IX, IY, IZ, IPSI, IU, IV, IW, IR = range(STATE_DIM)


class _FloatOps:
    """Elementary operations on Python floats."""

    cos = staticmethod(math.cos)
    sin = staticmethod(math.sin)
    sqrt = staticmethod(math.sqrt)
    abs = staticmethod(abs)


class _NumpyOps:
    """Elementary operations on numpy arrays (batched path)."""

    cos = staticmethod(np.cos)
    sin = staticmethod(np.sin)
    sqrt = staticmethod(np.sqrt)
    abs = staticmethod(np.abs)


_FLOAT = _FloatOps()
_NUMPY = _NumpyOps()


def _casadi_ops() -> Any:
    from auv_env.ops import casadi_ops  # casadi is imported only by its users

    return casadi_ops()


def _is_casadi(value: Any) -> bool:
    return type(value).__module__.startswith("casadi")


def _abs_function(ops: Any, smooth_abs: float | None) -> Callable[[Any], Any]:
    if smooth_abs is None:
        return ops.abs
    if not smooth_abs > 0.0:
        raise ValueError(f"smooth_abs must be a positive epsilon or None, got {smooth_abs!r}")
    eps2 = float(smooth_abs) ** 2
    sqrt = ops.sqrt
    return lambda a: sqrt(a * a + eps2)


class ModelParameters(NamedTuple):
    """Coefficients of Eq. 3 in the form the equations use, derived from a coefficient set.

    Each field is a float, an (N,) array or a CasADi symbol, matching the coefficients it came from.
    Built by :func:`model_parameters`; derived quantities are computed here, never stored in a set.
    """

    m11: Any
    m22: Any
    m33: Any
    m44: Any
    net_weight: Any  # W - B (N), positive down
    X_u: Any
    X_uu: Any
    Y_v: Any
    Y_vv: Any
    Z_w: Any
    Z_ww: Any
    N_r: Any
    N_rr: Any


def model_parameters(coeffs: Any) -> ModelParameters:
    """The :class:`ModelParameters` of a coefficient set, batch, or symbolic stand-in."""
    if isinstance(coeffs, ModelParameters):
        return coeffs
    m11, m22, m33, m44 = effective_inertias(coeffs)
    c = coeffs
    return ModelParameters(m11, m22, m33, m44, c.weight - c.buoyancy,
                           c.X_u, c.X_uu, c.Y_v, c.Y_vv, c.Z_w, c.Z_ww, c.N_r, c.N_rr)


def _equations_of_motion(ops: Any, psi: Any, u: Any, v: Any, w: Any, r: Any, t: Sequence[Any],
                         p: ModelParameters, d: Any, current: Sequence[Any] | None,
                         absf: Callable[[Any], Any], acceleration: Sequence[Any] | None = None,
                         trig: tuple[Any, Any] | None = None) -> tuple[Any, ...]:
    """Eq. 3: the single place the physics is written. Positions do not enter the dynamics.

    ``acceleration``: the water's acceleration ``a`` (NED) of a flow that varies in time and space, which adds
    ``R^T a`` to the body accelerations (see :func:`_flow_derivative`); ``trig``: ``(cos psi, sin psi)`` if the
    caller has them already.
    """
    m11, m22, m33, m44, net_weight, X_u, X_uu, Y_v, Y_vv, Z_w, Z_ww, N_r, N_rr = p
    tau_x, tau_z, tau_n = t
    cpsi, spsi = (ops.cos(psi), ops.sin(psi)) if trig is None else trig
    if current is None:
        u_r, v_r, w_r = u, v, w
    else:
        v_n, v_e, v_d = current
        u_c = v_n * cpsi + v_e * spsi
        v_c = v_e * cpsi - v_n * spsi
        u_r, v_r, w_r = u - u_c, v - v_c, w - v_d
    du = (m22 * v_r * r + X_u * u_r + X_uu * absf(u_r) * u_r + tau_x) / m11
    dv = (d - m11 * u_r * r + Y_v * v_r + Y_vv * absf(v_r) * v_r) / m22
    dw = (net_weight + Z_w * w_r + Z_ww * absf(w_r) * w_r + tau_z) / m33
    dr = ((m11 - m22) * u_r * v_r + N_r * r + N_rr * absf(r) * r + tau_n) / m44
    if current is not None:  # the body-frame current turns with the vehicle: nu' = nu_r' + (r v_c, -r u_c, 0)
        du = du + r * v_c
        dv = dv - r * u_c
    if acceleration is not None:
        a_n, a_e, a_d = acceleration
        du = du + a_n * cpsi + a_e * spsi
        dv = dv + a_e * cpsi - a_n * spsi
        dw = dw + a_d
    return (u * cpsi - v * spsi, u * spsi + v * cpsi, w, r, du, dv, dw, dr)


def derivative_components(ops: Any, s: Sequence[Any], t: Sequence[Any], p: ModelParameters, d: Any,
                          current: Sequence[Any] | None, absf: Callable[[Any], Any]) -> tuple[Any, ...]:
    """Eq. 3 on a component sequence ``s`` (8 items) - the entry point the environments use."""
    return _equations_of_motion(ops, s[3], s[4], s[5], s[6], s[7], t, p, d, current, absf)


def rk4_components(ops: Any, s: Sequence[Any], t: Sequence[Any], p: ModelParameters, dt: Any, d: Any,
                   current: Any, absf: Callable[[Any], Any], substeps: int = 1, time: Any = 0.0,
                   carry: list[Any] | None = None, h: Any = None) -> tuple[Any, ...]:
    """Fixed-step RK4 on component sequences, ``substeps`` steps of ``dt / substeps``.

    Generic over the backend (only arithmetic on components). Inputs are held constant over the step.
    Stage values of x, y, z are never formed: the dynamics do not depend on them.

    ``current``: None, a uniform steady current ``(V_N, V_E, V_D)``, or a flow uniform in space that varies in time
    (an object with ``at(ops, t) -> ((v_n, v_e, v_d), (a_n, a_e, a_d))``, e.g. :class:`auv_env.physics.waves.StepFlow`;
    ``time`` is then the time at the start of the step): it is evaluated at the two new stage times of each sub-step
    (its middle, shared by k2 and k3, and its end, which the next sub-step's k1 takes over; sub-step times accumulate,
    ``t + h + h ...``) and its acceleration enters as in :func:`_flow_derivative`. ``carry``: a one-item list with the
    flow at ``time`` from the caller's previous sub-step (or None); it is left holding the flow at the step's end.
    ``h``: the sub-step length if the caller has it (a step finished after some of its sub-steps were taken
    elsewhere: ``dt / substeps`` need not give back the same float).
    """
    f = _equations_of_motion
    h = dt / substeps if h is None else h
    half = 0.5 * h
    sixth = h / 6.0
    x, y, z, psi, u, v, w, r = s
    at = getattr(current, "at", None)
    c1 = c2 = c4 = current
    a1 = a2 = a4 = None
    if at is not None:
        t0 = time
        c4, a4 = at(ops, t0) if carry is None or carry[0] is None else carry[0]
    for _ in range(substeps):
        if at is not None:
            c1, a1 = c4, a4
            c2, a2 = at(ops, t0 + half)
            t0 = t0 + h
            c4, a4 = at(ops, t0)
        k1 = f(ops, psi, u, v, w, r, t, p, d, c1, absf, a1)
        k2 = f(ops, psi + half * k1[3], u + half * k1[4], v + half * k1[5], w + half * k1[6], r + half * k1[7],
               t, p, d, c2, absf, a2)
        k3 = f(ops, psi + half * k2[3], u + half * k2[4], v + half * k2[5], w + half * k2[6], r + half * k2[7],
               t, p, d, c2, absf, a2)
        k4 = f(ops, psi + h * k3[3], u + h * k3[4], v + h * k3[5], w + h * k3[6], r + h * k3[7],
               t, p, d, c4, absf, a4)
        x = x + sixth * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0])
        y = y + sixth * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1])
        z = z + sixth * (k1[2] + 2.0 * (k2[2] + k3[2]) + k4[2])
        psi = psi + sixth * (k1[3] + 2.0 * (k2[3] + k3[3]) + k4[3])
        u = u + sixth * (k1[4] + 2.0 * (k2[4] + k3[4]) + k4[4])
        v = v + sixth * (k1[5] + 2.0 * (k2[5] + k3[5]) + k4[5])
        w = w + sixth * (k1[6] + 2.0 * (k2[6] + k3[6]) + k4[6])
        r = r + sixth * (k1[7] + 2.0 * (k2[7] + k3[7]) + k4[7])
    if carry is not None and at is not None:
        carry[0] = (c4, a4)
    return (x, y, z, psi, u, v, w, r)


def _relative_state(ops: Any, s: Sequence[Any], water: Sequence[Any], sign: float) -> tuple[Any, ...]:
    """``s`` with the body-frame water velocity ``R(psi)^T V`` subtracted (sign -1: ground -> relative) or added."""
    v_n, v_e, v_d = water
    c, sn = ops.cos(s[3]), ops.sin(s[3])
    u_c, v_c = v_n * c + v_e * sn, v_e * c - v_n * sn
    if sign < 0:
        return (s[0], s[1], s[2], s[3], s[4] - u_c, s[5] - v_c, s[6] - v_d, s[7])
    return (s[0], s[1], s[2], s[3], s[4] + u_c, s[5] + v_c, s[6] + v_d, s[7])


def _flow_derivative(ops: Any, time: Any, x: Any, y: Any, z: Any, psi: Any, u: Any, v: Any, w: Any, r: Any,
                     t: Sequence[Any], p: ModelParameters, d: Any, flow: Any,
                     absf: Callable[[Any], Any]) -> tuple[Any, ...]:
    """Eq. 3 in a time- and space-varying irrotational flow (waves): the current's acceleration enters.

    With ``nu_c = R(psi)^T V(t, p)``, ``nu = nu_r + nu_c`` and the Froude-Krylov plus added-mass force of the
    accelerating water on a (near) neutrally buoyant body, the relative-velocity equations keep the form of
    Eq. 3 (Fossen 2011, Sec. 10.3 and 8.2) and ``nu' = nu_r' + (r v_c, -r u_c, 0) + R^T a``, where ``a`` is the
    water's acceleration along the vehicle's path (the flow object returns it, given the vehicle's velocity).
    """
    cpsi, spsi = ops.cos(psi), ops.sin(psi)
    xdot, ydot = u * cpsi - v * spsi, u * spsi + v * cpsi
    v_n, v_e, v_d, a_n, a_e, a_d = flow.flow(ops, time, x, y, z, xdot, ydot, w)
    return _equations_of_motion(ops, psi, u, v, w, r, t, p, d, (v_n, v_e, v_d), absf, (a_n, a_e, a_d), (cpsi, spsi))


def rk4_flow_components(ops: Any, s: Sequence[Any], t: Sequence[Any], p: ModelParameters, dt: Any, d: Any,
                        flow: Any, time: Any, absf: Callable[[Any], Any], substeps: int = 1, *, h: Any = None,
                        first: int = 0) -> tuple[Any, ...]:
    """RK4 as :func:`rk4_components` in a flow that varies in time and space.

    ``flow.flow(ops, t, x, y, z, xdot, ydot, zdot) -> (v_n, v_e, v_d, a_n, a_e, a_d)`` gives the water velocity and
    its acceleration along the vehicle's path (NED, m/s and m/s^2) at time ``t`` and position ``(x, y, z)`` for a
    vehicle moving at ``(xdot, ydot, zdot)``; ``time`` is the time at the start of the step. Stage positions and
    times are formed here, since the flow depends on them. A flow uniform in space (one with ``at``) goes to
    :func:`rk4_components`, which needs neither. ``h`` and ``first``: the sub-step length and the index of the first
    sub-step, for a step taken in parts (sub-step ``i`` starts at ``time + i h``, as in one piece).
    """
    if hasattr(flow, "at"):
        if first:  # rk4_components accumulates sub-step times from ``time``: pass the part's own start time instead
            raise ValueError("a flow with 'at' takes the part's start time, not a first sub-step index")
        return rk4_components(ops, s, t, p, dt, d, flow, absf, substeps, time, h=h)
    f = _flow_derivative
    h = dt / substeps if h is None else h
    half = 0.5 * h
    sixth = h / 6.0
    state = tuple(s)
    for i in range(first, first + substeps):
        t0 = time + i * h
        k1 = f(ops, t0, *state, t, p, d, flow, absf)
        k2 = f(ops, t0 + half, *(a + half * b for a, b in zip(state, k1)), t, p, d, flow, absf)
        k3 = f(ops, t0 + half, *(a + half * b for a, b in zip(state, k2)), t, p, d, flow, absf)
        k4 = f(ops, t0 + h, *(a + h * b for a, b in zip(state, k3)), t, p, d, flow, absf)
        state = tuple(a + sixth * (b1 + 2.0 * (b2 + b3) + b4) for a, b1, b2, b3, b4 in zip(state, k1, k2, k3, k4))
    return state


# -- accuracy of the fixed-step integrator ------------------------------------------------------------------------
#: Sub-steps are chosen so that one control step of RK4 agrees with a high-accuracy integration of Eq. 3 to about
#: this relative error on the body velocities (checked against scipy's DOP853 in the tests).
RK4_TOLERANCE = 1e-3
#: ``n >= SUBSTEP_CONSTANT (dt rho)^(5/4)``: RK4's error on ``y' = -rho y`` over one control step of ``n`` sub-steps is
#: ``n (h rho)^5 / 120`` (h = dt / n); asking it to stay below RK4_TOLERANCE gives
#: ``n^4 >= (dt rho)^5 / (120 tol)``, i.e. a constant ``(120 tol)^(-1/4) = 1.70``. The quadratic damping's kink at
#: zero speed and the state's change within the step cost accuracy, so the constant is calibrated against DOP853 on
#: random extreme plants, states and inputs: 2.0 left a worst case of 4.2e-3, 2.5 of 9.7e-4, 3.0 of 7.5e-4.
SUBSTEP_CONSTANT = 3.0
#: Upper bound on sub-steps per control step; the divergence guard of the environment catches what is beyond it.
MAX_SUBSTEPS = 512


def stiffness_bound(ops: Any, s: Sequence[Any], p: ModelParameters, current: Sequence[Any] | None) -> Any:
    """A bound on the spectral radius of the Jacobian of Eq. 3's velocity dynamics at ``s`` (1/s).

    The row-sum (Gershgorin) norm of the Jacobian in mass-weighted coordinates ``sqrt(m_ii) nu_i`` (a similarity
    transform, so the eigenvalues are the Jacobian's; it balances the large Munk entry ``(m11 - m22) u / m44`` of
    the yaw row against the small ``m11 u / m22`` of the sway row). It is the fastest local time scale: the
    quadratic damping makes it grow with speed (a yaw rate of 1 rad/s already gives ``2 |N_rr| / m44 ~ 15 /s``
    with hong2022). Generic over the backend; the coefficients may be (N,) arrays.
    """
    m11, m22, m33, m44, _, X_u, X_uu, Y_v, Y_vv, Z_w, Z_ww, N_r, N_rr = p
    absf, sqrt = ops.abs, ops.sqrt
    u, v, w, r = s[4], s[5], s[6], s[7]
    if current is None:
        u_r, v_r, w_r, cur = u, v, w, 0.0
    else:
        c, sn = ops.cos(s[3]), ops.sin(s[3])
        v_n, v_e, v_d = current
        u_r, v_r, w_r = u - v_n * c - v_e * sn, v - v_e * c + v_n * sn, w - v_d
        cur = absf(v_n) + absf(v_e)  # the body-frame current turns with psi and r: coupling to heading
    au, av, ar = absf(u_r), absf(v_r), absf(r)
    s11, s22, s44 = sqrt(m11), sqrt(m22), sqrt(m44)
    munk = absf(m11 - m22)
    diag_u = (absf(X_u) + 2.0 * absf(X_uu) * au) / m11
    diag_v = (absf(Y_v) + 2.0 * absf(Y_vv) * av) / m22
    diag_r = (absf(N_r) + 2.0 * absf(N_rr) * ar) / m44
    row_u = diag_u + (s22 / s11) * ar + m22 * av / (s11 * s44) + cur * (diag_u + ar + 1.0)
    row_v = diag_v + (s11 / s22) * ar + m11 * au / (s22 * s44) + cur * (diag_v + ar + 1.0)
    row_w = (absf(Z_w) + 2.0 * absf(Z_ww) * absf(w_r)) / m33
    row_r = diag_r + munk * (av / s11 + au / s22) / s44 * (1.0 + cur)
    return ops.maximum(ops.maximum(row_u, row_v), ops.maximum(row_w, ops.maximum(row_r, 1.0)))


def substeps_for(rate: float, dt: float, minimum: int = 1) -> int:
    """RK4 sub-steps for one step of ``dt`` s at stiffness ``rate`` (1/s): see :data:`SUBSTEP_CONSTANT`."""
    x = dt * rate
    if not x < 1e6:  # NaN or absurd: the caller's guard handles it
        return MAX_SUBSTEPS
    n = math.ceil(SUBSTEP_CONSTANT * x ** 1.25)
    return min(max(n, minimum), MAX_SUBSTEPS)


def substeps_array(rate: np.ndarray, dt: float, minimum: int = 1) -> np.ndarray:
    """:func:`substeps_for` on an (N,) array (identical values row by row)."""
    x = dt * np.asarray(rate, dtype=float)
    with np.errstate(invalid="ignore", over="ignore"):
        n = np.ceil(SUBSTEP_CONSTANT * np.where(x < 1e6, x, 1e6) ** 1.25)
    n = np.where(np.isfinite(x), n, MAX_SUBSTEPS)
    return np.clip(n, minimum, MAX_SUBSTEPS).astype(np.int64)


def integrate_components(ops: Any, state: Sequence[Any], tau: Sequence[Any], p: ModelParameters, dt: float,
                         disturbance: Any, current: Sequence[Any] | None, minimum: int = 1, *, flow: Any = None,
                         time: Any = 0.0, relative: bool = False) -> tuple[Any, ...]:
    """One step of ``dt`` s of Eq. 3 by RK4 with sub-steps chosen from the stiffness (the environments' integrator).

    The count comes from :func:`stiffness_bound` at the start of the step (:func:`substeps_for`, at least
    ``minimum``) and is checked at its end, since the inputs can spin the vehicle up within the step; if the end asks
    for more, the step is redone with them. Floats or ``(N,)`` arrays (``ops.batched``): on arrays every vehicle gets
    exactly the count a single vehicle in its state would get, so single and vector environments agree.

    ``flow``: a time- and space-varying flow (waves, see :func:`rk4_flow_components`) instead of the uniform
    ``current``; ``time`` is then the time at the start of the step.

    ``relative=True`` (opt-in): in a flow uniform in space - a steady ``current``, or a ``flow`` with ``velocity`` and
    ``displacement`` such as the waves' step interpolant (:class:`auv_env.physics.waves.StepFlow`) - integrate the
    velocity relative to the water. For such a flow ``d(nu_r)/dt`` is Eq. 3 on ``nu_r`` in still water (the turning of
    the body-frame current and the water's acceleration cancel out of it, see :func:`_flow_derivative`) and the
    flow enters the kinematics alone, ``(x, y, z)' = R(psi) nu_r + V(t)``: the step is the still-water step of the
    relative state (converted at the step's start and back at its end) plus the water's displacement over the step,
    ``integral V dt`` (exact for the interpolant; RK4 integrates a cubic in time exactly too). The sub-step counts are
    the default's (from the same stiffness bound). The same ODE, so the same solution to the integrator's accuracy
    (tests/test_speed_relative.py, against DOP853), at the cost of a still-water step - but not the default's
    numbers (a different truncation error). Any other flow keeps the flow form.
    """
    if relative and (current is not None if flow is None else hasattr(flow, "displacement")):
        if flow is None:
            water_now = water_end = current
            shift = tuple(dt * c for c in current)
        else:
            water_now, water_end = flow.velocity(ops, time), flow.velocity(ops, time + dt)
            shift = flow.displacement(ops, time + dt)
        still = _relative_state(ops, state, water_now, -1.0)

        def ground(out: Sequence[Any]) -> tuple[Any, ...]:
            g = _relative_state(ops, out, water_end, 1.0)
            return (g[0] + shift[0], g[1] + shift[1], g[2] + shift[2], *g[3:])
    else:
        relative = False

    def rate(s: Sequence[Any], t: Any) -> Any:
        water = current if flow is None else flow.flow(ops, t, s[0], s[1], s[2])[:3]
        return stiffness_bound(ops, s, p, water)

    def run(count: int) -> tuple[Any, ...]:
        if relative:  # still water for the relative state
            return ground(rk4_components(ops, still, tau, p, dt, disturbance, None, ops.abs, count))
        if flow is None:
            return rk4_components(ops, state, tau, p, dt, disturbance, current, ops.abs, count)
        return rk4_flow_components(ops, state, tau, p, dt, disturbance, flow, time, ops.abs, count)

    start = rate(state, time)
    if not ops.batched:
        n = substeps_for(start, dt, minimum)
        out = run(n)
        n_end = substeps_for(max(start, rate(out, time + dt)), dt, minimum)
        return run(n_end) if n_end > n else out

    def run_rows(counts: np.ndarray) -> tuple[Any, ...]:
        top = int(counts.max())
        if counts.min() == top:
            return run(top)
        if relative:
            return ground(_rk4_rows_compacting(ops, still, tau, p, dt, disturbance, None, counts))
        if flow is None or hasattr(flow, "values"):
            return _rk4_rows_compacting(ops, state, tau, p, dt, disturbance, current, counts, flow, time)

        def derivative(t: Any, s: Sequence[Any]) -> tuple[Any, ...]:
            return _flow_derivative(ops, t, *s, tau, p, disturbance, flow, ops.abs)

        return _rk4_rows(state, derivative, dt, counts, time)

    n = substeps_array(start, dt, minimum)
    out = run_rows(n)
    n_end = substeps_array(np.maximum(start, rate(out, time + dt)), dt, minimum)
    redo = n_end > n
    if redo.any():
        again = run_rows(np.where(redo, n_end, 0))
        out = tuple(np.where(redo, b, a) for a, b in zip(out, again))
    return out


#: Below this many vehicles still sub-stepping, the batch integrator finishes them one by one on floats.
_SCALAR_TAIL = 16


def _rk4_rows_compacting(ops: Any, state: Sequence[Any], tau: Sequence[Any], p: ModelParameters, dt: float,
                         disturbance: Any, current: Sequence[Any] | None, counts: np.ndarray, flow: Any = None,
                         time: Any = 0.0) -> tuple[np.ndarray, ...]:
    """:func:`_rk4_rows`, working only on the rows still stepping.

    Sub-step counts are skewed (a few stiff vehicles need several times the median), so rows that have taken their
    count leave the working arrays; each remaining row's arithmetic is still the scalar RK4's. The rows are sorted
    by count, so the finished ones are always the first few: dropping them is a slice (views, no copies). A ``flow``
    must offer ``values`` (its per-vehicle numbers) and ``with_values(values)`` (the same flow for other numbers:
    a block of rows of them, or one vehicle's floats); the last few stiff vehicles finish on floats.
    """
    n = len(counts)
    out = [np.array(np.broadcast_to(c, (n,)), dtype=float) for c in state]
    order = np.argsort(counts, kind="stable")
    idx = order[counts[order] > 0]
    left = counts[idx]
    # finished[k]: how many rows have taken their count after k sub-steps (rows sorted by count)
    finished = np.searchsorted(left, np.arange(int(left[-1]) + 1), side="right").tolist()
    # Every per-vehicle input in one table of rows, so that dropping the finished vehicles is one slice.
    water = (None if current is None else tuple(current)) if flow is None else tuple(flow.values)
    leaves = [*tau, *p, disturbance, time, *(water or ())]
    per_row = [isinstance(v, np.ndarray) and v.ndim == 1 and v.shape[0] == n for v in leaves]
    table = np.array([v for v, r in zip(leaves, per_row) if r], dtype=float).reshape(-1, n)
    table = np.ascontiguousarray(table[:, idx])  # fancy indexing returns it column-major: rows must be contiguous
    shared = [float(v) if not r else None for v, r in zip(leaves, per_row)]  # the float tail's values
    # the flow's values as one block of the table (views of its rows) when they are all per-vehicle
    block = sum(per_row[:18]) if flow is not None and all(per_row[18:]) else None

    # (position in leaves, row of the table) of the per-vehicle leaves; with the flow as one block, only those before
    # it are taken one by one (the block is handed over as one slice)
    positions = [i for i, r in enumerate(per_row) if r]
    pairs = list(zip(positions, range(len(positions))))
    head = pairs if block is None else [(i, j) for i, j in pairs if i < 18]

    def unpack(rows: Any, floats: bool = False) -> tuple[Any, ...]:
        """(tau, parameters, disturbance, time, current or flow) from the table's rows (arrays, or one row's floats)."""
        vals = list(shared if floats else leaves)
        for i, j in pairs if floats else head:
            vals[i] = rows[j]
        w = vals[18:]
        if water is None:
            w = None
        elif flow is not None:
            w = flow.with_values(rows[block:] if block is not None and not floats else w)
        return vals[0:3], ModelParameters(*vals[3:16]), vals[16], vals[17], w

    st = [c[idx] for c in out]
    t_in, p_in, d_in, time_in, w_in = unpack(table)
    h = dt / left
    done_steps = removed = 0
    uniform = flow is None or hasattr(flow, "at")
    clock = time_in  # uniform flows: each row's sub-step time, accumulated as rk4_components does
    carry: list[Any] = [None]  # and the flow at it, from the previous sub-step
    while True:
        k = finished[done_steps] - removed  # rows that have taken their count: the first k
        if k:
            rows = idx[:k]
            for arr, comp in zip(out, st):
                arr[rows] = comp[:k]
            removed += k
            st = [c[k:] for c in st]
            table = table[:, k:]
            idx, left, h = idx[k:], left[k:], h[k:]
            if not len(idx):
                break
            t_in, p_in, d_in, time_in, w_in = unpack(table)
            if flow is not None and uniform:
                clock = clock[k:]
                carry[0] = tuple(tuple(c[k:] for c in group) for group in carry[0])
        if len(idx) <= _SCALAR_TAIL:  # a few stiff vehicles left: floats beat tiny arrays
            from auv_env.ops import FLOAT_OPS

            clocks = np.broadcast_to(clock, idx.shape).tolist() if flow is not None and uniform else None
            for j, (row, values, s_j) in enumerate(zip(idx.tolist(), table.T.tolist(), np.array(st).T.tolist())):
                remaining = int(left[j]) - done_steps
                h_j = float(h[j])
                t_j, p_j, d_j, time_j, w_j = unpack(values, True)
                args = (FLOAT_OPS, s_j, t_j, p_j, h_j * remaining, d_j, w_j)
                # h_j itself, not (h_j remaining) / remaining: the row's arithmetic stays a single vehicle's
                comps = (rk4_components(*args, abs, remaining, time_j if clocks is None else clocks[j], h=h_j)
                         if uniform else rk4_flow_components(*args, time_j, abs, remaining, h=h_j, first=done_steps))
                for arr, comp in zip(out, comps):
                    arr[row] = comp
            break
        if uniform:  # one sub-step, per-row h
            st = list(rk4_components(ops, st, t_in, p_in, h, d_in, w_in, ops.abs, 1, clock, carry))
            if flow is not None:
                clock = clock + h
        else:
            st = list(rk4_flow_components(ops, st, t_in, p_in, h, d_in, w_in, time_in, ops.abs, 1, h=h,
                                          first=done_steps))
        done_steps += 1
    return tuple(out)


def _rk4_rows(state: Sequence[Any], derivative: Callable[[Any, Sequence[Any]], tuple[Any, ...]], dt: float,
              counts: np.ndarray, time: Any) -> tuple[np.ndarray, ...]:
    """RK4 over a batch where row i takes ``counts[i]`` sub-steps of ``dt / counts[i]`` (rows with 0: unchanged).

    One pass of ``max(counts)`` sub-steps with a per-row step; a row that has taken its count is held. Each row's
    arithmetic is the scalar RK4's (:func:`rk4_components`, :func:`rk4_flow_components`) operation for operation,
    so a row equals a single vehicle's step.
    """
    h = dt / np.maximum(counts, 1)
    half = 0.5 * h
    sixth = h / 6.0
    st = tuple(state)
    for i in range(int(counts.max())):
        t0 = time + i * h
        k1 = derivative(t0, st)
        k2 = derivative(t0 + half, tuple(a + half * b for a, b in zip(st, k1)))
        k3 = derivative(t0 + half, tuple(a + half * b for a, b in zip(st, k2)))
        k4 = derivative(t0 + h, tuple(a + h * b for a, b in zip(st, k3)))
        active = counts > i
        st = tuple(np.where(active, a + sixth * (b1 + 2.0 * (b2 + b3) + b4), a)
                   for a, b1, b2, b3, b4 in zip(st, k1, k2, k3, k4))
    return st


def _check_length(name: str, values: Sequence[Any], n: int) -> None:
    if len(values) != n:
        raise ValueError(f"{name}: expected {n} components, got {len(values)}")


def _dispatch(state: Any, tau: Any, d: Any, current: Any) -> tuple[Any, list[Any], list[Any], Any, Any, Callable]:
    """Pick the backend and split inputs into components. Returns (ops, s, t, d, current, pack)."""
    if any(_is_casadi(x) for x in (state, tau, d, current)):
        import casadi

        ops = _casadi_ops()
        s = [state[i] for i in range(STATE_DIM)]
        t = [tau[i] for i in range(TAU_DIM)]
        cur = None if current is None else [current[i] for i in range(3)]
        return ops, s, t, d, cur, lambda comps: casadi.vertcat(*comps)
    if isinstance(state, np.ndarray) and state.ndim == 2:
        if state.shape[1] != STATE_DIM:
            raise ValueError(f"state: expected shape (N, {STATE_DIM}), got {state.shape}")
        tau_arr = np.asarray(tau, dtype=float)
        if tau_arr.shape[-1] != TAU_DIM:
            raise ValueError(f"tau: expected shape (N, {TAU_DIM}) or ({TAU_DIM},), got {tau_arr.shape}")
        s = [state[:, i] for i in range(STATE_DIM)]
        t = [tau_arr[..., i] for i in range(TAU_DIM)]
        cur = None if current is None else [np.asarray(current, dtype=float)[..., i] for i in range(3)]
        d_arr = np.asarray(d, dtype=float)
        return _NUMPY, s, t, d_arr, cur, lambda comps: np.stack(np.broadcast_arrays(*comps), axis=-1)
    if isinstance(state, np.ndarray):
        if state.shape != (STATE_DIM,):
            raise ValueError(f"state: expected shape ({STATE_DIM},) or (N, {STATE_DIM}), got {state.shape}")
        s = state.tolist()
        pack: Callable = lambda comps: np.array(comps, dtype=float)  # noqa: E731
    else:
        s = list(state)
        _check_length("state", s, STATE_DIM)
        pack = tuple
    t = tau.tolist() if isinstance(tau, np.ndarray) else list(tau)
    _check_length("tau", t, TAU_DIM)
    cur = None
    if current is not None:
        cur = current.tolist() if isinstance(current, np.ndarray) else list(current)
        _check_length("current", cur, 3)
    return _FLOAT, s, t, float(d), cur, pack


def state_derivative(state: Any, tau: Any, coeffs: Any, sway_disturbance: Any = 0.0, current: Any = None,
                     *, smooth_abs: float | None = None) -> Any:
    """Time derivative of the state under Eq. 3.

    Args:
        state: ``[x, y, z, psi, u, v, w, r]`` as a tuple/list, an (8,) or (N, 8) array, or CasADi.
        tau: ``[tau_X, tau_Z, tau_N]`` (N, N, N m), shape matching the state's backend.
        coeffs: A :class:`coefficients.CoefficientSet`, a :class:`coefficients.CoefficientBatch`
            (batched path) or any object with the same attribute names (e.g. CasADi symbols).
        sway_disturbance: Sway force ``d_Y`` (N), scalar or (N,).
        current: Ocean current ``(V_N, V_E, V_D)`` in m/s (NED), or None for still water.
        smooth_abs: If set, ``|a|`` becomes ``sqrt(a^2 + smooth_abs^2)`` (for gradient-based solvers).

    Returns:
        The derivative, in the container kind of ``state`` (tuple, array, or CasADi column).
    """
    ops, s, t, d, cur, pack = _dispatch(state, tau, sway_disturbance, current)
    return pack(derivative_components(ops, s, t, model_parameters(coeffs), d, cur, _abs_function(ops, smooth_abs)))


def rk4_step(state: Any, tau: Any, coeffs: Any, dt: float, sway_disturbance: Any = 0.0, current: Any = None,
             *, smooth_abs: float | None = None, substeps: int = 1) -> Any:
    """Advance the state by ``dt`` seconds with fixed-step RK4 (inputs held constant over the step).

    Same arguments as :func:`state_derivative`, plus the step ``dt`` (s) and ``substeps`` (the step is
    split into that many RK4 steps of ``dt / substeps``). Pure: the input state is never modified.
    """
    if substeps < 1:
        raise ValueError(f"substeps must be >= 1, got {substeps}")
    ops, s, t, d, cur, pack = _dispatch(state, tau, sway_disturbance, current)
    return pack(rk4_components(ops, s, t, model_parameters(coeffs), float(dt) if not _is_casadi(dt) else dt, d, cur,
                               _abs_function(ops, smooth_abs), substeps))


def integrate(state: Sequence[float], tau: Sequence[float], coeffs: Any, dt: float, sway_disturbance: float = 0.0,
              current: Sequence[float] | None = None, *, min_substeps: int = 1) -> tuple[float, ...]:
    """Advance one vehicle by ``dt`` s with the environments' accurate integrator (:func:`integrate_components`).

    Unlike :func:`rk4_step` (a fixed number of sub-steps, for symbolic models), the sub-steps follow the stiffness,
    so the step agrees with a high-accuracy integration to :data:`RK4_TOLERANCE`. Floats in, a tuple out.
    """
    from auv_env.ops import FLOAT_OPS

    s = [float(v) for v in state]
    _check_length("state", s, STATE_DIM)
    t = [float(v) for v in tau]
    _check_length("tau", t, TAU_DIM)
    cur = None if current is None else [float(v) for v in current]
    return integrate_components(FLOAT_OPS, s, t, model_parameters(coeffs), float(dt), float(sway_disturbance), cur,
                                min_substeps)


def kinetic_energy(state: Any, coeffs: Any) -> Any:
    """Kinetic energy ``0.5 nu^T M nu`` (J) of the motion relative to still water, M = diag(m11..m44)."""
    m11, m22, m33, m44 = effective_inertias(coeffs)
    arr = np.asarray(state, dtype=float)
    u, v, w, r = (arr[..., i] for i in (IU, IV, IW, IR))
    return 0.5 * (m11 * u * u + m22 * v * v + m33 * w * w + m44 * r * r)


def steady_speed(linear: float, quadratic: float, force: float) -> float:
    """Steady speed U >= 0 solving ``linear U + quadratic U|U| + force = 0`` for ``force >= 0``.

    With damping derivatives ``linear, quadratic <= 0`` (e.g. ``X_u, X_uu``) this is the terminal
    speed under a constant thrust ``force`` along that axis.
    """
    a, b = -quadratic, -linear
    if force < 0:
        raise ValueError("steady_speed expects a non-negative force; use symmetry for negative thrust")
    if a == 0.0:
        if b == 0.0:
            raise ValueError("no damping: the speed grows without bound")
        return force / b
    return (-b + math.sqrt(b * b + 4.0 * a * force)) / (2.0 * a)


def terminal_heave_speed(coeffs: Any, tau_z: float = 0.0) -> float:
    """Steady heave velocity w (m/s, positive down) under ``tau_Z`` and net weight ``W - B``."""
    net = coeffs.weight - coeffs.buoyancy + tau_z
    speed = steady_speed(coeffs.Z_w, coeffs.Z_ww, abs(net))
    return math.copysign(speed, net)
