# Ideal sensors: the paper's cases (no noise, no ADC, no offset, no bandwidth limit). Layer on a scenario:
#   hydraulic-loading simulate constant_force --sensors ideal
/**:
  ros__parameters:
    sensors:
      position_noise_std: 0.0
      position_bits: 0
      position_bandwidth: .inf
      force_noise_std: 0.0
      force_offset: 0.0
      force_bits: 0
      force_bandwidth: .inf
      pressure_noise_std: 0.0
      pressure_bits: 0
      pressure_bandwidth: .inf
