"""sixton_core.tilt: the lift a sink asks for (the tilt scale is tested with the PID's cap)."""
import math

from sixton_core.tilt import stopping_deceleration


def test_stopping_deceleration_stops_a_sink_within_the_height_and_asks_nothing_climbing():
    # 2 m/s down, 1 m left: v^2 / (2 h) = 2 m/s^2 brings it to rest in that metre
    assert math.isclose(stopping_deceleration(-2.0, 1.0, 0.05), 2.0)
    assert stopping_deceleration(1.5, 1.0, 0.05) == 0.0
    assert math.isclose(stopping_deceleration(-1.0, 0.0, 0.05), 1.0 / 0.1)   # the least height
