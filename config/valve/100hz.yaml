# A slower servo valve: spool lag second order at 100 Hz, zeta 0.7 (the low end of flapper-nozzle valves).
# Layer on a scenario: hydraulic-loading simulate constant_force --sensors realistic --valve 100hz
/**:
  ros__parameters:
    valve:
      natural_frequency: 100.0
      damping_ratio: 0.7
      null_bias: 0.0
