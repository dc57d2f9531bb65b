<!--
  The 3-link planar arm of Okabe & Aiyama, Table I: the single source of truth for the arm.
  The planner reads lengths, masses, centres of mass, inertias, friction and limits from this
  file through MuJoCo; only a test holds Table I's numbers to check this file against the paper.

  Horizontal plane: every joint turns about z and gravity points along -z, so gravity exerts no
  joint torque. Contacts are off. Joint angles are relative (q2 from link 1, q3 from link 2).

  Coulomb friction is `frictionloss`, made close to true Coulomb friction by the stiff
  solreffriction/solimpfriction below (DESIGN.md); viscous friction is `damping`.
  Link inertia is about the centre of gravity; only the z entry matters in the plane, the x/y
  entries are set to satisfy MuJoCo's triangle inequality.
-->
<mujoco model="okabe_aiyama_arm3">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.0001" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>

  <default>
    <joint type="hinge" axis="0 0 1" limited="false" armature="0"
           solreffriction="0.0002 1" solimpfriction="0.99 0.999 0.001"/>
    <geom type="capsule" size="0.006" contype="0" conaffinity="0" rgba="0.6 0.6 0.7 1"/>
    <motor ctrllimited="true" forcelimited="true" gear="1"/>
  </default>

  <custom>
    <!-- Planning torque limits tau_lim (Table I), N m. -->
    <numeric name="torque_limit" data="0.900 0.550 0.305"/>
    <!-- Joint velocity limits qd_lim (Table I), rad/s. MJCF has no field for these. -->
    <numeric name="velocity_limit" data="8.38 8.38 13.98"/>
  </custom>

  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="j1" damping="0.10" frictionloss="0.1"/>
      <inertial pos="0.0958 0 0" mass="0.228" diaginertia="174.0e-5 174.0e-5 174.0e-5"/>
      <geom fromto="0 0 0 0.200 0 0"/>
      <body name="link2" pos="0.200 0 0">
        <joint name="j2" damping="0.10" frictionloss="0.3"/>
        <inertial pos="0.0749 0 0" mass="0.119" diaginertia="50.8e-5 50.8e-5 50.8e-5"/>
        <geom fromto="0 0 0 0.150 0 0"/>
        <body name="link3" pos="0.150 0 0">
          <joint name="j3" damping="0.02" frictionloss="0.2"/>
          <inertial pos="0.0036 0 0" mass="0.087" diaginertia="3.2e-5 3.2e-5 3.2e-5"/>
          <geom fromto="0 0 0 0.050 0 0"/>
          <site name="hand" pos="0.050 0 0" size="0.003"/>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Motors: range is the motor's peak torque (3x the planning limit), above tau_lim. -->
  <actuator>
    <motor name="m1" joint="j1" ctrlrange="-2.700 2.700" forcerange="-2.700 2.700"/>
    <motor name="m2" joint="j2" ctrlrange="-1.650 1.650" forcerange="-1.650 1.650"/>
    <motor name="m3" joint="j3" ctrlrange="-0.915 0.915" forcerange="-0.915 0.915"/>
  </actuator>
</mujoco>
