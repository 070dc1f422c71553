<mujoco model="stiff-reference">
  <compiler angle="radian" inertiafromgeom="false"/>

  <option timestep="0.001" tolerance="1e-12" iterations="50">
    <flag contact="disable" eulerdamp="disable" autoreset="disable" island="disable"/>
  </option>

  <worldbody>
    <geom name="stiff/motor_housing" size="0.03 0.022" pos="0 -0.12 0.3" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.25 0.25 0.28 1"/>
    <geom name="stiff/gearbox_housing" size="0.022 0.012" pos="0 -0.086 0.3" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.2 0.35 0.7 1"/>
    <geom name="floor" size="1 1 0.05" pos="0 0.3 -0.15" type="plane" rgba="0.85 0.85 0.82 1"/>
    <camera name="overview" quat="0.683802 0.485268 0.315362 0.444384" pos="1.1 -0.5 0.6"/>
    <light name="key" pos="0.8 -0.6 1.5" dir="-0.421076 0.336861 -0.842152"/>
    <body name="stiff/motor" pos="0 -0.1 0.3">
      <inertial pos="0 0 0" mass="0.05" diaginertia="1e-10 1e-10 1e-10"/>
      <joint name="stiff/motor" armature="6.37999e-05" damping="1.5e-05" axis="0 1 0"/>
      <geom size="0.004 0.04" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom size="0.012 0.003 0.002" pos="0 -0.045 0" type="box" rgba="0.95 0.55 0.1 1"/>
    </body>
    <body name="link" pos="0 0.05 0.3">
      <inertial pos="0 0 -0.1" mass="15.2905" diaginertia="0.227095 0.227095 0.227095"/>
      <joint name="link" damping="0.02" axis="0 1 0"/>
      <geom name="link_hub" size="0.03 0.02" quat="0.707107 -0.707107 0 0" type="cylinder" rgba="0.75 0.77 0.8 1"/>
      <geom name="link_bar" size="0.015 0.175" pos="0 0.03 -0.175" type="capsule" rgba="0.8 0.15 0.15 1"/>
      <geom name="link_bob" size="0.05" pos="0 0.03 -0.35" rgba="0.8 0.15 0.15 1"/>
    </body>
  </worldbody>

  <equality>
    <joint name="stiff/gear" joint1="stiff/motor" joint2="link" polycoef="0 139 0 0 0" solref="0.002" solimp="0.9999 0.9999"/>
  </equality>

  <actuator>
    <general name="stiff/motor" joint="stiff/motor" forcelimited="true" forcerange="-0.4158 0.4158" biastype="affine" gainprm="0.0385"/>
  </actuator>

  <custom>
    <text name="design_fingerprint" data="cc66494b541f"/>
    <text name="load"><![CDATA[{"J_out": 0.38, "MgL": 15.0, "name": "pendulum", "nu_out": 0.02}]]></text>
  </custom>
</mujoco>
