"""The study store: one SQLite database ``DIR/results.sqlite``.

Tables:
    ``study(key TEXT PRIMARY KEY, value TEXT)``: ``spec`` (the study's canonical JSON), ``hash``, ``name``,
        ``created`` (UTC ISO time), ``schema_version``, ``episodes_total``.
    ``episodes``: one row per finished episode, committed as it arrives: ``controller, env, env_id, scenario,
        stressor, value`` (canonical JSON of the swept value, ``""`` without a sweep), ``value_num`` (the value as a
        number where it is one), ``episode, seed, success, return, steps, wall_time, dt, solve_times`` (JSON list of
        the MPC's per-step solve times in s, to 1e-7 s; NULL for other controllers), ``worker`` (host:pid),
        ``finished`` and one REAL column per episode metric and per-episode solver statistic (``rms_distance``,
        ``solve_time_median``, ..., from the unrounded times), added as they first appear. ``(controller, env,
        scenario, stressor, value, episode)`` is unique.
"""

from __future__ import annotations

import datetime
import json
import math
import re
import sqlite3
from pathlib import Path
from typing import Any

from agents.evaluate import UsageError

DB_NAME = "results.sqlite"
KEY_COLUMNS = ("controller", "env", "scenario", "stressor", "value", "episode")
FIXED_COLUMNS = {
    "controller": "TEXT NOT NULL", "env": "TEXT NOT NULL", "env_id": "TEXT NOT NULL", "scenario": "TEXT NOT NULL",
    "stressor": "TEXT NOT NULL", "value": "TEXT NOT NULL", "value_num": "REAL", "episode": "INTEGER NOT NULL",
    "seed": "INTEGER NOT NULL", "success": "REAL", "return": "REAL", "steps": "INTEGER", "wall_time": "REAL",
    "dt": "REAL", "solve_times": "TEXT", "worker": "TEXT", "finished": "TEXT",
}
#: Solve times are stored to 1e-7 s: a tenth of a microsecond is far below their run-to-run spread, and the full
#: float repr would double the database (an NMPC episode stores one time per step).
SOLVE_TIME_DIGITS = 7
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def _q(name: str) -> str:
    return '"' + name + '"'


class Store:
    """The results database of one study folder (single writer: the runner's main process)."""

    def __init__(self, folder: str | Path) -> None:
        self.path = Path(folder) / DB_NAME
        self.conn = sqlite3.connect(self.path)
        self.conn.execute("PRAGMA journal_mode=WAL")  # a killed writer loses at most its open transaction
        self.conn.execute("PRAGMA synchronous=NORMAL")
        self.conn.execute("CREATE TABLE IF NOT EXISTS study (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        columns = ", ".join(f"{_q(k)} {v}" for k, v in FIXED_COLUMNS.items())
        self.conn.execute(f"CREATE TABLE IF NOT EXISTS episodes (id INTEGER PRIMARY KEY, {columns}, "
                          f"UNIQUE ({', '.join(KEY_COLUMNS)}))")
        self.conn.commit()
        self._columns = self.columns()

    def close(self) -> None:
        """Close the connection."""
        self.conn.close()

    def columns(self) -> list[str]:
        """The episodes table's columns, in order."""
        return [row[1] for row in self.conn.execute("PRAGMA table_info(episodes)")]

    # -- the study ----------------------------------------------------------------------------------------
    def study_info(self) -> dict[str, str]:
        """The ``study`` table as a dict (empty for a new store)."""
        return dict(self.conn.execute("SELECT key, value FROM study"))

    def set_study(self, spec: dict[str, Any], digest: str, version: int, total: int) -> None:
        """Record the study this store belongs to (once); ``total`` = its number of episodes."""
        now = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
        with self.conn:
            self.conn.executemany("INSERT INTO study (key, value) VALUES (?, ?)", [
                ("spec", json.dumps(spec, sort_keys=True)), ("hash", digest), ("name", spec.get("name", "")),
                ("created", now), ("schema_version", str(version)), ("episodes_total", str(total))])

    # -- episodes -----------------------------------------------------------------------------------------
    def done_keys(self) -> set[tuple]:
        """Keys ``(controller, env, scenario, stressor, value, episode)`` of every stored episode."""
        return {tuple(r) for r in self.conn.execute(f"SELECT {', '.join(KEY_COLUMNS)} FROM episodes")}

    def add(self, key: tuple, env_id: str, row: dict[str, Any], solve_times: list[float] | None, worker: str) -> None:
        """Insert one episode and commit (new metric columns are added first)."""
        record: dict[str, Any] = dict(zip(KEY_COLUMNS, key))
        value = json.loads(key[4]) if key[4] else None
        numeric = isinstance(value, (int, float)) and not isinstance(value, bool)
        record.update(env_id=env_id, value_num=float(value) if numeric else None, worker=worker,
                      solve_times=None if solve_times is None else json.dumps(
                          [round(t, SOLVE_TIME_DIGITS) for t in solve_times]),
                      finished=datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"))
        for name, v in row.items():
            if name in ("episode",):
                continue
            if not _IDENT.match(name):
                raise UsageError(f"episode field {name!r} cannot be a column name")
            record[name] = v
        with self.conn:
            for name in record:
                if name not in self._columns:
                    self.conn.execute(f"ALTER TABLE episodes ADD COLUMN {_q(name)} REAL")
                    self._columns.append(name)
            names = list(record)
            values = [None if isinstance(v, float) and math.isnan(v) else v for v in record.values()]
            self.conn.execute(f"INSERT INTO episodes ({', '.join(map(_q, names))}) "
                              f"VALUES ({', '.join('?' * len(names))})", values)

    def rows(self, cell: tuple | None = None) -> list[dict[str, Any]]:
        """Every stored episode (or a cell's: its first five key values) as a dict, in key order; NULL as NaN."""
        where, args = "", ()
        if cell is not None:
            where, args = " WHERE " + " AND ".join(f"{k} = ?" for k in KEY_COLUMNS[:5]), tuple(cell)
        cursor = self.conn.execute(f"SELECT * FROM episodes{where} ORDER BY {', '.join(KEY_COLUMNS)}", args)
        names = [d[0] for d in cursor.description]
        out = []
        for values in cursor:
            row = dict(zip(names, values))
            for k, v in row.items():
                if v is None and k not in ("solve_times", "value_num"):
                    row[k] = math.nan
            out.append(row)
        return out


def check_study_db(path: Path) -> None:
    """Refuse (without changing it) a ``results.sqlite`` that is not a study store."""
    try:
        with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as conn:
            tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    except sqlite3.DatabaseError as exc:
        raise UsageError(f"{path}: not a study database ({exc})") from None
    if not {"study", "episodes"} <= tables:
        raise UsageError(f"{path}: an SQLite file without the study tables; not a study folder")


def open_existing(folder: str | Path) -> Store:
    """The store of an existing study folder (for the report); one clear error otherwise."""
    folder = Path(folder)
    if not (folder / DB_NAME).is_file():
        raise UsageError(f"{folder}: no {DB_NAME}; not a study folder")
    check_study_db(folder / DB_NAME)
    try:
        store = Store(folder)
        info = store.study_info()
    except sqlite3.DatabaseError as exc:
        raise UsageError(f"{folder / DB_NAME}: not a study database ({exc})") from None
    if "spec" not in info:
        raise UsageError(f"{folder / DB_NAME}: holds no study")
    return store
