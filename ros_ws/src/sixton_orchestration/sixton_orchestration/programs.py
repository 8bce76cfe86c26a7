"""Set-point programs: what a maneuvers campaign flies instead of one scenario's fixed set-points.

A program is a take-off to a random altitude, then events at random times: steps and doublets
per channel (roll and pitch up to beyond the pi/4 soft limit), yaw steps, yaw programs across the
+-pi seam, climbs and descents (some to just above the ground), then a final hold at a level
attitude; with it the run's environment: a battery that is constant or sags over the flight, and
a vertical gust (a step or a ramp) at a random time. Deterministic from a numpy Generator: a
campaign draws run k's program from (seed, k) alone (campaign.Campaign.program_of).

A campaign's ``program:`` block sets any field of ProgramSettings (the schema; every default is
written there once); a pair [lo, hi] is a uniform draw. Altitudes [m] are the sensor's reading,
as the set-points are: on the ground it reads the vehicle's sensors.altitude_offset_m (0.10 m),
which the caller passes as ``ground_m``. Yaw set-points lie in (-pi, pi].

    program:
      takeoff_altitude_m: [2.0, 8.0]
      events: {tilt_step: 3, yaw_seam: 1, altitude_near_ground: 1}   # relative weights; 0: never
      tilt_amplitude_rad: [0.1, 1.2]
"""
from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from sixton_core.angles import wrap_angle

# the event kinds, in the fixed order the draws use (a new kind goes at the end: the same seed
# then draws the same programs wherever its weight is 0)
EVENT_KINDS = {
    "tilt_step": "roll or pitch to +-tilt_amplitude_rad for tilt_hold_s, back to level",
    "tilt_doublet": "roll or pitch +a for doublet_half_s, -a for as long, back to level",
    "yaw_step": "yaw by +-yaw_step_rad from where it is (wrapped to (-pi, pi])",
    "yaw_doublet": "yaw +a, -a about where it is (a from yaw_step_rad), back",
    "yaw_seam": "yaw to +-seam_yaw_rad, then after seam_dwell_s to the other side: the short way crosses +-pi",
    "altitude_step": "climb or descend to altitude_m",
    "altitude_near_ground": "descend to near_ground_m above the ground",
    "altitude_doublet": "altitude +a, -a (no lower than near_ground_m above the ground), back",
}
DEFAULT_EVENT_WEIGHTS = {"tilt_step": 3.0, "tilt_doublet": 2.0, "yaw_step": 1.0, "yaw_doublet": 0.5,
                         "yaw_seam": 1.0, "altitude_step": 1.5, "altitude_near_ground": 1.0,
                         "altitude_doublet": 0.5}
TILT_AMPLITUDE_MAX_RAD = 1.5          # below pi/2: a set-point the attitude can still mean
FINAL_HOLD_MIN_S = 4.0                # "settled" is judged on the last 3 s: a hold that covers them
FINAL_ALTITUDE_MIN_M = 1.0
FIT_TRIES = 20                        # draws for an event that ends before the final hold, then the hold


class ProgramError(ValueError):
    """A program setting is wrong; the message names the field (program.<field>)."""


@dataclass(frozen=True)
class ProgramSettings:
    """The program generator's knobs: pairs are uniform ranges [lo, hi]; times [s], angles [rad],
    altitudes [m] (sensor reading), voltages [V], wind [m/s, up positive]."""

    takeoff_altitude_m: tuple = (2.0, 8.0)       # the first set-point, at t = 0, level
    first_event_s: tuple = (3.0, 5.0)            # the first event's time
    event_gap_s: tuple = (1.0, 3.0)              # from an event's last change to the next event
    final_hold_s: float = 6.0                    # level, to the end of the flight
    final_altitude_m: tuple = (1.5, 8.0)         # the hold's altitude: the program's last one, clipped to this
    events: dict = field(default_factory=lambda: dict(DEFAULT_EVENT_WEIGHTS))   # relative weights
    tilt_amplitude_rad: tuple = (0.1, 1.2)
    tilt_hold_s: tuple = (1.5, 4.0)              # a tilt step's length (events come one after another:
                                                 # roll and pitch are not asked at once)
    doublet_half_s: tuple = (0.5, 1.5)
    yaw_step_rad: tuple = (0.3, 2.0)
    seam_yaw_rad: tuple = (2.6, 3.1)
    seam_dwell_s: tuple = (2.0, 4.0)
    altitude_m: tuple = (1.0, 8.0)
    near_ground_m: tuple = (0.3, 1.0)            # above the ground
    altitude_doublet_m: tuple = (0.3, 1.5)
    battery_v: tuple = (11.9, 14.0)              # a constant battery's voltage
    battery_sag_share: float = 0.5               # of runs: a battery that sags instead
    battery_sag_from_v: float = 14.0             # at t = 0, linearly to battery_sag_to_v at the end
    battery_sag_to_v: tuple = (11.9, 13.0)
    gust_mps: tuple = (0.0, 5.0)                 # upward wind after the gust
    gust_start_s: tuple = (3.0, 20.0)
    gust_ramp_s: tuple = (0.0, 3.0)              # 0: a step


# each field's check: (kind, lowest, highest); kind "range" is [lo, hi] with lowest <= lo <= hi <= highest
_CHECKS = {
    "takeoff_altitude_m": ("range", 1.0, 100.0),
    "first_event_s": ("range", 0.5, math.inf),
    "event_gap_s": ("range", 0.1, math.inf),
    "final_hold_s": ("number", FINAL_HOLD_MIN_S, math.inf),
    "final_altitude_m": ("range", FINAL_ALTITUDE_MIN_M, 100.0),
    "tilt_amplitude_rad": ("range", 0.0, TILT_AMPLITUDE_MAX_RAD),
    "tilt_hold_s": ("range", 0.1, math.inf),
    "doublet_half_s": ("range", 0.05, math.inf),
    "yaw_step_rad": ("range", 0.0, math.pi),
    "seam_yaw_rad": ("range", math.pi / 2, math.pi - 1e-3),
    "seam_dwell_s": ("range", 0.1, math.inf),
    "altitude_m": ("range", 0.3, 100.0),
    "near_ground_m": ("range", 0.0, 100.0),
    "altitude_doublet_m": ("range", 0.0, 100.0),
    "battery_v": ("range", 6.0, 30.0),
    "battery_sag_share": ("number", 0.0, 1.0),
    "battery_sag_from_v": ("number", 6.0, 30.0),
    "battery_sag_to_v": ("range", 6.0, 30.0),
    "gust_mps": ("range", -20.0, 20.0),
    "gust_start_s": ("range", 0.01, math.inf),
    "gust_ramp_s": ("range", 0.0, math.inf),
}


def _finite(value, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ProgramError(f"{where}: expected a finite number, got {value!r}")
    return float(value)


def parse_settings(block, where: str = "program") -> ProgramSettings:
    """ProgramSettings from a campaign's ``program:`` mapping (None or {}: the defaults); every
    error names the field."""
    if block is None:
        block = {}
    if not isinstance(block, dict):
        raise ProgramError(f"{where}: expected a mapping of ProgramSettings fields, got {type(block).__name__}")
    names = [f.name for f in dataclasses.fields(ProgramSettings)]
    unknown = sorted(set(block) - set(names))
    if unknown:
        raise ProgramError(f"{where}: unknown key(s) {unknown}; allowed: {sorted(names)}")
    values = {}
    for name, raw in block.items():
        at = f"{where}.{name}"
        if name == "events":
            if not isinstance(raw, dict):
                raise ProgramError(f"{at}: expected a mapping of event kind to weight, got {raw!r}")
            bad = sorted(set(raw) - set(EVENT_KINDS))
            if bad:
                raise ProgramError(f"{at}: unknown event kind(s) {bad}; allowed: {list(EVENT_KINDS)}")
            weights = {**DEFAULT_EVENT_WEIGHTS, **{k: _finite(v, f"{at}.{k}") for k, v in raw.items()}}
            if any(w < 0 for w in weights.values()) or not any(w > 0 for w in weights.values()):
                raise ProgramError(f"{at}: weights must be >= 0 and one > 0, got {weights}")
            values[name] = weights
            continue
        kind, lowest, highest = _CHECKS[name]
        if kind == "number":
            v = _finite(raw, at)
            if not lowest <= v <= highest:
                raise ProgramError(f"{at}: must lie in [{lowest}, {highest}], got {raw!r}")
            values[name] = v
            continue
        if not isinstance(raw, list) or len(raw) != 2:
            raise ProgramError(f"{at}: expected [lo, hi], got {raw!r}")
        lo, hi = _finite(raw[0], f"{at}[0]"), _finite(raw[1], f"{at}[1]")
        if not lo <= hi:
            raise ProgramError(f"{at}: need lo <= hi, got {raw!r}")
        if not (lowest <= lo and hi <= highest):
            raise ProgramError(f"{at}: must lie within [{lowest}, {highest}], got {raw!r}")
        values[name] = (lo, hi)
    return ProgramSettings(**values)


def check_duration(settings: ProgramSettings, duration_s: float, where: str = "duration_s") -> None:
    """A flight long enough for the take-off, one event, the final hold and the gust."""
    need = settings.first_event_s[1] + settings.final_hold_s + 0.5
    if duration_s < need:
        raise ProgramError(f"{where}: a program needs a flight of at least {need:.2f} s (program.first_event_s's "
                           f"hi + program.final_hold_s + 0.5 s), got {duration_s}")
    if settings.gust_start_s[1] + settings.gust_ramp_s[1] >= duration_s:
        raise ProgramError(f"program.gust_start_s: the gust (its start's hi + program.gust_ramp_s's hi) must come "
                           f"within the flight of {duration_s} s, got {list(settings.gust_start_s)}")


@dataclass(frozen=True)
class Program:
    """One run's program: set-points (the scenario file's {time_s, roll, pitch, yaw, altitude}),
    the events that made them ((time_s, kind)), and the environment's [time_s, value] profiles."""

    setpoints: list
    events: list
    battery: list
    wind_up: list
    ground_m: float
    duration_s: float

    def columns(self) -> dict:
        """The program as a run's table columns (program.*; PROGRAM_COLUMNS says what each is)."""
        sp = self.setpoints
        yaws = [p["yaw"] for p in sp]
        crossings = sum(1 for a, b in itertools.pairwise(yaws) if abs(b - a) > math.pi)
        return {"program.events": len(self.events),
                "program.takeoff_altitude_m": sp[0]["altitude"],
                "program.final_altitude_m": sp[-1]["altitude"],
                "program.lowest_altitude_m": min(p["altitude"] for p in sp),
                "program.tilt_max_rad": max(max(abs(p["roll"]), abs(p["pitch"])) for p in sp),
                "program.seam_crossings": crossings,
                "program.final_hold_s": self.duration_s - sp[-1]["time_s"],
                "program.battery_sag": int(len(self.battery) > 1),
                "program.battery_end_v": self.battery[-1][1],
                "program.gust_mps": self.wind_up[-1][1],
                "program.gust_start_s": self.wind_up[1][0]}


PROGRAM_COLUMNS = {
    "program.events": "events after the take-off [-]",
    "program.takeoff_altitude_m": "take-off set-point [m]",
    "program.final_altitude_m": "final hold's altitude [m]",
    "program.lowest_altitude_m": "lowest altitude set-point [m]",
    "program.tilt_max_rad": "largest roll or pitch set-point [rad]",
    "program.seam_crossings": "yaw set-point changes whose short way crosses +-pi [-]",
    "program.final_hold_s": "final hold's length [s]",
    "program.battery_sag": "battery sags (1) or is constant (0)",
    "program.battery_end_v": "battery at the end [V]",
    "program.gust_mps": "upward gust [m/s]",
    "program.gust_start_s": "gust's start [s]",
}


def generate(rng: np.random.Generator, settings: ProgramSettings, duration_s: float, ground_m: float) -> Program:
    """A program of ``duration_s`` [s] drawn from ``rng`` (the same generator state, the same
    program); ``ground_m``: the altitude the sensor reads on the ground [m]."""
    s = settings
    check_duration(s, duration_s)

    def u(pair):
        return float(rng.uniform(*pair))

    def sign():
        return 1.0 if rng.random() < 0.5 else -1.0

    # the environment first: its draws do not depend on how many events the program has
    if rng.random() < s.battery_sag_share:
        battery = [[0.0, s.battery_sag_from_v], [duration_s, u(s.battery_sag_to_v)]]
    else:
        battery = [[0.0, u(s.battery_v)]]
    gust, start, ramp = u(s.gust_mps), u(s.gust_start_s), u(s.gust_ramp_s)
    wind_up = [[0.0, 0.0], [start, 0.0], [start + max(ramp, 0.01), gust]]

    current = {"roll": 0.0, "pitch": 0.0, "yaw": 0.0, "altitude": u(s.takeoff_altitude_m)}
    setpoints = [{"time_s": 0.0, **current}]
    events = []
    kinds = [k for k in EVENT_KINDS if s.events.get(k, 0.0) > 0]
    weights = np.array([s.events[k] for k in kinds])
    weights = weights / weights.sum()
    near_lo = ground_m + s.near_ground_m[0]
    hold_at = duration_s - s.final_hold_s
    t = u(s.first_event_s)
    while True:
        # an event whose last change comes at least the shortest gap before the final hold: a change
        # just before it would leave the hold a step of its own to fly (a descent ordered 0.03 s
        # before the hold turned the hold's clipped altitude into a 6.5 m step)
        for _ in range(FIT_TRIES):
            kind = kinds[int(rng.choice(len(kinds), p=weights))]
            changes = _event(kind, current, s, ground_m, near_lo, u, sign, rng)   # [(offset_s, {channel: value})]
            if t + changes[-1][0] + s.event_gap_s[0] <= hold_at:
                break
        else:
            break
        events.append((t, kind))
        for offset, change in changes:
            current = {**current, **change}
            setpoints.append({"time_s": t + offset, **current})
        t += changes[-1][0] + u(s.event_gap_s)
        if t >= hold_at:
            break
    # the hold asks no more than the level attitude and a climb out of a descent near the ground:
    # its last 3 s judge whether the flight settled, not how fast a new step of it is flown
    lo, hi = s.final_altitude_m
    setpoints.append({"time_s": hold_at, "roll": 0.0, "pitch": 0.0, "yaw": current["yaw"],
                      "altitude": min(max(current["altitude"], lo), hi)})
    return Program(setpoints=setpoints, events=events, battery=battery, wind_up=wind_up, ground_m=ground_m,
                   duration_s=duration_s)


def _event(kind, current, s: ProgramSettings, ground_m, near_lo, u, sign, rng) -> list:
    """One event's changes, each (offset from the event's time [s], {channel: new value})."""
    if kind in ("tilt_step", "tilt_doublet"):
        channel = ("roll", "pitch")[int(rng.integers(2))]
        a = sign() * u(s.tilt_amplitude_rad)
        if kind == "tilt_step":
            return [(0.0, {channel: a}), (u(s.tilt_hold_s), {channel: 0.0})]
        half = u(s.doublet_half_s)
        return [(0.0, {channel: a}), (half, {channel: -a}), (2 * half, {channel: 0.0})]
    yaw = current["yaw"]
    if kind == "yaw_step":
        return [(0.0, {"yaw": wrap_angle(yaw + sign() * u(s.yaw_step_rad))})]
    if kind == "yaw_doublet":
        a, half = sign() * u(s.yaw_step_rad), u(s.doublet_half_s)
        return [(0.0, {"yaw": wrap_angle(yaw + a)}), (half, {"yaw": wrap_angle(yaw - a)}), (2 * half, {"yaw": yaw})]
    if kind == "yaw_seam":
        side = sign()
        near, across, dwell = u(s.seam_yaw_rad), u(s.seam_yaw_rad), u(s.seam_dwell_s)
        if abs(yaw) >= s.seam_yaw_rad[0]:        # already beside the seam: across it now
            return [(0.0, {"yaw": -math.copysign(across, yaw)})]
        return [(0.0, {"yaw": side * near}), (dwell, {"yaw": -side * across})]
    if kind == "altitude_step":
        return [(0.0, {"altitude": u(s.altitude_m)})]
    if kind == "altitude_near_ground":
        return [(0.0, {"altitude": ground_m + u(s.near_ground_m)})]
    h = current["altitude"]                       # altitude_doublet
    a, half = u(s.altitude_doublet_m), u(s.doublet_half_s)
    return [(0.0, {"altitude": h + a}), (half, {"altitude": max(h - a, near_lo)}), (2 * half, {"altitude": h})]
