# Robustness: the paper's nominal case over sampled vehicles, batteries, winds and sensors.
description: "Mass +-20 %, inertia +-30 %, rotor coefficients +-10 %, motor lag x0.5-2, upward gust up to 5 m/s, battery 11-14 V, sensor noise."
scenarios: [nominal_mpc]
controllers: [mpc, pid]
count: 1000
seed: 1
duration_s: 25.0
parameters:
  vehicle.mass_scale: {uniform: [0.8, 1.2]}
  vehicle.inertia_scale: {uniform: [0.7, 1.3]}
  vehicle.thrust_scale: {uniform: [0.9, 1.1]}
  vehicle.torque_scale: {uniform: [0.9, 1.1]}
  vehicle.motor_lag_scale: {uniform: [0.5, 2.0]}
  environment.wind_up_mps: {uniform: [0.0, 5.0]}
  environment.battery_v: {uniform: [11.0, 14.0]}
  sensors.attitude_noise_rad: {normal: {mean: 0.0, std: 0.002, min: 0.0, max: 0.01}}
  sensors.altitude_noise_m: {choice: [0.0, 0.005, 0.01]}
