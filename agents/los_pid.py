"""Classical baseline: line-of-sight guidance and PID loops on surge speed, depth and heading.

Guidance (per task) turns the reference into a desired heading ``psi_d``, depth ``z_d`` and surge speed
``u_d``:

* Waypoint: ``psi_d`` = bearing to the goal, ``u_d`` = ``cruise_speed`` reduced near the goal and by
  ``max(cos(heading error), 0)``, ``z_d`` = goal depth.
* PathFollowing: lookahead-based LOS (Fossen 2011, Sec. 10.3.2):
  ``psi_d = course - atan(e / lookahead)`` with ``e`` the cross-track error (positive to the right of the path)
  and ``lookahead`` = 5 m by default; the active segment advances when the vehicle passes its end; ``z_d`` is
  the path depth ``lookahead`` metres ahead.
* DepthHeading: the references themselves.
* StationKeeping: far from the target (> ``capture_radius``) LOS to the target; close to it, hold the target
  heading and regulate the body-x position error with a signed (forward/reverse) surge speed.

PID loops, tuned once on the *nominal* coefficients:

* heading: PD(+I) placed for ``m44 psi'' - N_r psi' = tau_N`` at natural frequency ``omega`` and damping
  ``zeta_heading``. The vehicle is directionally unstable (Munk moment ``(m11 - m22) u v``), so ``omega`` is the
  smallest value on a 0.25 rad/s grid for which the linearised sway-yaw-heading loop is stable with a margin
  (all eigenvalues below -0.1 /s) at speeds from a quarter of the top speed to the top speed, and stable at
  rest (a set without linear sway damping, ``Y_v = 0``, keeps a zero eigenvalue and only needs no unstable
  one); for ``hong2022`` that is 2.75 rad/s;
* depth: PID placed for ``m33 z'' - Z_w z' = tau_Z`` at ``omega_depth`` with ``zeta``, buoyancy feedforward;
* surge: PI on ``u`` with the steady damping ``-(X_u u_d + X_uu |u_d| u_d)`` as feedforward.

Derivative action acts on the measured rate (no kick on reference steps); integrators use
conditional integration (no integration while the output saturates in the error's direction) and a clamp
(anti-windup). The yaw moment has priority over surge in the shared horizontal thrusters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from agents.base import Controller, PlantView, plant_views
from auv_env.ops import FLOAT_OPS, wrap_angle
from auv_env.physics.dynamics import steady_speed


def heading_loop_eigenvalue(c, kp: float, kd: float, speed: float) -> float:
    """Largest real part of the linearised sway-yaw-heading loop under ``tau_N = -kp psi - kd r`` at ``speed``."""
    A = np.array([
        [c.Y_v / c.m22, -c.m11 * speed / c.m22, 0.0],
        [(c.m11 - c.m22) * speed / c.m44, (c.N_r - kd) / c.m44, -kp / c.m44],
        [0.0, 1.0, 0.0],
    ])
    return float(np.linalg.eigvals(A).real.max())


def stabilising_heading_frequency(c, zeta: float, top_speed: float, margin: float = 0.1) -> float:
    """Smallest natural frequency (0.25 rad/s grid) whose PD heading loop is stable at all speeds up to the top."""
    speeds = np.linspace(0.25 * top_speed, top_speed, 10)
    if c.Y_v == 0.0:  # no linear sway damping: linearised about v = 0 a zero eigenvalue remains whatever the gains
        margin = -1e-9
    for omega in np.arange(1.0, 8.01, 0.25):
        kp, kd = c.m44 * omega ** 2, max(2 * zeta * omega * c.m44 + c.N_r, 0.0)
        # at rest a set without linear sway damping (Y_v = 0) is only marginally stable in sway: allow 0 there
        if heading_loop_eigenvalue(c, kp, kd, 0.0) <= 1e-12 and all(
                heading_loop_eigenvalue(c, kp, kd, u) < -margin for u in speeds):
            return float(omega)
    raise ValueError(f"no heading gains up to 8 rad/s stabilise set {c.name!r} up to {top_speed:.2f} m/s")


@dataclass
class PID:
    """One loop: ``u = ff + kp e + ki I - kd rate``, output limited to ``+/- limit``, with anti-windup."""

    kp: float
    ki: float
    kd: float
    limit: float
    integral_limit: float
    integral: float = 0.0

    def step(self, error: float, rate: float, dt: float, feedforward: float = 0.0) -> float:
        """One control period; ``rate`` is the measured derivative of the controlled variable."""
        unsat = feedforward + self.kp * error + self.ki * self.integral - self.kd * rate
        out = min(max(unsat, -self.limit), self.limit)
        if out == unsat or (unsat > self.limit and error < 0) or (unsat < -self.limit and error > 0):
            self.integral = min(max(self.integral + error * dt, -self.integral_limit), self.integral_limit)
        return out


class LOSPIDController(Controller):
    """LOS guidance + PID autopilot (see the module docstring). Construct it from the env it drives.

    Args:
        env: A Gymnasium env of this package, its vector env, or an SB3 DummyVecEnv of them.
        lookahead: LOS lookahead distance (m).
        cruise_speed: Surge speed on transits (m/s).
        omega_heading: Heading-loop natural frequency (rad/s).
        omega_depth: Depth-loop natural frequency (rad/s).
        zeta: Damping ratio of both loops.
        capture_radius: Station keeping switches from transit to holding inside this distance (m).
        oracle: Read the true state (a marked oracle baseline) instead of the navigation filter's estimate.
        filter_settings: Process-noise assumptions of that filter (:class:`auv_env.sensing.FilterSettings` or a
            mapping of its fields; None: the defaults).
    """

    def __init__(self, env, lookahead: float = 5.0, cruise_speed: float = 0.9, omega_heading: float | None = None,
                 zeta_heading: float = 1.5, omega_depth: float = 0.6, zeta: float = 0.9,
                 capture_radius: float = 3.0, oracle: bool = False, filter_settings: Any = None) -> None:
        self.lookahead, self.cruise_speed, self.capture_radius = lookahead, cruise_speed, capture_radius
        views = plant_views(env)
        nominal, sim = views[0].nominal_coefficients, views[0].simulation
        if omega_heading is None:
            top = steady_speed(nominal.X_u, nominal.X_uu, float(sim.layout.wrench_limits[0][0]))
            omega_heading = stabilising_heading_frequency(nominal, zeta_heading, top)
        self._omega = (omega_heading, zeta_heading, omega_depth, zeta)
        super().__init__(env, oracle=oracle, filter_settings=filter_settings)

    def reset_memory(self, index: int) -> None:
        """Fresh integrators and path segment for a new episode."""
        c = self.nominal
        w_h, zeta_h, w_d, zeta = self._omega
        pos, _ = self.simulation.layout.wrench_limits
        self.tau_max = pos
        if not hasattr(self, "_loops"):
            self._loops: dict[int, tuple[PID, PID, PID]] = {}
            self._segment: dict[int, int] = {}
        heading = PID(kp=c.m44 * w_h ** 2, ki=0.1 * c.m44 * w_h ** 3, kd=max(2 * zeta_h * w_h * c.m44 + c.N_r, 0.0),
                      limit=float(pos[2]), integral_limit=0.5)
        depth = PID(kp=c.m33 * w_d ** 2, ki=0.1 * c.m33 * w_d ** 3, kd=max(2 * zeta * w_d * c.m33 + c.Z_w, 0.0),
                    limit=float(pos[1]), integral_limit=5.0)
        surge = PID(kp=2.0 * c.m11, ki=0.5 * c.m11, kd=0.0, limit=float(pos[0]), integral_limit=2.0)
        self._loops[index] = (surge, depth, heading)
        self._segment[index] = 0

    # -- guidance --------------------------------------------------------------------------------------
    def guidance(self, index: int, view: PlantView) -> tuple[float, float, float]:
        """Desired heading (rad), depth (m) and surge speed (m/s)."""
        x, y, _, psi = view.state()[:4]
        ref = view.reference()
        task = self.simulation.task.name
        if task == "waypoint":
            dx, dy = ref["goal_x"] - x, ref["goal_y"] - y
            psi_d = math.atan2(dy, dx)
            distance = math.hypot(dx, dy)
            u_d = min(self.cruise_speed, 0.1 + 0.15 * distance) * max(math.cos(wrap_angle(psi_d - psi)), 0.0)
            return psi_d, ref["goal_z"], u_d
        if task == "path_following":
            return self._path_guidance(index, x, y, ref)
        if task == "depth_heading":
            z_d, psi_d, u_d = self.simulation.task.references(FLOAT_OPS, ref, view.time())
            return psi_d, z_d, u_d
        if task == "station_keeping":
            dx, dy = ref["target_x"] - x, ref["target_y"] - y
            distance = math.hypot(dx, dy)
            if distance > self.capture_radius:
                psi_d = math.atan2(dy, dx)
                u_d = min(0.5, 0.1 * distance) * max(math.cos(wrap_angle(psi_d - psi)), 0.0)
            else:
                psi_d = ref["target_psi"]
                ahead = math.cos(psi) * dx + math.sin(psi) * dy
                u_d = max(min(0.3 * ahead, 0.4), -0.4)
            return psi_d, ref["target_z"], u_d
        raise ValueError(f"LOSPIDController has no guidance for task {task!r}")

    def _path_guidance(self, index: int, x: float, y: float, ref: dict) -> tuple[float, float, float]:
        task = self.simulation.task  # the path geometry is the task's (per-segment length and course, computed once)
        k, along, cross = task.locate(ref, self._segment[index], x, y)
        self._segment[index] = k
        length, course = ref["seg_length"][k], ref["seg_course"][k]
        psi_d = course - math.atan(cross / self.lookahead)
        ahead = min(max((along + self.lookahead) / length, 0.0), 1.0)
        z_d = ref["wz"][k] + ahead * (ref["wz"][k + 1] - ref["wz"][k])
        return psi_d, z_d, self.cruise_speed

    # -- autopilot ---------------------------------------------------------------------------------------
    def wrench(self, index: int, view: PlantView) -> np.ndarray:
        """PID outputs for the guidance set-points."""
        s = view.state()
        psi_d, z_d, u_d = self.guidance(index, view)
        surge, depth, heading = self._loops[index]
        dt = self.simulation.dt
        c = self.nominal
        e_psi = wrap_angle(psi_d - s[3])
        tau_n = heading.step(e_psi, s[7], dt)
        tau_z = depth.step(z_d - s[2], s[6], dt, feedforward=c.buoyancy - c.weight)
        feedforward = -(c.X_u * u_d + c.X_uu * abs(u_d) * u_d)
        # yaw has priority in the shared horizontal thrusters: what is left of the diamond goes to surge
        surge.limit = float(self.tau_max[0]) * max(1.0 - abs(tau_n) / float(self.tau_max[2]), 0.0)
        tau_x = surge.step(u_d - s[4], 0.0, dt, feedforward=feedforward)
        return np.array([tau_x, tau_z, tau_n])
