# Paper section 4.2: 200 N; K_1 jumps from 1e5 to 1.5e5 N/m at 5 s.
/**:
  ros__parameters:
    use_sim_time: true  # every node follows /clock from bench_simulator
    scenario: stiffness_change
    duration: 10.0
    control_period: 2.0e-4
    headline_event: stiffness_change
    headline_time: 5.0
    plant:
      specimen_stiffness: 1.0e+5
      contact_position: 0.1
      stiffness_step_time: 5.0
      stiffness_step_value: 1.5e+5
    estimator:
      initial_stiffness: 2.0e+4
      initial_contact_position: 0.095
    spectrum:
      kind: constant
      level: 200.0
