# The topic contract of hydraulic_loading: every topic, its type, who publishes and subscribes,
# the fields used with their SI units, and its QoS. Nodes, the recorder and the tests read this file;
# test/test_contract.py fails if the code and this file drift.
#
# "named values": a sensor_msgs/JointState whose `name` lists quantities and whose `position` holds
# their values (same index, SI units as listed); used where common_interfaces has no stamped vector.
# frame_id: the header.frame_id (REP 105), a link of config/rig.urdf: rig_base (the load frame, x along the stroke
# toward the specimen), cylinder (fixed to it), piston_rod (the prismatic joint `piston`, x_p), load_cell (on the rod
# end, measuring F_1 along x). robot_state_publisher with that URDF gives their TF from /rig/joint_states.
namespace: /rig
qos:
  control:   {reliability: reliable, durability: volatile, history: keep_last, depth: 1000}
  latched:   {reliability: reliable, durability: transient_local, history: keep_last, depth: 1}
  clock:     {reliability: reliable, durability: volatile, history: keep_last, depth: 1000}  # a lagging recorder loses none
  # a realtime subscriber of sensor data (realtime_qos): best effort matches a SensorDataQoS driver (best effort, what
  # hardware drivers publish) and a reliable one; a late sample is worth nothing in realtime, so the newest few are kept
  sensor_data: {reliability: best_effort, durability: volatile, history: keep_last, depth: 5}
topics:
  - name: /clock
    type: rosgraph_msgs/msg/Clock
    publisher: bench_simulator
    subscribers: []
    qos: clock
    fields: {clock: "sim time t_k = k T_s (s) of the newest sample, at the simulator's clock_publish_frequency (1 kHz: every 5th sample of 0.2 ms)"}
  - name: /rig/joint_states
    type: sensor_msgs/msg/JointState
    frame_id: rig_base
    publisher: bench_simulator
    subscribers: [impedance_controller, rbf_observer, position_controller]
    qos: control
    realtime_qos: sensor_data
    fields: {header.stamp: "t_k", name: "[piston]", position: "[x_p] LVDT (m)"}
  - name: /rig/load_cell
    type: geometry_msgs/msg/WrenchStamped
    frame_id: load_cell
    publisher: bench_simulator
    subscribers: [impedance_controller]
    qos: control
    realtime_qos: sensor_data
    fields: {header.stamp: "t_k", wrench.force.x: "F_1 contact force (N)"}
  - name: /rig/pressure_a
    type: sensor_msgs/msg/FluidPressure
    frame_id: cylinder
    publisher: bench_simulator
    subscribers: [position_controller, impedance_controller]
    qos: control
    realtime_qos: sensor_data
    fields: {header.stamp: "t_k", fluid_pressure: "P_A cap-side chamber (Pa)"}
  - name: /rig/pressure_b
    type: sensor_msgs/msg/FluidPressure
    frame_id: cylinder
    publisher: bench_simulator
    subscribers: [position_controller, impedance_controller]
    qos: control
    realtime_qos: sensor_data
    fields: {header.stamp: "t_k", fluid_pressure: "P_B rod-side chamber (Pa)"}
  - name: /rig/ground_truth
    names: [position, velocity, acceleration, load_pressure, force, stiffness, contact_position]  # the JointState's name[] (position[] holds the values)
    type: sensor_msgs/msg/JointState
    publisher: bench_simulator
    subscribers: []
    qos: control
    fields:
      header.stamp: "t_k"
      named values: "position (m), velocity (m/s), acceleration (m/s^2), load_pressure (Pa), force (N), stiffness K_m (N/m), contact_position x_e (m)"
  - name: /rig/force_reference
    type: geometry_msgs/msg/WrenchStamped
    frame_id: load_cell
    publisher: impedance_controller
    subscribers: []
    qos: control
    fields: {header.stamp: "t_k", wrench.force.x: "F_r load spectrum (N)"}
  - name: /rig/position_command
    names: [position, velocity, acceleration, jerk, valve_enable]  # the JointState's name[] (position[] holds the values)
    type: sensor_msgs/msg/JointState
    publisher: impedance_controller
    subscribers: [position_controller]
    qos: control
    fields:
      header.stamp: "t_k"
      named values: "position r = x_r + e raw command (m), velocity r1 (m/s), acceleration r2 (m/s^2), jerk r3 (m/s^3): derivative feed-forward for the command filter (0 under the paper's laws); valve_enable (1, or 0 after a stop: valve null)"
  - name: /rig/impedance_state
    names: [stiffness_estimate, contact_position_estimate, damping, force_error, force_error_rate, reference_position, in_contact]  # the JointState's name[] (position[] holds the values)
    type: sensor_msgs/msg/JointState
    publisher: impedance_controller
    subscribers: []
    qos: control
    fields:
      header.stamp: "t_k"
      named values: "stiffness_estimate K_m_hat (N/m), contact_position_estimate x_e_hat (m), damping B_d (N s/m), force_error F_E (N), force_error_rate (N/s), reference_position x_r (m), in_contact (0/1)"
  - name: /rig/state_estimate
    names: [position, velocity, acceleration]  # the JointState's name[] (position[] holds the values)
    type: sensor_msgs/msg/JointState
    publisher: rbf_observer
    subscribers: [position_controller, impedance_controller]
    qos: control
    fields:
      header.stamp: "t_k"
      named values: "position x1_hat (m), velocity x2_hat (m/s), acceleration x3_hat (m/s^2)"
  - name: /rig/valve_command
    names: [voltage, flow_input, saturated, position_command, velocity_command, load_pressure]  # the JointState's name[] (position[] holds the values)
    type: sensor_msgs/msg/JointState
    publisher: position_controller
    subscribers: [bench_simulator, rbf_observer, impedance_controller]
    qos: control
    fields:
      header.stamp: "t_k"
      named values: "voltage u (V), flow_input U (V sqrt(Pa)), saturated (0/1), position_command x_c (m), velocity_command x_c' (m/s), load_pressure P_L = P_A - P_B (Pa) the command was computed with (the observer's input for the next sample: it needs no pressure topic)"
  - name: /rig/recorder_status
    names: [last_sample]  # the JointState's name[] (position[] holds the values)
    type: sensor_msgs/msg/JointState
    publisher: bag_recorder
    subscribers: [bench_simulator]
    qos: control
    optional: true
    fields:
      header.stamp: "t_k of the newest sample recorded"
      header.frame_id: "the reporting node (bag_recorder, or the run tool's collector): the simulator waits for the slowest"
      named values: "last_sample k (flow control: lockstep waits when the recorder falls behind)"
  - name: /rig/safety_status
    type: diagnostic_msgs/msg/DiagnosticStatus
    publisher: impedance_controller
    subscribers: [bench_simulator]
    qos: latched
    fields:
      level: "OK / WARN (indicate) / ERROR (hold, unload, stop)"
      message: "the latched action and the newest trip"
      values: "action, trips, invalid_samples, and per trip: source, time (s), value, bound, action, cycles"
  - name: /rig/procedure_status
    type: diagnostic_msgs/msg/DiagnosticStatus
    publisher: impedance_controller
    subscribers: [bench_simulator]
    qos: latched
    optional: true
    fields:
      level: "OK (running, returning) / WARN (held, unloading, interlock, ended) / ERROR (ended by a specimen failure)"
      message: "step i/n name: state, or how the procedure ended"
      values: "procedure, state, step, steps, step_name, step_kind, step_time_s, step_cycles, taper_in_cycles, taper_out_cycles, cycles (programmed full cycles), measured_cycles (rainflow of F_1), reversals, damage, stiffness_reference_n_per_m, stiffness_drop_pct, ended, failure_cycle; published at each change of step or state and once a second of sim time, only while the programme is a procedure (spectrum.kind procedure); the simulator ends the run when state is ended"
  - name: /rig/cycle_records
    names: [cycle, step, peak, valley, programmed_peak, programmed_valley, stiffness]  # the JointState's name[] (position[] holds the values)
    type: sensor_msgs/msg/JointState
    frame_id: load_cell
    publisher: impedance_controller
    subscribers: []
    qos: control
    optional: true
    fields:
      header.stamp: "t_k of the cycle's last sample"
      named values: "one per full-amplitude cycle of a procedure's cycles step: cycle (the programme's full cycles so far), step (1-based), peak and valley of the measured F_1 over the cycle (N), programmed_peak, programmed_valley (N), stiffness (the cycle's least-squares slope of F_1 over x_p, N/m; 0 if none)"
  - name: /diagnostics
    type: diagnostic_msgs/msg/DiagnosticArray
    publisher: bench_simulator
    subscribers: []
    qos: control
    fields: {status: "bench_simulator: pacing, deadline misses, stale commands, loop latency (s); impedance_controller (also publishing): one status per safety trip"}
