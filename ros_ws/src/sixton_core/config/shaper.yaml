# Reference shaper node parameters. The limits take their defaults from
# sixton_core/reference_shaper.py (ShaperSettings, declared by shaper_node.py): set only what you
# change here or in a scenario's `shaper:` block.
sixton_reference_shaper:
  ros__parameters:
    use_sim_time: true  # one step per state, on the simulator's clock
