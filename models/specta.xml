<mujoco model="specta-reference">
  <compiler angle="radian" inertiafromgeom="false"/>

  <option timestep="0.001" tolerance="1e-12" iterations="50">
    <flag contact="disable" eulerdamp="disable" autoreset="disable" island="disable"/>
  </option>

  <worldbody>
    <geom name="unit1/motor_housing" size="0.03 0.022" pos="0 0.05 0.12" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.25 0.25 0.28 1"/>
    <geom name="unit1/ratchet_pawl" size="0.008 0.01 0.015" pos="0 0.14 0.06" type="box" rgba="0.25 0.25 0.28 1"/>
    <geom name="unit1/psi_disc_in" size="0.026 0.004" pos="0 0.104 0.12" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.95 0.55 0.1 1"/>
    <geom size="0.002 0.007 0.09" pos="-0.03 0.19 0.21" type="box" rgba="0.1 0.1 0.1 1"/>
    <geom size="0.002 0.007 0.09" pos="0.03 0.19 0.21" type="box" rgba="0.1 0.1 0.1 1"/>
    <geom name="unit2/motor_housing" size="0.03 0.022" pos="0 0.19 0.12" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.25 0.25 0.28 1"/>
    <geom name="unit2/gearbox_housing" size="0.022 0.012" pos="0 0.224 0.12" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.2 0.35 0.7 1"/>
    <geom name="unit2/ratchet_pawl" size="0.008 0.01 0.015" pos="0 0.28 0.06" type="box" rgba="0.25 0.25 0.28 1"/>
    <geom name="unit2/psi_disc_in" size="0.026 0.004" pos="0 0.244 0.12" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.95 0.55 0.1 1"/>
    <geom size="0.002 0.007 0.09" pos="-0.03 0.33 0.21" type="box" rgba="0.1 0.1 0.1 1"/>
    <geom size="0.002 0.007 0.09" pos="0.03 0.33 0.21" type="box" rgba="0.1 0.1 0.1 1"/>
    <geom name="unit3/motor_housing" size="0.03 0.022" pos="0 -0.16 0.3" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.25 0.25 0.28 1"/>
    <geom name="unit3/gearbox_housing" size="0.022 0.012" pos="0 -0.126 0.3" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.2 0.35 0.7 1"/>
    <geom name="output_gearbox_housing" size="0.04 0.03 0.04" pos="0 0.42 0.3" type="box" rgba="0.2 0.35 0.7 1"/>
    <body name="output_axis" pos="0 0 0.3">
      <inertial pos="0 0 0" mass="0.05" diaginertia="0.00015 0.00015 0.00015"/>
      <joint name="output_axis" axis="0 1 0"/>
      <geom name="output_axis_shaft" size="0.008 0.25" pos="0 0.17 0" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom size="0.012 0.01 0.003" pos="0 -0.05 0.01" type="box" rgba="0.8 0.15 0.15 1"/>
      <geom name="unit1/axis_pulley" size="0.03 0.008" pos="0 0.19 0" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom name="unit2/axis_pulley" size="0.03 0.008" pos="0 0.33 0" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
    </body>
    <body name="unit1/motor" pos="0 0.07 0.12">
      <inertial pos="0 0 0" mass="0.05" diaginertia="1e-10 1e-10 1e-10"/>
      <joint name="unit1/motor" armature="8.31999e-05" damping="5.8e-05" axis="0 1 0"/>
      <geom size="0.004 0.04" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom size="0.012 0.003 0.002" pos="0 -0.045 0" type="box" rgba="0.95 0.55 0.1 1"/>
    </body>
    <body name="unit1/drum" pos="0 0.14 0.12">
      <inertial pos="0 0 0" mass="0.05" diaginertia="0.0001 0.0001 0.0001"/>
      <joint name="unit1/drum" solreflimit="0.002" solimplimit="0.9999 0.9999" solreffriction="0.002" solimpfriction="0.9999 0.9999" range="0 62.8319" frictionloss="0.03" axis="0 1 0" limited="true"/>
      <geom name="unit1/psi_disc" size="0.026 0.004" pos="0 -0.028 0" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.95 0.55 0.1 1"/>
      <geom name="unit1/drum" size="0.045 0.016" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom name="unit1/spring_coil" size="0.038 0.0165" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.2 0.65 0.3 1"/>
      <geom name="unit1/gamma_disc_in" size="0.026 0.004" pos="0 0.026 0" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.95 0.55 0.1 1"/>
      <geom size="0.006 0.017 0.006" pos="0.04 0 0" type="box" rgba="0.8 0.15 0.15 1"/>
      <site name="unit1/wind_marker" pos="0.045 0 0"/>
    </body>
    <body name="unit1/pulley" pos="0 0.19 0.12">
      <inertial pos="0 0 0" mass="0.05" diaginertia="5e-05 5e-05 5e-05"/>
      <joint name="unit1/pulley" axis="0 1 0"/>
      <geom name="unit1/gamma_disc_out" size="0.026 0.004" pos="0 -0.016 0" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.95 0.55 0.1 1"/>
      <geom name="unit1/pulley" size="0.03 0.008" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom size="0.005 0.009 0.004" pos="0.027 0 0" type="box" rgba="0.8 0.15 0.15 1"/>
    </body>
    <body name="unit2/motor" pos="0 0.21 0.12">
      <inertial pos="0 0 0" mass="0.05" diaginertia="1e-10 1e-10 1e-10"/>
      <joint name="unit2/motor" armature="9.499e-07" damping="1.7e-06" axis="0 1 0"/>
      <geom size="0.004 0.04" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom size="0.012 0.003 0.002" pos="0 -0.045 0" type="box" rgba="0.95 0.55 0.1 1"/>
    </body>
    <body name="unit2/drum" pos="0 0.28 0.12">
      <inertial pos="0 0 0" mass="0.05" diaginertia="0.0001 0.0001 0.0001"/>
      <joint name="unit2/drum" solreflimit="0.002" solimplimit="0.9999 0.9999" solreffriction="0.002" solimpfriction="0.9999 0.9999" range="0 62.8319" frictionloss="0.03" axis="0 1 0" limited="true"/>
      <geom name="unit2/psi_disc" size="0.026 0.004" pos="0 -0.028 0" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.95 0.55 0.1 1"/>
      <geom name="unit2/drum" size="0.045 0.016" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom name="unit2/spring_coil" size="0.038 0.0165" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.2 0.65 0.3 1"/>
      <geom name="unit2/gamma_disc_in" size="0.026 0.004" pos="0 0.026 0" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.95 0.55 0.1 1"/>
      <geom size="0.006 0.017 0.006" pos="0.04 0 0" type="box" rgba="0.8 0.15 0.15 1"/>
      <site name="unit2/wind_marker" pos="0.045 0 0"/>
    </body>
    <body name="unit2/pulley" pos="0 0.33 0.12">
      <inertial pos="0 0 0" mass="0.05" diaginertia="5e-05 5e-05 5e-05"/>
      <joint name="unit2/pulley" axis="0 1 0"/>
      <geom name="unit2/gamma_disc_out" size="0.026 0.004" pos="0 -0.016 0" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.95 0.55 0.1 1"/>
      <geom name="unit2/pulley" size="0.03 0.008" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom size="0.005 0.009 0.004" pos="0.027 0 0" type="box" rgba="0.8 0.15 0.15 1"/>
    </body>
    <body name="unit3/motor" pos="0 -0.14 0.3">
      <inertial pos="0 0 0" mass="0.05" diaginertia="1e-10 1e-10 1e-10"/>
      <joint name="unit3/motor" armature="9.499e-07" damping="1.7e-06" axis="0 1 0"/>
      <geom size="0.004 0.04" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom size="0.012 0.003 0.002" pos="0 -0.045 0" type="box" rgba="0.95 0.55 0.1 1"/>
    </body>
    <body name="link" pos="0 0.47 0.3">
      <inertial pos="0 0 -0.1" mass="15.2905" diaginertia="0.227095 0.227095 0.227095"/>
      <joint name="link" damping="0.02" axis="0 1 0"/>
      <geom name="link_hub" size="0.03 0.02" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom name="link_bar" size="0.015 0.175" pos="0 0.03 -0.175" type="capsule" rgba="0.8 0.15 0.15 1"/>
      <geom name="link_bob" size="0.05" pos="0 0.03 -0.35" rgba="0.8 0.15 0.15 1"/>
    </body>
  </worldbody>

  <equality>
    <joint name="unit1/psi" joint1="unit1/motor" joint2="unit1/drum" active="false" solref="0.002" solimp="0.9999 0.9999"/>
    <joint name="unit1/gamma" joint1="unit1/pulley" joint2="unit1/drum" polycoef="0 -1 0 0 0" active="false" solref="0.002" solimp="0.9999 0.9999"/>
    <joint name="unit1/belt" joint1="output_axis" joint2="unit1/pulley" solref="0.002" solimp="0.9999 0.9999"/>
    <joint name="unit2/psi" joint1="unit2/motor" joint2="unit2/drum" polycoef="0 109 0 0 0" active="false" solref="0.002" solimp="0.9999 0.9999"/>
    <joint name="unit2/gamma" joint1="unit2/pulley" joint2="unit2/drum" polycoef="0 -1 0 0 0" active="false" solref="0.002" solimp="0.9999 0.9999"/>
    <joint name="unit2/belt" joint1="output_axis" joint2="unit2/pulley" solref="0.002" solimp="0.9999 0.9999"/>
    <joint name="unit3/gear" joint1="unit3/motor" joint2="output_axis" polycoef="0 109 0 0 0" solref="0.002" solimp="0.9999 0.9999"/>
    <joint name="output_gearbox" joint1="output_axis" joint2="link" polycoef="0 10 0 0 0" solref="0.002" solimp="0.9999 0.9999"/>
  </equality>

  <actuator>
    <general name="unit1/motor" joint="unit1/motor" forcelimited="true" forcerange="-0.4872 0.4872" biastype="affine" gainprm="0.0525"/>
    <general name="unit2/motor" joint="unit2/motor" forcelimited="true" forcerange="-0.056835 0.056835" biastype="affine" gainprm="0.0135"/>
    <general name="unit3/motor" joint="unit3/motor" forcelimited="true" forcerange="-0.056835 0.056835" biastype="affine" gainprm="0.0135"/>
    <general name="unit1/spring" joint="unit1/drum" forcelimited="true" forcerange="-0.3 0" biastype="affine" gainprm="0" biasprm="0 -0.0381972"/>
    <general name="unit2/spring" joint="unit2/drum" forcelimited="true" forcerange="-0.3 0" biastype="affine" gainprm="0" biasprm="0 -0.0381972"/>
  </actuator>

  <custom>
    <text name="design_fingerprint" data="fae38a9dd1ad"/>
    <text name="load"><![CDATA[{"J_out": 0.38, "MgL": 15.0, "name": "pendulum", "nu_out": 0.02}]]></text>
  </custom>
</mujoco>
