"""Every JSON the stack writes is standard JSON (issue #33, item 6): a figure a run has not (NaN)
or an unbounded one (inf) is written as null, never as the bare NaN / Infinity that Python's
json module writes by default and JSON.parse rejects; and the readers take that null as "no
figure". Fast paths only: the shared writer (sixton_core.jsonio), the run report's metrics.json
on a short bag written here, bench_flight's flight.json writer, results.py on a null flight.json."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from testenv import REPO


def strict_loads(text: str):
    """json.loads that refuses NaN, Infinity and -Infinity (as JSON.parse does)."""
    def refuse(constant: str):
        raise ValueError(f"not standard JSON: bare {constant}")

    return json.loads(text, parse_constant=refuse)


def test_strict_loads_refuses_what_pythons_json_writes_by_default():
    with pytest.raises(ValueError, match="bare NaN"):
        strict_loads(json.dumps({"settling_time_s": math.nan}))
    with pytest.raises(ValueError, match="bare Infinity"):
        strict_loads(json.dumps([math.inf]))


def test_finite_json_writes_null_for_every_non_finite_figure():
    from sixton_core.jsonio import dumps, finite_json

    value = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf, "np_nan": np.float64("nan"),
             "np_f32": np.float32(0.5), "np_int": np.int64(3), "np_bool": np.bool_(True),
             "array": np.array([1.0, np.nan, np.inf]), "tuple": (1, math.nan), "nested": [{"x": [math.nan]}],
             "kept": [0.25, 2, "text", None, True]}
    back = strict_loads(dumps(value, indent=1))
    assert back == {"nan": None, "inf": None, "-inf": None, "np_nan": None, "np_f32": 0.5, "np_int": 3,
                    "np_bool": True, "array": [1.0, None, None], "tuple": [1, None], "nested": [{"x": [None]}],
                    "kept": [0.25, 2, "text", None, True]}
    assert type(back["np_int"]) is int and type(back["np_bool"]) is bool
    assert finite_json(math.nan) is None and finite_json(1.5) == 1.5


def _short_bag(path, steps: int = 300):
    """A 3 s PID flight, written without DDS: roll steps toward a 0.3 rad set-point it never
    reaches (no 90 % rise, never settled: nan), no wind or battery change (no disturbance
    window: nan), no certified bound (the PID: nan share of certified steps)."""
    from rclpy.serialization import serialize_message
    from sixton_msgs.msg import ControllerStatus, FlightReference, MotorCommand, VehicleState
    from sixton_tools.recording import open_run_bag

    def stamp(msg, k):
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(k * 10_000_000, 1_000_000_000)

    with open_run_bag(path) as bag:
        sp = FlightReference()
        sp.roll, sp.altitude = 0.3, 5.0
        stamp(sp, 0)
        bag.write("/sixton/setpoint", serialize_message(sp), 0)
        for k in range(steps):
            t_ns = k * 10_000_000
            s = VehicleState()
            s.sequence, s.altitude, s.battery_voltage = k, 5.0, 14.8
            s.roll = 0.05 * (1 - math.exp(-k / 50))         # 0.05 of 0.3 rad: never 90 %, never settled
            s.orientation.w = 1.0
            stamp(s, k)
            bag.write("/sixton/state", serialize_message(s), t_ns)
            r = FlightReference()
            r.roll, r.altitude = 0.3, 5.0
            stamp(r, k)
            bag.write("/sixton/reference", serialize_message(r), t_ns)
            c, st = MotorCommand(), ControllerStatus()
            c.state_sequence = st.state_sequence = k
            c.mv = [2000.0] * 6
            st.controller = "pid"
            stamp(c, k)
            stamp(st, k)
            bag.write("/sixton/motor_command", serialize_message(c), t_ns)
            bag.write("/sixton/controller_status", serialize_message(st), t_ns)


def test_the_run_reports_metrics_json_is_standard_json_with_null_for_a_missing_figure(tmp_path):
    from sixton_tools.report import write_report

    _short_bag(tmp_path / "run" / "bag")
    out = write_report([tmp_path / "run"], tmp_path / "report")
    [metrics] = strict_loads((out / "metrics.json").read_text())
    roll = metrics["channels"]["roll"]
    # the figures this flight has not are null (a NaN in the report's own numbers)...
    assert roll["rise_time_s"] is None and roll["settling_time_s"] is None
    assert roll["disturbance_deviation"] is None and metrics["certified_steps_pct"] is None
    # ...and the ones it has are numbers
    assert metrics["controller"] == "pid" and roll["overshoot_pct"] == 0.0 and roll["iae"] > 0


def test_bench_flights_writer_writes_null_for_nan_and_infinity(tmp_path):
    from sixton_bench import flight as bench_flight

    payload = {"cases": {"nominal": {"pid": {"channels": {"roll": {"settling_time_s": math.nan,
                                                                    "rise_time_s": np.float64("nan"),
                                                                    "iae": 0.125}},
                                              "certified_steps_pct": math.nan, "iterations_max": np.int64(0)}}},
               "targets_missed": {}, "ablation": {}, "ablation_delay": None, "gap_anatomy": {},
               "overshoot_target_pct": 5.0, "tolerance": math.inf}
    path = bench_flight.write_flight(payload, tmp_path)
    assert path == tmp_path / "flight.json"
    back = strict_loads(path.read_text())
    pid = back["cases"]["nominal"]["pid"]
    assert pid["channels"]["roll"] == {"settling_time_s": None, "rise_time_s": None, "iae": 0.125}
    assert pid["certified_steps_pct"] is None and pid["iterations_max"] == 0 and back["tolerance"] is None


def test_results_reads_a_flight_json_with_null_figures():
    """results.py on the committed bench_out/flight.json as bench_flight writes it now (nulls where
    the committed file may still hold NaN): its tables print a dash, nothing raises."""
    from sixton_bench import results
    from sixton_core.jsonio import finite_json

    flight = finite_json(json.loads((REPO / "bench_out" / "flight.json").read_text()))
    pid = flight["cases"]["nominal"]["pid"]
    pid["channels"]["altitude"]["disturbance_deviation"] = None     # nominal: no disturbance window
    pid["channels"]["roll"]["settling_time_s"] = None               # as a run that never settled
    lines = results.flight_section(flight)
    assert any(line.startswith("| PID |") and "/ - /" in line for line in lines)
    assert "Largest altitude deviation" not in "\n".join(lines[:lines.index("### wind")])
    for anatomy in flight.get("gap_anatomy", {}).values():
        anatomy["mpc"]["channels"]["roll"]["settling_time_s"] = None
    results.flight_section(flight)
    flight["ablation"]["nominal"]["flight"]["channels"]["roll"]["settling_time_s"] = None
    assert results.readme_causes_block(flight).startswith("| flight-profile change taken back |")
    assert "| - / " in results.headline_block(flight, None, None, None)   # the PID's roll settling
