# Stress: a 20 m climb near full thrust while tilted 0.6 rad in roll and pitch.
# Flown by the MPC (scripts/bench_flight.py and the scenario tests report both).
description: "Stress: a 20 m climb near full thrust while tilted 0.6 rad in roll and pitch."
controller: mpc
mode: lockstep
duration_s: 30.0
setpoints:
  - {time_s: 0.0, roll: 0.2618, pitch: -0.2618, yaw: 0.7854, altitude: 5.0}
  - {time_s: 6.0, roll: 0.6, pitch: -0.6, yaw: 0.7854, altitude: 25.0}
  - {time_s: 18.0, roll: 0.0, pitch: 0.0, yaw: 0.7854, altitude: 25.0}
disturbances:
  wind_up: [[0.0, 0.0]]
  battery: [[0.0, 14.0]]
shaper:
  mode: slew
