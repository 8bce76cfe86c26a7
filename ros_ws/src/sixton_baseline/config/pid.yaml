# Cascaded-PID node parameters. The gains take their defaults from sixton_baseline/pid.py
# (PidGains, declared with descriptions and units by pid_node.py): set only what you change here
# or in a scenario's `pid:` block.
sixton_pid:
  ros__parameters:
    stale_timeout_s: 0.03  # 3 periods without a fresh state -> failsafe [s]
    failsafe_mv_scale: 0.97  # failsafe command = 0.97 x 14 V hover trim [-]
    use_sim_time: true  # run on the simulator clock
