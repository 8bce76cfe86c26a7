# MPC node parameters. Every law parameter takes its default from the chosen profile
# (sixton_mpc/controller.py PROFILES; sixton_mpc/parameters.py has each parameter's description,
# unit and range): set only what you change here or in a scenario's `mpc:` block.
sixton_mpc:
  ros__parameters:
    profile: flight  # flight (the node's default) | paper (the paper's eqs. 3-6 exactly)
    stale_timeout_s: 0.03  # 3 periods without a fresh state -> failsafe [s]
    failsafe_mv_scale: 0.97  # failsafe command = 0.97 x 14 V hover trim: slow level descent [-]
    use_sim_time: true  # the stack runs on the simulator's /clock; state ages are judged against it
