# A realistic servo valve: a flapper-nozzle valve of this size, spool lag second order at 150 Hz, zeta 0.7
# (data sheets give the -90 deg frequency: 100-200 Hz for two-stage flapper-nozzle valves of 10-40 l/min).
# Layer on a scenario (with the realistic sensors): hydraulic-loading simulate constant_force --sensors realistic --valve realistic
/**:
  ros__parameters:
    valve:
      natural_frequency: 150.0
      damping_ratio: 0.7
      null_bias: 0.0
    inner:
      valve_natural_frequency: 150.0
      valve_damping_ratio: 0.7
      position_integral: 14.0  # more of the 0.1 Hz flow disturbance rejected on the LVDT; the automatic design keeps
      # 12 dB / 65 deg (K_x 178 -> 167 1/s); below ~90 Hz it finds no gain for 14 rad/s (refused: use the default 10)
      # (R1 + 150 Hz, 10 seeds: 4.1 0.0197 % / 0.079 N -> 0.0194 % / 0.074 N, 4.4 0.214/0.060/0.055 -> 0.190/0.055/0.051 N)
      command_filter_bandwidth: 600.0  # valve headroom: at 750 rad/s (the static valve's default) a 500 N step needs 8.7 V and overshoots 0.25 %
      feedforward_adaptation: 1000.0  # gamma_ff: learn what the nominal model misses (R1, 10 seeds: 1e4 -> 1000 takes the weak valve's 4.1 0.219 -> 0.174 %, docs/results.md)
    outer:
      approach_speed: 0.8  # valve headroom in free space: the 4.1 approach peaks at 6.6 V (1 m/s needs ~8.3 V against B_p)
      loading_speed: 0.7  # in contact the load pressure leaves less pressure drop: a 500 N step at 0.8 m/s needs 9.4 V, at 0.7 7.4 V
