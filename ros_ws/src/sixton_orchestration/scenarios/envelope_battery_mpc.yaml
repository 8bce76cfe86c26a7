# Stress: aggressive 0.6 rad swings on an 11.9 V battery from the start.
# Flown by the MPC (scripts/bench_flight.py and the scenario tests report both).
description: "Stress: aggressive 0.6 rad swings on an 11.9 V battery from the start."
controller: mpc
mode: lockstep
duration_s: 30.0
setpoints:
  - {time_s: 0.0, roll: 0.2618, pitch: -0.2618, yaw: 0.7854, altitude: 5.0}
  - {time_s: 5.0, roll: 0.6, pitch: -0.6, yaw: 0.7854, altitude: 5.0}
  - {time_s: 10.0, roll: -0.6, pitch: 0.6, yaw: 0.7854, altitude: 5.0}
  - {time_s: 15.0, roll: 0.6, pitch: 0.6, yaw: 0.7854, altitude: 5.0}
  - {time_s: 20.0, roll: 0.0, pitch: 0.0, yaw: 0.7854, altitude: 5.0}
disturbances:
  wind_up: [[0.0, 0.0]]
  battery: [[0.0, 11.9]]
shaper:
  mode: slew
