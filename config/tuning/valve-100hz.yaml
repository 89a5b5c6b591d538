# Controller tuning for the 100hz valve profile (config/valve/100hz.yaml): `--tuning auto` (the default) applies it with that profile.
# Measurements behind each value: docs/results.md.
/**:
  ros__parameters:
    inner:
      valve_natural_frequency: 100.0
      valve_damping_ratio: 0.7
      command_filter_bandwidth: 500.0
      classical:
        position_integral: 14.0
        feedforward_adaptation: 1000.0
    outer:
      scheduled:
        approach_speed: 0.8
        loading_speed: 0.7
        integral_bandwidth: 300.0
