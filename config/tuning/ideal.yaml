# Controller tuning for the ideal sensor profile (config/sensors/ideal.yaml): `--tuning auto` (the default) applies it with that profile.
# Measurements behind each value: docs/results.md.
/**:
  ros__parameters:
    inner:
      law: auto
      command_filter_bandwidth: 750.0
    outer:
      scheduled:
        force_sensor_bandwidth: .inf
        noise_reference: 0.27
