<!-- A 0.5 kg quadrotor of 0.24 m diagonal wheelbase, deliberately unlike the
     M100: other names, other geometry, and no ctrlrange on its motors (its
     thrust limit is stated in models/mini.yaml instead, as a drop-in model from
     elsewhere may need). It carries no cameras. -->
<mujoco model="mini">
  <worldbody>
    <body name="mini" pos="0 0 1">
      <freejoint/>
      <geom name="mini_core" type="box" size="0.04 0.04 0.015" mass="0.3" group="3" rgba="0.8 0.2 0.1 1"/>
      <geom name="mini_arm_a" type="capsule" fromto="-0.0849 -0.0849 0 0.0849 0.0849 0" size="0.006" mass="0.04" group="3"/>
      <geom name="mini_arm_b" type="capsule" fromto="-0.0849 0.0849 0 0.0849 -0.0849 0" size="0.006" mass="0.04" group="3"/>
      <geom name="mini_prop1" type="cylinder" size="0.063 0.005" pos="0.0849 -0.0849 0.012" mass="0.03" group="3"/>
      <geom name="mini_prop2" type="cylinder" size="0.063 0.005" pos="-0.0849 -0.0849 0.012" mass="0.03" group="3"/>
      <geom name="mini_prop3" type="cylinder" size="0.063 0.005" pos="-0.0849 0.0849 0.012" mass="0.03" group="3"/>
      <geom name="mini_prop4" type="cylinder" size="0.063 0.005" pos="0.0849 0.0849 0.012" mass="0.03" group="3"/>
      <site name="p1" pos="0.0849 -0.0849 0.012"/>
      <site name="p2" pos="-0.0849 -0.0849 0.012"/>
      <site name="p3" pos="-0.0849 0.0849 0.012"/>
      <site name="p4" pos="0.0849 0.0849 0.012"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="thrust1" site="p1" gear="0 0 1 0 0 0.01"/>
    <motor name="thrust2" site="p2" gear="0 0 1 0 0 -0.01"/>
    <motor name="thrust3" site="p3" gear="0 0 1 0 0 0.01"/>
    <motor name="thrust4" site="p4" gear="0 0 1 0 0 -0.01"/>
  </actuator>
</mujoco>
