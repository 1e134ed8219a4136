"""Rendering: a top view (track, goal/path/target, vehicle outline and heading) and depth over time.

Frames are drawn with matplotlib's Agg canvas (no display needed) and returned as ``(H, W, 3)`` uint8.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

FRAME_SIZE = (960, 480)  # width, height in pixels


def _figure() -> tuple[Any, Any, Any]:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    width, height = FRAME_SIZE
    fig = Figure(figsize=(width / 100, height / 100), dpi=100)
    canvas = FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1, 1.3]})
    return fig, canvas, axes


def vehicle_outline(x: float, y: float, psi: float, length: float, width: float) -> np.ndarray:
    """Corners (east, north) of a pointed hull outline at NED position (x, y) and heading psi."""
    body = np.array([[0.5, 0.0], [0.3, 0.5], [-0.5, 0.5], [-0.5, -0.5], [0.3, -0.5], [0.5, 0.0]])
    body = body * np.array([length, width])
    c, s = math.cos(psi), math.sin(psi)
    north = x + c * body[:, 0] - s * body[:, 1]
    east = y + s * body[:, 0] + c * body[:, 1]
    return np.column_stack([east, north])


def render_frame(history: Sequence[Sequence[float]], times: Sequence[float], task_name: str,
                 ref: Mapping[str, Any], length: float, width: float, depth_reference: Sequence[float] | None = None,
                 title: str = "") -> np.ndarray:
    """Draw one frame.

    Args:
        history: States ``[x, y, z, psi, ...]`` since the reset (at least one).
        times: Their times (s).
        task_name: Which reference to draw (``waypoint``, ``path_following``, ``station_keeping``, ...).
        ref: The task reference (goal, path waypoints, target).
        length: Vehicle length (m) for the outline (drawn at least 1/40 of the view).
        width: Vehicle width (m).
        depth_reference: Optional depth reference at each time.
        title: Figure title.
    """
    fig, canvas, (top, side) = _figure()
    states = np.asarray(history, dtype=float)
    top.plot(states[:, 1], states[:, 0], color="tab:blue", lw=1.5, label="track")
    points = [states[:, :2]]
    if task_name in ("waypoint",):
        top.plot(ref["goal_y"], ref["goal_x"], marker="*", ms=14, color="tab:red", ls="none", label="goal")
        points.append(np.array([[ref["goal_x"], ref["goal_y"]]]))
    elif task_name == "station_keeping":
        top.plot(ref["target_y"], ref["target_x"], marker="+", ms=16, mew=2, color="tab:red", ls="none",
                 label="target")
        points.append(np.array([[ref["target_x"], ref["target_y"]]]))
    elif task_name == "path_following":
        wx, wy = np.asarray(ref["wx"]), np.asarray(ref["wy"])
        top.plot(wy, wx, "o--", color="tab:red", lw=1, ms=4, label="path")
        points.append(np.column_stack([wx, wy]))
    allp = np.vstack(points)
    span = max(float(np.ptp(allp[:, 0])), float(np.ptp(allp[:, 1])), 5.0)
    scale = max(1.0, span / 40.0 / max(length, 1e-3))
    x, y, _, psi = states[-1, :4]
    outline = vehicle_outline(x, y, psi, length * scale, width * scale)
    top.fill(outline[:, 0], outline[:, 1], color="tab:orange", alpha=0.9, label="vehicle")
    top.arrow(y, x, 0.08 * span * math.sin(psi), 0.08 * span * math.cos(psi), width=0.006 * span, color="k")
    top.set(xlabel="east y (m)", ylabel="north x (m)", title="top view", aspect="equal")
    top.legend(loc="upper right", fontsize=7)
    top.grid(alpha=0.3)
    side.plot(times, states[:, 2], color="tab:blue", label="depth")
    if depth_reference is not None:
        side.plot(times, depth_reference, color="tab:red", ls="--", label="reference")
    elif task_name == "waypoint":
        side.axhline(ref["goal_z"], color="tab:red", ls="--", label="goal depth")
    elif task_name == "station_keeping":
        side.axhline(ref["target_z"], color="tab:red", ls="--", label="target depth")
    side.invert_yaxis()
    side.set(xlabel="time (s)", ylabel="depth z (m)", title="depth")
    side.legend(loc="upper right", fontsize=7)
    side.grid(alpha=0.3)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    canvas.draw()
    frame = np.asarray(canvas.buffer_rgba())[..., :3].copy()
    return frame
