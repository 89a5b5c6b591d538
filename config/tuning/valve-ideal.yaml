# Controller tuning for the ideal valve profile (config/valve/ideal.yaml): `--tuning auto` (the default) applies it with that profile.
# Measurements behind each value: docs/results.md.
/**:
  ros__parameters:
    inner:
      valve_natural_frequency: .inf
      valve_damping_ratio: 0.7
