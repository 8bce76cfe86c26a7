# MPC node parameters. Every parameter has one default, in its schema (sixton_mpc/parameters.py:
# the law's from the chosen profile's settings dataclasses, `profile` flight unless set;
# sixton_core/controller_parameters.py: the node's own); docs/parameters.md lists them with units and
# ranges. Set here, or in a scenario's `mpc:` block, only what you change.
sixton_mpc:
  ros__parameters:
    use_sim_time: true  # the stack runs on the simulator's /clock; state ages are judged against it
