"""The orchestrator's pure parts, alone: the campaigns' Wilson interval, the set-point program
generator (deterministic, within its ranges) and the program verdict on synthetic flights."""
import numpy as np
import pytest
from sixton_orchestration import campaign as campaigns
from sixton_orchestration import programs


def test_wilson_interval_known_values():
    lo, hi = campaigns.wilson_interval(0, 10)
    assert lo == 0 and hi == pytest.approx(0.2775, abs=1e-3)
    lo, hi = campaigns.wilson_interval(50, 100)
    assert lo == pytest.approx(0.4038, abs=1e-3) and hi == pytest.approx(0.5962, abs=1e-3)


def _programs(n, settings=None, duration_s=30.0, ground_m=0.1, seed=0):
    settings = settings or programs.ProgramSettings()
    return [programs.generate(np.random.default_rng([seed, k]), settings, duration_s, ground_m) for k in range(n)]


def test_the_program_generator_is_deterministic_and_honours_its_ranges():
    import itertools
    import math

    settings = programs.ProgramSettings()
    many = _programs(400)
    assert many == _programs(400) and many != _programs(400, seed=1)
    kinds, sags, constants = set(), 0, 0
    for p in many:
        sp = p.setpoints
        assert all(b["time_s"] > a["time_s"] for a, b in itertools.pairwise(sp))
        assert all(-math.pi < s["yaw"] <= math.pi for s in sp)
        assert all(max(abs(s["roll"]), abs(s["pitch"])) <= 1.2 for s in sp)
        assert all(s["altitude"] >= 0.1 + 0.3 - 1e-12 for s in sp)
        assert 2.0 <= sp[0]["altitude"] <= 8.0 and sp[0]["time_s"] == 0.0
        final = sp[-1]   # the final hold: level, >= 1 m, to the end, nothing after it
        assert final["roll"] == final["pitch"] == 0.0 and final["altitude"] >= 1.0
        assert final["time_s"] == pytest.approx(30.0 - settings.final_hold_s) and settings.final_hold_s >= 4.0
        assert all(t < final["time_s"] for t, _ in p.events)
        if len(p.battery) == 1:
            constants += 1
            assert 11.9 <= p.battery[0][1] <= 14.0
        else:
            sags += 1
            assert p.battery[0] == [0.0, 14.0] and p.battery[1][0] == 30.0 and 11.9 <= p.battery[1][1] <= 13.0
        assert p.wind_up[0] == [0.0, 0.0] and 0.0 <= p.wind_up[-1][1] <= 5.0 and 3.0 <= p.wind_up[1][0] <= 20.0
        kinds |= {k for _, k in p.events}
    assert kinds == set(programs.EVENT_KINDS) and sags > 100 and constants > 100
    columns = [p.columns() for p in many]
    assert sum(c["program.tilt_max_rad"] > math.pi / 4 for c in columns) > 50        # beyond the soft limit
    assert sum(c["program.seam_crossings"] > 0 for c in columns) > 50                # yaw across +-pi
    seam = [(a["yaw"], b["yaw"]) for p in many for a, b in itertools.pairwise(p.setpoints)
            if min(abs(a["yaw"]), abs(b["yaw"])) >= 2.6 and a["yaw"] * b["yaw"] < 0]   # from beside it to beside it
    assert len(seam) > 50
    near = [s["altitude"] for p in many for t, kind in p.events if kind == "altitude_near_ground"
            for s in p.setpoints if s["time_s"] == t]                                  # descents near the ground
    assert len(near) > 50 and all(0.1 + 0.3 <= h <= 0.1 + 1.0 for h in near)            # 0.3-1 m above it
    # a weight of 0: never that kind (no yaw at all here)
    still = programs.parse_settings({"events": {"yaw_step": 0, "yaw_doublet": 0, "yaw_seam": 0}})
    assert all(s["yaw"] == 0.0 for p in _programs(100, still) for s in p.setpoints)


def _flight(altitude, on_ground=None, roll=None, roll_sp=None, reference_altitude=None, dt=0.01):
    """A synthetic RunData: the state, shaped reference and set-point given as arrays over t."""
    from sixton_core.vehicle import VehicleParams, default_params_path
    from sixton_tools.run_data import RunData, Series

    n = len(altitude)
    t = np.arange(n) * dt
    zero = np.zeros(n)
    roll = zero if roll is None else roll
    roll_sp = zero if roll_sp is None else roll_sp
    on_ground = (altitude <= 0.1) if on_ground is None else on_ground
    state = Series(t, {"roll": roll, "pitch": zero, "yaw": zero, "altitude": altitude, "roll_rate": zero,
                       "pitch_rate": zero, "yaw_rate": zero, "climb_rate": zero, "on_ground": on_ground})
    # the shaped roll reference: the set-point slewed at 1 rad/s (its rate: the slew's)
    shaped = np.zeros(n)
    for k in range(1, n):
        shaped[k] = shaped[k - 1] + np.clip(roll_sp[k] - shaped[k - 1], -dt, dt)
    rate = np.r_[0.0, np.diff(shaped) / dt]
    h_ref = np.full(n, altitude.max()) if reference_altitude is None else reference_altitude
    reference = Series(t, {"roll": shaped, "roll_rate": rate, "pitch": zero, "pitch_rate": zero, "yaw": zero,
                           "yaw_rate": zero, "altitude": h_ref, "climb_rate": zero})
    setpoint = Series(t, {"roll": roll_sp, "pitch": zero, "yaw": zero, "altitude": np.full(n, altitude[-1])})
    lo, hi = VehicleParams.from_yaml(default_params_path()).mv_limits()
    command = Series(t, {"mv": np.tile((np.asarray(lo) + np.asarray(hi)) / 2, (n, 1))})
    return RunData(bag=None, state=state, reference=reference, setpoint=setpoint, command=command,
                   status=Series(t, {}), controller="pid", solver="", counts={})


def _hover(n=1000):
    """0.1 m (on the ground) for 0.5 s, then 3 m."""
    h = np.full(n, 3.0)
    h[:50] = 0.1
    return h


def test_the_program_verdict_counts_a_touchdown_only_where_the_reference_asks_half_a_metre():
    ok = campaigns.program_verdict(_flight(_hover()))
    assert ok["success"] and ok["no_ground_contact"] and ok["tilt_limit_held"] and ok["settled"]
    h = _hover()
    h[400:450] = 0.1                                   # a touchdown at 4 s
    for asked, contact in ((0.7, True), (0.45, False)):
        reference = np.full(len(h), 3.0)
        reference[350:460] = asked                     # what the shaped reference asks around it
        v = campaigns.program_verdict(_flight(h, reference_altitude=reference))
        assert v["no_ground_contact"] is (not contact) and v["ground_contacts_asked"] == int(contact), asked
        assert v["ground_contacts"] == 1 and v["settled"]
    never = campaigns.program_verdict(_flight(np.full(1000, 0.1)))   # never took off
    assert not never["no_ground_contact"] and not never["success"]


def test_the_program_verdict_forgives_a_tilt_overshoot_in_a_transient_only():
    import math

    n = 1000
    roll_sp = np.zeros(n)
    roll_sp[200:] = 1.0                                # a step beyond the soft limit at 2 s; shaped by 3 s,
                                                       # so a transient to 4.5 s
    for start, held in ((250, True), (400, True), (600, False)):
        roll = np.minimum(roll_sp, math.pi / 4)
        roll[start:start + 30] = math.pi / 4 + 0.05    # 0.05 rad beyond the limit for 0.3 s
        v = campaigns.program_verdict(_flight(_hover(n), roll=roll, roll_sp=roll_sp))
        assert v["tilt_limit_held"] is held, start
        assert v["tilt_beyond_limit_steady_rad"] == (0.0 if held else pytest.approx(0.05))
        assert v["success"] is held and v["settled"] and v["no_ground_contact"]
    # the limit itself, held for good: no failure
    assert campaigns.program_verdict(_flight(_hover(n), roll=np.minimum(roll_sp, math.pi / 4 + 0.019),
                                             roll_sp=roll_sp))["tilt_limit_held"]
