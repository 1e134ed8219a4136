"""Why the StationKeeping controllers differ under noisy navigation (study parts 24-25): the estimate they hold.

    python studies/station_keeping_navigation.py [--study studies/mpc_vs_rl_part24.yaml --study ...]
        [--navigation extreme] [--episodes 20] [--controllers nmpc,ppo-nominal.StationKeeping.s0,...]
        [--sensor heading_std_deg=0 ...]

A controller that is not an oracle regulates its *estimate* of the pose to the target; the true distance, which
scores the episode, is that plus the estimate's error. The estimates differ by controller: a policy's observation
comes from the env's onboard navigation solution (dead reckoning blended with the USBL fixes,
:mod:`auv_env.sensing.navigation`), the NMPC and LOS/PID act on their own EKF
(:class:`auv_env.sensing.NavigationFilter`, which predicts with the model), the oracle on the truth. Which term
separates two controllers says why one holds station better: holding its estimate tighter, or acting on a better
estimate. For every controller of the studies' StationKeeping cell under the ``--navigation`` preset (a sweep value,
from the nominal level; run folders of learned controllers come from ``studies/train_rl_variants.py``), this runs
the studies' episodes (seeds ``seed, seed + 1, ...``) through ``agents.evaluate.run_episodes`` and records at each
decision the true horizontal position and speed (truth for analysis only) and the position the controller acted on
(:meth:`agents.base.PlantView.state`, read after the controller's ``predict``, before the step). Per controller it
prints the success rate, what it acts on, and the medians over the episodes of each episode's RMS (over its second
half) of: the true horizontal distance to the target, the estimated one (what the controller sees), the estimate's
horizontal error, and the true speed over ground; then, over the episodes of the controllers acting on an
estimate, the Spearman correlation (scipy) of the estimate's error with the true distance and with the speed.
``--sensor KEY=VALUE`` changes one data-sheet value of the preset (:data:`auv_env.sensing.navigation.PRESETS`) for
every controller, an ablation of which sensor error does the damage.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import fields
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_STUDIES = (str(ROOT / "studies" / "mpc_vs_rl_part24.yaml"), str(ROOT / "studies" / "mpc_vs_rl_part25.yaml"))
#: Per-step record columns: true x, y, estimated x, y, true speed over ground (m, m, m, m, m/s).
COLUMNS = ("x", "y", "x_est", "y_est", "speed")


class NavigationLog(gym.Wrapper):
    """Records the truth and the position a controller acted on, at each step before the plant moves.

    ``view`` is the :class:`~agents.base.PlantView` the controller's ``predict`` read (:func:`acting_view`).
    """

    def __init__(self, env: gym.Env, view: Any) -> None:
        super().__init__(env)
        self.view = view
        self.episodes: list[list[tuple[float, ...]]] = []
        self.targets: list[tuple[float, float]] = []

    def reset(self, **kwargs: Any) -> Any:
        """Reset the env, then start a new episode's record at its target."""
        out = self.env.reset(**kwargs)
        ref = self.env.unwrapped.reference
        self.episodes.append([])
        self.targets.append((float(ref["target_x"]), float(ref["target_y"])))
        return out

    def step(self, action: Any) -> Any:
        """Record the truth and the acted-on estimate at the decision's time, then step."""
        state, estimate = self.env.unwrapped.state, self.view.state()
        self.episodes[-1].append((float(state[0]), float(state[1]), float(estimate[0]), float(estimate[1]),
                                  math.hypot(float(state[4]), float(state[5]))))
        return self.env.step(action)


def acts_on(controller: Any, env: gym.Env) -> str:
    """What ``controller`` acts on in ``env``.

    ``"oracle"``, ``"truth"`` (navigation off), ``"EKF"`` (a model-based controller's own filter) or ``"onboard"``
    (a policy: the env's onboard navigation solution).
    """
    from agents.base import Controller

    if isinstance(controller, Controller):
        return {"filter": "EKF"}.get(controller.information, controller.information)
    return "truth" if env.unwrapped.simulation.navigation is None else "onboard"


def acting_view(controller: Any, env: gym.Env) -> Any:
    """The :class:`~agents.base.PlantView` whose ``state()`` is what ``controller`` acts on in ``env``.

    A model-based controller's own view (its EKF's estimate with navigation on, the truth as an oracle); for a
    trained policy a plain view of the env (the onboard navigation solution its observation is computed from).
    """
    from agents.base import Controller, PlantView

    if isinstance(controller, Controller):
        return controller.views[0]
    return PlantView(env.unwrapped)


def episode_errors(record: list[tuple[float, ...]], target: tuple[float, float]) -> dict[str, float]:
    """RMS over the second half of an episode: true and estimated distance, estimate error, true speed."""
    half = np.asarray(record[len(record) // 2:], dtype=float).reshape(-1, len(COLUMNS))
    if not half.size:
        return {k: math.nan for k in ("true", "estimated", "error", "speed")}
    true = np.hypot(half[:, 0] - target[0], half[:, 1] - target[1])
    estimated = np.hypot(half[:, 2] - target[0], half[:, 3] - target[1])
    error = np.hypot(half[:, 2] - half[:, 0], half[:, 3] - half[:, 1])
    rms = lambda a: float(np.sqrt(np.mean(a * a)))  # noqa: E731
    return {"true": rms(true), "estimated": rms(estimated), "error": rms(error), "speed": rms(half[:, 4])}


def sensor_sheet(preset: str, overrides: list[str]) -> Any:
    """The navigation keyword for ``preset`` with ``KEY=VALUE`` data-sheet overrides (the preset name without any).

    Raises:
        UsageError: an override that is not ``KEY=NUMBER``, a preset without a data sheet, or a value the
            :class:`~auv_env.sensing.navigation.Navigation` data sheet rejects (the message names the field).
    """
    from agents.evaluate import UsageError
    from auv_env.sensing.navigation import PRESETS, Navigation

    if not overrides:
        return preset
    if preset not in PRESETS:
        raise UsageError(f"--sensor: the navigation {preset!r} has no data sheet to change (presets: {list(PRESETS)})")
    sheet: dict[str, float] = dict(PRESETS[preset])
    known = [f.name for f in fields(Navigation)]
    for item in overrides:
        key, sep, value = item.partition("=")
        try:
            sheet[key.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep or not key.strip():
            raise UsageError(f"--sensor {item!r}: expected KEY=NUMBER, e.g. heading_std_deg=0")
        if key.strip() not in known:
            raise UsageError(f"--sensor {item!r}: unknown data-sheet key; known: {', '.join(known)}")
    try:
        Navigation(**sheet)
    except ValueError as exc:
        raise UsageError(f"--sensor: {exc}") from None
    return sheet


def main(argv: list[str] | None = None) -> int:
    """Run the episodes and print the table and the correlations."""
    from scipy import stats

    from agents.evaluate import UsageError, run_episodes
    from agents.study.runner import build_task, select_controllers
    from agents.study.spec import StudyError, load_study

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--study", action="append", default=None,
                        help="a study file (repeatable; default parts 24 and 25)")
    parser.add_argument("--navigation", default="extreme", help="the navigation sweep value (default extreme)")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--controllers", default=None, help="comma-separated study controller names (default: all)")
    parser.add_argument("--sensor", action="append", default=[], metavar="KEY=VALUE",
                        help="override one data-sheet value of the preset (repeatable)")
    args = parser.parse_args(argv)
    try:
        if args.episodes < 1:
            raise UsageError(f"--episodes must be at least 1, got {args.episodes}")
        navigation = sensor_sheet(args.navigation, args.sensor)
        tasks, seen = [], set()
        for path in args.study or DEFAULT_STUDIES:
            for task in load_study(path).tasks():
                key = task["key"]
                if (task["episode"] == 0 and key[3] == "navigation" and json.loads(key[4]) == args.navigation
                        and task["env_id"].split("/")[-1].startswith("StationKeeping")
                        and task["controller"]["name"] not in seen):
                    seen.add(task["controller"]["name"])
                    tasks.append(task)
        if not tasks:
            raise UsageError(f"--navigation {args.navigation!r}: no StationKeeping cell of the studies has that "
                             "navigation sweep value")
        tasks = select_controllers(tasks, args.controllers, "the studies' StationKeeping cell")
        # every env and controller is built before the first episode, so a bad run folder stops the script at once
        runs = []
        for task in tasks:
            if args.sensor:
                task = {**task, "env_kwargs": {**task["env_kwargs"], "navigation": navigation}}
            env, controller = build_task(task)
            runs.append((task, NavigationLog(env, acting_view(controller, env)), controller))
    except (UsageError, StudyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2

    changed = "".join(f", {item}" for item in args.sensor)
    print(f"StationKeeping, navigation {args.navigation!r}{changed}, {args.episodes} episodes; medians over the "
          "episodes of second-half RMS values")
    print(f"{'controller':32s} success  acts on   true dist (m)  estimated dist (m)  estimate error (m)  "
          "speed (m/s)")
    pooled = []
    for task, env, controller in runs:
        source = acts_on(controller, env)
        rows = run_episodes(controller, env, args.episodes, task["seed"])["rows"]
        errors = [episode_errors(rec, target) for rec, target in zip(env.episodes, env.targets, strict=True)]
        if source in ("EKF", "onboard"):
            pooled += errors
        med = {k: float(np.nanmedian([e[k] for e in errors])) for k in ("true", "estimated", "error", "speed")}
        success = float(np.mean([r["success"] for r in rows]))
        print(f"{task['controller']['name']:32s} {success:6.0%}   {source:8s} {med['true']:12.2f}  "
              f"{med['estimated']:18.2f}  "
              f"{med['error']:18.2f}  {med['speed']:11.3f}")
    table = {k: np.array([e[k] for e in pooled]) for k in ("true", "error", "speed")}
    finite = np.isfinite(table["true"]) & np.isfinite(table["error"]) & np.isfinite(table["speed"])
    if finite.sum() < 3:
        print("Spearman rank correlation: undefined (fewer than 3 episodes acting on an estimate)")
        return 0
    parts = []
    for key, label in (("true", "true distance"), ("speed", "speed")):
        rho = stats.spearmanr(table["error"][finite], table[key][finite])
        parts.append(f"with the {label} {rho.statistic:.2f} (p = {rho.pvalue:.1g})")
    print(f"Spearman rank correlation of the estimate's error over {int(finite.sum())} episodes acting on an "
          f"estimate: {'; '.join(parts)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
