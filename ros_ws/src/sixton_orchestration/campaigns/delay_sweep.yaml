# Delay sweep: the nominal case with the command acting 0..8 periods late (the empirical delay
# margin beside scripts/bench_margins.py's analytic one), over sampled vehicles.
description: "Command delay 0..8 periods, mass +-10 %, motor lag x0.75-1.5."
scenarios: [nominal_mpc]
controllers: [mpc, pid]
count: 1000
seed: 2
duration_s: 20.0
parameters:
  loop.command_delay_steps: {grid: [0, 1, 2, 3, 4, 5, 6, 7, 8]}
  vehicle.mass_scale: {uniform: [0.9, 1.1]}
  vehicle.motor_lag_scale: {uniform: [0.75, 1.5]}
