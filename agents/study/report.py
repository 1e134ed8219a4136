"""The study report: ``python -m agents.study report DIR`` -> DIR/report.md, DIR/figures/*.png, DIR/episodes.csv.

Statistics (all from the stored episodes; every interval is 95 %):

* success rate with the Wilson score interval (``scipy.stats.binomtest(...).proportion_ci(method="wilson")``);
* the task's error metric - ``rms_distance`` (Waypoint, StationKeeping), ``rms_cross_track`` (PathFollowing),
  ``rms_depth`` and ``rms_heading`` (DepthHeading), read from the metric columns the env's ``episode_metrics``
  produced - and the control energy, as the interquartile mean (IQM, ``scipy.stats.trim_mean(x, 0.25)``) with a
  percentile bootstrap interval from ``scipy.stats.bootstrap`` (rliable's method; within one cell there is one
  stratum; aggregates over tasks resample each task separately, i.e. the stratified bootstrap);
* CVaR 10 %: the mean of the worst ``ceil(0.1 n)`` episodes (largest errors);
* where the study has an oracle NMPC: each controller's IQM error divided by the oracle's (1 = oracle);
* sweeps: success and IQM error against the swept value (one line per controller, interval bands) and the break
  point, the smallest value where the success rate falls below 90 %;
* probability of improvement P(A better than B) for the study's ``compare`` pairs: per task the Mann-Whitney
  statistic ``U / (n m)`` on the task's comparison metric (``Task.comparison_metric``: Waypoint's time to goal, the
  first error metric elsewhere; a missing value counts as the worst; ties count one half), averaged over tasks,
  with a stratified bootstrap interval (rliable's definition);
* MPC solve times: distribution (median, p90, p99, max) and deadline misses against the study's ``deadline`` (s),
  by default each episode's env ``dt``;
* a summary by controller family (the training seeds of an RL variant, :func:`family_summary`): per level and sweep
  value the pooled success, the range of the runs' own rates and the median comparison metric - point values only,
  since the runs' episodes share their seeds and are not independent draws (the per-controller tables above carry
  the intervals).

The bootstrap uses a fixed generator (seed 0), so the report is reproducible from the store.
"""

from __future__ import annotations

import csv
import json
import math
import re
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from agents.study.store import open_existing

CONFIDENCE = 0.95
BREAK_SUCCESS = 0.9
CVAR_FRACTION = 0.1
PRIMARY = (("rms_distance",), ("rms_cross_track",), ("rms_depth", "rms_heading"))


# -- statistics -----------------------------------------------------------------------------------------------
def wilson(successes: int, n: int) -> tuple[float, float]:
    """Wilson score 95 % interval of a success rate."""
    if n == 0:
        return (math.nan, math.nan)
    ci = stats.binomtest(int(successes), int(n)).proportion_ci(confidence_level=CONFIDENCE, method="wilson")
    return (float(ci.low), float(ci.high))


def iqm(x: Any, axis: int = -1) -> Any:
    """Interquartile mean (25 % trimmed mean)."""
    return stats.trim_mean(x, 0.25, axis=axis)


def _finite(values: Any) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    return v[np.isfinite(v)]


def bootstrap_ci(samples: list[np.ndarray], statistic: Any, n_resamples: int, seed: int = 0) -> tuple[float, float]:
    """Percentile bootstrap 95 % interval; several samples are resampled independently (stratified)."""
    if any(s.size == 0 for s in samples):
        return (math.nan, math.nan)
    if all(np.ptp(s) == 0 for s in samples):  # every resample gives the same value
        value = float(statistic(*samples, axis=-1))
        return (value, value)
    if any(s.size < 2 for s in samples):
        return (math.nan, math.nan)
    res = stats.bootstrap(tuple(samples), statistic, n_resamples=n_resamples, confidence_level=CONFIDENCE,
                          method="percentile", vectorized=True, rng=np.random.default_rng(seed))
    return (float(res.confidence_interval.low), float(res.confidence_interval.high))


def iqm_with_ci(values: Any, n_resamples: int) -> tuple[float, float, float]:
    """IQM and its bootstrap interval of the finite values."""
    x = _finite(values)
    if x.size == 0:
        return (math.nan, math.nan, math.nan)
    low, high = bootstrap_ci([x], lambda a, axis=-1: iqm(a, axis=axis), n_resamples)
    return (float(iqm(x)), low, high)


def _pooled_iqm(*samples: np.ndarray, axis: int = -1) -> Any:
    """IQM of several samples pooled (the statistic of a stratified bootstrap over tasks)."""
    return iqm(np.concatenate(samples, axis=axis), axis=axis)


def cvar_worst(values: Any, fraction: float = CVAR_FRACTION) -> float:
    """Mean of the worst (largest) ``ceil(fraction * n)`` values."""
    x = np.sort(_finite(values))
    if x.size == 0:
        return math.nan
    k = max(1, math.ceil(fraction * x.size))
    return float(x[-k:].mean())


def probability_of_improvement(pairs: list[tuple[np.ndarray, np.ndarray]], n_resamples: int
                               ) -> tuple[float, float, float]:
    """P(A has a lower metric than B), averaged over tasks; ``pairs`` = [(metric_A, metric_B) per task].

    A missing (non-finite) value is the worst: an episode that never reached the goal has no time to goal, and
    dropping it would credit the controller that failed.
    """
    pairs = [(_worst_if_missing(a), _worst_if_missing(b)) for a, b in pairs]
    pairs = [(a, b) for a, b in pairs if a.size and b.size]
    if not pairs:
        return (math.nan, math.nan, math.nan)

    def statistic(*samples: np.ndarray, axis: int = -1) -> np.ndarray:
        values = []
        for a, b in zip(samples[::2], samples[1::2]):
            # U of (b, a): pairs with b > a, ties one half (scipy's definition)
            values.append(stats.mannwhitneyu(b, a, axis=axis).statistic / (a.shape[axis] * b.shape[axis]))
        return np.mean(values, axis=0)

    flat = [s for pair in pairs for s in pair]
    point = float(statistic(*flat))
    if any(s.size < 2 for s in flat):
        return (point, math.nan, math.nan)
    res = stats.bootstrap(tuple(flat), statistic, n_resamples=n_resamples, confidence_level=CONFIDENCE,
                          method="percentile", vectorized=True, rng=np.random.default_rng(0))
    return (point, float(res.confidence_interval.low), float(res.confidence_interval.high))


def _worst_if_missing(values: Any) -> np.ndarray:
    x = np.asarray(values, dtype=float).ravel()
    return np.where(np.isfinite(x), x, np.inf)


def comparison_metric(rows: list[dict[str, Any]]) -> str:
    """The metric that compares controllers on one task's rows.

    The task's ``Task.comparison_metric_name()`` if the rows' ``env_id`` is registered and they hold that column;
    else their first error metric (:func:`task_metrics`).
    """
    import gymnasium as gym

    import auv_env  # noqa: F401  (registers the ids)

    env_id = rows[0].get("env_id")
    if env_id in gym.registry:
        env = gym.make(env_id)
        name = env.unwrapped.simulation.task.comparison_metric_name()
        env.close()
        if name in rows[0]:
            return name
    return task_metrics(rows)[0]


def task_metrics(rows: list[dict[str, Any]]) -> list[str]:
    """The task's error metric(s) among the rows' columns (module docstring)."""
    present = [k for k in rows[0] if k.startswith("rms_") and any(np.isfinite(float(r[k])) for r in rows)]
    for names in PRIMARY:
        if all(n in present for n in names):
            return list(names)
    return present[:1]


# -- the report -----------------------------------------------------------------------------------------------
def _numeric(sweep: dict[str, Any]) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in sweep["values"])


def sweep_values(sweep: dict[str, Any]) -> list[tuple[str, Any]]:
    """A sweep's values in plotting order (numbers ascending, others as given): (the store's text, the value)."""
    pairs = [(json.dumps(v, sort_keys=True, separators=(",", ":")), v) for v in sweep["values"]]
    return sorted(pairs, key=lambda pair: pair[1]) if _numeric(sweep) else pairs


def family(controller: str) -> str:
    """A controller's family: its name before the first ``.`` (the training seeds of one RL variant share one)."""
    return controller.split(".", 1)[0]


def family_summary(rows: list[dict[str, Any]], spec: dict[str, Any]) -> tuple[list[str], dict[tuple, dict]]:
    """Per task, one row per controller family and one column per level and sweep value (markdown and numbers).

    A cell pools the episodes of the family's controllers: the success rate, the members' own success rates (their
    spread is the training seeds'; a cell that lacks some members, as a partial study may, says how many it has),
    and the median of the task's comparison metric over the episodes that have a value (a time to goal only where
    the goal was reached - read it beside the success rate). No interval: the members play the same episode seeds,
    so pooled episodes are not independent draws.
    """
    columns = [(s["name"], s["name"], "", "") for s in spec["scenarios"]]
    for sweep in spec["sweeps"]:
        columns += [(f"{sweep['name']} {value}", sweep["scenario"], sweep["stressor"], stored)
                    for stored, value in sweep_values(sweep)]
    cells = _group(rows, "env", "scenario", "stressor", "value", "controller")
    lines: list[str] = []
    results: dict[tuple, dict] = {}
    for env in [e["name"] for e in spec["envs"]]:
        env_rows = [r for r in rows if r["env"] == env]
        if not env_rows:
            continue
        metric = comparison_metric(env_rows)
        families: dict[str, list[str]] = {}
        for ctrl in (c["name"] for c in spec["controllers"]):
            if any(r["controller"] == ctrl for r in env_rows):
                families.setdefault(family(ctrl), []).append(ctrl)
        present = [c for c in columns if any(k[:4] == (env, *c[1:]) for k in cells)]
        lines += [f"### {env}", "", "| family | " + " | ".join(c[0] for c in present) + " |",
                  "| --- |" + " --- |" * len(present)]
        for name, members in families.items():
            texts = []
            for label, scenario, stressor, value in present:
                per_member = {m: cells[key] for m in members if (key := (env, scenario, stressor, value, m)) in cells}
                pooled = [r for member_rows in per_member.values() for r in member_rows]
                if not pooled:
                    texts.append("-")
                    continue
                k = int(sum(float(r["success"]) >= 0.5 for r in pooled))
                rates = {m: sum(float(r["success"]) >= 0.5 for r in m_rows) / len(m_rows)
                         for m, m_rows in per_member.items()}
                values = _finite([r.get(metric, math.nan) for r in pooled])
                median = float(np.median(values)) if values.size else math.nan
                results[(env, label, name)] = {"n": len(pooled), "success": k / len(pooled), "member_success": rates,
                                               "metric": metric, "median": median}
                low, high = min(rates.values()), max(rates.values())
                spread = f" ({low:.0%}-{high:.0%})" if low < high else ""
                partial = f" [{len(rates)} of {len(members)} runs]" if len(rates) < len(members) else ""
                texts.append(f"{k / len(pooled):.0%}{spread}{partial} / {_fmt(median)}")
            runs = f" ({len(members)} runs)" if len(members) > 1 else ""
            lines.append(f"| {name}{runs} | " + " | ".join(texts) + " |")
        lines += ["", f"Cells: success pooled over the family's runs (the range of the runs' own rates in brackets "
                  f"where they differ) / median `{metric}`"
                  + (" over the episodes that reached the goal" if metric == "time_to_goal" else "") + ".", ""]
    return lines, results


def _fmt(x: float, digits: int = 3) -> str:
    return "-" if not np.isfinite(x) else f"{x:.{digits}g}"


def _ci(point: float, low: float, high: float) -> str:
    if not np.isfinite(point):
        return "-"
    return f"{_fmt(point)} [{_fmt(low)}, {_fmt(high)}]"


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_")


def _group(rows: list[dict[str, Any]], *keys: str) -> dict[tuple, list[dict[str, Any]]]:
    out: dict[tuple, list[dict[str, Any]]] = defaultdict(list)
    for r in rows:
        out[tuple(r[k] for k in keys)].append(r)
    return out


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def controller_styles(controllers: list[str]) -> dict[str, tuple[Any, str]]:
    """One colour per controller family and the legend label of each controller (figures stay readable).

    The family is the name before the first ``.`` (``ppo-nominal.Waypoint.s3`` -> ``ppo-nominal``: the training
    seeds of one RL variant); its members share the colour and only the first carries the label
    ``family (n runs)``, the others ``_nolegend_``. tab10 up to 10 families, tab20 beyond (colours repeat only
    past 20 families).
    """
    families: dict[str, list[str]] = {}
    for ctrl in controllers:
        families.setdefault(ctrl.split(".", 1)[0], []).append(ctrl)
    try:
        cmap = _plt().get_cmap("tab10" if len(families) <= 10 else "tab20")
        palette = [cmap(i % cmap.N) for i in range(len(families))]
    except ImportError:  # no matplotlib: the labels still hold
        palette = [None] * len(families)
    styles = {}
    for colour, (family, members) in zip(palette, families.items()):
        for i, ctrl in enumerate(members):
            label = ctrl if len(members) == 1 else (f"{family} ({len(members)} runs)" if i == 0 else "_nolegend_")
            styles[ctrl] = (colour, label)
    return styles


def _cell_stats(rows: list[dict[str, Any]], metrics: list[str], n_resamples: int) -> dict[str, Any]:
    n = len(rows)
    k = int(sum(float(r["success"]) >= 0.5 for r in rows))
    out: dict[str, Any] = {"n": n, "success": k / n if n else math.nan, "success_ci": wilson(k, n)}
    for m in [*metrics, "control_energy"]:
        values = [r.get(m, math.nan) for r in rows]
        out[m] = iqm_with_ci(values, n_resamples)
        out[f"{m}_cvar"] = cvar_worst(values)
    ttg = _finite([r.get("time_to_goal", math.nan) for r in rows])
    out["time_to_goal"] = float(np.median(ttg)) if ttg.size else math.nan
    return out


def build_report(rows: list[dict[str, Any]], spec: dict[str, Any], n_resamples: int = 2000,
                 figures: Path | None = None) -> tuple[str, dict[str, Any]]:
    """The markdown report and its numbers (``results``) from stored rows and the study's canonical spec."""
    lines = [f"# Study `{spec['name']}`", ""]
    if spec.get("description"):
        lines += [spec["description"], ""]
    controllers = [c["name"] for c in spec["controllers"]]
    envs = [e["name"] for e in spec["envs"]]
    oracle = spec.get("oracle")
    total = spec.get("episodes_total", "?")
    lines += [f"{len(rows)} of {total} episodes stored; {spec['episodes']} per cell, seeds {spec['seed']}.."
              f"{spec['seed'] + spec['episodes'] - 1} (identical for every controller). Intervals are 95 %: "
              "Wilson for success, percentile bootstrap (scipy.stats.bootstrap, stratified over tasks for "
              "aggregates) for IQM and probability of improvement. CVaR = mean of the worst 10 % of episodes.", ""]
    results: dict[str, Any] = {"cells": {}, "sweeps": {}, "improvement": {}, "solve_times": {}, "normalised": {}}
    family_lines, results["families"] = family_summary(rows, spec)
    if family_lines:
        lines += ["## Summary by controller family", "", *family_lines]
    base = [r for r in rows if r["stressor"] == ""]
    by_cell = _group(base, "env", "scenario", "controller")
    metrics_of = {env: task_metrics(env_rows) for (env,), env_rows in _group(rows, "env").items()}
    plt = _plt() if figures is not None else None

    # per task x level x controller
    for env in envs:
        if env not in metrics_of:
            continue
        metrics = metrics_of[env]
        scenarios = [s["name"] for s in spec["scenarios"] if any(k[:2] == (env, s["name"]) for k in by_cell)]
        if not scenarios:
            continue
        lines += [f"## {env}", ""]
        head = ["level", "controller", "n", "success [95 % CI]"]
        for m in metrics:
            head += [f"{m} IQM [95 % CI]", f"{m} CVaR10"]
        head += ["control energy IQM [95 % CI]", "time to goal (median, s)"]
        if oracle:
            head.append(f"{metrics[0]} / oracle")
        lines += ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
        for scenario in scenarios:
            oracle_iqm = math.nan
            if oracle and (env, scenario, oracle) in by_cell:
                oracle_iqm = iqm_with_ci([r[metrics[0]] for r in by_cell[(env, scenario, oracle)]], 2)[0]
            for ctrl in controllers:
                cell = by_cell.get((env, scenario, ctrl))
                if not cell:
                    continue
                s = _cell_stats(cell, metrics, n_resamples)
                results["cells"][(env, scenario, ctrl)] = s
                cells = [scenario, ctrl, str(s["n"]), f"{s['success']:.0%} [{s['success_ci'][0]:.0%}, "
                         f"{s['success_ci'][1]:.0%}]"]
                for m in metrics:
                    cells += [_ci(*s[m]), _fmt(s[f"{m}_cvar"])]
                cells += [_ci(*s["control_energy"]), _fmt(s["time_to_goal"])]
                if oracle:
                    cells.append(_fmt(s[metrics[0]][0] / oracle_iqm) if np.isfinite(oracle_iqm) else "-")
                lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
        if plt is not None:
            fig, ax = plt.subplots(1, 2, figsize=(11, 4))
            width = 0.8 / max(len(controllers), 1)
            styles = controller_styles(controllers)
            for j, ctrl in enumerate(controllers):
                xs, succ, err, lo, hi, slo, shi = [], [], [], [], [], [], []
                for i, scenario in enumerate(scenarios):
                    s = results["cells"].get((env, scenario, ctrl))
                    if s is None:
                        continue
                    xs.append(i + (j - (len(controllers) - 1) / 2) * width)
                    succ.append(s["success"])
                    slo.append(s["success"] - s["success_ci"][0])
                    shi.append(s["success_ci"][1] - s["success"])
                    p, low, high = s[metrics[0]]
                    err.append(p)
                    lo.append(p - low if np.isfinite(low) else 0.0)
                    hi.append(high - p if np.isfinite(high) else 0.0)
                colour, label = styles[ctrl]
                ax[0].bar(xs, succ, width, yerr=[slo, shi], label=label, color=colour, capsize=2)
                ax[1].bar(xs, err, width, yerr=[lo, hi], label=label, color=colour, capsize=2)
            for a, title in zip(ax, ("success (Wilson 95 %)", f"{metrics[0]} IQM (bootstrap 95 %)")):
                a.set_xticks(range(len(scenarios)), scenarios)
                a.set_title(title)
            ax[0].set_ylim(0, 1.05)
            ax[1].legend(fontsize=8)
            fig.suptitle(env)
            fig.tight_layout()
            name = f"summary_{_slug(env)}.png"
            fig.savefig(figures / name, dpi=100)
            plt.close(fig)
            lines += [f"![{env}](figures/{name})", ""]

    # across tasks, normalised to the oracle
    if oracle:
        lines += [f"## Across tasks, normalised to the oracle `{oracle}`", "",
                  "Each episode's error metric divided by the oracle's IQM on the same task and level (1 = the "
                  "oracle); IQM over all tasks' episodes with a stratified (per task) bootstrap 95 % CI.", "",
                  "| level | controller | tasks | normalised error IQM [95 % CI] |", "| --- | --- | --- | --- |"]
        for scenario in [s["name"] for s in spec["scenarios"]]:
            for ctrl in controllers:
                samples, tasks = [], []
                for env in envs:
                    cell, ref = by_cell.get((env, scenario, ctrl)), by_cell.get((env, scenario, oracle))
                    if not cell or not ref:
                        continue
                    m = metrics_of[env][0]
                    scale = iqm(_finite([r[m] for r in ref]))
                    x = _finite([r[m] for r in cell]) / scale
                    if x.size and np.isfinite(scale) and scale > 0:
                        samples.append(x)
                        tasks.append(env)
                if not samples:
                    continue
                point = float(iqm(np.concatenate(samples)))
                low, high = bootstrap_ci(samples, _pooled_iqm, n_resamples)
                results["normalised"][(scenario, ctrl)] = (point, low, high)
                lines.append(f"| {scenario} | {ctrl} | {', '.join(tasks)} | {_ci(point, low, high)} |")
        lines.append("")

    # sweeps
    for sweep in spec["sweeps"]:
        sweep_rows = [r for r in rows if r["stressor"] == sweep["stressor"] and r["scenario"] == sweep["scenario"]]
        values = [stored for stored, _ in sweep_values(sweep)]
        numeric = _numeric(sweep)
        for env in envs:
            env_rows = [r for r in sweep_rows if r["env"] == env]
            if not env_rows:
                continue
            metric = metrics_of[env][0]
            lines += [f"## Sweep `{sweep['name']}` ({sweep['stressor']}, scenario {sweep['scenario']}) on {env}", ""]
            head = ["controller", "break point (success < 90 %)"] + [f"{sweep['stressor']} = {v}" for v in values]
            lines += ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
            cells = _group(env_rows, "controller", "value")
            curves = {}
            for ctrl in controllers:
                curve = []
                for v in values:
                    cell = cells.get((ctrl, v))
                    if not cell:
                        continue
                    s = _cell_stats(cell, [metric], n_resamples)
                    curve.append((v, s))
                if not curve:
                    continue
                curves[ctrl] = curve
                broken = [v for v, s in curve if s["success"] < BREAK_SUCCESS]
                row = [ctrl, broken[0] if broken else "none"]
                row += [f"{s['success']:.0%}, {_fmt(s[metric][0])}" for _, s in curve]
                lines.append("| " + " | ".join(row) + " |")
                results["sweeps"][(sweep["name"], env, ctrl)] = {"break_point": broken[0] if broken else None,
                                                                 "curve": curve}
            lines += ["", f"Cells: success rate, {metric} IQM.", ""]
            if plt is not None and curves:
                fig, ax = plt.subplots(1, 2, figsize=(11, 4))
                styles = controller_styles(list(curves))
                for ctrl, curve in curves.items():
                    colour, label = styles[ctrl]
                    # a family of runs (training seeds) draws thin lines and no bands: its spread is the seeds'
                    single = label == ctrl
                    line = {"marker": "o", "color": colour, "label": label, "lw": 1.5 if single else 0.9,
                            "ms": 4 if single else 2.5, "alpha": 1.0 if single else 0.7}
                    x = [json.loads(v) for v, _ in curve] if numeric else list(range(len(curve)))
                    s = [c["success"] for _, c in curve]
                    ax[0].plot(x, s, **line)
                    m = [c[metric] for _, c in curve]
                    ax[1].plot(x, [p for p, _, _ in m], **line)
                    if single:
                        ax[0].fill_between(x, [c["success_ci"][0] for _, c in curve],
                                           [c["success_ci"][1] for _, c in curve], color=colour, alpha=0.2)
                        ax[1].fill_between(x, [lo for _, lo, _ in m], [hi for _, _, hi in m], color=colour,
                                           alpha=0.2)
                ax[0].axhline(BREAK_SUCCESS, color="grey", lw=0.8, ls="--")
                ax[0].set(xlabel=sweep["stressor"], ylabel="success rate", ylim=(0, 1.05))
                ax[1].set(xlabel=sweep["stressor"], ylabel=f"{metric} (IQM)")
                if not numeric:
                    for a in ax:
                        a.set_xticks(range(len(values)), values, rotation=30)
                ax[1].legend(fontsize=8)
                fig.suptitle(f"{env}: {sweep['stressor']} (95 % bands)")
                fig.tight_layout()
                name = f"sweep_{_slug(sweep['name'])}_{_slug(env)}.png"
                fig.savefig(figures / name, dpi=100)
                plt.close(fig)
                lines += [f"![sweep {sweep['name']} {env}](figures/{name})", ""]

    # probability of improvement
    if spec.get("compare"):
        compared = {env: comparison_metric(env_rows) for (env,), env_rows in _group(base, "env").items()}
        lines += ["## Probability of improvement", "",
                  "P(A's metric is lower than B's on an episode), Mann-Whitney U / (n m) per task, averaged over the "
                  "tasks, stratified bootstrap 95 % CI. The metric is the task's comparison metric (`Task."
                  "comparison_metric`): " + ", ".join(f"{env.split('/')[-1]} `{m}`" for env, m in compared.items())
                  + "; an episode without a value (a time to goal where the goal was never reached) counts as the "
                  "worst.", "",
                  "| A | B | level | tasks | P(A better) [95 % CI] |", "| --- | --- | --- | --- | --- |"]
        for a, b in spec["compare"]:
            for scenario in [s["name"] for s in spec["scenarios"]]:
                pairs, tasks = [], []
                for env in envs:
                    ra, rb = by_cell.get((env, scenario, a)), by_cell.get((env, scenario, b))
                    if ra and rb:
                        m = compared[env]
                        pairs.append((np.array([r.get(m, math.nan) for r in ra], float),
                                      np.array([r.get(m, math.nan) for r in rb], float)))
                        tasks.append(env)
                if not pairs:
                    continue
                p = probability_of_improvement(pairs, n_resamples)
                results["improvement"][(a, b, scenario)] = p
                lines.append(f"| {a} | {b} | {scenario} | {', '.join(tasks)} | {_ci(*p)} |")
        lines.append("")

    # solve times
    timed = [r for r in rows if isinstance(r.get("solve_times"), str)]
    if timed:
        deadline = spec.get("deadline")
        lines += ["## MPC solve times", "",
                  f"Deadline: {f'{deadline:g} s (study)' if deadline else 'the env dt'}. A miss is a solve slower "
                  "than the deadline.", "",
                  "| controller | solves | median ms | p90 ms | p99 ms | max ms | deadline misses |",
                  "| --- | --- | --- | --- | --- | --- | --- |"]
        all_times = {}
        for (ctrl,), ctrl_rows in sorted(_group(timed, "controller").items()):
            times, misses = [], 0
            for r in ctrl_rows:
                t = np.asarray(json.loads(r["solve_times"]), dtype=float)
                times.append(t)
                misses += int(np.sum(t > (deadline or r["dt"])))
            t = np.concatenate(times) if times else np.zeros(0)
            if t.size == 0:
                continue
            all_times[ctrl] = t
            q = np.quantile(t, [0.5, 0.9, 0.99]) * 1e3
            results["solve_times"][ctrl] = {"n": int(t.size), "median": q[0] / 1e3, "p90": q[1] / 1e3,
                                            "p99": q[2] / 1e3, "max": float(t.max()), "misses": misses}
            lines.append(f"| {ctrl} | {t.size} | {q[0]:.2f} | {q[1]:.2f} | {q[2]:.2f} | {t.max() * 1e3:.2f} | "
                         f"{misses} ({misses / t.size:.2%}) |")
        lines.append("")
        if plt is not None and all_times:
            fig, ax = plt.subplots(figsize=(7, 4))
            lo = max(min(float(t.min()) for t in all_times.values()), 1e-6)
            hi = max(float(t.max()) for t in all_times.values())
            bins = np.geomspace(lo, max(hi, lo * 1.01), 50)
            for ctrl, t in all_times.items():
                ax.hist(t, bins=bins, histtype="step", label=ctrl)
            dts = {r["dt"] for r in timed}
            line = deadline or (dts.pop() if len(dts) == 1 else None)
            if line:
                ax.axvline(line, color="red", ls="--", label=f"deadline {line:g} s")
            ax.set(xscale="log", xlabel="solve time (s)", ylabel="solves", title="MPC solve times")
            ax.legend(fontsize=8)
            fig.tight_layout()
            fig.savefig(figures / "solve_times.png", dpi=100)
            plt.close(fig)
            lines += ["![solve times](figures/solve_times.png)", ""]
    lines += ["Episodes: `episodes.csv` (the store's `episodes` table).", ""]
    return "\n".join(lines), results


def export_csv(rows: list[dict[str, Any]], path: Path) -> None:
    """The episodes table as CSV (solve times left out: they are in the database)."""
    fields = [k for k in (rows[0] if rows else {}) if k != "solve_times"]
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=fields, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)


def write_report(folder: str | Path, n_resamples: int = 2000) -> Path:
    """Regenerate DIR/report.md, DIR/figures/ and DIR/episodes.csv from DIR/results.sqlite."""
    folder = Path(folder)
    store = open_existing(folder)
    try:
        info = store.study_info()
        spec = dict(json.loads(info["spec"]), episodes_total=int(info.get("episodes_total", 0)))
        rows = store.rows()
    finally:
        store.close()
    figures = folder / "figures"
    figures.mkdir(exist_ok=True)
    text, _ = build_report(rows, spec, n_resamples, figures)
    if rows:
        export_csv(rows, folder / "episodes.csv")
    path = folder / "report.md"
    path.write_text(text)
    return path
