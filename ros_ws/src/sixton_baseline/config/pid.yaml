# Cascaded-PID node parameters. Every parameter has one default, in its schema
# (sixton_baseline/pid.py's PID_PARAMETERS, from PidGains; sixton_core/controller_parameters.py:
# the node's own); docs/parameters.md lists them with units and ranges. Set here, or in a scenario's
# `pid:` block, only what you change.
sixton_pid:
  ros__parameters:
    use_sim_time: true  # run on the simulator clock
