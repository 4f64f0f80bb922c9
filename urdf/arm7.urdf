<?xml version="1.0"?>
<!--
  arm7: a human batter's arm (3 shoulder, 1 elbow, 3 wrist revolute joints), for nac-sim, which
  puts a bat in its hand (the standard bat below, nac-sim's scene.bat default, gripped at
  scene.grip). SI units, Z up. Every link frame sits at the joint that moves it; at q = 0 the
  arm points along the link x axes. The torso (root link) is fixed to the world by the
  scene, the shoulder beside the tee.

  The body is an adult male of stature H = 1.80 m and mass M = 80 kg.

  Segments, after Winter, "Biomechanics and Motor Control of Human Movement", 4th ed. (2009),
  Table 4.1 (Dempster's cadaver data; segment lengths after Drillis & Contini):
    upper arm   length 0.186 H = 0.335 m, mass 0.028 M = 2.24 kg, centre of mass 0.436 of the
                length from the shoulder (0.146 m), radius of gyration about it 0.322 of the
                length, so I = 2.24 kg · (0.108 m)² = 0.02603 kg·m² about the transverse axes;
    forearm     length 0.146 H = 0.263 m, mass 0.016 M = 1.28 kg, centre of mass 0.430 (0.113 m),
                radius of gyration 0.303, I = 0.00812 kg·m²;
    hand        length 0.108 H = 0.194 m, mass 0.006 M = 0.48 kg, radius of gyration 0.297 of the
                hand length, I = 0.00160 kg·m²; its centre of mass is put at the fist that grips
                the handle, 0.06 m past the wrist (the table's 0.506 refers to the open hand).
  The table gives no moment about the segments' long axes; those are a solid cylinder's,
  ½ m r², with the collision radii (0.045, 0.035 m) and a box for the hand.
  The two shoulder and the two wrist links are the housings of the spherical joints: 10 g
  placeholders (URDF needs a mass on every moving link), not anatomy.

  Joint strength (effort, N·m): the mean maximum isometric torque of healthy adult men.
    shoulder_yaw, shoulder_pitch  90   static shoulder flexion, 89.9 N·m ("Dynamic shoulder
                                       flexion strength for use in occupational risk analysis
                                       and clinical assessment", 26 men); yaw (horizontal
                                       flexion, the swing) is given the same, lacking a
                                       comparable horizontal measurement
    shoulder_roll                 48   the strongest shoulder group of an isokinetic study
                                       ("Isokinetic muscle strength parameters for shoulder
                                       movements", Clin. Biomech. 1989: adduction 48.0 N·m in
                                       men), an upper bound for internal/external rotation
    elbow                         58   mean of flexion 0.78 and extension 0.67 N·m per kg body
                                       mass (Lategan & Krüger 2003, 199 men), at 80 kg
    wrist_roll                    14.7 mean of supination 16.2 and pronation 13.1 N·m
                                       (O'Sullivan & Gallwey 2002, J. Electromyogr. Kinesiol.
                                       12:275, 24 men)
    wrist_pitch                   9.7  mean of flexion 12.2 and extension 7.1 N·m
                                       (Delp, Grierson & Buchanan 1996, J. Biomech. 29:1371)
    wrist_yaw                     10.3 mean of radial 11.0 and ulnar 9.5 N·m deviation (ibid.)
  Joint speed (velocity, rad/s): the torque-velocity model's unloaded speed (nac-sim derates the
  torque with Hill's hyperbola and enforces the limit, see src/sim/actuator.rs).
    shoulder_yaw, shoulder_pitch  16.4 the peak rotation of the shoulder segment in professional
                                       batting, 937 °/s (Welch et al. 1995, J. Orthop. Sports
                                       Phys. Ther. 22:193)
    shoulder_roll                 131  peak humeral internal rotation in pitching, 7500 °/s
                                       (Seroyer et al. 2010, Sports Health 2:135)
    elbow                         37   peak elbow angular velocity in pitching, 2100-2700 °/s;
                                       the lower bound (2100 °/s)
    wrist joints                  37   no measured value found; the elbow's
  Joint ranges: generous bounds that leave a swing free; they are not clinical data, and some
  (shoulder roll ±2.0, wrist roll ±1.6 rad) are wider than the normal active ranges. The elbow
  stops at 0.05 rad past straight (hyperextension). Damping: small passive viscous damping (an
  estimate, no source).

  The standard bat (src/sim/bat.rs, BatPreset::Standard): wood, 0.84 m (33 in), 0.9 kg (32 oz),
  balance point 0.561 m from the knob, barrel radius 0.033 m, handle 0.015 m; its moment of
  inertia about the 6-in (0.152 m) point is 0.187 kg·m², at the light end of wood bats. It is gripped 0.07 m past the
  wrist, along the hand (scene.grip); its knob sticks out 0.05 m behind the grip.

  Collision shapes leave gaps at the joints, so no two links that are not adjacent overlap; the
  torso and the head collide with the arm and the bat (nac-sim reports such strikes).
-->
<robot name="arm7">
  <material name="skin"><color rgba="0.85 0.68 0.55 1"/></material>
  <material name="shirt"><color rgba="0.15 0.25 0.55 1"/></material>

  <link name="torso">
    <visual>
      <origin xyz="-0.03 0.24 -0.24" rpy="0 0 0"/>
      <geometry><cylinder radius="0.15" length="0.50"/></geometry>
      <material name="shirt"/>
    </visual>
    <visual>
      <origin xyz="-0.03 0.24 0.24" rpy="0 0 0"/>
      <geometry><sphere radius="0.11"/></geometry>
      <material name="skin"/>
    </visual>
    <collision name="trunk">
      <origin xyz="-0.03 0.24 -0.24" rpy="0 0 0"/>
      <geometry><cylinder radius="0.15" length="0.50"/></geometry>
    </collision>
    <collision name="head">
      <origin xyz="-0.03 0.24 0.24" rpy="0 0 0"/>
      <geometry><sphere radius="0.11"/></geometry>
    </collision>
  </link>

  <!-- Shoulder: yaw (horizontal swing), pitch (raise/lower), roll (about the upper arm). -->
  <joint name="shoulder_yaw" type="revolute">
    <parent link="torso"/>
    <child link="shoulder_yaw_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.2" effort="90" velocity="16.4"/>
    <dynamics damping="0.2" friction="0"/>
  </joint>
  <link name="shoulder_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0.000002" ixy="0" ixz="0" iyy="0.000002" iyz="0" izz="0.000002"/>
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
    <limit lower="-1.6" upper="1.6" effort="90" velocity="16.4"/>
    <dynamics damping="0.2" friction="0"/>
  </joint>
  <link name="shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0.000002" ixy="0" ixz="0" iyy="0.000002" iyz="0" izz="0.000002"/>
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
    <limit lower="-2.0" upper="2.0" effort="48" velocity="131"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.146 0 0" rpy="0 0 0"/>
      <mass value="2.24"/>
      <inertia ixx="0.002268" ixy="0" ixz="0" iyy="0.02603" iyz="0" izz="0.02603"/>
    </inertial>
    <visual>
      <origin xyz="0.165 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.045" length="0.18"/></geometry>
      <material name="shirt"/>
    </visual>
    <collision>
      <origin xyz="0.165 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.045" length="0.18"/></geometry>
    </collision>
  </link>

  <!-- Elbow: flexion about the upper arm's z axis (the forearm trails a counter-clockwise swing). -->
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.335 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.4" upper="0.05" effort="58" velocity="37"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.113 0 0" rpy="0 0 0"/>
      <mass value="1.28"/>
      <inertia ixx="0.000784" ixy="0" ixz="0" iyy="0.00812" iyz="0" izz="0.00812"/>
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
    <origin xyz="0.263 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="14.7" velocity="37"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0.000002" ixy="0" ixz="0" iyy="0.000002" iyz="0" izz="0.000002"/>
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
    <limit lower="-1.2" upper="1.2" effort="9.7" velocity="37"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="wrist_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="0.000002" ixy="0" ixz="0" iyy="0.000002" iyz="0" izz="0.000002"/>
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
    <limit lower="-1.5" upper="0.6" effort="10.3" velocity="37"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <mass value="0.48"/>
      <inertia ixx="0.000305" ixy="0" ixz="0" iyy="0.0016" iyz="0" izz="0.0016"/>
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

</robot>
