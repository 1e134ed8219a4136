"""Waypoint: reach a 3-D goal position from a random start pose; heading free."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any

import numpy as np

from auv_env.tasks.base import (
    ObservationSpec,
    Task,
    TaskStep,
    check_positive,
    check_range,
    soft_position_scale,
)

_POS = 20.0  # m, position scale of the observation
_CLIP = 5.0


class WaypointTask(Task):
    """Reach ``goal`` within ``success_radius``.

    Args:
        distance_range: Horizontal start-goal distance (m), uniform.
        depth_range: Start depth (m), uniform.
        goal_depth_change: Goal depth minus start depth (m), uniform; the goal depth is limited to
            ``goal_depth_limits``.
        goal_depth_limits: Allowed goal depths (m).
        success_radius: Distance to the goal that counts as reached (m).
        lost_margin: The episode fails when the distance exceeds the initial one by this much (m).
        initial_speed: Initial surge speed (m/s), uniform.
    """

    name = "waypoint"
    observation_spec = (
        ObservationSpec("goal_x_body", "goal position ahead of the vehicle (body x)", "m / 20", _CLIP),
        ObservationSpec("goal_y_body", "goal position to starboard (body y)", "m / 20", _CLIP),
        ObservationSpec("goal_depth_error", "goal depth minus depth", "m / 10", _CLIP),
        ObservationSpec("goal_distance", "3-D distance to the goal", "m / 20", _CLIP),
        ObservationSpec("goal_bearing_sin", "sine of the goal bearing relative to the heading", "-", 1.0),
        ObservationSpec("goal_bearing_cos", "cosine of the goal bearing relative to the heading", "-", 1.0),
    )
    error_names = ("distance",)
    # The RMS distance to a goal is set mostly by how far away the goal starts (10-30 m), the same for every
    # controller on a seed; how soon it is reached is what differs.
    comparison_metric = "time_to_goal"

    def __init__(self, distance_range: Sequence[float] = (10.0, 30.0), depth_range: Sequence[float] = (5.0, 20.0),
                 goal_depth_change: Sequence[float] = (-5.0, 5.0), goal_depth_limits: Sequence[float] = (2.0, 40.0),
                 success_radius: float = 1.0, lost_margin: float = 20.0,
                 initial_speed: Sequence[float] = (0.0, 0.5)) -> None:
        owner = "Waypoint"
        self.distance_range = check_range(owner, "distance_range", distance_range, minimum=0.0)
        self.depth_range = check_range(owner, "depth_range", depth_range, minimum=0.0)
        self.goal_depth_change = check_range(owner, "goal_depth_change", goal_depth_change)
        self.goal_depth_limits = check_range(owner, "goal_depth_limits", goal_depth_limits, minimum=0.0)
        self.initial_speed = check_range(owner, "initial_speed", initial_speed)
        check_positive(owner, success_radius=success_radius, lost_margin=lost_margin)
        self.success_radius = float(success_radius)
        self.lost_margin = float(lost_margin)

    def sample(self, rng: np.random.Generator) -> tuple[tuple[float, ...], dict[str, Any]]:
        """Start pose and goal."""
        z0 = float(rng.uniform(*self.depth_range))
        psi0 = float(rng.uniform(-math.pi, math.pi))
        u0 = float(rng.uniform(*self.initial_speed))
        distance = float(rng.uniform(*self.distance_range))
        bearing = float(rng.uniform(-math.pi, math.pi))
        gz = min(max(z0 + float(rng.uniform(*self.goal_depth_change)), self.goal_depth_limits[0]),
                 self.goal_depth_limits[1])
        gx, gy = distance * math.cos(bearing), distance * math.sin(bearing)
        ref = {"goal_x": gx, "goal_y": gy, "goal_z": gz, "initial_distance": math.sqrt(distance**2 + (gz - z0) ** 2)}
        return (0.0, 0.0, z0, psi0, u0, 0.0, 0.0, 0.0), ref

    def init_progress(self, ref: Mapping[str, Any], state: Sequence[float]) -> dict[str, Any]:
        """Distance at the start."""
        return {"distance": ref["initial_distance"]}

    def evaluate(self, ops: Any, ref: Mapping[str, Any], prog: Mapping[str, Any], s: Sequence[Any],
                 t: Any) -> TaskStep:
        """Reward: metres of progress towards the goal this step."""
        dx, dy, dz = ref["goal_x"] - s[0], ref["goal_y"] - s[1], ref["goal_z"] - s[2]
        distance = ops.sqrt(dx * dx + dy * dy + dz * dz)
        c, sn = ops.cos(s[3]), ops.sin(s[3])
        ex, ey = c * dx + sn * dy, c * dy - sn * dx  # body frame
        horizontal = ops.maximum(ops.hypot(ex, ey), 1e-9)
        obs = [
            ops.clip(ex / _POS, -_CLIP, _CLIP),
            ops.clip(ey / _POS, -_CLIP, _CLIP),
            ops.clip(dz / 10.0, -_CLIP, _CLIP),
            ops.minimum(distance / _POS, _CLIP),
            ey / horizontal,
            ex / horizontal,
        ]
        return TaskStep(
            observation=obs,
            reward=prog["distance"] - distance,
            success=distance < self.success_radius,
            failure=distance > ref["initial_distance"] + self.lost_margin,
            errors=(distance,),
            progress={"distance": distance},
        )

    # -- control-relevant definition ----------------------------------------------------------------------------
    #: position/depth/sway/yaw_rate: residual weights (squared in the cost); bearing: weight of the goal bearing,
    #: faded out inside ~2 m where the heading is free; huber: distance (m) beyond which position costs grow linearly.
    control_weights = MappingProxyType({"position": 2.0, "depth": 2.0, "bearing": 20.0, "sway": 2.0, "yaw_rate": 2.0,
                                        "huber": 5.0})
    control_reference_names = ("goal_x", "goal_y", "goal_z")

    def control_reference(self, ops: Any, ref: Mapping[str, Any], progress: dict[str, Any], state: Sequence[float],
                          t: float, horizon: int, dt: float, weights: Mapping[str, float]) -> list[list[Any]]:
        """The goal at every stage."""
        return [[ref["goal_x"], ref["goal_y"], ref["goal_z"]] for _ in range(horizon + 1)]

    def control_residuals(self, ops: Any, x: Sequence[Any], u: Sequence[Any], ref_k: Sequence[Any],
                          weights: Mapping[str, float]) -> list[Any]:
        """Horizontal position (soft beyond ``huber``), depth, goal bearing, sway speed and yaw rate."""
        w = {k: math.sqrt(v) for k, v in weights.items()}
        dx, dy, dz = ref_k[0] - x[0], ref_k[1] - x[1], ref_k[2] - x[2]
        q = dx * dx + dy * dy
        scale = soft_position_scale(ops, q, w["position"], weights["huber"])
        norm = ops.sqrt(q + 1.0)
        cos_b = (ops.cos(x[3]) * dx + ops.sin(x[3]) * dy) / norm
        sin_b = (ops.cos(x[3]) * dy - ops.sin(x[3]) * dx) / norm
        fade = ops.sqrt(q / (q + 4.0)) * w["bearing"]
        return [scale * dx, scale * dy, w["depth"] * dz, fade * (1.0 - cos_b), fade * sin_b, w["sway"] * x[5],
                w["yaw_rate"] * x[7]]
