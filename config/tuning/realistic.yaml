# Controller tuning for the realistic sensor profile (config/sensors/realistic.yaml): `--tuning auto` (the default) applies it with that profile.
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
      hold:
        bandwidth_scale: 0.1
        tracking_bandwidth: 20.0
    estimator:
      rls_memory: 5.0
