# The paper's nominal case (fig. 3): the eq. 7 setpoint from the ground, no disturbance.
# Flown by the MPC.
description: "The paper's nominal case (fig. 3): the eq. 7 setpoint from the ground, no disturbance."
controller: mpc
mode: lockstep
duration_s: 30.0
setpoints:
  - {time_s: 0.0, roll: 0.2618, pitch: -0.2618, yaw: 0.7854, altitude: 5.0}
disturbances:
  wind_up: [[0.0, 0.0]]
  battery: [[0.0, 14.0]]
shaper:
  mode: slew
