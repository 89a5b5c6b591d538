# Controller tuning for the r2 sensor profile (config/sensors/r2.yaml): `--tuning auto` (the default) applies it with that profile.
# Measurements behind each value: docs/results.md.
/**:
  ros__parameters:
    inner:
      law: classical
      command_filter_bandwidth: 600.0
    outer:
      scheduled:
        force_sensor_bandwidth: 2000.0
        noise_reference: 0.1
        bandwidth: 30.0
        integral_bandwidth: 200.0
      harmonic:
        tracking_gain: 0.5
    estimator:
      rls_memory: 5.0
