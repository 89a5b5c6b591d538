# R1, the realistic profile: load cell 1.0 N, 16 bit over +-5 kN (LSB 0.153 N); LVDT 2 um, 16 bit over 0.3 m (LSB 4.6 um); pressures 20 kPa, 12 bit over 0-21 MPa (LSB 5.1 kPa); 2 kHz first-order bandwidth (anti-alias) on every channel.
# Layer on a scenario: hydraulic-loading simulate constant_force --sensors realistic
# Against data sheets (see README "Sensors"): a 5 kN strain-gauge load cell with a 24-bit conditioner is
# ~0.02 % FS noise (1 N) at 2.5 kHz bandwidth; a 300 mm LVDT with its demodulator ~0.001 % FS (2-3 um);
# a 0-25 MPa thin-film pressure transducer ~0.1 % FS (20 kPa). The ADCs are the controller's own.
/**:
  ros__parameters:
    sensors:
      position_noise_std: 2.0e-06
      position_bits: 16
      position_range_low: -0.05
      position_range_high: 0.25
      position_bandwidth: 2000.0
      force_noise_std: 1.0
      force_bits: 16
      force_range_low: -5000.0
      force_range_high: 5000.0
      force_bandwidth: 2000.0
      pressure_noise_std: 20000.0
      pressure_bits: 12
      pressure_range_low: 0.0
      pressure_range_high: 2.1e+7
      pressure_bandwidth: 2000.0
