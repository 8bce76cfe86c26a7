# Stress: descending from 5 m to 0.4 m while tilted 0.5 rad, then climbing back; the vehicle must not touch the ground.
# Flown by the cascaded-PID baseline (scripts/bench_flight.py and the scenario tests report both).
description: "Stress: descending from 5 m to 0.4 m while tilted 0.5 rad, then climbing back; the vehicle must not touch the ground."
controller: pid
mode: lockstep
duration_s: 30.0
setpoints:
  - {time_s: 0.0, roll: 0.2618, pitch: -0.2618, yaw: 0.7854, altitude: 5.0}
  - {time_s: 6.0, roll: 0.5, pitch: -0.5, yaw: 0.7854, altitude: 5.0}
  - {time_s: 10.0, roll: 0.5, pitch: -0.5, yaw: 0.7854, altitude: 0.4}
  - {time_s: 20.0, roll: 0.0, pitch: 0.0, yaw: 0.7854, altitude: 5.0}
disturbances:
  wind_up: [[0.0, 0.0]]
  battery: [[0.0, 14.0]]
shaper:
  mode: slew
