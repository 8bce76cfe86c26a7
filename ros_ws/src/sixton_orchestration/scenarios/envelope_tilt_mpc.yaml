# Stress: set-points beyond the soft tilt limit pi/4 (1.0 and 1.2 rad) at 5 m; the MPC must hold |roll|, |pitch| <= pi/4 + 0.02 rad and its altitude.
# Flown by the MPC (scripts/bench_flight.py and the scenario tests report both).
description: "Stress: set-points beyond the soft tilt limit pi/4 (1.0 and 1.2 rad) at 5 m; the MPC must hold |roll|, |pitch| <= pi/4 + 0.02 rad and its altitude."
controller: mpc
mode: lockstep
duration_s: 30.0
setpoints:
  - {time_s: 0.0, roll: 0.2618, pitch: -0.2618, yaw: 0.7854, altitude: 5.0}
  - {time_s: 6.0, roll: 1.0, pitch: -1.0, yaw: 0.7854, altitude: 5.0}
  - {time_s: 14.0, roll: 1.2, pitch: 0.0, yaw: 0.7854, altitude: 5.0}
  - {time_s: 22.0, roll: 0.0, pitch: 0.0, yaw: 0.7854, altitude: 5.0}
disturbances:
  wind_up: [[0.0, 0.0]]
  battery: [[0.0, 14.0]]
shaper:
  mode: slew
