<?xml version="1.0"?>
<!-- The rig's frames (REP 103 / 105), for robot_state_publisher: TF of every frame the contract's messages name
     (msg_defs/contract.yaml frame_id), the piston from /rig/joint_states. x along the stroke, toward the specimen. -->
<robot name="hydraulic_loading_rig">
  <link name="rig_base"/>       <!-- the load frame: the fixed reaction base the cylinder is mounted on -->
  <link name="cylinder"/>       <!-- the cylinder body: chamber pressures P_A (cap side), P_B (rod side) -->
  <link name="piston_rod"/>     <!-- moves with the piston, x_p from the LVDT -->
  <link name="load_cell"/>      <!-- on the rod end, through the SEA: F_1 along x -->
  <joint name="cylinder_mount" type="fixed">
    <parent link="rig_base"/>
    <child link="cylinder"/>
  </joint>
  <joint name="piston" type="prismatic">
    <parent link="cylinder"/>
    <child link="piston_rod"/>
    <axis xyz="1 0 0"/>
    <!-- the stroke ends (safety.position_low / position_high), the velocity limit, the force limit in N -->
    <limit lower="-0.05" upper="0.30" velocity="1.5" effort="3000.0"/>
  </joint>
  <joint name="load_cell_mount" type="fixed">
    <parent link="piston_rod"/>
    <child link="load_cell"/>
  </joint>
</robot>
