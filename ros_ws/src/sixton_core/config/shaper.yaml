# Reference shaper node parameters. Every parameter has one default, in its schema
# (sixton_core/reference_shaper.py's SHAPER_PARAMETERS, the limits from ShaperSettings);
# docs/parameters.md lists them with units and ranges. Set here, or in a scenario's `shaper:` block,
# only what you change.
sixton_reference_shaper:
  ros__parameters:
    use_sim_time: true  # one step per state, on the simulator's clock
