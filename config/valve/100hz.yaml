# A slower servo valve: spool lag second order at 100 Hz, zeta 0.7 (the low end of flapper-nozzle valves).
# Layer on a scenario: hydraulic-loading simulate constant_force --sensors realistic --valve 100hz
/**:
  ros__parameters:
    valve:
      natural_frequency: 100.0
      damping_ratio: 0.7
      null_bias: 0.0
    inner:
      valve_natural_frequency: 100.0
      valve_damping_ratio: 0.7
      position_integral: 14.0  # more of the 0.1 Hz flow disturbance rejected on the LVDT; the automatic design keeps
      # 12 dB / 65 deg (K_x 123 -> 100 1/s); below ~90 Hz it finds no gain for 14 rad/s (refused: use the default 10)
      # (R1 + 100 Hz, 10 seeds: 4.1 0.0206 % / 0.083 N -> 0.0198 % / 0.080 N, 4.4 0.224/0.065/0.065 -> 0.221/0.061/0.063 N)
      command_filter_bandwidth: 500.0  # the command within what a 100 Hz valve follows (R1, 4 seeds: 4.3 overshoot 0.30 % at 600 rad/s, 0.079 % at 500; 4.1 0.16 % -> 0.023 %)
      feedforward_adaptation: 1000.0  # gamma_ff: learn what the nominal model misses (R1, 10 seeds: 1e4 -> 1000 takes the weak valve's 4.1 0.219 -> 0.174 %, docs/results.md)
    outer:
      approach_speed: 0.8  # valve headroom in free space: the 4.1 approach peaks at 6.6 V (1 m/s needs ~8.3 V against B_p)
      loading_speed: 0.7  # in contact the load pressure leaves less pressure drop: a 500 N step at 0.8 m/s needs 9.4 V, at 0.7 7.4 V
      integral_bandwidth: 300.0  # the force integral takes the 0.1 Hz disturbance the slower position loop leaves: it runs
      # with the impedance (3 rad/s at R1; 150 rad/s, the cap, with a quiet load cell) (R1 + 100 Hz, 1 s zero, 20 seeds:
      # 4.4 0.142/0.044/0.036 -> 0.143/0.039/0.039 N; 150 Hz keeps 200: there 300 puts 4.1 at 0.02005 % without the zero)
