<!--
  KUKA LBR iiwa 14 R820 with a dispensing nozzle on the flange, for MuJoCo 2.2.2.

  Source of kinematics and link inertials (copied exactly, body frames unchanged):
    google-deepmind/mujoco_menagerie, kuka_iiwa_14/iiwa14.xml, commit
    c71a0fa7ee4ebd1c7bc957418eb0f82c7bc1e035 (BSD-3-Clause; the Menagerie model is derived from
    Drake's manipulation/models/iiwa_description/urdf/iiwa14_spheres_dense_collision.urdf).
    Copied: body pos/quat, joint axes (all z of the child frame) and ranges, and every <inertial>
    (mass, pos, diaginertia, quat), including the fixed base (link 0).
  Not copied: meshes, sphere collision geoms, contact excludes, the position actuators
    (gainprm 2000 / biasprm 0 -2000 -200), the light, integrator="implicitfast" (needs MuJoCo
    >= 2.3.3) and autolimits (ranges are written with limited="true" instead).
  Added here (assumptions, stated beside each below and in the README, "Your own arm"): primitive visual geoms, the nozzle body and its
    `hand` site, joint friction/damping, motors, limits as custom numeric data, the keyframe.

  Geoms are visual only (contype/conaffinity 0) and carry no mass (inertiafromgeom="false").
  Coulomb friction is `frictionloss`, made close to true Coulomb friction by the stiff
  solreffriction/solimpfriction below (same as arm3.xml); viscous friction is `damping`.
  Gravity is -9.81 along world z; the base frame is the world frame.
-->
<mujoco model="iiwa14_nozzle">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.0001" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>

  <default>
    <joint type="hinge" axis="0 0 1" limited="true" armature="0"
           solreffriction="0.0002 1" solimpfriction="0.99 0.999 0.001"/>
    <geom type="capsule" contype="0" conaffinity="0" rgba="0.6 0.6 0.6 1"/>
    <site size="0.005" rgba="1 0 0 1"/>
    <motor ctrllimited="true" forcelimited="true" gear="1"/>
    <!-- Menagerie joint range classes: A1/A3/A5 +-170 deg, A2/A4/A6 +-120 deg, A7 +-175 deg. -->
    <default class="r170"><joint range="-2.96706 2.96706"/></default>
    <default class="r120"><joint range="-2.0944 2.0944"/></default>
    <default class="r175"><joint range="-3.05433 3.05433"/></default>
  </default>

  <custom>
    <!-- Maximum joint torques, KUKA LBR iiwa 14 R820 data sheet (A1..A7), N m. -->
    <numeric name="torque_limit" data="320 320 176 176 110 40 40"/>
    <!-- Maximum joint speeds, data sheet 85 85 100 75 130 135 135 deg/s, in rad/s.
         MJCF has no field for these. -->
    <numeric name="velocity_limit" data="1.483530 1.483530 1.745329 1.308997 2.268928 2.356194 2.356194"/>
    <!-- The task: the nozzle tip's position and orientation (m = 6), one redundant DOF. -->
    <text name="task" data="pose"/>
    <!-- Rx = Sigma . q = q3: the upper arm's turn, which carries the elbow around the
         shoulder-wrist line (the self-motion's main joint at the start pose). -->
    <numeric name="sigma" data="0 0 1 0 0 0 0"/>
    <!-- The harness's velocity-loop gains (sim, validate), an ASSUMPTION: a loop bandwidth of
         200 rad/s on the joint's own inertia at the start key, kp = 200 M_jj (M from the chain:
         2.130 2.922 0.884 0.889 0.0236 0.0243 0.00101 kg m^2), ki = 20 kp (the ratio arm3's
         gains have). Measured on the shipped path's optimal plan (sim, README "Your own arm"):
         bandwidths 100 / 200 / 400 rad/s keep the hand within 0.44 / 0.25 / 0.28 mm of the path;
         at 1000 rad/s joints 2 and 3 chatter up to the motors' peak. -->
    <numeric name="servo_kp" data="426 584 177 178 4.71 4.86 0.202"/>
    <numeric name="servo_ki" data="8520 11690 3540 3560 94.2 97.2 4.04"/>
  </custom>

  <!--
    Joint friction: ASSUMPTIONS, not measured and not from KUKA or the Menagerie.
      frictionloss (Coulomb) = 2 % of the joint's torque limit:
        6.40 6.40 3.52 3.52 2.20 0.80 0.80 N m
      damping (viscous) chosen so that damping * velocity_limit = 2 % of the torque limit:
        4.31 4.31 2.02 2.69 0.970 0.340 0.340 N m s/rad
    (For comparison Drake's URDF uses damping 0.5 on every joint and no Coulomb friction.)
  -->
  <worldbody>
    <!-- Link 0 (fixed base). Inertial from the Menagerie; it is welded to the world. -->
    <body name="base">
      <inertial mass="5" pos="-0.1 0 0.07" diaginertia="0.05 0.06 0.03"/>
      <geom type="cylinder" fromto="0 0 0 0 0 0.1575" size="0.11" rgba="0.4 0.4 0.4 1"/>
      <body name="link1" pos="0 0 0.1575">
        <inertial mass="5.76" pos="0 -0.03 0.12" diaginertia="0.0333 0.033 0.0123"/>
        <joint name="joint1" class="r170" frictionloss="6.40" damping="4.31"/>
        <geom fromto="0 0 0 0 0 0.2025" size="0.075"/>
        <body name="link2" pos="0 0 0.2025" quat="0 0 1 1">
          <inertial mass="6.35" pos="0.0003 0.059 0.042" diaginertia="0.0305 0.0304 0.011" quat="0 0 1 1"/>
          <joint name="joint2" class="r120" frictionloss="6.40" damping="4.31"/>
          <geom fromto="0 0 0 0 0.2045 0" size="0.075" rgba="1 0.423529 0.0392157 1"/>
          <body name="link3" pos="0 0.2045 0" quat="0 0 1 1">
            <inertial mass="3.5" pos="0 0.03 0.13" diaginertia="0.025 0.0238 0.0076"/>
            <joint name="joint3" class="r170" frictionloss="3.52" damping="2.02"/>
            <geom fromto="0 0 0 0 0 0.2155" size="0.07"/>
            <body name="link4" pos="0 0 0.2155" quat="1 1 0 0">
              <inertial mass="3.5" pos="0 0.067 0.034" diaginertia="0.017 0.0164 0.006" quat="1 1 0 0"/>
              <joint name="joint4" class="r120" frictionloss="3.52" damping="2.69"/>
              <geom fromto="0 0 0 0 0.1845 0" size="0.07" rgba="1 0.423529 0.0392157 1"/>
              <body name="link5" pos="0 0.1845 0" quat="0 0 1 1">
                <inertial mass="3.5" pos="0.0001 0.021 0.076" diaginertia="0.01 0.0087 0.00449"/>
                <joint name="joint5" class="r170" frictionloss="2.20" damping="0.970"/>
                <geom fromto="0 0 0 0 0 0.2155" size="0.06"/>
                <body name="link6" pos="0 0 0.2155" quat="1 1 0 0">
                  <inertial mass="1.8" pos="0 0.0006 0.0004" diaginertia="0.0049 0.0047 0.0036" quat="1 1 0 0"/>
                  <joint name="joint6" class="r120" frictionloss="0.80" damping="0.340"/>
                  <geom fromto="0 0 0 0 0.081 0" size="0.06" rgba="1 0.423529 0.0392157 1"/>
                  <body name="link7" pos="0 0.081 0" quat="0 0 1 1">
                    <inertial mass="1.2" pos="0 0 0.02" diaginertia="0.001 0.001 0.001"/>
                    <joint name="joint7" class="r175" frictionloss="0.80" damping="0.340"/>
                    <!-- Flange: the Menagerie's attachment_site is at z = 0.045 in this frame. -->
                    <geom type="cylinder" fromto="0 0 0 0 0 0.045" size="0.045" rgba="0.3 0.3 0.3 1"/>
                    <site name="flange" pos="0 0 0.045"/>
                    <!--
                      Dispensing nozzle (ASSUMPTION, not from the Menagerie): a solid cylinder,
                      radius 0.01 m, 0.10 m long along the flange z axis, mass 0.2 kg, rigidly
                      mounted on the flange (a body with no joint is welded to link7).
                      Inertia about its centre: Ixx = Iyy = m (3 r^2 + L^2) / 12 = 1.7167e-4,
                      Izz = m r^2 / 2 = 1.0e-5 kg m^2. `hand` is the nozzle tip.
                    -->
                    <body name="nozzle" pos="0 0 0.045">
                      <inertial mass="0.2" pos="0 0 0.05" diaginertia="1.7167e-4 1.7167e-4 1.0e-5"/>
                      <geom type="cylinder" fromto="0 0 0 0 0 0.10" size="0.01" rgba="0.8 0.8 0.2 1"/>
                      <site name="hand" pos="0 0 0.10" size="0.003"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Motors: range is the harness's motor peak torque, 1.5x the data-sheet maximum
       (torque_limit), as arm3.xml's motors peak above its planning limit: the servo saturates
       above tau_lim, so the harness gate (peak |tau| <= tau_lim) measures what a plan demands
       instead of being met by clipping. A real iiwa's drives stop at the data-sheet figure. -->
  <actuator>
    <motor name="m1" joint="joint1" ctrlrange="-480 480" forcerange="-480 480"/>
    <motor name="m2" joint="joint2" ctrlrange="-480 480" forcerange="-480 480"/>
    <motor name="m3" joint="joint3" ctrlrange="-264 264" forcerange="-264 264"/>
    <motor name="m4" joint="joint4" ctrlrange="-264 264" forcerange="-264 264"/>
    <motor name="m5" joint="joint5" ctrlrange="-165 165" forcerange="-165 165"/>
    <motor name="m6" joint="joint6" ctrlrange="-60 60" forcerange="-60 60"/>
    <motor name="m7" joint="joint7" ctrlrange="-60 60" forcerange="-60 60"/>
  </actuator>

  <keyframe>
    <!-- Elbow-up, wrist-bent, non-singular pose (q2, q4, q6 far from 0, all within range):
         nozzle tip `hand` at (0.55, 0, 0.25) m in the base frame, nozzle axis along -z.
         Solved by Newton iteration on q2, q4, q6 with q1 = q3 = q5 = q7 = 0. -->
    <key name="start" qpos="0 0.573011 0 -1.631679 0 0.936903 0"/>
  </keyframe>
</mujoco>
