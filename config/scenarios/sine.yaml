# Paper section 4.4, eq. (41) with E15: F_r = 500 sin(2 pi t) + 1000 N; statistics for t >= 5 s.
/**:
  ros__parameters:
    use_sim_time: true  # every node follows /clock from bench_simulator
    scenario: sine
    duration: 10.0
    control_period: 2.0e-4
    headline_event: sine
    sine_start: 5.0
    plant:
      specimen_stiffness: 1.0e+5
      contact_position: 0.1
    estimator:
      initial_stiffness: 2.0e+4
      initial_contact_position: 0.095
    spectrum:
      kind: sine
      level: 1000.0
      amplitude: 500.0
      frequency: 1.0
