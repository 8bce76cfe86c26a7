# Lift before tilt and yaw: an 11.9 V battery from the start (the upper rotors reach 1.39x their
# hover thrust, the lower 1.67x), roll 0.6 / pitch -0.6 climbing to 10 m with a pi/2 turn, then
# roll -0.6 / pitch 0.6 down to 2 m with the heading reversed, a 4 m/s updraft from 14 s: the tilt
# asks 1.47x the hover thrust, so the law must give up yaw and tilt, never altitude (issue #32).
# Flown by the MPC.
description: "Lift first at 11.9 V: tilted climb to 10 m, tilted descent to 2 m with a heading reversal, updraft."
controller: mpc
mode: lockstep
duration_s: 30.0
setpoints:
  - {time_s: 0.0, roll: 0.6, pitch: -0.6, yaw: 1.5708, altitude: 10.0}
  - {time_s: 8.0, roll: -0.6, pitch: 0.6, yaw: -1.5708, altitude: 2.0}
disturbances:
  wind_up: [[0.0, 0.0], [14.0, 0.0], [14.5, 4.0]]
  battery: [[0.0, 11.9]]
shaper:
  mode: slew
