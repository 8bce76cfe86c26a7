# Stress: large yaw steps (3 rad, then through +-pi to -3 rad, then 0) while tilted 0.26 rad.
# Flown by the MPC (scripts/bench_flight.py and the scenario tests report both).
description: "Stress: large yaw steps (3 rad, then through +-pi to -3 rad, then 0) while tilted 0.26 rad."
controller: mpc
mode: lockstep
duration_s: 30.0
setpoints:
  - {time_s: 0.0, roll: 0.2618, pitch: -0.2618, yaw: 0.0, altitude: 5.0}
  - {time_s: 5.0, roll: 0.2618, pitch: -0.2618, yaw: 3.0, altitude: 5.0}
  - {time_s: 13.0, roll: 0.2618, pitch: -0.2618, yaw: -3.0, altitude: 5.0}
  - {time_s: 21.0, roll: 0.2618, pitch: -0.2618, yaw: 0.0, altitude: 5.0}
disturbances:
  wind_up: [[0.0, 0.0]]
  battery: [[0.0, 14.0]]
shaper:
  mode: slew
