"""Path following: track a piecewise-linear 3-D path (random, or a lawn-mower survey pattern)."""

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
    check_positive,
    check_range,
    heading_residuals,
    unwrap_near,
)

_CLIP = 5.0
PATH_KINDS = ("random", "lawnmower")


class PathFollowingTask(Task):
    """Follow the path through ``n_waypoints`` points; progress is the arc length covered.

    Args:
        path: ``"random"`` (segments of random length, turn and depth change) or ``"lawnmower"``
            (alternating survey legs and cross legs at constant depth).
        n_waypoints: Points of the path (>= 2); the episode succeeds past the end of the last segment.
        segment_length: Random-path segment length (m), uniform.
        max_turn: Random-path course change between segments (rad), uniform in +/- this.
        max_depth_change: Random-path depth change per segment (m), uniform in +/- this.
        depth_limits: Path depths are kept inside these (m).
        leg_length: Lawn-mower survey-leg length (m).
        leg_spacing: Lawn-mower spacing between legs (m).
        depth_range: Start depth (m), uniform.
        start_offset: Lateral offset of the start from the path (m), uniform in +/- this.
        start_heading_error: Start heading minus the first course (rad), uniform in +/- this.
        lost_distance: Cross-track or vertical error (m) at which the episode fails.
        cross_track_weight: Reward penalty per metre of cross-track error, per step.
        vertical_weight: Reward penalty per metre of vertical error, per step.
    """

    name = "path_following"
    observation_spec = (
        ObservationSpec("cross_track_error", "horizontal distance to the path, positive to its right", "m / 10", _CLIP),
        ObservationSpec("vertical_error", "depth minus path depth", "m / 5", _CLIP),
        ObservationSpec("along_track_remaining", "distance left on the current segment", "m / 20", _CLIP),
        ObservationSpec("course_error_sin", "sine of path course minus heading", "-", 1.0),
        ObservationSpec("course_error_cos", "cosine of path course minus heading", "-", 1.0),
        ObservationSpec("next_turn_sin", "sine of the course change at the segment end", "-", 1.0),
        ObservationSpec("next_turn_cos", "cosine of the course change at the segment end", "-", 1.0),
        ObservationSpec("path_remaining", "fraction of the path length still to cover", "-", 1.0),
    )
    error_names = ("cross_track", "vertical")
    table_keys = ("wx", "wy", "wz", "cum", "seg_length", "seg_course", "seg_turn")

    def __init__(self, path: str = "random", n_waypoints: int = 4, segment_length: Sequence[float] = (15.0, 25.0),
                 max_turn: float = 1.3, max_depth_change: float = 3.0, depth_limits: Sequence[float] = (2.0, 40.0),
                 leg_length: float = 20.0, leg_spacing: float = 8.0, depth_range: Sequence[float] = (5.0, 20.0),
                 start_offset: float = 3.0, start_heading_error: float = 1.0, lost_distance: float = 15.0,
                 cross_track_weight: float = 0.05, vertical_weight: float = 0.05) -> None:
        owner = "PathFollowing"
        if path not in PATH_KINDS:
            raise ValueError(f"{owner}: path must be one of {list(PATH_KINDS)}, got {path!r}")
        if not (isinstance(n_waypoints, int) and n_waypoints >= 2):
            raise ValueError(f"{owner}: n_waypoints must be an integer >= 2, got {n_waypoints!r}")
        self.path = path
        self.n_waypoints = n_waypoints
        self.segment_length = check_range(owner, "segment_length", segment_length, minimum=1e-3)
        self.depth_limits = check_range(owner, "depth_limits", depth_limits, minimum=0.0)
        self.depth_range = check_range(owner, "depth_range", depth_range, minimum=0.0)
        check_positive(owner, max_turn=max_turn, leg_length=leg_length, leg_spacing=leg_spacing,
                       lost_distance=lost_distance)
        for key, value in (("max_depth_change", max_depth_change), ("start_offset", start_offset),
                           ("start_heading_error", start_heading_error), ("cross_track_weight", cross_track_weight),
                           ("vertical_weight", vertical_weight)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"{owner}: {key} must be a non-negative number, got {value!r}")
        self.max_turn, self.max_depth_change = float(max_turn), float(max_depth_change)
        self.leg_length, self.leg_spacing = float(leg_length), float(leg_spacing)
        self.start_offset, self.start_heading_error = float(start_offset), float(start_heading_error)
        self.lost_distance = float(lost_distance)
        self.cross_track_weight, self.vertical_weight = float(cross_track_weight), float(vertical_weight)

    @property
    def table_length(self) -> int:
        """Number of path points."""
        return self.n_waypoints

    def sample(self, rng: np.random.Generator) -> tuple[tuple[float, ...], dict[str, Any]]:
        """The path, and a start near its beginning."""
        z0 = float(rng.uniform(*self.depth_range))
        course = float(rng.uniform(-math.pi, math.pi))
        first_course = course
        xs, ys, zs = [0.0], [0.0], [z0]
        side = 1.0 if rng.uniform() < 0.5 else -1.0
        for k in range(self.n_waypoints - 1):
            if self.path == "random":
                if k > 0:
                    course += float(rng.uniform(-self.max_turn, self.max_turn))
                length = float(rng.uniform(*self.segment_length))
                depth = zs[-1] + float(rng.uniform(-self.max_depth_change, self.max_depth_change))
                depth = min(max(depth, self.depth_limits[0]), self.depth_limits[1])
                leg_course = course
            else:  # lawn-mower: leg, cross leg, reversed leg, cross leg (same side), ...
                if k % 2 == 0:
                    leg_course = first_course + (math.pi if (k // 2) % 2 else 0.0)
                    length = self.leg_length
                else:
                    leg_course = first_course + side * 0.5 * math.pi
                    length = self.leg_spacing
                depth = z0
            xs.append(xs[-1] + length * math.cos(leg_course))
            ys.append(ys[-1] + length * math.sin(leg_course))
            zs.append(depth)
        cum = [0.0]
        for k in range(self.n_waypoints - 1):
            cum.append(cum[-1] + math.hypot(xs[k + 1] - xs[k], ys[k + 1] - ys[k]))
        offset = float(rng.uniform(-self.start_offset, self.start_offset))
        psi0 = wrap_angle(first_course + float(rng.uniform(-self.start_heading_error, self.start_heading_error)))
        x0, y0 = -offset * math.sin(first_course), offset * math.cos(first_course)
        # per-segment geometry, computed once per episode (padded to the table length with the last segment)
        lengths = [math.hypot(xs[k + 1] - xs[k], ys[k + 1] - ys[k]) for k in range(self.n_waypoints - 1)]
        courses = [math.atan2(ys[k + 1] - ys[k], xs[k + 1] - xs[k]) for k in range(self.n_waypoints - 1)]
        turns = [courses[k + 1] - courses[k] for k in range(self.n_waypoints - 2)] + [0.0]
        ref = {"wx": tuple(xs), "wy": tuple(ys), "wz": tuple(zs), "cum": tuple(cum), "total_length": cum[-1],
               "seg_length": tuple(lengths + lengths[-1:]), "seg_course": tuple(courses + courses[-1:]),
               "seg_turn": tuple([*turns, 0.0])}
        return (x0, y0, z0, psi0, 0.3, 0.0, 0.0, 0.0), ref

    def init_progress(self, ref: Mapping[str, Any], state: Sequence[float]) -> dict[str, Any]:
        """Start on segment 0 at the projection of the start point."""
        tx, ty = ref["wx"][1] - ref["wx"][0], ref["wy"][1] - ref["wy"][0]
        length = math.hypot(tx, ty)
        along = ((state[0] - ref["wx"][0]) * tx + (state[1] - ref["wy"][0]) * ty) / length
        return {"segment": 0, "arc": min(max(along, 0.0), length)}

    def evaluate(self, ops: Any, ref: Mapping[str, Any], prog: Mapping[str, Any], s: Sequence[Any],
                 t: Any) -> TaskStep:
        """Reward: arc length gained minus cross-track and vertical error penalties."""
        k = prog["segment"]
        last = self.n_waypoints - 2
        ax, ay, az = ops.take(ref["wx"], k), ops.take(ref["wy"], k), ops.take(ref["wz"], k)
        length = ops.take(ref["seg_length"], k)
        course = ops.take(ref["seg_course"], k)
        tx, ty = ops.cos(course), ops.sin(course)  # unit direction of the segment
        tz = ops.take(ref["wz"], k + 1) - az
        rx, ry = s[0] - ax, s[1] - ay
        along = rx * tx + ry * ty
        cross = ry * tx - rx * ty
        fraction = ops.clip(along / length, 0.0, 1.0)
        vertical = s[2] - (az + fraction * tz)
        course_error = course - s[3]
        has_next = k < last
        turn = ops.take(ref["seg_turn"], k)
        arc = ops.take(ref["cum"], k) + ops.clip(along, 0.0, length)
        passed_end = along >= length
        success = passed_end & (k == last)
        new_segment = k + (passed_end & has_next)
        obs = [
            ops.clip(cross / 10.0, -_CLIP, _CLIP),
            ops.clip(vertical / 5.0, -_CLIP, _CLIP),
            ops.clip((length - along) / 20.0, -_CLIP, _CLIP),
            ops.sin(course_error),
            ops.cos(course_error),
            ops.sin(turn),
            ops.cos(turn),
            ops.clip(1.0 - arc / ref["total_length"], 0.0, 1.0),
        ]
        abs_cross, abs_vertical = ops.abs(cross), ops.abs(vertical)
        reward = (arc - prog["arc"]) - self.cross_track_weight * ops.minimum(abs_cross, 10.0) \
            - self.vertical_weight * ops.minimum(abs_vertical, 10.0)
        return TaskStep(
            observation=obs,
            reward=reward,
            success=success,
            failure=(abs_cross > self.lost_distance) | (abs_vertical > self.lost_distance),
            errors=(cross, vertical),
            progress={"segment": new_segment, "arc": arc},
        )

    # -- path geometry for controllers (floats, one vehicle) -----------------------------------------------------
    def locate(self, ref: Mapping[str, Any], segment: int, x: float, y: float) -> tuple[int, float, float]:
        """Active segment, along-track and cross-track position (m) of ``(x, y)``, starting from ``segment``.

        The segment advances past its end exactly as in :meth:`evaluate` (using the per-episode ``seg_length`` and
        ``seg_course`` tables), so a controller's bookkeeping matches the env's.
        """
        last = self.n_waypoints - 2
        while True:
            course = ref["seg_course"][segment]
            tx, ty = math.cos(course), math.sin(course)
            rx, ry = x - ref["wx"][segment], y - ref["wy"][segment]
            along = rx * tx + ry * ty
            if along >= ref["seg_length"][segment] and segment < last:
                segment += 1
                continue
            return segment, along, ry * tx - rx * ty

    # -- control-relevant definition ----------------------------------------------------------------------------
    #: cross_track/along_track/depth/course/speed/yaw_rate: residual weights (squared in the cost) on the position
    #: across and along the path relative to a reference point moving along it, the depth, the course and the surge
    #: speed; cruise_speed (m/s): the reference point's speed and the speed reference; lead (m): the point's lead.
    control_weights = MappingProxyType({"cross_track": 4.0, "along_track": 1.0, "depth": 2.0, "course": 10.0,
                                        "speed": 5.0, "yaw_rate": 2.0, "cruise_speed": 0.9, "lead": 1.0})
    control_reference_names = ("x_ref", "y_ref", "z_ref", "course")

    def control_reference(self, ops: Any, ref: Mapping[str, Any], progress: dict[str, Any], state: Sequence[float],
                          t: float, horizon: int, dt: float, weights: Mapping[str, float]) -> list[list[Any]]:
        """A point moving along the path at ``cruise_speed`` from ``lead`` m ahead of the vehicle's projection.

        Beyond a segment's end the point continues on the next segment (past the path's end: straight on), its
        course is the segment's, unwrapped next to the vehicle's heading.
        """
        k, along, _ = self.locate(ref, int(progress.get("segment", 0)), state[0], state[1])
        progress["segment"] = k
        cum, lengths, courses = ref["cum"], ref["seg_length"], ref["seg_course"]
        last = self.n_waypoints - 2
        s0 = cum[k] + min(max(along, 0.0), lengths[k]) + weights["lead"]
        rows = []
        for i in range(horizon + 1):
            s = min(max(s0 + weights["cruise_speed"] * dt * i, 0.0), cum[last + 1] + 10.0)
            seg = k
            while seg < last and s >= cum[seg + 1]:
                seg += 1
            frac = (s - cum[seg]) / lengths[seg]
            c = courses[seg]
            z = ref["wz"][seg] + min(max(frac, 0.0), 1.0) * (ref["wz"][seg + 1] - ref["wz"][seg])
            rows.append([ref["wx"][seg] + (s - cum[seg]) * math.cos(c), ref["wy"][seg] + (s - cum[seg]) * math.sin(c),
                         z, unwrap_near(c, state[3])])
        return rows

    def control_residuals(self, ops: Any, x: Sequence[Any], u: Sequence[Any], ref_k: Sequence[Any],
                          weights: Mapping[str, float]) -> list[Any]:
        """Cross- and along-track offset from the reference point, depth, course, surge speed and yaw rate."""
        w = {k: math.sqrt(v) for k, v in weights.items()}
        c, s = ops.cos(ref_k[3]), ops.sin(ref_k[3])
        dx, dy = x[0] - ref_k[0], x[1] - ref_k[1]
        return [w["cross_track"] * (dy * c - dx * s), w["along_track"] * (dx * c + dy * s),
                w["depth"] * (x[2] - ref_k[2]), *heading_residuals(ops, x[3] - ref_k[3], w["course"]),
                w["speed"] * (x[4] - weights["cruise_speed"]), w["yaw_rate"] * x[7]]
