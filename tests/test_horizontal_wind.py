"""The horizontal wind and its turbulence through the orchestrator's scenario (issue #34 item 1):
the shipped horizontal_gust scenario, flown in process by both laws, drifts downwind with the
gust while the attitude and altitude loops hold; the wind it met is the scenario's, recorded per
axis; a bad turbulence entry is named."""
import numpy as np
import pytest
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios


@pytest.mark.parametrize("controller", ["mpc", "pid"])
def test_a_horizontal_gust_pushes_the_level_vehicle_downwind(controller):
    sc = scenarios.load("horizontal_gust_mpc").with_overrides(controller=controller)
    data = inprocess.fly(sc)
    t, east, north = data.state.t, data.state["wind_east"], data.state["wind_north"]
    position = data.state["position"]
    before = t < 5.0
    # what the vehicle met: the scenario's gust profile and the turbulence over it, a correlated
    # process over tens of metres (not a white noise, and no jump at the gust's step)
    gust = np.interp(t, *np.array(sc.wind_east).T)
    for turbulence in (east - gust, north):
        assert 0.2 < np.std(turbulence) < 3.0
        assert np.corrcoef(turbulence[:-1], turbulence[1:])[0, 1] > 0.95
    assert np.abs(position[before, 0]).max() < 1.0
    assert position[-1, 0] > 4.0 and abs(position[-1, 1]) < 0.5 * position[-1, 0]           # downwind: east
    aloft = t > 3.0
    assert np.abs(data.state["altitude"][aloft] - 3.0).max() < 0.25


def test_the_same_turbulence_seed_flies_the_same_flight_and_another_does_not():
    sc = scenarios.load("horizontal_gust_mpc")
    a, b = inprocess.fly(sc), inprocess.fly(sc)
    assert np.array_equal(a.state["wind_east"], b.state["wind_east"])
    other = inprocess.fly(scenarios.Scenario(**{**sc.__dict__, "turbulence_seed": 2}))
    assert not np.array_equal(a.state["wind_east"], other.state["wind_east"])


@pytest.mark.parametrize("entry, message", [
    ({"turbulence_wind20_mps": -1.0}, "disturbances.turbulence_wind20_mps"),
    ({"turbulence_wind20_mps": 99.0}, r"disturbances.turbulence_wind20_mps: must be <= 30"),
    ({"turbulence_seed": -3}, "disturbances.turbulence_seed: expected an int >= 0"),
    ({"wind_east": [[0.0, 1.0], [0.0, 2.0]]}, "disturbances.wind_east: times must increase strictly"),
    ({"wind_north": [[0.0, "fast"]]}, r"disturbances.wind_north\[0\]\[1\]"),
])
def test_a_bad_wind_entry_is_named(tmp_path, entry, message):
    import yaml

    data = yaml.safe_load(scenarios.SCENARIO_DIR.joinpath("horizontal_gust_mpc.yaml").read_text())
    data["disturbances"].update(entry)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(scenarios.ScenarioError, match=message):
        scenarios.load(path)
