# Paper section 4.1: constant 1000 N, x_e = 0.1 m, K_1 = 1e5 N/m; approach from rest at x = 0.
/**:
  ros__parameters:
    use_sim_time: true  # every node follows /clock from bench_simulator
    scenario: constant_force
    duration: 10.0
    control_period: 2.0e-4
    headline_event: approach
    headline_time: 0.0
    plant:
      specimen_stiffness: 1.0e+5
      contact_position: 0.1
    estimator:
      initial_stiffness: 2.0e+4
      initial_contact_position: 0.095
    spectrum:
      kind: constant
      level: 1000.0
