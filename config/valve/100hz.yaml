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
      command_filter_bandwidth: 600.0  # valve headroom: at 750 rad/s (the static valve's default) a 500 N step needs 8.7 V and overshoots 0.25 %
    outer:
      approach_speed: 0.7  # valve headroom: |u| stays below 8 V (1 m/s needs ~8.3 V against B_p; 0.7 m/s peaks at 7.4 V)
