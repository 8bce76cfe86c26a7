# Aggressive variant of the wind case: roll and pitch set-points of 0.5 rad (28.6 deg).
# Flown by the cascaded-PID baseline.
description: "Aggressive variant of the wind case: roll and pitch set-points of 0.5 rad (28.6 deg)."
controller: pid
mode: lockstep
duration_s: 30.0
setpoints:
  - {time_s: 0.0, roll: 0.5, pitch: -0.5, yaw: 0.7854, altitude: 5.0}
disturbances:
  wind_up: [[0.0, 0.0], [10.0, 0.0], [20.0, 5.0]]
  battery: [[0.0, 14.0]]
shaper:
  mode: slew
