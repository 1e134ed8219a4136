"""Depth, heading and surge-speed tracking: the classic autopilot problem."""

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
    false_like,
    heading_residuals,
    unwrap_near,
)

_CLIP = 5.0


class DepthHeadingTask(Task):
    """Track piecewise references for depth, heading and surge speed.

    The episode is split into ``n_segments`` segments of ``segment_duration`` s. At each segment start the
    references move to new targets, either as a step or smoothly (a raised-cosine blend over
    ``blend_time`` s), chosen per segment with probability ``smooth_probability``.

    Args:
        n_segments: Number of reference segments (>= 1); after the last one the references hold.
        segment_duration: Duration of each segment (s).
        blend_time: Duration of a smooth transition (s).
        smooth_probability: Probability that a transition is smooth rather than a step.
        depth_range: Start depth (m), uniform.
        depth_limits: Depth references are kept inside these (m).
        max_depth_change: Depth-reference change per segment (m), uniform in +/- this.
        max_heading_change: Heading-reference change per segment (rad), uniform in +/- this.
        speed_range: Surge-speed reference (m/s), uniform.
        depth_tolerance: Depth error scale of the reward (m).
        heading_tolerance: Heading error scale of the reward (rad).
        speed_tolerance: Speed error scale of the reward (m/s).
        approach_weight: Weight of a dense depth score ``exp(-|e_z| / approach_scale)`` added to the reward: the
            Gaussian depth score is flat beyond ~1 m, and reference steps are up to 5 m (0: none, the v1 reward).
        approach_scale: Depth error scale of the approach score (m).
        success_rms_depth: Episode success needs an RMS depth error below this (m). Depth steps of up to 5 m at
            the 0.48 m/s the heave thrusters allow already cost about 1 m RMS, hence 1.5 m.
        success_rms_heading: ... and an RMS heading error below this (rad).
        preview_times: Look-ahead times (s) of the reference preview in the observation: for each ``tau`` the
            changes of the depth, heading and speed references between ``t`` and ``t + tau`` (the schedule is the
            mission plan, known in advance; the MPC predicts over it, so a policy gets the same look-ahead).
            ``()``: no preview (v2 and earlier).
    """

    name = "depth_heading"
    #: Observation components without the preview (an instance's ``observation_spec`` appends the preview's).
    observation_spec = (
        ObservationSpec("depth_error", "depth reference minus depth", "m / 5", _CLIP),
        ObservationSpec("heading_error_sin", "sine of heading reference minus heading", "-", 1.0),
        ObservationSpec("heading_error_cos", "cosine of heading reference minus heading", "-", 1.0),
        ObservationSpec("speed_error", "surge-speed reference minus surge speed", "(m/s) / 0.5", _CLIP),
        ObservationSpec("speed_reference", "surge-speed reference", "m/s", _CLIP),
    )
    error_names = ("depth", "heading", "speed")
    success_terminates = False
    table_keys = ("z_ref", "psi_ref", "u_ref", "smooth")

    def __init__(self, n_segments: int = 6, segment_duration: float = 20.0, blend_time: float = 8.0,
                 smooth_probability: float = 0.5, depth_range: Sequence[float] = (5.0, 20.0),
                 depth_limits: Sequence[float] = (2.0, 40.0), max_depth_change: float = 5.0,
                 max_heading_change: float = 1.6, speed_range: Sequence[float] = (0.3, 0.9),
                 depth_tolerance: float = 0.5, heading_tolerance: float = 0.2, speed_tolerance: float = 0.1,
                 success_rms_depth: float = 1.5, success_rms_heading: float = 0.35, approach_weight: float = 0.5,
                 approach_scale: float = 2.0, preview_times: Sequence[float] = (1.0, 2.0, 4.0)) -> None:
        owner = "DepthHeading"
        if not (isinstance(n_segments, int) and n_segments >= 1):
            raise ValueError(f"{owner}: n_segments must be an integer >= 1, got {n_segments!r}")
        check_positive(owner, segment_duration=segment_duration, blend_time=blend_time,
                       max_depth_change=max_depth_change, max_heading_change=max_heading_change,
                       depth_tolerance=depth_tolerance, heading_tolerance=heading_tolerance,
                       speed_tolerance=speed_tolerance, success_rms_depth=success_rms_depth,
                       success_rms_heading=success_rms_heading, approach_scale=approach_scale)
        if isinstance(approach_weight, bool) or not (isinstance(approach_weight, (int, float))
                                                     and math.isfinite(approach_weight) and approach_weight >= 0):
            raise ValueError(f"{owner}: approach_weight must be a non-negative number, got {approach_weight!r}")
        self.approach_weight, self.approach_scale = float(approach_weight), float(approach_scale)
        if not 0.0 <= smooth_probability <= 1.0:
            raise ValueError(f"{owner}: smooth_probability must lie in [0, 1], got {smooth_probability!r}")
        self.n_segments = n_segments
        self.segment_duration, self.blend_time = float(segment_duration), float(blend_time)
        self.smooth_probability = float(smooth_probability)
        self.depth_range = check_range(owner, "depth_range", depth_range, minimum=0.0)
        self.depth_limits = check_range(owner, "depth_limits", depth_limits, minimum=0.0)
        self.speed_range = check_range(owner, "speed_range", speed_range)
        self.max_depth_change, self.max_heading_change = float(max_depth_change), float(max_heading_change)
        self.depth_tolerance, self.heading_tolerance = float(depth_tolerance), float(heading_tolerance)
        self.speed_tolerance = float(speed_tolerance)
        self.success_rms_depth, self.success_rms_heading = float(success_rms_depth), float(success_rms_heading)
        if isinstance(preview_times, (str, bytes)) or not isinstance(preview_times, Sequence):
            raise ValueError(f"{owner}: preview_times must be a sequence of times (s), got {preview_times!r}")
        times = []
        for tau in preview_times:
            if isinstance(tau, bool) or not (isinstance(tau, (int, float)) and math.isfinite(tau) and tau > 0):
                raise ValueError(f"{owner}: preview_times must hold positive finite times (s), got {preview_times!r}")
            times.append(float(tau))
        if times != sorted(set(times)):
            raise ValueError(f"{owner}: preview_times must be strictly increasing, got {preview_times!r}")
        self.preview_times = tuple(times)
        self.observation_spec = DepthHeadingTask.observation_spec + tuple(
            spec for tau in self.preview_times for spec in (
                ObservationSpec(f"depth_reference_change_{tau:g}s", f"depth reference at t + {tau:g} s minus now",
                                "m / 5", _CLIP),
                ObservationSpec(f"heading_reference_change_{tau:g}s",
                                f"heading reference at t + {tau:g} s minus now (unwrapped)", "rad / pi", _CLIP),
                ObservationSpec(f"speed_reference_change_{tau:g}s", f"speed reference at t + {tau:g} s minus now",
                                "(m/s) / 0.5", _CLIP)))

    @property
    def table_length(self) -> int:
        """Initial values plus one target per segment."""
        return self.n_segments + 1

    def sample(self, rng: np.random.Generator) -> tuple[tuple[float, ...], dict[str, Any]]:
        """Start state and the reference schedule (entry 0 holds the start values)."""
        z0 = float(rng.uniform(*self.depth_range))
        psi0 = float(rng.uniform(-math.pi, math.pi))
        u0 = float(rng.uniform(*self.speed_range))
        zs, psis, us, smooth = [z0], [psi0], [u0], [0.0]
        for _ in range(self.n_segments):
            zs.append(min(max(zs[-1] + float(rng.uniform(-self.max_depth_change, self.max_depth_change)),
                              self.depth_limits[0]), self.depth_limits[1]))
            psis.append(psis[-1] + float(rng.uniform(-self.max_heading_change, self.max_heading_change)))
            us.append(float(rng.uniform(*self.speed_range)))
            smooth.append(1.0 if rng.uniform() < self.smooth_probability else 0.0)
        ref = {"z_ref": tuple(zs), "psi_ref": tuple(psis), "u_ref": tuple(us), "smooth": tuple(smooth)}
        return (0.0, 0.0, z0, psi0, u0, 0.0, 0.0, 0.0), ref

    def references(self, ops: Any, ref: Mapping[str, Any], t: Any) -> tuple[Any, Any, Any]:
        """Depth (m), heading (rad, unwrapped) and surge-speed (m/s) references at time ``t`` (generic)."""
        k = ops.to_int(ops.minimum(t / self.segment_duration, float(self.n_segments) - 1e-9))
        tau = t - k * self.segment_duration
        smooth = ops.take(ref["smooth"], k + 1)
        blend = 0.5 * (1.0 - ops.cos(math.pi * ops.minimum(tau / self.blend_time, 1.0)))
        b = smooth * blend + (1.0 - smooth)
        out = []
        for key in ("z_ref", "psi_ref", "u_ref"):
            start = ops.take(ref[key], k)
            out.append(start + b * (ops.take(ref[key], k + 1) - start))
        return out[0], out[1], out[2]

    def evaluate(self, ops: Any, ref: Mapping[str, Any], prog: Mapping[str, Any], s: Sequence[Any],
                 t: Any) -> TaskStep:
        """Reward: the mean of Gaussian scores of the depth, heading and speed errors, plus the approach score.

        ``(exp(-(e_z/depth_tolerance)^2) + exp(-(e_psi/heading_tolerance)^2) + exp(-(e_u/speed_tolerance)^2)) / 3
        + approach_weight exp(-|e_z| / approach_scale)``.
        """
        z_ref, psi_ref, u_ref = self.references(ops, ref, t)
        e_z = z_ref - s[2]
        e_psi = wrap_angle(psi_ref - s[3])
        e_u = u_ref - s[4]
        reward = (ops.exp(-(e_z / self.depth_tolerance) ** 2) + ops.exp(-(e_psi / self.heading_tolerance) ** 2)
                  + ops.exp(-(e_u / self.speed_tolerance) ** 2)) / 3.0
        if self.approach_weight:
            reward = reward + self.approach_weight * ops.exp(-ops.abs(e_z) / self.approach_scale)
        obs = [
            ops.clip(e_z / 5.0, -_CLIP, _CLIP),
            ops.sin(e_psi),
            ops.cos(e_psi),
            ops.clip(e_u / 0.5, -_CLIP, _CLIP),
            ops.clip(u_ref, -_CLIP, _CLIP),
        ]
        for tau in self.preview_times:
            z_ahead, psi_ahead, u_ahead = self.references(ops, ref, t + tau)
            obs += [ops.clip((z_ahead - z_ref) / 5.0, -_CLIP, _CLIP),
                    ops.clip((psi_ahead - psi_ref) / math.pi, -_CLIP, _CLIP),
                    ops.clip((u_ahead - u_ref) / 0.5, -_CLIP, _CLIP)]
        never = false_like(ops, e_z)
        return TaskStep(obs, reward, never, never, (e_z, e_psi, e_u), {})

    def episode_success(self, ops: Any, reached: Any, failed: Any, rms_errors: Mapping[str, Any]) -> Any:
        """Success: no failure and RMS depth and heading errors under the thresholds."""
        return (failed == False) & (rms_errors["depth"] < self.success_rms_depth) & (  # noqa: E712
            rms_errors["heading"] < self.success_rms_heading)

    # -- control-relevant definition ----------------------------------------------------------------------------
    #: Residual weights (squared in the cost).
    control_weights = MappingProxyType({"depth": 4.0, "heading": 40.0, "speed": 60.0, "yaw_rate": 1.0})
    control_reference_names = ("z_ref", "psi_ref", "u_ref")

    def control_reference(self, ops: Any, ref: Mapping[str, Any], progress: dict[str, Any], state: Sequence[float],
                          t: float, horizon: int, dt: float, weights: Mapping[str, float]) -> list[list[Any]]:
        """The scheduled references at the prediction times (known in advance), heading unwrapped stage by stage."""
        rows, psi_prev = [], state[3]
        for k in range(horizon + 1):
            z_r, psi_r, u_r = self.references(ops, ref, t + k * dt)
            psi_prev = unwrap_near(psi_r, psi_prev)
            rows.append([z_r, psi_prev, u_r])
        return rows

    def control_residuals(self, ops: Any, x: Sequence[Any], u: Sequence[Any], ref_k: Sequence[Any],
                          weights: Mapping[str, float]) -> list[Any]:
        """Depth, heading, surge speed and yaw rate."""
        w = {k: math.sqrt(v) for k, v in weights.items()}
        return [w["depth"] * (x[2] - ref_k[0]), *heading_residuals(ops, x[3] - ref_k[1], w["heading"]),
                w["speed"] * (x[4] - ref_k[2]), w["yaw_rate"] * x[7]]
