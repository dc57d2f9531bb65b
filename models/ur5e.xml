<!--
  Universal Robots UR5e with a bent dispensing nozzle on the flange, for MuJoCo 2.2.2.

  Source of kinematics and link inertials (copied exactly, body frames unchanged):
    google-deepmind/mujoco_menagerie, universal_robots_ur5e/ur5e.xml, commit
    1b428b08bb26ca6024e7b21e8ff21a59f847eb87 (BSD-3-Clause).
    Copied: body pos/quat, joint axes and ranges (+-2 pi, the elbow +-pi), armature 0.1 on every
    joint, and every <inertial> (mass, pos, diaginertia, quat), the fixed base included.
  Not copied: meshes, collision geoms, materials, the light, the position actuators (kp 3500 /
    3000) and their damping (200 / 15 N m s/rad, a position servo's stabiliser, not friction),
    autolimits (ranges are written with limited="true" instead).
  Added here (assumptions, stated beside each below and in the README, "Your own arm"):
    primitive visual geoms, the nozzle body and its `hand` site, joint friction, motors, limits
    as custom numeric data, the servo gains, the keyframe.

  Geoms are visual only (contype/conaffinity 0) and carry no mass (inertiafromgeom="false").
  Coulomb friction is `frictionloss`, made close to true Coulomb friction by the stiff
  solreffriction/solimpfriction below (as in arm3.xml and iiwa14.xml); viscous friction is
  `damping`. Gravity is -9.81 along world z; the base frame is the world frame.
-->
<mujoco model="ur5e_nozzle">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.0001" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>

  <default>
    <joint type="hinge" axis="0 1 0" limited="true" range="-6.28319 6.28319" armature="0.1"
           solreffriction="0.0002 1" solimpfriction="0.99 0.999 0.001"/>
    <geom type="capsule" contype="0" conaffinity="0" rgba="0.49 0.678 0.8 1"/>
    <site size="0.005" rgba="1 0 0 1"/>
    <motor ctrllimited="true" forcelimited="true" gear="1"/>
  </default>

  <custom>
    <!-- Maximum joint torques, Universal Robots' published figures for the UR5e (size 3 joints
         150 N m, size 1 joints 28 N m). -->
    <numeric name="torque_limit" data="150 150 150 28 28 28"/>
    <!-- Maximum joint speeds, 180 deg/s on every joint (Universal Robots' data sheet), in rad/s.
         MJCF has no field for these. -->
    <numeric name="velocity_limit" data="3.141593 3.141593 3.141593 3.141593 3.141593 3.141593"/>
    <!-- The task: the nozzle tip's position and the nozzle's axis (m = 5); the nozzle is
         symmetric, so its turn about its own axis is free: one redundant DOF. -->
    <text name="task" data="axis"/>
    <!-- Rx = Sigma . q = q6: the flange's turn, which swings the bent nozzle about its own axis
         (the self-motion's main joint). -->
    <numeric name="sigma" data="0 0 0 0 0 1"/>
    <!-- The harness's velocity-loop gains (sim, validate), an ASSUMPTION: a loop bandwidth of
         30 rad/s on the joint's own inertia at the start key, kp = 30 M_jj
         (M from the chain, armature included: 1.031 2.204 0.805 0.126 0.108 0.100 kg m^2),
         ki = 20 kp. Measured on the shipped path's optimal plan (0.7455 m/s, 10 mm corners
         taken at 56 m/s^2; sim): bandwidths 400 / 200 / 100 / 50 / 25 rad/s peak joint 2 at
         1.40 / 1.18 / 1.06 / 0.99 / 0.95 tau_lim where the path's curvature jumps (its planned
         torque steps by 0.9 tau_lim in one sample), with the hand within 0.22 (200 rad/s) to
         0.61 mm (25 rad/s) of the path. -->
    <numeric name="servo_kp" data="30.93 66.12 24.15 3.78 3.24 3.0"/>
    <numeric name="servo_ki" data="618.6 1322.4 483.0 75.6 64.8 60.0"/>
  </custom>

  <!--
    Joint friction: ASSUMPTIONS, not measured and not from Universal Robots or the Menagerie.
      frictionloss (Coulomb) = 2 % of the joint's torque limit: 3.0 3.0 3.0 0.56 0.56 0.56 N m
      damping (viscous) chosen so that damping * velocity_limit = 2 % of the torque limit:
        0.955 0.955 0.955 0.178 0.178 0.178 N m s/rad
  -->
  <worldbody>
    <body name="base" quat="1 0 0 1">
      <inertial mass="4.0" pos="0 0 0" diaginertia="0.00443333156 0.00443333156 0.0072"/>
      <geom type="cylinder" fromto="0 0 0 0 0 0.1" size="0.075" rgba="0.2 0.2 0.2 1"/>
      <body name="shoulder_link" pos="0 0 0.163">
        <inertial mass="3.7" pos="0 0 0" diaginertia="0.0102675 0.0102675 0.00666"/>
        <joint name="shoulder_pan_joint" axis="0 0 1" frictionloss="3.0" damping="0.955"/>
        <geom type="cylinder" fromto="0 0 -0.06 0 0 0.06" size="0.06"/>
        <body name="upper_arm_link" pos="0 0.138 0" quat="1 0 1 0">
          <inertial mass="8.393" pos="0 0 0.2125" diaginertia="0.133886 0.133886 0.0151074"/>
          <joint name="shoulder_lift_joint" frictionloss="3.0" damping="0.955"/>
          <geom fromto="0 0 0 0 0 0.425" size="0.05" rgba="0.82 0.82 0.82 1"/>
          <body name="forearm_link" pos="0 -0.131 0.425">
            <inertial mass="2.275" pos="0 0 0.196" diaginertia="0.0311796 0.0311796 0.004095"/>
            <joint name="elbow_joint" range="-3.1415 3.1415" frictionloss="3.0" damping="0.955"/>
            <geom fromto="0 0 0 0 0 0.392" size="0.038" rgba="0.82 0.82 0.82 1"/>
            <body name="wrist_1_link" pos="0 0 0.392" quat="1 0 1 0">
              <inertial mass="1.219" pos="0 0.127 0" diaginertia="0.0025599 0.0025599 0.0021942"/>
              <joint name="wrist_1_joint" frictionloss="0.56" damping="0.178"/>
              <geom fromto="0 0 0 0 0.127 0" size="0.04"/>
              <body name="wrist_2_link" pos="0 0.127 0">
                <inertial mass="1.219" pos="0 0 0.1" diaginertia="0.0025599 0.0025599 0.0021942"/>
                <joint name="wrist_2_joint" axis="0 0 1" frictionloss="0.56" damping="0.178"/>
                <geom fromto="0 0 0 0 0 0.1" size="0.04"/>
                <body name="wrist_3_link" pos="0 0 0.1">
                  <inertial mass="0.1889" pos="0 0.0771683 0" quat="1 0 0 1"
                      diaginertia="0.000132134 9.90863e-05 9.90863e-05"/>
                  <joint name="wrist_3_joint" frictionloss="0.56" damping="0.178"/>
                  <geom type="cylinder" fromto="0 0.06 0 0 0.1 0" size="0.04" rgba="0.3 0.3 0.3 1"/>
                  <!-- Flange: 0.1 m along wrist_3's y axis (the joint's axis), its z out of it. -->
                  <site name="flange" pos="0 0.1 0" zaxis="0 1 0"/>
                  <!--
                    Dispensing nozzle (ASSUMPTION, not from the Menagerie): a straight tube
                    0.10 m long, radius 0.01 m, mass 0.2 kg, mounted on the flange at 45 degrees
                    to the flange's axis, so that turning it about its own axis moves the wrist
                    (a nozzle along the flange axis would leave that turn to joint 6 alone).
                    Inertia about its centre along the tube u = (sin 45, 0, cos 45) (flange
                    frame): I = I_perp (E - u u^T) + I_ax u u^T, I_perp = m (3 r^2 + L^2) / 12 =
                    1.7167e-4, I_ax = m r^2 / 2 = 1.0e-5 kg m^2. `hand` is the nozzle tip, its
                    z axis along the tube.
                  -->
                  <body name="nozzle" pos="0 0.1 0" zaxis="0 1 0">
                    <inertial mass="0.2" pos="0.035355 0 0.035355"
                        fullinertia="9.0833e-5 1.7167e-4 9.0833e-5 0 -8.0833e-5 0"/>
                    <geom type="cylinder" fromto="0 0 0 0.070711 0 0.070711" size="0.01" rgba="0.8 0.8 0.2 1"/>
                    <site name="hand" pos="0.070711 0 0.070711" zaxis="1 0 1" size="0.003"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Motors: range is the harness's motor peak torque, 1.5x the published maximum
       (torque_limit), as for arm3.xml and iiwa14.xml: the servo saturates above tau_lim, so
       the harness gate (peak |tau| <= tau_lim) measures what a plan demands. -->
  <actuator>
    <motor name="m1" joint="shoulder_pan_joint" ctrlrange="-225 225" forcerange="-225 225"/>
    <motor name="m2" joint="shoulder_lift_joint" ctrlrange="-225 225" forcerange="-225 225"/>
    <motor name="m3" joint="elbow_joint" ctrlrange="-225 225" forcerange="-225 225"/>
    <motor name="m4" joint="wrist_1_joint" ctrlrange="-42 42" forcerange="-42 42"/>
    <motor name="m5" joint="wrist_2_joint" ctrlrange="-42 42" forcerange="-42 42"/>
    <motor name="m6" joint="wrist_3_joint" ctrlrange="-42 42" forcerange="-42 42"/>
  </actuator>

  <keyframe>
    <key name="start" qpos="-1.5708 -1.5708 1.5708 -1.5708 -1.5708 0"/>
  </keyframe>
</mujoco>
