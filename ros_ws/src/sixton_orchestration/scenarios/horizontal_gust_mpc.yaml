# A horizontal gust: the wind towards east steps from 0 to 5 m/s between 5 and 5.5 s, light
# Dryden turbulence over it (15 kt at 20 ft, MIL-F-8785C). The MPC holds level and 3 m; with
# attitude and altitude control only (no position loop yet, issue #34) the vehicle drifts downwind.
description: "Horizontal gust: east wind 0 -> 5 m/s at 5 s with light Dryden turbulence; level hover at 3 m drifts downwind."
controller: mpc
mode: lockstep
duration_s: 15.0
setpoints:
  - {time_s: 0.0, roll: 0.0, pitch: 0.0, yaw: 0.0, altitude: 3.0}
disturbances:
  wind_east: [[0.0, 0.0], [5.0, 0.0], [5.5, 5.0]]
  turbulence_wind20_mps: 7.7
  turbulence_seed: 1
  battery: [[0.0, 14.0]]
shaper:
  mode: slew
