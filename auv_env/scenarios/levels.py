"""Named difficulty levels: one documented table per task that sets every stressor.

``gym.make(id, scenario=LEVEL)`` starts from ``level_table(id, LEVEL)`` and lets explicit keywords override
single entries (``gym.make(id, scenario="hard", delay=0)``); the resolved values are in ``info["scenario"]`` and
``env.unwrapped.simulation.describe()["scenario"]``. ``"nominal"`` is every default, i.e. the behaviour of the
v0 environments without the keyword. The table (:data:`TABLE`, printed by :func:`markdown_table`):

* ``current``: Gauss-Markov speed and direction (random mean direction per episode; ``direction_std`` is the
  drift about it), the extreme level adds a step change (+0.1 m/s and a 60 deg turn at a random time);
* ``disturbance``: OU sway force (std, N; 5 s correlation);
* ``mismatch``: log-uniform coefficient factors ``x[1/k, k]`` (:mod:`auv_env.scenarios.mismatch`);
* ``loads``: constant unknown surge/heave/yaw loads up to a fraction of each axis' authority
  (:mod:`auv_env.scenarios.loads`);
* ``thruster_faults``: :mod:`auv_env.scenarios.faults`; ``navigation``: :mod:`auv_env.sensing` presets;
* ``delay``: control steps between an action and its effect;
* ``waves`` (DepthHeading only: the task that lives in the wave zone's depth range): JONSWAP sea states;
* task tightness: success radius / tube / RMS thresholds / hold time per task.

The values come from the issue's starting table, calibrated with ``python benchmarks/calibrate_levels.py``
(see the README's calibration table for what each level does to NMPC and LOS/PID).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from typing import Any

LEVELS: tuple[str, ...] = ("nominal", "moderate", "hard", "extreme")
TASK_NAMES: tuple[str, ...] = ("waypoint", "path_following", "depth_heading", "station_keeping")
#: Keywords a level sets besides the task options.
STRESSOR_KEYS: tuple[str, ...] = ("current", "disturbance", "waves", "mismatch", "loads", "thruster_faults",
                                  "navigation", "delay")
_ID_TO_TASK = {"Waypoint": "waypoint", "PathFollowing": "path_following", "DepthHeading": "depth_heading",
               "StationKeeping": "station_keeping"}
_DEG = math.pi / 180.0


def _current(mean: float, high: float, direction_std_deg: float, step: bool = False) -> dict[str, Any]:
    spec: dict[str, Any] = {"kind": "gauss_markov", "mean_speed": mean, "speed_std": 0.05, "speed_bounds": (0.0, high),
                            "direction_std": direction_std_deg * _DEG, "direction_time_constant": 60.0}
    if step:
        spec.update(step_time=(20.0, 60.0), step_speed=0.1, step_angle=60.0 * _DEG)
    return spec


def _ou(std: float) -> dict[str, Any]:
    return {"kind": "ou", "std": std, "correlation_time": 5.0}


_COMMON: dict[str, dict[str, Any]] = {
    "nominal": {"current": None, "disturbance": "ou", "waves": None, "mismatch": None, "loads": None,
                "thruster_faults": None, "navigation": None, "delay": 0},
    "moderate": {"current": _current(0.2, 0.35, 10.0), "disturbance": _ou(2.0), "waves": None, "mismatch": 1.25,
                 "loads": 0.05, "thruster_faults": {"gain_spread": 0.1}, "navigation": "moderate", "delay": 1},
    "hard": {"current": _current(0.4, 0.55, 30.0), "disturbance": _ou(5.0), "waves": None, "mismatch": 2.0,
             "loads": 0.15, "thruster_faults": {"gain_spread": 0.1, "weak_loss": 0.3, "lag_factor": 2.0,
                                                "deadband": 0.05},
             "navigation": "hard", "delay": 2},
    "extreme": {"current": _current(0.6, 0.7, 30.0, step=True), "disturbance": _ou(10.0), "waves": None,
                "mismatch": 3.0, "loads": 0.3,
                "thruster_faults": {"gain_spread": 0.1, "lag_factor": 2.0, "deadband": 0.05, "failure": 0.0,
                                    "failure_time": (10.0, 40.0), "group": "horizontal"},
                "navigation": "extreme", "delay": 3},
}

# Per task: entries that differ from _COMMON (task options, the station-keeping current, waves, fault windows).
_TASK: dict[str, dict[str, dict[str, Any]]] = {
    "waypoint": {
        "nominal": {},
        "moderate": {"success_radius": 0.75},
        "hard": {"success_radius": 0.5},
        "extreme": {"success_radius": 0.5, "failure_time": (5.0, 20.0)},
    },
    "path_following": {
        "nominal": {},
        "moderate": {"lost_distance": 10.0},
        "hard": {"lost_distance": 6.0},
        "extreme": {"lost_distance": 4.0},
    },
    "depth_heading": {
        "nominal": {},
        "moderate": {"success_rms_depth": 1.25, "success_rms_heading": 0.3,
                     "waves": {"height": 0.5, "period": 4.0, "spectrum": "jonswap", "components": 8}},
        "hard": {"success_rms_depth": 1.0, "success_rms_heading": 0.25,
                 "waves": {"height": 1.0, "period": 6.0, "spectrum": "jonswap", "components": 8}},
        "extreme": {"success_rms_depth": 1.0, "success_rms_heading": 0.25,
                    "waves": {"height": 2.0, "period": 8.0, "spectrum": "jonswap", "components": 8}},
    },
    "station_keeping": {
        "nominal": {"current": "gauss_markov"},
        "moderate": {"success_rms_distance": 1.5},
        "hard": {"success_rms_distance": 1.0, "success_radius": 1.5, "hold_time": 20.0},
        "extreme": {"success_rms_distance": 1.0, "success_radius": 1.0, "hold_time": 30.0},
    },
}


def task_name(env_id_or_task: Any) -> str:
    """The task name of an env id (``"auv_env/Waypoint-v1"``), a task name, or a task/env object or class."""
    if isinstance(env_id_or_task, str):
        if env_id_or_task in TASK_NAMES:
            return env_id_or_task
        base = env_id_or_task.split("/")[-1].split("-v")[0]
        if base in _ID_TO_TASK:
            return _ID_TO_TASK[base]
        raise ValueError(f"scenario: unknown env id or task {env_id_or_task!r}; tasks: {list(TASK_NAMES)}")
    for obj in (env_id_or_task, getattr(env_id_or_task, "task_class", None),
                getattr(getattr(env_id_or_task, "simulation", None), "task", None)):
        name = getattr(obj, "name", None)
        if isinstance(name, str) and name in TASK_NAMES:
            return name
    raise ValueError(f"scenario: cannot tell the task of {env_id_or_task!r}")


def check_level(level: Any) -> str:
    """``level`` if it is a level name, else one clear error naming the argument."""
    if not isinstance(level, str) or level not in LEVELS:
        raise ValueError(f"scenario must be one of {list(LEVELS)}, got {level!r}")
    return level


def level_table(env_id_or_task: Any, level: str) -> dict[str, Any]:
    """Every keyword ``level`` sets for the task: the stressors and the task options (a fresh copy).

    A task's ``failure_time`` entry replaces the level's thruster-failure window (it must fall inside the episode).
    """
    name = task_name(env_id_or_task)
    check_level(level)
    table = copy.deepcopy(_COMMON[level])
    extra = copy.deepcopy(_TASK[name][level])
    window = extra.pop("failure_time", None)
    if window is not None and isinstance(table.get("thruster_faults"), dict):
        table["thruster_faults"]["failure_time"] = window
    table.update(extra)
    return table


#: The whole table: task -> level -> keywords.
TABLE: Mapping[str, Mapping[str, Mapping[str, Any]]] = {
    task: {level: level_table(task, level) for level in LEVELS} for task in TASK_NAMES}


def _short(key: str, value: Any) -> str:
    if value is None:
        return "-"
    if key == "current" and isinstance(value, Mapping):
        text = f"{value['mean_speed']:g} m/s, {value['direction_std'] / _DEG:.0f} deg drift"
        if value.get("step_time"):
            text += f", step +{value['step_speed']:g} m/s / {value['step_angle'] / _DEG:.0f} deg"
        return text
    if key == "disturbance" and isinstance(value, Mapping):
        return f"OU {value['std']:g} N"
    if key == "waves" and isinstance(value, Mapping):
        return f"Hs {value['height']:g} m, Tp {value['period']:g} s"
    if key == "loads":
        return f"{100 * value:g} %"
    if key == "thruster_faults" and isinstance(value, Mapping):
        parts = []
        if value.get("gain_spread"):
            parts.append(f"gain +/-{100 * value['gain_spread']:g} %")
        if value.get("weak_loss"):
            parts.append(f"one at -{100 * value['weak_loss']:g} %")
        if value.get("lag_factor", 1.0) != 1.0:
            parts.append(f"lag x{value['lag_factor']:g}")
        if value.get("deadband"):
            parts.append(f"deadband {100 * value['deadband']:g} %")
        if value.get("failure") is not None:
            parts.append(f"one {value['group']} at {100 * value['failure']:g} % from t in {value['failure_time']}")
        return ", ".join(parts)
    return str(value)


def markdown_table(env_id_or_task: Any) -> str:
    """The task's level table as Markdown (one row per keyword, one column per level)."""
    name = task_name(env_id_or_task)
    rows = [TABLE[name][level] for level in LEVELS]
    keys = list(dict.fromkeys(k for row in rows for k in row))
    lines = ["| keyword | " + " | ".join(LEVELS) + " |", "| --- |" + " --- |" * len(LEVELS)]
    for key in keys:
        lines.append(f"| `{key}` | " + " | ".join(_short(key, row.get(key)) for row in rows) + " |")
    return "\n".join(lines)
