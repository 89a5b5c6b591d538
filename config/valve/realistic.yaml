# A realistic servo valve: a flapper-nozzle valve of this size, spool lag second order at 150 Hz, zeta 0.7
# (data sheets give the -90 deg frequency: 100-200 Hz for two-stage flapper-nozzle valves of 10-40 l/min).
# Layer on a scenario (with the realistic sensors): hydraulic-loading simulate constant_force --sensors realistic --valve realistic
/**:
  ros__parameters:
    valve:
      natural_frequency: 150.0
      damping_ratio: 0.7
      null_bias: 0.0
