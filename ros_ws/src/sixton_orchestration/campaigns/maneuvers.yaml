# Maneuvers: each run flies its own sampled set-point program (sixton_orchestration/programs.py):
# a take-off to 2-8 m, then steps and doublets per channel at random times (roll and pitch up to
# 1.2 rad, beyond the pi/4 soft limit), yaw steps and yaw programs across the +-pi seam, climbs
# and descents (some to 0.3-1 m above the ground), a level final hold of 6 s; a battery constant
# at 11.9-14 V or sagging from 14 V to 11.9-13 V; an upward gust of 0-5 m/s (a step or a ramp)
# at a random time; sensor noise; the command 0-2 periods late; the vehicle's mass and inertia
# +-10 % (the controllers keep the nominal model). Judged by program_verdict (sixton_orchestration/campaign/flight.py).
# Choose on `seed`; judge on `holdout_seed` (sixton_orchestrator.py campaign maneuvers --holdout).
description: "Sampled set-point programs: tilt steps and doublets up to 1.2 rad, yaw across the seam, descents to 0.3-1 m above the ground; battery 11.9-14 V constant or sagging, gusts up to 5 m/s, sensor noise, command delay 0-2."
scenarios: [nominal_mpc]
controllers: [mpc, pid]
count: 1000
seed: 4
holdout_seed: 104
duration_s: 30.0
program: {}            # every ProgramSettings default (programs.py)
parameters:
  vehicle.mass_scale: {uniform: [0.9, 1.1]}
  vehicle.inertia_scale: {uniform: [0.9, 1.1]}
  sensors.attitude_noise_rad: {uniform: [0.0, 0.005]}
  sensors.altitude_noise_m: {uniform: [0.0, 0.01]}
  loop.command_delay_steps: {choice: [0, 1, 2]}
