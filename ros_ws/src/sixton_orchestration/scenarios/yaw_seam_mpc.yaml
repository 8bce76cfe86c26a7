# Yaw across the +-pi seam (issue #32): 3.0 rad, then -3.0 rad (0.28 rad the short way, through
# pi), then 3.1 rad (back through pi), hovering at 4 m. Flown by the MPC.
description: "Yaw across the +-pi seam: 0 -> 3.0 -> -3.0 -> 3.1 rad (the short way through pi) at 4 m."
controller: mpc
mode: lockstep
duration_s: 24.0
setpoints:
  - {time_s: 0.0, roll: 0.0, pitch: 0.0, yaw: 0.0, altitude: 4.0}
  - {time_s: 4.0, roll: 0.0, pitch: 0.0, yaw: 3.0, altitude: 4.0}
  - {time_s: 12.0, roll: 0.0, pitch: 0.0, yaw: -3.0, altitude: 4.0}
  - {time_s: 17.0, roll: 0.0, pitch: 0.0, yaw: 3.1, altitude: 4.0}
disturbances:
  wind_up: [[0.0, 0.0]]
  battery: [[0.0, 14.0]]
shaper:
  mode: slew
