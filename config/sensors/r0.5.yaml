# R0.5: the realistic profile (R1) with half its noise; same ADCs and bandwidths.
# Layer on a scenario: hydraulic-loading simulate constant_force --sensors r0.5
# Against data sheets (see README "Sensors"): a 5 kN strain-gauge load cell with a 24-bit conditioner is
# ~0.02 % FS noise (1 N) at 2.5 kHz bandwidth; a 300 mm LVDT with its demodulator ~0.001 % FS (2-3 um);
# a 0-25 MPa thin-film pressure transducer ~0.1 % FS (20 kPa). The ADCs are the controller's own.
/**:
  ros__parameters:
    sensors:
      position_noise_std: 1.0e-06
      position_bits: 16
      position_range_low: -0.05
      position_range_high: 0.25
      position_bandwidth: 2000.0
      force_noise_std: 0.5
      force_bits: 16
      force_range_low: -5000.0
      force_range_high: 5000.0
      force_bandwidth: 2000.0
      pressure_noise_std: 10000.0
      pressure_bits: 12
      pressure_range_low: 0.0
      pressure_range_high: 2.1e+7
      pressure_bandwidth: 2000.0
    inner:  # the controller for such sensors: the paper's backstepping differentiates the LVDT through the
      # observer (R1: 0.285 V of valve chatter); the classical law needs neither x2_hat nor x3_hat (0.009 V)
      law: classical
      command_filter_bandwidth: 600.0  # R1, 6 seeds: 4.3 overshoot 0.13 % at 750 rad/s, 0.064 % at 600
    outer:
      force_sensor_bandwidth: 2000.0  # the controller's model of its load cell (data sheet)
      noise_reference: 0.1  # the classical law's position integral rejects the flow disturbance on the LVDT, so the
      # force loop can pass less load-cell noise (R1, 6 seeds, 150 Hz valve: 4.4 0.375/0.083/0.093 N -> 0.24/0.057/0.060 N)
      harmonic_tracking_gain: 0.5  # the cyclic compensation learns at 5 1/s, then averages the load-cell noise down to
      # 0.5 1/s, its floor raised only while the periodic error moves (core/control/force/harmonic.py): its coefficients' noise,
      # sigma_F sqrt(gamma dt / 2), made the 4.4 max's tail (R1 + 1 s zero, 40 seeds, 150 Hz valve: 0.177/0.038/0.039 N
      # at a fixed 2 1/s -> 0.147/0.037/0.038 N; 100 Hz 0.172 -> 0.145 N; the weak 100 Hz valve's median max 0.120 ->
      # 0.128 N, where a fixed 0.5 gives 0.168 N); the RLS follows a specimen that softens (5 % mid-sine: as fast as at 2)
      scheduled_bandwidth: 30.0  # the impedance e answers only the force the model k_hat (x_p - x_e_hat) does not explain,
      # which the RLS holds to a few mN, so at sigma_F 1 N it runs at 3 rad/s (was 15): less load-cell noise 0.5-5 Hz
      integral_bandwidth: 200.0  # ... and the integral on F_E, which rejects the position loop's own error (the 0.1 Hz
      # disturbance), at 2 rad/s (was 1) (R1 + 150 Hz valve, 10 seeds, both lines: 4.4 0.191/0.056/0.051 ->
      # 0.161/0.057/0.040 N, 4.1 overshoot 0.0199 -> 0.018 %, 4.3 0.036 -> 0.027 %; static valve R1 4.4 0.234/0.067/0.050 -> 0.178/0.071/0.039 N)
    estimator:
      rls_memory: 5.0  # the RLS's force prediction passes sigma_F sqrt(dt / 2 T) of noise (0.5 s: 0.014 N at 1 N); a static
      # load pauses the forgetting anyway and a change resets it (R1 + 150 Hz valve, 10 seeds, with the line above:
      # 4.4 0.241/0.064/0.061 -> 0.214/0.060/0.055 N)
