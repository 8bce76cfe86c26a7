"""The parameter schema: declared defaults, and checks that name the field."""
import pytest
from sixton_core.schema import Param, check, defaults, descriptor

SCHEMA = (Param("rate", 1.5, "a rate [1/s]", (0.0, 10.0)), Param("count", 3, "a count [-]", (1, 5)),
          Param("mode", "slew", "a mode"), Param("on", True, "a switch", read_only=False),
          Param("limits", [1.0, 2.0], "limits [m]"))


def test_defaults_and_descriptors():
    assert defaults(SCHEMA) == {"rate": 1.5, "count": 3, "mode": "slew", "on": True, "limits": [1.0, 2.0]}
    d = descriptor(SCHEMA[0])
    assert d.read_only and d.floating_point_range[0].from_value == 0.0 and d.floating_point_range[0].to_value == 10.0
    assert descriptor(SCHEMA[1]).integer_range[0].to_value == 5
    assert not descriptor(SCHEMA[3]).read_only


@pytest.mark.parametrize(("values", "message"), [
    ({"raet": 1.0}, r"node: unknown parameter\(s\) \['raet'\]; allowed: \['count', 'limits', 'mode', 'on', 'rate'\]"),
    ({"rate": "fast"}, "node: parameter 'rate' must be a finite number"),
    ({"rate": float("inf")}, "node: parameter 'rate' must be a finite number"),
    ({"rate": 11.0}, r"node: parameter 'rate' must be in \[0.0, 10.0\]"),
    ({"count": 2.0}, "node: parameter 'count' must be an integer"),
    ({"count": True}, "node: parameter 'count' must be an integer"),
    ({"on": 1}, "node: parameter 'on' must be true or false"),
    ({"limits": [1.0, "x"]}, "node: parameter 'limits' must be a list of finite numbers"),
])
def test_a_wrong_value_names_the_parameter(values, message):
    with pytest.raises(ValueError, match=message):
        check(values, SCHEMA, "node")


def test_good_values_come_back_typed():
    assert check({"rate": 2, "limits": [1, 2]}, SCHEMA, "node") == {"rate": 2.0, "limits": [1.0, 2.0]}


def test_check_raises_the_callers_error_with_the_same_message():
    """error=: the caller's own exception type (the orchestrator's one-line ScenarioError), the
    message the ValueError would have had."""
    class CallersError(RuntimeError):
        pass

    schema = [Param("gain", 1.0, "a gain [-]", (0.0, 2.0))]
    with pytest.raises(ValueError) as plain:
        check({"gain": 3.0}, schema, "block")
    with pytest.raises(CallersError) as own:
        check({"gain": 3.0}, schema, "block", error=CallersError)
    assert str(own.value) == str(plain.value) and "parameter 'gain' must be in [0.0, 2.0]" in str(own.value)
    with pytest.raises(CallersError, match=r"unknown parameter\(s\) \['gian'\]"):
        check({"gian": 1.0}, schema, "block", error=CallersError)
    assert check({"gain": 2}, schema, "block", error=CallersError) == {"gain": 2.0}
