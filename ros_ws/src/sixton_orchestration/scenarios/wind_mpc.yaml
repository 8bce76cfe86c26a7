# The paper's upward wind gust (fig. 4): 0 m/s until 10 s, rising to 5 m/s at 20 s.
# Flown by the MPC.
description: "The paper's upward wind gust (fig. 4): 0 m/s until 10 s, rising to 5 m/s at 20 s."
controller: mpc
mode: lockstep
duration_s: 30.0
setpoints:
  - {time_s: 0.0, roll: 0.2618, pitch: -0.2618, yaw: 0.7854, altitude: 5.0}
disturbances:
  wind_up: [[0.0, 0.0], [10.0, 0.0], [20.0, 5.0]]
  battery: [[0.0, 14.0]]
shaper:
  mode: slew
