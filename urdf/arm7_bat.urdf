<?xml version="1.0"?>
<!--
  arm7_bat: an anthropomorphic 7-DOF arm (3 shoulder, 1 elbow, 3 wrist revolute joints) holding a
  baseball bat, for nac-sim. SI units, Z up. Every link frame sits at the joint that moves it; at
  q = 0 the arm and the bat point along the link x axes.

  Segment lengths: shoulder-elbow 0.30 m, elbow-wrist 0.28 m, wrist-grip 0.06 m (adult male).
  Masses: upper arm 2.0 kg, forearm 1.3 kg, hand 0.45 kg, bat 0.90 kg (wood, 0.84 m, balance point
  0.561 m from the knob, barrel radius 0.033 m). The two shoulder and the two wrist links are the
  small housings of the spherical joints (visual spheres, no collision shape).
  Inertias are those of the solid collision (or, for the housings, visual) shapes with these masses;
  tests/urdf_model.rs recomputes them from the geometry.
  Collision shapes leave gaps at the joints, so no two links that are not adjacent overlap.
  The arm's base (torso) is fixed to the world by the scene: the shoulder is mounted beside the tee.
-->
<robot name="arm7_bat">
  <material name="skin"><color rgba="0.85 0.68 0.55 1"/></material>
  <material name="shirt"><color rgba="0.15 0.25 0.55 1"/></material>
  <material name="wood"><color rgba="0.80 0.62 0.38 1"/></material>
  <material name="steel"><color rgba="0.5 0.5 0.55 1"/></material>

  <link name="torso">
    <visual>
      <origin xyz="-0.12 0.16 -0.22" rpy="0 0 0"/>
      <geometry><box size="0.22 0.36 0.50"/></geometry>
      <material name="shirt"/>
    </visual>
  </link>

  <!-- Shoulder: yaw (horizontal swing), pitch (raise/lower), roll (about the upper arm). -->
  <joint name="shoulder_yaw" type="revolute">
    <parent link="torso"/>
    <child link="shoulder_yaw_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.2" effort="250" velocity="30"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="shoulder_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="shirt"/>
    </visual>
  </link>

  <joint name="shoulder_pitch" type="revolute">
    <parent link="shoulder_yaw_link"/>
    <child link="shoulder_pitch_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="250" velocity="30"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="shirt"/>
    </visual>
  </link>

  <joint name="shoulder_roll" type="revolute">
    <parent link="shoulder_pitch_link"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.0" upper="2.0" effort="120" velocity="30"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0019093" ixy="0" ixz="0" iyy="0.0085254" iyz="0" izz="0.0085254"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.045" length="0.15"/></geometry>
      <material name="shirt"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.045" length="0.15"/></geometry>
    </collision>
  </link>

  <!-- Elbow: flexion about the upper arm's z axis (the forearm trails a counter-clockwise swing). -->
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.30 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.4" upper="0.05" effort="150" velocity="30"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.13 0 0" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00075418" ixy="0" ixz="0" iyy="0.0038452" iyz="0" izz="0.0038452"/>
    </inertial>
    <visual>
      <origin xyz="0.13 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.035" length="0.13"/></geometry>
      <material name="skin"/>
    </visual>
    <collision>
      <origin xyz="0.13 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.035" length="0.13"/></geometry>
    </collision>
  </link>

  <!-- Wrist: roll (pronation/supination), pitch (flexion), yaw (radial/ulnar deviation: the cock). -->
  <joint name="wrist_roll" type="revolute">
    <parent link="forearm"/>
    <child link="wrist_roll_link"/>
    <origin xyz="0.28 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="40" velocity="30"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000054" ixy="0" ixz="0" iyy="0.000054" iyz="0" izz="0.000054"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="skin"/>
    </visual>
  </link>

  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_roll_link"/>
    <child link="wrist_pitch_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="100" velocity="30"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="wrist_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000054" ixy="0" ixz="0" iyy="0.000054" iyz="0" izz="0.000054"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="skin"/>
    </visual>
  </link>

  <joint name="wrist_yaw" type="revolute">
    <parent link="wrist_pitch_link"/>
    <child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="0.6" effort="100" velocity="30"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.00028594" ixy="0" ixz="0" iyy="0.00042094" iyz="0" izz="0.000615"/>
    </inertial>
    <visual>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <geometry><box size="0.10 0.08 0.035"/></geometry>
      <material name="skin"/>
    </visual>
    <collision>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <geometry><box size="0.10 0.08 0.035"/></geometry>
    </collision>
  </link>

  <!-- The bat is gripped 0.06 m past the wrist, along the hand; its knob sticks out 0.05 m behind. -->
  <joint name="bat_grip" type="fixed">
    <parent link="hand"/>
    <child link="bat"/>
    <origin xyz="0.06 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bat">
    <inertial>
      <origin xyz="0.51085 0 0" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.00040075" ixy="0" ixz="0" iyy="0.036254" iyz="0" izz="0.036254"/>
    </inertial>
    <visual>
      <origin xyz="0.185 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.015" length="0.44"/></geometry>
      <material name="wood"/>
    </visual>
    <visual>
      <origin xyz="0.595 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.033" length="0.324"/></geometry>
      <material name="wood"/>
    </visual>
    <collision name="handle">
      <origin xyz="0.185 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.015" length="0.44"/></geometry>
    </collision>
    <collision name="barrel">
      <origin xyz="0.595 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.033" length="0.324"/></geometry>
    </collision>
  </link>
</robot>
