"""The study file: schema, validation (errors name the key) and the expansion into cells and episodes.

A study file is YAML (every key but ``controllers`` and ``envs`` optional)::

    name: quick                       # a label for the report
    episodes: 20                      # per cell (>= 1)
    seed: 0                           # episode i of every cell is reset with seed + i
    max_episode_steps: 300            # optional cap for every env (an env entry may override it)
    env_kwargs: {current: none}       # optional env keywords for every env
    deadline: 0.2                     # MPC solve-time deadline (s) for the report; default: the env's dt
    batch_episodes: 25                # a trained policy's episodes run this many at a time through the
                                      # task's native vector env (default 1: one env per episode)
    controllers:                      # each: a string (mpc, pid, a run folder or model zip) or a mapping
      - pid
      - {name: nmpc, type: mpc, options: {horizon: 20, offset_free: true}}   # options -> MPCController
      - {name: nmpc-oracle, type: mpc, options: {oracle: true}}   # an oracle MPC: the report's normaliser
      - {name: ppo-rand, path: runs/ppo_rand}                      # type policy: a run folder or .zip
      - {name: ppo-nom, path: runs/ppo_nom/best_model.zip, envs: [Waypoint-v1]}  # envs: where it runs
    envs:                             # each: an id or {id, name, kwargs, max_episode_steps}
      - auv_env/Waypoint-v1
      - {id: auv_env/StationKeeping-v2, kwargs: {disturbance: none}}
    scenarios:                        # each: a level name (env keyword scenario=NAME) or {name, kwargs}
      - nominal                       # (nominal = the env's defaults; default: [nominal] without sweeps)
      - hard
      - {name: mismatch-30, kwargs: {perturbation: 0.3}}
    sweeps:                           # one stressor each: an env keyword path and its values
      - {stressor: current.speed, values: {start: 0.0, stop: 0.8, num: 9}, scenario: nominal,
         base: {current: constant}}   # base: env keywords the sweep starts from (optional)
      - {stressor: perturbation, values: [0.0, 0.2, 0.4]}
    compare:                          # probability of improvement of the first over the second
      - [ppo-rand, pid]
    oracle: nmpc-oracle               # optional; default: the mpc controller with options.oracle true

Keyword precedence inside a cell: ``env_kwargs`` < the env's ``kwargs`` < the scenario's (or the sweep's ``base``)
< the swept value. A dotted stressor (``current.speed``, ``mismatch.k``) sets an entry inside a mapping keyword
(a kind name such as ``current: constant`` becomes ``{kind: constant, speed: ...}``).

A controller runs on every env unless it names its ``envs`` (env names); a trained policy defaults to the envs
with its run's env id (its observation layout). A cell is (controller, env, scenario, stressor, value); its
episodes are ``0..episodes-1`` on seeds ``seed + i``, identical for every controller. The canonical form
(defaults filled in, paths absolute) and its hash identify the study in its store.
"""

from __future__ import annotations

import dataclasses
import hashlib
import inspect
import json
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents.evaluate import UsageError, check_policy_path, policy_environment, set_env_path

SCHEMA_VERSION = 1
TOP_KEYS = ("name", "description", "episodes", "seed", "max_episode_steps", "env_kwargs", "deadline", "batch_episodes",
            "controllers", "envs", "scenarios", "sweeps", "compare", "oracle")
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+=@-]*$")
PATH_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$")


class StudyError(UsageError):
    """A malformed study (file or command line); the message names the key."""


@dataclass(frozen=True)
class ControllerSpec:
    """One controller of a study: ``kind`` mpc, pid or policy (``path`` a run folder or model zip)."""

    name: str
    kind: str
    options: dict[str, Any] = field(default_factory=dict)
    path: str | None = None
    envs: tuple[str, ...] | None = None  # the env names it runs on; None = all

    @property
    def factory(self) -> str:
        """The spec :func:`agents.evaluate.make_controller` takes."""
        return self.path if self.kind == "policy" else self.kind

    @property
    def is_oracle(self) -> bool:
        """An MPC told the plant's true coefficients (contract 5)."""
        return self.kind == "mpc" and bool(self.options.get("oracle", False))


@dataclass(frozen=True)
class EnvSpec:
    """One task of a study."""

    name: str
    id: str
    kwargs: dict[str, Any] = field(default_factory=dict)
    max_episode_steps: int | None = None


@dataclass(frozen=True)
class ScenarioSpec:
    """A named set of env keywords: a level (``{"scenario": NAME}``; nominal = ``{}``) or a custom mapping."""

    name: str
    kwargs: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class SweepSpec:
    """One stressor (an env keyword path) over a grid of values, on top of a base scenario."""

    name: str
    stressor: str
    values: tuple[Any, ...]
    scenario: str = "nominal"
    base: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Cell:
    """One (controller, env, scenario, stressor, value) combination with its resolved env keywords."""

    controller: ControllerSpec
    env: EnvSpec
    scenario: str
    stressor: str
    value: str  # canonical JSON of the swept value ("" without a sweep)
    env_kwargs: dict[str, Any]

    @property
    def key(self) -> tuple[str, str, str, str, str]:
        """The store's identity of the cell (an episode adds its index)."""
        return (self.controller.name, self.env.name, self.scenario, self.stressor, self.value)

    @property
    def label(self) -> str:
        """Human-readable one-liner."""
        extra = f" {self.stressor}={self.value}" if self.stressor else ""
        return f"{self.controller.name} | {self.env.name} | {self.scenario}{extra}"


@dataclass(frozen=True)
class Study:
    """A validated study (see the module docstring)."""

    name: str
    episodes: int
    seed: int
    controllers: tuple[ControllerSpec, ...]
    envs: tuple[EnvSpec, ...]
    scenarios: tuple[ScenarioSpec, ...]
    sweeps: tuple[SweepSpec, ...] = ()
    compare: tuple[tuple[str, str], ...] = ()
    oracle: str | None = None
    deadline: float | None = None
    description: str = ""
    #: A policy cell's episodes run in fixed chunks (episodes ``k*b .. k*b+b-1``) of this many through the task's
    #: native vector env; 1 = one env per episode. Batched float32 inference differs from one-row inference in the
    #: last bits, so the chunking is part of the study's identity (and a resumed chunk reruns whole).
    batch_episodes: int = 1
    #: The folder relative policy paths were resolved against (the study file's); not part of the study's identity.
    base: str = field(default="", compare=False)

    def canonical(self) -> dict[str, Any]:
        """Plain data with every default filled in (what the store keeps; policy paths absolute)."""
        data = dataclasses.asdict(self)
        del data["base"]
        if data["batch_episodes"] == 1:  # the default before the key existed: the published studies keep their hash
            del data["batch_episodes"]
        data["schema_version"] = SCHEMA_VERSION
        return json.loads(canonical_json(data))

    @property
    def hash(self) -> str:
        """SHA-256 (16 hex digits) of the canonical form with policy paths relative to :attr:`base`.

        Relative, so that a study folder committed or copied with its repository resumes from another checkout.
        """
        data = self.canonical()
        if self.base:
            for entry in data["controllers"]:
                if entry.get("path"):
                    entry["path"] = os.path.relpath(entry["path"], self.base)
        return hashlib.sha256(canonical_json(data).encode()).hexdigest()[:16]

    def cells(self) -> list[Cell]:
        """Every cell, controller-innermost so a cell's controllers run on the same plants back to back."""
        scenarios = {s.name: s for s in self.scenarios}
        out = []
        for env in self.envs:
            controllers = [c for c in self.controllers if c.envs is None or env.name in c.envs]
            for scenario in self.scenarios:
                for ctrl in controllers:
                    out.append(Cell(ctrl, env, scenario.name, "", "", _merge(env.kwargs, scenario.kwargs)))
            for sweep in self.sweeps:
                base = _merge(env.kwargs, scenarios.get(sweep.scenario, level_scenario(sweep.scenario)).kwargs,
                              sweep.base)
                for value in sweep.values:
                    kwargs = set_env_path(base, sweep.stressor, value)
                    for ctrl in controllers:
                        out.append(Cell(ctrl, env, sweep.scenario, sweep.stressor, canonical_json(value), kwargs))
        return out

    def tasks(self) -> list[dict[str, Any]]:
        """One picklable task per episode, cell by cell."""
        out = []
        for cell in self.cells():
            for i in range(self.episodes):
                out.append({"key": (*cell.key, i), "controller": dataclasses.asdict(cell.controller),
                            "env_id": cell.env.id, "env_kwargs": cell.env_kwargs,
                            "max_episode_steps": cell.env.max_episode_steps, "episode": i, "seed": self.seed + i})
        return out


def canonical_json(data: Any) -> str:
    """Sorted, compact JSON (tuples as lists); raises StudyError on values JSON cannot hold."""
    try:
        return json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise StudyError(f"study holds a value that is not plain data: {exc}") from None


def _merge(*layers: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for layer in layers:
        out.update(json.loads(json.dumps(dict(layer))))
    return out


def levels() -> tuple[str, ...]:
    """Scenario level names the installed env knows (``auv_env.scenarios.LEVELS``; nominal at least)."""
    import auv_env.scenarios as scenarios

    return tuple(getattr(scenarios, "LEVELS", ("nominal",)))


def level_scenario(name: str) -> ScenarioSpec:
    """A level as a scenario: nominal is the env's defaults (contract 4), any other sets ``scenario=NAME``."""
    return ScenarioSpec(name, {} if name == "nominal" else {"scenario": name})


# -- validation -----------------------------------------------------------------------------------------------
def _where(prefix: str, key: Any) -> str:
    return f"{prefix}[{key}]" if isinstance(key, int) else (f"{prefix}.{key}" if prefix else str(key))


def _mapping(value: Any, where: str, allowed: tuple[str, ...], required: tuple[str, ...] = ()) -> dict[str, Any]:
    if not isinstance(value, Mapping):
        raise StudyError(f"{where}: expected a mapping, got {value!r}")
    unknown = [k for k in value if k not in allowed]
    if unknown:
        raise StudyError(f"{_where(where, unknown[0])}: unknown key; allowed: {list(allowed)}")
    for key in required:
        if key not in value:
            raise StudyError(f"{_where(where, key)}: missing")
    return dict(value)


def _int(value: Any, where: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise StudyError(f"{where}: expected an integer >= {minimum}, got {value!r}")
    return int(value)


def _name(value: Any, where: str) -> str:
    if not isinstance(value, str) or not NAME_RE.match(value):
        raise StudyError(f"{where}: expected a name of letters, digits and _.+=@- , got {value!r}")
    return value


def _plain(value: Any, where: str) -> Any:
    try:
        json.dumps(value, allow_nan=False)
    except (TypeError, ValueError):
        raise StudyError(f"{where}: expected plain YAML data (numbers, strings, lists, mappings), got {value!r}") \
            from None
    return value


def _kwargs(value: Any, where: str) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, Mapping) or not all(isinstance(k, str) and k.isidentifier() for k in value):
        raise StudyError(f"{where}: expected a mapping of env keyword names to values, got {value!r}")
    return dict(_plain(dict(value), where))


def _controller_options(kind: str, options: dict[str, Any], where: str) -> None:
    """Check option names (and MPC config values) without building anything."""
    if kind == "pid":
        from agents.los_pid import LOSPIDController

        allowed = [p for p in inspect.signature(LOSPIDController.__init__).parameters if p not in ("self", "env")]
    elif kind == "mpc":
        from agents.mpc import MPCConfig, MPCController

        config_fields = [f.name for f in dataclasses.fields(MPCConfig)]
        extra = [p.name for p in inspect.signature(MPCController.__init__).parameters.values()
                 if p.name not in ("self", "env", "config") and p.kind is not inspect.Parameter.VAR_KEYWORD]
        allowed = config_fields + extra
        try:
            MPCConfig(**{k: v for k, v in options.items() if k in config_fields})
        except (TypeError, ValueError) as exc:
            raise StudyError(f"{where}: {exc}") from None
    else:
        allowed = []
    for key in options:
        if key not in allowed:
            raise StudyError(f"{_where(where, key)}: unknown option of a {kind} controller; allowed: {allowed}")


def _controller(entry: Any, where: str, base: Path) -> ControllerSpec:
    if isinstance(entry, str):
        entry = {"type": entry} if entry in ("mpc", "pid") else {"path": entry}
    entry = _mapping(entry, where, ("name", "type", "path", "options", "envs"))
    kind = entry.get("type", "policy" if "path" in entry else None)
    if kind not in ("mpc", "pid", "policy"):
        raise StudyError(f"{_where(where, 'type')}: expected mpc, pid or policy (with path), got {kind!r}")
    options = entry.get("options") or {}
    if not isinstance(options, Mapping):
        raise StudyError(f"{_where(where, 'options')}: expected a mapping, got {options!r}")
    options = dict(_plain(dict(options), _where(where, "options")))
    path = None
    if kind == "policy":
        if not isinstance(entry.get("path"), str):
            raise StudyError(f"{_where(where, 'path')}: a policy needs the path of a run folder or model zip")
        resolved = Path(entry["path"]).expanduser()
        resolved = resolved if resolved.is_absolute() else (base / resolved)
        try:
            check_policy_path(str(resolved))
        except UsageError as exc:
            raise StudyError(f"{_where(where, 'path')}: {exc}") from None
        # absolute but not symlink-resolved: the hash's relative path is the file's, whatever links the tree has
        path = os.path.abspath(resolved)
        if options:
            raise StudyError(f"{_where(where, 'options')}: a trained policy takes no options")
    elif "path" in entry:
        raise StudyError(f"{_where(where, 'path')}: only a policy has a path")
    else:
        _controller_options(kind, options, _where(where, "options"))
    default_name = kind if kind != "policy" else Path(path).stem if path.endswith(".zip") else Path(path).name
    name = _name(entry.get("name", default_name), _where(where, "name"))
    envs = entry.get("envs")
    if envs is not None:
        if not isinstance(envs, list) or not envs or not all(isinstance(e, str) for e in envs):
            raise StudyError(f"{_where(where, 'envs')}: expected a non-empty list of env names, got {envs!r}")
        envs = tuple(envs)
    return ControllerSpec(name=name, kind=kind, options=options, path=path, envs=envs)


def _controller_envs(ctrl: ControllerSpec, where: str, envs: tuple[EnvSpec, ...]) -> ControllerSpec:
    """Check a controller's ``envs`` against the study's; a policy defaults to its run's env id."""
    names = [e.name for e in envs]
    if ctrl.envs is not None:
        for i, name in enumerate(ctrl.envs):
            if name not in names:
                raise StudyError(f"{where}.envs[{i}]: {name!r} is not an env of this study ({names})")
        return ctrl
    if ctrl.kind != "policy":
        return ctrl
    trained = policy_environment(ctrl.path)
    if trained is None:
        return ctrl
    matching = tuple(e.name for e in envs if e.id == trained[0])
    if not matching:
        raise StudyError(f"{where}: the policy was trained on {trained[0]}, which the study's envs do not include; "
                         "add it or name the controller's envs")
    return dataclasses.replace(ctrl, envs=matching)


def _env(entry: Any, where: str, default_steps: int | None, common: dict[str, Any]) -> EnvSpec:
    import auv_env

    if isinstance(entry, str):
        entry = {"id": entry}
    entry = _mapping(entry, where, ("id", "name", "kwargs", "max_episode_steps"), ("id",))
    env_id = entry["id"]
    if not isinstance(env_id, str) or env_id not in auv_env.ENV_IDS:
        raise StudyError(f"{_where(where, 'id')}: unknown env {env_id!r}; choose from {list(auv_env.ENV_IDS)}")
    steps = entry.get("max_episode_steps", default_steps)
    if steps is not None:
        steps = _int(steps, _where(where, "max_episode_steps"), 1)
    name = _name(entry.get("name", env_id.split("/")[-1]), _where(where, "name"))
    return EnvSpec(name=name, id=env_id, kwargs=_merge(common, _kwargs(entry.get("kwargs"), _where(where, "kwargs"))),
                   max_episode_steps=steps)


def _scenario(entry: Any, where: str) -> ScenarioSpec:
    if isinstance(entry, str):
        known = levels()
        if entry not in known:
            raise StudyError(f"{where}: unknown scenario level {entry!r}; levels: {list(known)} (or give "
                             "{name: ..., kwargs: {...}})")
        return level_scenario(entry)
    entry = _mapping(entry, where, ("name", "kwargs"), ("name", "kwargs"))
    return ScenarioSpec(_name(entry["name"], _where(where, "name")), _kwargs(entry["kwargs"], _where(where, "kwargs")))


def _values(value: Any, where: str) -> tuple[Any, ...]:
    if isinstance(value, Mapping):
        grid = _mapping(value, where, ("start", "stop", "num"), ("start", "stop", "num"))
        for key in ("start", "stop"):
            v = grid[key]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise StudyError(f"{_where(where, key)}: expected a finite number, got {v!r}")
        num = _int(grid["num"], _where(where, "num"), 1)
        return tuple(round(float(v), 12) for v in np.linspace(grid["start"], grid["stop"], num))
    if not isinstance(value, (list, tuple)) or not value:
        raise StudyError(f"{where}: expected a non-empty list of values or {{start, stop, num}}, got {value!r}")
    values = tuple(_plain(v, _where(where, i)) for i, v in enumerate(value))
    if len({canonical_json(v) for v in values}) != len(values):
        raise StudyError(f"{where}: values repeat")
    return values


def _sweep(entry: Any, where: str, scenario_names: set[str]) -> SweepSpec:
    entry = _mapping(entry, where, ("name", "stressor", "values", "scenario", "base"), ("stressor", "values"))
    stressor = entry["stressor"]
    if not isinstance(stressor, str) or not PATH_RE.match(stressor):
        raise StudyError(f"{_where(where, 'stressor')}: expected an env keyword or dotted path such as "
                         f"current.speed, got {stressor!r}")
    scenario = entry.get("scenario", "nominal")
    if not isinstance(scenario, str) or (scenario not in scenario_names and scenario not in levels()):
        raise StudyError(f"{_where(where, 'scenario')}: {scenario!r} is neither a scenario of this study nor a "
                         f"level {list(levels())}")
    name = _name(entry.get("name", stressor), _where(where, "name"))
    return SweepSpec(name=name, stressor=stressor, values=_values(entry["values"], _where(where, "values")),
                     scenario=scenario, base=_kwargs(entry.get("base"), _where(where, "base")))


def _unique(names: list[str], where: str) -> None:
    seen: set[str] = set()
    for i, name in enumerate(names):
        if name in seen:
            raise StudyError(f"{where}[{i}]: name {name!r} is used twice; give each a distinct name:")
        seen.add(name)


def study_from_dict(data: Any, source: str = "study", base: Path | None = None) -> Study:
    """Validate plain data (a parsed study file) into a :class:`Study`; errors name ``source`` and the key."""
    base = base or Path.cwd()
    try:
        return _study(data, base)
    except StudyError as exc:
        raise StudyError(f"{source}: {exc}") from None


def _study(data: Any, base: Path) -> Study:
    data = _mapping(data, "study", TOP_KEYS, ("controllers", "envs"))
    name = _name(data.get("name", "study"), "name")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise StudyError(f"description: expected text, got {description!r}")
    episodes = _int(data.get("episodes", 20), "episodes", 1)
    seed = _int(data.get("seed", 0), "seed", 0)
    steps = data.get("max_episode_steps")
    steps = None if steps is None else _int(steps, "max_episode_steps", 1)
    common = _kwargs(data.get("env_kwargs"), "env_kwargs")
    deadline = data.get("deadline")
    if deadline is not None and (isinstance(deadline, bool) or not isinstance(deadline, (int, float))
                                 or not math.isfinite(deadline) or deadline <= 0):
        raise StudyError(f"deadline: expected a positive number of seconds, got {deadline!r}")
    batch_episodes = _int(data.get("batch_episodes", 1), "batch_episodes", 1)
    for key in ("controllers", "envs"):
        if not isinstance(data[key], list) or not data[key]:
            raise StudyError(f"{key}: expected a non-empty list, got {data[key]!r}")
    controllers = tuple(_controller(c, f"controllers[{i}]", base) for i, c in enumerate(data["controllers"]))
    _unique([c.name for c in controllers], "controllers")
    envs = tuple(_env(e, f"envs[{i}]", steps, common) for i, e in enumerate(data["envs"]))
    _unique([e.name for e in envs], "envs")
    controllers = tuple(_controller_envs(c, f"controllers[{i}]", envs) for i, c in enumerate(controllers))
    raw_sweeps = data.get("sweeps") or []
    if not isinstance(raw_sweeps, list):
        raise StudyError(f"sweeps: expected a list, got {raw_sweeps!r}")
    raw_scenarios = data.get("scenarios", [] if raw_sweeps else ["nominal"])
    if not isinstance(raw_scenarios, list):
        raise StudyError(f"scenarios: expected a list, got {raw_scenarios!r}")
    scenarios = tuple(_scenario(s, f"scenarios[{i}]") for i, s in enumerate(raw_scenarios))
    _unique([s.name for s in scenarios], "scenarios")
    sweeps = tuple(_sweep(s, f"sweeps[{i}]", {s.name for s in scenarios}) for i, s in enumerate(raw_sweeps))
    _unique([s.name for s in sweeps], "sweeps")
    # the store keys an episode by (scenario, stressor, value): two such sweeps would share (and mix) their cells
    first: dict[tuple[str, str], int] = {}
    for i, sweep in enumerate(sweeps):
        j = first.setdefault((sweep.scenario, sweep.stressor), i)
        if j != i:
            raise StudyError(f"sweeps[{i}]: sweeps[{j}] already varies {sweep.stressor!r} from scenario "
                             f"{sweep.scenario!r}; merge their values into one sweep")
    if not scenarios and not sweeps:
        raise StudyError("scenarios: empty and no sweeps; the study has no cells")
    names = [c.name for c in controllers]
    compare = []
    raw_compare = data.get("compare") or []
    if not isinstance(raw_compare, list):
        raise StudyError(f"compare: expected a list of [A, B] pairs, got {raw_compare!r}")
    for i, pair in enumerate(raw_compare):
        if not (isinstance(pair, (list, tuple)) and len(pair) == 2 and all(p in names for p in pair)
                and pair[0] != pair[1]):
            raise StudyError(f"compare[{i}]: expected [A, B], two different controller names of {names}, got {pair!r}")
        compare.append((pair[0], pair[1]))
    oracle = data.get("oracle")
    if oracle is None:
        oracle = next((c.name for c in controllers if c.is_oracle), None)
    elif oracle not in names:
        raise StudyError(f"oracle: {oracle!r} is not a controller of this study ({names})")
    return Study(name=name, episodes=episodes, seed=seed, controllers=controllers, envs=envs, scenarios=scenarios,
                 sweeps=sweeps, compare=tuple(compare), oracle=oracle,
                 deadline=None if deadline is None else float(deadline), description=description,
                 batch_episodes=batch_episodes, base=os.path.abspath(base))


def load_study(path: str | Path) -> Study:
    """Read and validate a study file (relative policy paths are relative to the file's folder)."""
    path = Path(path)
    if path.is_dir():
        raise StudyError(f"{path}: a folder; give a study YAML file")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise StudyError(f"{path}: no such study file") from None
    except UnicodeDecodeError as exc:
        raise StudyError(f"{path}: not UTF-8 text ({exc})") from None
    except yaml.YAMLError as exc:
        raise StudyError(f"{path}: not valid YAML ({' '.join(str(exc).split())})") from None
    except OSError as exc:
        raise StudyError(f"{path}: cannot read ({exc})") from None
    return study_from_dict(data, str(path), Path(os.path.abspath(path)).parent)


def study_from_args(controllers: str, envs: str, scenarios: str | None, episodes: int, seed: int,
                    max_episode_steps: int | None = None, env_kwargs: dict[str, Any] | None = None,
                    deadline: float | None = None, sweeps: list[tuple[str, list[Any]]] | None = None) -> Study:
    """The file-less form (``--controllers mpc,pid,RUN_DIR --envs ID,ID --scenarios nominal,hard``).

    ``sweeps``: (stressor, values) pairs (``--sweep perturbation=0,0.2,0.4``); without ``scenarios`` a study with
    sweeps has only the sweep cells.
    """
    data: dict[str, Any] = {"name": "cli", "episodes": episodes, "seed": seed,
                            "controllers": [c for c in controllers.split(",") if c],
                            "envs": [e for e in envs.split(",") if e],
                            "sweeps": [{"stressor": k, "values": v} for k, v in sweeps or []]}
    if scenarios is not None or not sweeps:
        data["scenarios"] = [s for s in (scenarios or "nominal").split(",") if s]
    if max_episode_steps is not None:
        data["max_episode_steps"] = max_episode_steps
    if env_kwargs:
        data["env_kwargs"] = env_kwargs
    if deadline is not None:
        data["deadline"] = deadline
    return study_from_dict(data, "command line")
