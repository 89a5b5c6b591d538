# The paper's own settings (section 4, Table 1): the gains, the observer, the impedance and the estimator as
# published. They are the code defaults, so this profile changes nothing on its own; layer it last to undo
# another tuning: hydraulic-loading simulate sine --tuning valve-realistic --tuning paper
/**:
  ros__parameters:
    observer:
      bandwidth: 1000.0
      omega_1: 3.0
      omega_2: 3.0
      omega_3: 1.0
    inner:
      law: auto
      k_1: 1000.0
      k_2: 1000.0
      k_3: 1500.0
      command_filter_bandwidth: 750.0
      valve_natural_frequency: .inf
    estimator:
      gamma_3: 5.0e-05
      gamma_4: 0.5
      initial_stiffness: 20000.0
      initial_contact_position: 0.095
    outer:
      impedance:
        mass: 50.0
        damping: 5000.0
        stiffness: 1000.0
      variable:
        initial: 1000.0
        range: 200000.0
        sigma: 100.0
        rate_threshold: 200.0
      scheduled:
        noise_reference: 0.27
        force_sensor_bandwidth: .inf
