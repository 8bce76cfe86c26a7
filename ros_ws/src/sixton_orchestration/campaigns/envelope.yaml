# The envelope sweep as a campaign: tilt set-point x battery voltage, sampled.
description: "Tilt set-point 0.1-1.2 rad (roll +tilt, pitch -tilt) x battery 11-14 V from the start."
scenarios: [nominal_mpc]
controllers: [mpc, pid]
count: 1000
seed: 3
duration_s: 20.0
parameters:
  setpoint.tilt_rad: {uniform: [0.1, 1.2]}
  environment.battery_v: {uniform: [11.0, 14.0]}
