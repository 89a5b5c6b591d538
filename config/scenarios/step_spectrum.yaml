# Paper section 4.3 (Figure 10 is missing): 500 N, 1000 N at 2.5 s, 1500 N at 5 s, 1000 N at 7.5 s.
/**:
  ros__parameters:
    use_sim_time: true  # every node follows /clock from bench_simulator
    scenario: step_spectrum
    duration: 10.0
    control_period: 2.0e-4
    headline_event: step
    headline_time: 5.0
    plant:
      specimen_stiffness: 1.0e+5
      contact_position: 0.1
    estimator:
      initial_stiffness: 2.0e+4
      initial_contact_position: 0.095
    spectrum:
      kind: steps
      step_times: [0.0, 2.5, 5.0, 7.5]
      step_values: [500.0, 1000.0, 1500.0, 1000.0]
