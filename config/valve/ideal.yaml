# The paper's static servo valve: the flow follows the command within the control period.
# Layer on a scenario: hydraulic-loading simulate constant_force --valve ideal
/**:
  ros__parameters:
    valve:
      natural_frequency: .inf
      damping_ratio: 0.7
      null_bias: 0.0
