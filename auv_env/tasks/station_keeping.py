"""Station keeping: hold a position and heading against the sway disturbance and a current."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any

import numpy as np

from auv_env.ops import wrap_angle
from auv_env.tasks.base import (
    ObservationSpec,
    Task,
    TaskStep,
    body_frame_error,
    check_positive,
    check_range,
    false_like,
    heading_residuals,
    soft_position_scale,
    unwrap_near,
)

_CLIP = 5.0


class StationKeepingTask(Task):
    """Hold ``target`` position and heading.

    The vehicle cannot push sideways: against a cross current it must trade heading for position.

    Args:
        depth_range: Target depth (m), uniform.
        start_offset: Horizontal start distance from the target (m), uniform in [0, this].
        start_depth_offset: Start depth minus target depth (m), uniform in +/- this.
        start_heading_error: Start heading minus target heading (rad), uniform in +/- this.
        position_tolerance: Distance scale of the reward (m).
        heading_tolerance: Heading error scale of the reward (rad).
        heading_weight: Weight of the heading score relative to the position score.
        approach_weight: Weight of a dense approach score ``exp(-d / approach_scale)`` that rewards closing in from
            afar, where the precise ``exp(-(d / position_tolerance)^2)`` score is flat (0: none, the v1 reward).
        approach_scale: Distance scale of the approach score (m).
        heading_gated: Scale the heading score by the precise position score, so that heading counts only on station
            (against a cross current the vehicle must turn away from the target heading to hold position; an
            ungated heading score makes holding the heading and drifting a local optimum). False: the v1 reward.
        lost_distance: Distance (m) at which the episode fails.
        success_rms_distance: Episode success needs an RMS distance below this (m).
        success_radius: If set (m), episode success also needs the vehicle to have stayed within this 3-D distance
            of the target for ``hold_time`` s without a break (the first time it has is ``time_to_goal``, and
            earns the success bonus once). None (default): the RMS criterion alone.
        hold_time: Continuous time inside ``success_radius`` that counts as holding station (s, >= 0).
    """

    name = "station_keeping"
    observation_spec = (
        ObservationSpec("target_x_body", "target position ahead (body x)", "m / 10", _CLIP),
        ObservationSpec("target_y_body", "target position to starboard (body y)", "m / 10", _CLIP),
        ObservationSpec("target_depth_error", "target depth minus depth", "m / 5", _CLIP),
        ObservationSpec("heading_error_sin", "sine of target heading minus heading", "-", 1.0),
        ObservationSpec("heading_error_cos", "cosine of target heading minus heading", "-", 1.0),
        ObservationSpec("target_distance", "3-D distance to the target", "m / 10", _CLIP),
    )
    error_names = ("distance", "heading")
    success_terminates = False

    def __init__(self, depth_range: Sequence[float] = (5.0, 20.0), start_offset: float = 3.0,
                 start_depth_offset: float = 1.0, start_heading_error: float = 0.5,
                 position_tolerance: float = 1.0, heading_tolerance: float = 0.3, heading_weight: float = 0.25,
                 approach_weight: float = 0.5, approach_scale: float = 5.0, heading_gated: bool = True,
                 lost_distance: float = 25.0, success_rms_distance: float = 2.0,
                 success_radius: float | None = None, hold_time: float = 0.0) -> None:
        owner = "StationKeeping"
        self.depth_range = check_range(owner, "depth_range", depth_range, minimum=0.0)
        check_positive(owner, position_tolerance=position_tolerance, heading_tolerance=heading_tolerance,
                       lost_distance=lost_distance, success_rms_distance=success_rms_distance,
                       approach_scale=approach_scale)
        for key, value in (("start_offset", start_offset), ("start_depth_offset", start_depth_offset),
                           ("start_heading_error", start_heading_error), ("heading_weight", heading_weight),
                           ("approach_weight", approach_weight)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"{owner}: {key} must be a non-negative number, got {value!r}")
        self.start_offset, self.start_depth_offset = float(start_offset), float(start_depth_offset)
        self.start_heading_error, self.heading_weight = float(start_heading_error), float(heading_weight)
        self.approach_weight, self.approach_scale = float(approach_weight), float(approach_scale)
        if not isinstance(heading_gated, bool):
            raise ValueError(f"{owner}: heading_gated must be True or False, got {heading_gated!r}")
        self.heading_gated = heading_gated
        self.position_tolerance, self.heading_tolerance = float(position_tolerance), float(heading_tolerance)
        self.lost_distance, self.success_rms_distance = float(lost_distance), float(success_rms_distance)
        if success_radius is not None:
            check_positive(owner, success_radius=success_radius)
            success_radius = float(success_radius)
        if isinstance(hold_time, bool) or not (isinstance(hold_time, (int, float)) and math.isfinite(hold_time)
                                               and hold_time >= 0):
            raise ValueError(f"{owner}: hold_time must be a non-negative number of seconds, got {hold_time!r}")
        if hold_time and success_radius is None:
            raise ValueError(f"{owner}: hold_time needs success_radius (the radius to hold within)")
        self.success_radius, self.hold_time = success_radius, float(hold_time)

    def init_progress(self, ref: Mapping[str, Any], state: Sequence[float]) -> dict[str, Any]:
        """With ``success_radius``: when the current stay inside began (inf: outside) and whether it was held."""
        if self.success_radius is None:
            return {}
        d = math.sqrt((ref["target_x"] - state[0]) ** 2 + (ref["target_y"] - state[1]) ** 2
                      + (ref["target_z"] - state[2]) ** 2)
        return {"inside_since": 0.0 if d <= self.success_radius else math.inf, "held": 0.0}

    def sample(self, rng: np.random.Generator) -> tuple[tuple[float, ...], dict[str, Any]]:
        """Target pose, and a start near it, at rest."""
        zt = float(rng.uniform(*self.depth_range))
        psi_t = float(rng.uniform(-math.pi, math.pi))
        radius = float(rng.uniform(0.0, self.start_offset))
        bearing = float(rng.uniform(-math.pi, math.pi))
        z0 = zt + float(rng.uniform(-self.start_depth_offset, self.start_depth_offset))
        psi0 = wrap_angle(psi_t + float(rng.uniform(-self.start_heading_error, self.start_heading_error)))
        state = (radius * math.cos(bearing), radius * math.sin(bearing), max(z0, 0.5), psi0, 0.0, 0.0, 0.0, 0.0)
        return state, {"target_x": 0.0, "target_y": 0.0, "target_z": zt, "target_psi": psi_t}

    def evaluate(self, ops: Any, ref: Mapping[str, Any], prog: Mapping[str, Any], s: Sequence[Any],
                 t: Any) -> TaskStep:
        """Reward: ``P (1 + heading_weight H) + approach_weight exp(-d / approach_scale)`` (v2).

        ``P = exp(-(d / position_tolerance)^2)`` is the on-station score, ``H = exp(-(e_psi / heading_tolerance)^2)``
        the heading score; with ``heading_gated=False`` the heading score is added instead of gated, ``P +
        heading_weight H`` (v1, which with ``approach_weight=0`` is the whole v1 reward).
        """
        dx, dy, dz = ref["target_x"] - s[0], ref["target_y"] - s[1], ref["target_z"] - s[2]
        distance = ops.sqrt(dx * dx + dy * dy + dz * dz)
        ex, ey = body_frame_error(ops, dx, dy, s[3])
        e_psi = wrap_angle(ref["target_psi"] - s[3])
        on_station = ops.exp(-(distance / self.position_tolerance) ** 2)
        heading_score = self.heading_weight * ops.exp(-(e_psi / self.heading_tolerance) ** 2)
        reward = on_station * (1.0 + heading_score) if self.heading_gated else on_station + heading_score
        if self.approach_weight:
            reward = reward + self.approach_weight * ops.exp(-distance / self.approach_scale)
        obs = [
            ops.clip(ex / 10.0, -_CLIP, _CLIP),
            ops.clip(ey / 10.0, -_CLIP, _CLIP),
            ops.clip(dz / 5.0, -_CLIP, _CLIP),
            ops.sin(e_psi),
            ops.cos(e_psi),
            ops.minimum(distance / 10.0, _CLIP),
        ]
        if self.success_radius is None:
            return TaskStep(obs, reward, false_like(ops, distance), distance > self.lost_distance, (distance, e_psi),
                            {})
        inside = distance <= self.success_radius
        since = ops.where(inside, ops.minimum(prog["inside_since"], t), math.inf)
        held = inside & (t - since >= self.hold_time - 1e-9)
        success = held & (prog["held"] == 0.0)  # the event, once: the bonus is paid once
        progress = {"inside_since": since, "held": ops.where(held, 1.0, prog["held"])}
        return TaskStep(obs, reward, success, distance > self.lost_distance, (distance, e_psi), progress)

    def episode_success(self, ops: Any, reached: Any, failed: Any, rms_errors: Mapping[str, Any]) -> Any:
        """Success: no failure, an RMS distance below ``success_rms_distance`` (and the hold, if configured)."""
        ok = (failed == False) & (rms_errors["distance"] < self.success_rms_distance)  # noqa: E712
        return ok if self.success_radius is None else ok & reached

    # -- control-relevant definition ----------------------------------------------------------------------------
    #: Residual weights (squared in the cost); huber: distance (m) beyond which position costs grow linearly;
    #: terminal: the factor on the last stage (the MPC's generic default is 5).
    control_weights = MappingProxyType({"position": 4.0, "depth": 4.0, "heading": 2.0, "velocity": 4.0,
                                        "yaw_rate": 2.0, "huber": 3.0, "terminal": 20.0})
    # Why terminal 20: a 2 s horizon (N = 20) is short for holding a point with an unactuated sway, so the terminal
    # stage stands in for the cost-to-go. With the default 5, consecutive plans differed enough that one QP a step
    # cost +3-11 % over IPOPT (two QPs were needed); with 20 the optimum itself is 8.6 % cheaper in closed loop and
    # one QP a step is within 1.6 % of it (20 episodes x 100 steps, N = 20). At N = 40 the factor changes nothing.
    control_reference_names = ("target_x", "target_y", "target_z", "target_psi")

    def control_reference(self, ops: Any, ref: Mapping[str, Any], progress: dict[str, Any], state: Sequence[float],
                          t: float, horizon: int, dt: float, weights: Mapping[str, float]) -> list[list[Any]]:
        """The target pose at every stage, its heading unwrapped next to the vehicle's."""
        row = [ref["target_x"], ref["target_y"], ref["target_z"], unwrap_near(ref["target_psi"], state[3])]
        return [list(row) for _ in range(horizon + 1)]

    def control_residuals(self, ops: Any, x: Sequence[Any], u: Sequence[Any], ref_k: Sequence[Any],
                          weights: Mapping[str, float]) -> list[Any]:
        """Position (soft beyond ``huber``), depth, heading, body velocities and yaw rate."""
        w = {k: math.sqrt(v) for k, v in weights.items()}
        dx, dy, dz = ref_k[0] - x[0], ref_k[1] - x[1], ref_k[2] - x[2]
        scale = soft_position_scale(ops, dx * dx + dy * dy, w["position"], weights["huber"])
        return [scale * dx, scale * dy, w["depth"] * dz, *heading_residuals(ops, x[3] - ref_k[3], w["heading"]),
                w["velocity"] * x[4], w["velocity"] * x[5], w["yaw_rate"] * x[7]]
