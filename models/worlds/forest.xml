<!-- Forest: six textured trees between the start and a goal 20 m ahead, spaced
     so that a drone with a 1.5 m safety bubble fits between them (every gap is
     at least 3.6 m between trunk centres). Textures as in tree.xml. -->
<mujoco model="forest">
  <option timestep="0.001"/>
  <visual>
    <global offwidth="320" offheight="240"/>
    <quality offsamples="0" shadowsize="0"/>
    <map znear="0.005" zfar="60"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="ground" type="2d" builtin="flat" rgb1="0.42 0.38 0.3" mark="random" random="0.45"
             markrgb="0.12 0.1 0.08" width="1024" height="1024"/>
    <material name="ground" texture="ground" texrepeat="1.5 1.5" specular="0"/>
    <texture name="bark" type="cube" builtin="flat" rgb1="0.45 0.32 0.2" mark="random" random="0.5"
             markrgb="0.12 0.08 0.05" width="256" height="256"/>
    <material name="bark" texture="bark" texuniform="true" texrepeat="3 3" specular="0"/>
    <texture name="foliage" type="cube" builtin="flat" rgb1="0.25 0.5 0.2" mark="random" random="0.5"
             markrgb="0.05 0.15 0.04" width="256" height="256"/>
    <material name="foliage" texture="foliage" texuniform="true" texrepeat="2 2" specular="0"/>
  </asset>
  <worldbody>
    <light pos="0 0 30" dir="0.3 0.2 -1" directional="true" diffuse="0.5 0.5 0.5" castshadow="false"/>
    <geom name="ground" type="plane" size="60 60 2" material="ground"/>
    <body name="tree0" pos="5.0 0.4 0">
      <geom name="tree0_trunk" type="cylinder" size="0.160 2.0" pos="0 0 2.0" material="bark"/>
      <geom name="tree0_canopy" type="ellipsoid" size="1.00 1.00 1.20" pos="0 0 5.10" material="foliage"/>
    </body>
    <body name="tree1" pos="8.5 -2.3 0">
      <geom name="tree1_trunk" type="cylinder" size="0.144 2.0" pos="0 0 2.0" material="bark"/>
      <geom name="tree1_canopy" type="ellipsoid" size="0.90 0.90 1.08" pos="0 0 4.98" material="foliage"/>
    </body>
    <body name="tree2" pos="9.0 2.6 0">
      <geom name="tree2_trunk" type="cylinder" size="0.176 2.0" pos="0 0 2.0" material="bark"/>
      <geom name="tree2_canopy" type="ellipsoid" size="1.10 1.10 1.32" pos="0 0 5.22" material="foliage"/>
    </body>
    <body name="tree3" pos="12.5 0.2 0">
      <geom name="tree3_trunk" type="cylinder" size="0.160 2.0" pos="0 0 2.0" material="bark"/>
      <geom name="tree3_canopy" type="ellipsoid" size="1.00 1.00 1.20" pos="0 0 5.10" material="foliage"/>
    </body>
    <body name="tree4" pos="15.5 -2.0 0">
      <geom name="tree4_trunk" type="cylinder" size="0.144 2.0" pos="0 0 2.0" material="bark"/>
      <geom name="tree4_canopy" type="ellipsoid" size="0.90 0.90 1.08" pos="0 0 4.98" material="foliage"/>
    </body>
    <body name="tree5" pos="16.5 2.4 0">
      <geom name="tree5_trunk" type="cylinder" size="0.160 2.0" pos="0 0 2.0" material="bark"/>
      <geom name="tree5_canopy" type="ellipsoid" size="1.00 1.00 1.20" pos="0 0 5.10" material="foliage"/>
    </body>
  </worldbody>
</mujoco>
