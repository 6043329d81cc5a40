<?xml version="1.0"?>
<!-- Four-omniwheel base. Single source of the robot geometry (plain URDF, no xacro).
     base_link: robot centre on the floor plane, REP-103 axes (x forward, y left, z up).
     Wheel i joint frame: origin at the wheel centre, yaw = atan2(y_i, x_i) (x of that frame
     points radially outward), and the joint axis is -x, radially INWARD. A positive joint
     velocity then rolls the wheel so that the robot moves along axle x z = z x (outward
     radius), counter-clockwise tangential: the positive rim speed v_i of the paper's eq. 1
     (v0 = vx + l w, v1 = -vx + l w, v2 = -vy + l w, v3 = vy + l w at heading 0). -->
<robot name="omni">

  <material name="chassis_grey">
    <color rgba="0.6 0.6 0.62 1"/>
  </material>
  <material name="wheel_dark">
    <color rgba="0.15 0.15 0.15 1"/>
  </material>
  <material name="roller_orange">
    <color rgba="1 0.5 0.05 1"/>
  </material>
  <material name="mast_grey">
    <color rgba="0.8 0.8 0.8 1"/>
  </material>
  <material name="marker_blue">
    <color rgba="0 0.2 1 1"/>
  </material>
  <material name="marker_green">
    <color rgba="0 0.8 0.1 1"/>
  </material>

  <!-- Root link: no inertial on purpose (KDL does not accept an inertia on the root link). -->
  <link name="base_link"/>

  <joint name="chassis_joint" type="fixed">
    <parent link="base_link"/>
    <child link="chassis_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Body: solid cylinder r=0.13 m, h=0.06 m, centred at z=0.08 m, m=3 kg. -->
  <link name="chassis_link">
    <inertial>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.013575" ixy="0" ixz="0" iyy="0.013575" iyz="0" izz="0.02535"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.13" length="0.06"/>
      </geometry>
      <material name="chassis_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.13" length="0.06"/>
      </geometry>
    </collision>
  </link>

  <!-- Wheel 0 at (0, -0.15): yaw atan2(y, x) = -1.5707963, axle -x (radially inward). -->
  <joint name="wheel_0_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_0_link"/>
    <origin xyz="0 -0.15 0.05" rpy="0 0 -1.5707963"/>
    <axis xyz="-1 0 0"/>
  </joint>

  <link name="wheel_0_link">
    <!-- Solid cylinder r=0.05 m, width 0.03 m, m=0.25 kg; axle along x. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0003125" ixy="0" ixz="0" iyy="0.000175" iyz="0" izz="0.000175"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry>
        <cylinder radius="0.05" length="0.03"/>
      </geometry>
    </collision>
    <!-- Hub (same axis and width as the collision cylinder, smaller radius so the rollers show). -->
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry>
        <cylinder radius="0.036" length="0.03"/>
      </geometry>
      <material name="wheel_dark"/>
    </visual>
    <!-- Six free rollers, visuals only, every 60 deg around the axle; roller axis tangent to the rim. -->
    <visual>
      <origin xyz="0 0.039 0" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0.0195 0.033775" rpy="1.0471976 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0195 0.033775" rpy="2.0943951 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.039 0" rpy="3.1415927 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0195 -0.033775" rpy="4.1887902 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0.0195 -0.033775" rpy="5.2359878 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
  </link>

  <!-- Wheel 1 at (0, 0.15): yaw atan2(y, x) = 1.5707963, axle -x (radially inward). -->
  <joint name="wheel_1_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_1_link"/>
    <origin xyz="0 0.15 0.05" rpy="0 0 1.5707963"/>
    <axis xyz="-1 0 0"/>
  </joint>

  <link name="wheel_1_link">
    <!-- Solid cylinder r=0.05 m, width 0.03 m, m=0.25 kg; axle along x. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0003125" ixy="0" ixz="0" iyy="0.000175" iyz="0" izz="0.000175"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry>
        <cylinder radius="0.05" length="0.03"/>
      </geometry>
    </collision>
    <!-- Hub (same axis and width as the collision cylinder, smaller radius so the rollers show). -->
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry>
        <cylinder radius="0.036" length="0.03"/>
      </geometry>
      <material name="wheel_dark"/>
    </visual>
    <!-- Six free rollers, visuals only, every 60 deg around the axle; roller axis tangent to the rim. -->
    <visual>
      <origin xyz="0 0.039 0" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0.0195 0.033775" rpy="1.0471976 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0195 0.033775" rpy="2.0943951 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.039 0" rpy="3.1415927 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0195 -0.033775" rpy="4.1887902 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0.0195 -0.033775" rpy="5.2359878 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
  </link>

  <!-- Wheel 2 at (-0.15, 0): yaw atan2(y, x) = 3.1415927, axle -x (radially inward). -->
  <joint name="wheel_2_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_2_link"/>
    <origin xyz="-0.15 0 0.05" rpy="0 0 3.1415927"/>
    <axis xyz="-1 0 0"/>
  </joint>

  <link name="wheel_2_link">
    <!-- Solid cylinder r=0.05 m, width 0.03 m, m=0.25 kg; axle along x. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0003125" ixy="0" ixz="0" iyy="0.000175" iyz="0" izz="0.000175"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry>
        <cylinder radius="0.05" length="0.03"/>
      </geometry>
    </collision>
    <!-- Hub (same axis and width as the collision cylinder, smaller radius so the rollers show). -->
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry>
        <cylinder radius="0.036" length="0.03"/>
      </geometry>
      <material name="wheel_dark"/>
    </visual>
    <!-- Six free rollers, visuals only, every 60 deg around the axle; roller axis tangent to the rim. -->
    <visual>
      <origin xyz="0 0.039 0" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0.0195 0.033775" rpy="1.0471976 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0195 0.033775" rpy="2.0943951 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.039 0" rpy="3.1415927 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0195 -0.033775" rpy="4.1887902 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0.0195 -0.033775" rpy="5.2359878 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
  </link>

  <!-- Wheel 3 at (0.15, 0): yaw atan2(y, x) = 0, axle -x (radially inward). -->
  <joint name="wheel_3_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_3_link"/>
    <origin xyz="0.15 0 0.05" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
  </joint>

  <link name="wheel_3_link">
    <!-- Solid cylinder r=0.05 m, width 0.03 m, m=0.25 kg; axle along x. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0003125" ixy="0" ixz="0" iyy="0.000175" iyz="0" izz="0.000175"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry>
        <cylinder radius="0.05" length="0.03"/>
      </geometry>
    </collision>
    <!-- Hub (same axis and width as the collision cylinder, smaller radius so the rollers show). -->
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry>
        <cylinder radius="0.036" length="0.03"/>
      </geometry>
      <material name="wheel_dark"/>
    </visual>
    <!-- Six free rollers, visuals only, every 60 deg around the axle; roller axis tangent to the rim. -->
    <visual>
      <origin xyz="0 0.039 0" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0.0195 0.033775" rpy="1.0471976 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0195 0.033775" rpy="2.0943951 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.039 0" rpy="3.1415927 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0195 -0.033775" rpy="4.1887902 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0.0195 -0.033775" rpy="5.2359878 0 0"/>
      <geometry>
        <cylinder radius="0.011" length="0.03"/>
      </geometry>
      <material name="roller_orange"/>
    </visual>
  </link>

  <!-- marker_center: blue ball over the robot centre, 40 mm diameter, on a thin mast from the chassis top. -->
  <joint name="marker_center_joint" type="fixed">
    <parent link="base_link"/>
    <child link="marker_center_link"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
  </joint>

  <link name="marker_center_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.02"/>
      </geometry>
      <material name="marker_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.004" length="0.07"/>
      </geometry>
      <material name="mast_grey"/>
    </visual>
  </link>

  <!-- marker_heading: green ball toward +x (heading), 40 mm diameter, on a thin mast from the chassis top. -->
  <joint name="marker_heading_joint" type="fixed">
    <parent link="base_link"/>
    <child link="marker_heading_link"/>
    <origin xyz="0.12 0 0.2" rpy="0 0 0"/>
  </joint>

  <link name="marker_heading_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.02"/>
      </geometry>
      <material name="marker_green"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.004" length="0.07"/>
      </geometry>
      <material name="mast_grey"/>
    </visual>
  </link>

</robot>
