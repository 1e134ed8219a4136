"""The captive-test campaign format: a folder with ``campaign.toml`` and CSV files (a contract; keep it exact).

``campaign.toml``::

    [vehicle]              # what captive tests cannot measure
    name = "myauv"
    mass = 16.5            # kg
    I_z = 0.60             # kg m^2
    length = 0.7615        # m
    weight = 162.0         # N
    buoyancy = 165.0       # N
    # optional: width, height (m), for rendering

    [fluid]
    density = 998.2        # kg/m^3

    [[towing]]             # steady straight-line tows along one body axis
    axis = "x"             # "x" -> X_u, X_uu ; "y" -> Y_v, Y_vv ; "z" -> Z_w, Z_ww
    file = "towing_x.csv"  # columns: speed (m/s, signed), force (N)
    direction = "+"        # optional: "+" | "-", to report tows in the two directions apart

    [[rotating_arm]]       # steady turns, zero drift; yaw rate r = speed / radius
    file = "rotating_arm.csv"   # columns: radius (m), speed (m/s), moment (N m)

    [[pmm]]                # one harmonic run
    mode = "sway"          # "surge" | "sway" | "heave" | "yaw"
    amplitude = 0.04       # m (rad for yaw)
    frequency = 0.6        # Hz
    speed = 0.5            # carriage (inflow) speed, m/s
    file = "pmm_sway_1.csv"     # columns: time (s), force (N) - for yaw: time (s), moment (N m)

Recorded loads are the hydrodynamic force (moment) on the body along the test's axis, in the body frame of
Eq. 3, with rigid-body inertia and tare removed: they oppose the motion. PMM motions, with w = 2 pi f and
a = amplitude: surge ``u = speed + a w cos wt``; sway ``v = a w cos wt`` (heave: ``w``) with ``u = speed``;
yaw ``r = a w cos wt`` with ``u = speed``.
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from coefficients.io import check_keys, read_toml
from coefficients.schema import CoefficientError
from coefficients.schema import format_toml_value as _fmt

AXES = ("x", "y", "z")
PMM_MODES = ("surge", "sway", "heave", "yaw")
#: PMM mode -> (acceleration, linear, quadratic) coefficient names.
PMM_COEFFICIENTS = {
    "surge": ("X_udot", "X_u", "X_uu"),
    "sway": ("Y_vdot", "Y_v", "Y_vv"),
    "heave": ("Z_wdot", "Z_w", "Z_ww"),
    "yaw": ("N_rdot", "N_r", "N_rr"),
}
#: Towing axis -> (linear, quadratic) coefficient names.
TOWING_COEFFICIENTS = {"x": ("X_u", "X_uu"), "y": ("Y_v", "Y_vv"), "z": ("Z_w", "Z_ww")}
AXIS_OF_MODE = {"surge": "x", "sway": "y", "heave": "z", "yaw": "yaw"}
VEHICLE_REQUIRED = ("name", "mass", "I_z", "length", "weight", "buoyancy")
VEHICLE_OPTIONAL = ("width", "height")
MIN_POINTS = {"towing": 3, "rotating_arm": 3, "pmm": 20}
#: A PMM run must cover a whole number of periods to within this fraction of a period.
WHOLE_PERIOD_TOLERANCE = 0.02


class CampaignError(CoefficientError):
    """A malformed campaign; the message names the file, the entry and the problem."""


@dataclass(frozen=True)
class TowingTest:
    """One towing entry: signed speeds (m/s) and forces (N) along ``axis``."""

    axis: str
    file: str
    speed: np.ndarray
    force: np.ndarray
    direction: str | None = None

    @property
    def label(self) -> str:
        """A short name, e.g. ``towing x+``."""
        return f"towing {self.axis}{self.direction or ''}"


@dataclass(frozen=True)
class RotatingArmTest:
    """One rotating-arm entry: radius (m), speed (m/s), moment (N m); yaw rate r = speed / radius."""

    file: str
    radius: np.ndarray
    speed: np.ndarray
    moment: np.ndarray

    @property
    def yaw_rate(self) -> np.ndarray:
        """R = U / R (rad/s)."""
        return self.speed / self.radius


@dataclass(frozen=True)
class PMMRun:
    """One harmonic run of ``mode`` with its imposed motion."""

    mode: str
    amplitude: float
    frequency: float
    speed: float
    file: str
    time: np.ndarray
    load: np.ndarray

    @property
    def omega(self) -> float:
        """Circular frequency (rad/s)."""
        return 2.0 * math.pi * self.frequency

    def motion(self) -> tuple[np.ndarray, np.ndarray]:
        """Velocity (m/s or rad/s) and acceleration along the run's axis at the sample times."""
        w, a, t = self.omega, self.amplitude, self.time
        velocity = a * w * np.cos(w * t)
        acceleration = -a * w * w * np.sin(w * t)
        if self.mode == "surge":
            velocity = velocity + self.speed
        return velocity, acceleration


@dataclass
class Campaign:
    """A parsed, validated campaign."""

    folder: Path
    vehicle: dict[str, Any]
    density: float
    towing: list[TowingTest] = field(default_factory=list)
    rotating_arm: list[RotatingArmTest] = field(default_factory=list)
    pmm: list[PMMRun] = field(default_factory=list)


def _number(value: Any, where: str, key: str, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise CampaignError(f"{where}: {key} must be a finite number, got {value!r}")
    if positive and value <= 0:
        raise CampaignError(f"{where}: {key} must be > 0, got {value!r}")
    return float(value)


def read_csv(path: Path, columns: tuple[str, ...], where: str, min_points: int) -> dict[str, np.ndarray]:
    """Read a CSV with a header row; check the columns, numbers and point count (errors name file and line)."""
    if path.is_dir():
        raise CampaignError(f"{where}: {path} is a directory, expected a CSV file")
    if not path.is_file():
        raise CampaignError(f"{where}: file {path} does not exist")
    try:
        return _read_csv(path, columns, where, min_points)
    except UnicodeDecodeError as exc:
        raise CampaignError(f"{where}: {path} is not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise CampaignError(f"{where}: cannot read {path}: {exc.strerror or exc}") from None


def _read_csv(path: Path, columns: tuple[str, ...], where: str, min_points: int) -> dict[str, np.ndarray]:
    with path.open(newline="", encoding="utf-8") as handle:
        reader = csv.reader(handle)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise CampaignError(f"{where}: {path} is empty; expected a header row {list(columns)}") from None
        missing = [c for c in columns if c not in header]
        if missing:
            raise CampaignError(f"{where}: {path} lacks column(s) {missing}; header is {header}, "
                                f"expected {list(columns)}")
        index = [header.index(c) for c in columns]
        rows = []
        for lineno, row in enumerate(reader, start=2):
            if not row or all(not cell.strip() for cell in row):
                continue
            try:
                values = [float(row[i]) for i in index]
            except (ValueError, IndexError):
                raise CampaignError(f"{where}: {path} line {lineno}: expected numbers in columns {list(columns)}, "
                                    f"got {row}") from None
            if not all(math.isfinite(v) for v in values):
                raise CampaignError(f"{where}: {path} line {lineno}: non-finite value in {row}")
            rows.append(values)
    if len(rows) < min_points:
        raise CampaignError(f"{where}: {path} has {len(rows)} data point(s); at least {min_points} are needed")
    data = np.array(rows, dtype=float)
    return {c: data[:, j] for j, c in enumerate(columns)}


def _file(entry: Mapping[str, Any], where: str) -> str:
    name = entry["file"]
    if not isinstance(name, str) or not name.strip():
        raise CampaignError(f"{where}: file must be a file name (a string), got {name!r}")
    return name


def _entries(data: Mapping[str, Any], key: str, origin: str) -> list[Mapping[str, Any]]:
    entries = data.get(key, [])
    if not isinstance(entries, list) or not all(isinstance(e, Mapping) for e in entries):
        raise CampaignError(f"{origin}: [[{key}]] must be an array of tables")
    return entries


def load_campaign(folder: str | os.PathLike[str]) -> Campaign:
    """Parse and validate a campaign folder.

    Raises:
        CampaignError: naming the file, the entry (e.g. ``pmm[2]``) and the problem: a missing file or column,
            an unknown mode or axis, too few points, non-increasing time, runs not covering whole periods.
    """
    folder = Path(folder)
    toml_path = folder / "campaign.toml"
    if not folder.is_dir():
        raise CampaignError(f"{folder}: not a campaign folder (" + ("a file" if folder.exists() else "no such folder")
                            + "); expected a folder with campaign.toml")
    if not toml_path.is_file():
        raise CampaignError(f"{folder}: no campaign.toml in this folder")
    data = read_toml(toml_path)
    origin = str(toml_path)
    unknown = sorted(set(data) - {"vehicle", "fluid", "towing", "rotating_arm", "pmm"})
    if unknown:
        raise CampaignError(f"{origin}: unknown section(s) {unknown}")
    for section in ("vehicle", "fluid"):
        if not isinstance(data.get(section), Mapping):
            raise CampaignError(f"{origin}: missing [{section}] table")
    vehicle_table = data["vehicle"]
    check_keys(vehicle_table, VEHICLE_REQUIRED, VEHICLE_OPTIONAL, f"{origin} [vehicle]", CampaignError)
    vehicle: dict[str, Any] = {"name": str(vehicle_table["name"])}
    for key in VEHICLE_REQUIRED[1:] + tuple(k for k in VEHICLE_OPTIONAL if k in vehicle_table):
        vehicle[key] = _number(vehicle_table[key], f"{origin} [vehicle]", key, positive=key not in ("weight",
                                                                                                      "buoyancy"))
    check_keys(data["fluid"], ("density",), (), f"{origin} [fluid]", CampaignError)
    density = _number(data["fluid"]["density"], f"{origin} [fluid]", "density", positive=True)
    campaign = Campaign(folder, vehicle, density)

    for i, entry in enumerate(_entries(data, "towing", origin)):
        where = f"{origin} towing[{i}]"
        check_keys(entry, ("axis", "file"), ("direction",), where, CampaignError)
        if entry["axis"] not in AXES:
            raise CampaignError(f"{where}: unknown axis {entry['axis']!r}; expected one of {list(AXES)}")
        direction = entry.get("direction")
        if direction not in (None, "+", "-"):
            raise CampaignError(f"{where}: direction must be '+' or '-', got {direction!r}")
        cols = read_csv(folder / _file(entry, where), ("speed", "force"), where, MIN_POINTS["towing"])
        campaign.towing.append(TowingTest(entry["axis"], entry["file"], cols["speed"], cols["force"], direction))

    for i, entry in enumerate(_entries(data, "rotating_arm", origin)):
        where = f"{origin} rotating_arm[{i}]"
        check_keys(entry, ("file",), (), where, CampaignError)
        cols = read_csv(folder / _file(entry, where), ("radius", "speed", "moment"), where, MIN_POINTS["rotating_arm"])
        if np.any(cols["radius"] <= 0):
            raise CampaignError(f"{where}: {entry['file']}: radii must be > 0")
        campaign.rotating_arm.append(RotatingArmTest(entry["file"], cols["radius"], cols["speed"], cols["moment"]))

    for i, entry in enumerate(_entries(data, "pmm", origin)):
        where = f"{origin} pmm[{i}]"
        check_keys(entry, ("mode", "amplitude", "frequency", "speed", "file"), (), where, CampaignError)
        if entry["mode"] not in PMM_MODES:
            raise CampaignError(f"{where}: unknown mode {entry['mode']!r}; expected one of {list(PMM_MODES)}")
        amplitude = _number(entry["amplitude"], where, "amplitude", positive=True)
        frequency = _number(entry["frequency"], where, "frequency", positive=True)
        speed = _number(entry["speed"], where, "speed")
        load_name = "moment" if entry["mode"] == "yaw" else "force"
        cols = read_csv(folder / _file(entry, where), ("time", load_name), where, MIN_POINTS["pmm"])
        time = cols["time"]
        steps = np.diff(time)
        if np.any(steps <= 0):
            k = int(np.flatnonzero(steps <= 0)[0])
            raise CampaignError(f"{where}: {entry['file']}: time is not increasing at data row {k + 2} "
                                f"(line {k + 3}): {time[k]} then {time[k + 1]}")
        dt = float(np.median(steps))
        periods = (time[-1] - time[0] + dt) * frequency
        if abs(periods - round(periods)) > WHOLE_PERIOD_TOLERANCE or round(periods) < 1:
            raise CampaignError(f"{where}: {entry['file']}: the run covers {periods:.3f} periods of "
                                f"{frequency} Hz; harmonic analysis needs a whole number of periods")
        campaign.pmm.append(PMMRun(entry["mode"], amplitude, frequency, speed, entry["file"], time, cols[load_name]))
    if not (campaign.towing or campaign.rotating_arm or campaign.pmm):
        raise CampaignError(f"{origin}: the campaign has no [[towing]], [[rotating_arm]] or [[pmm]] entries")
    return campaign


def write_campaign(campaign: Campaign, folder: str | os.PathLike[str]) -> Path:
    """Write a campaign folder (``campaign.toml`` and its CSV files)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    lines = ["# Captive-test campaign (format: coefficients/campaign.py)", "[vehicle]"]
    lines += [f"{k} = {_fmt(v)}" for k, v in campaign.vehicle.items()]
    lines += ["", "[fluid]", f"density = {_fmt(campaign.density)}"]

    def write(name: str, header: tuple[str, ...], columns: tuple[np.ndarray, ...]) -> None:
        with (folder / name).open("w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(header)
            writer.writerows(zip(*(np.asarray(c).tolist() for c in columns)))

    for test in campaign.towing:
        lines += ["", "[[towing]]", f"axis = {_fmt(test.axis)}", f"file = {_fmt(test.file)}"]
        if test.direction:
            lines.append(f"direction = {_fmt(test.direction)}")
        write(test.file, ("speed", "force"), (test.speed, test.force))
    for test in campaign.rotating_arm:
        lines += ["", "[[rotating_arm]]", f"file = {_fmt(test.file)}"]
        write(test.file, ("radius", "speed", "moment"), (test.radius, test.speed, test.moment))
    for run in campaign.pmm:
        lines += ["", "[[pmm]]", f"mode = {_fmt(run.mode)}", f"amplitude = {_fmt(run.amplitude)}",
                  f"frequency = {_fmt(run.frequency)}", f"speed = {_fmt(run.speed)}", f"file = {_fmt(run.file)}"]
        write(run.file, ("time", "moment" if run.mode == "yaw" else "force"), (run.time, run.load))
    (folder / "campaign.toml").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return folder
