<!--
  The pre-grasp scene of the paper (Sec. IV, Fig. 5): REEM in front of a table
  with a Pringles-like can carrying ArUco id 26 on its lid.  Menagerie layout:
  this scene includes the robot file.  The can's pose is a scenario setting
  (scenario key object.pose); the values here are the defaults of
  scenarios/pregrasp.yaml.
-->
<mujoco model="reem_pregrasp_scene">
  <include file="reem_upper_body.xml"/>

  <statistic center="0.3 -0.1 1.0" extent="1.2"/>

  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
    <map znear="0.01" zfar="50"/>
  </visual>

  <asset>
    <!-- The floor's checkerboard as geometry, not a texture: the same squares at a
         third of the software rasteriser's cost (tools/make_floor.py says why). -->
    <mesh name="floor_light" file="floor_light.obj"/>
    <mesh name="floor_dark" file="floor_dark.obj"/>
    <material name="floor_light" rgba="0.55 0.55 0.58 1" reflectance="0"/>
    <material name="floor_dark" rgba="0.45 0.45 0.48 1" reflectance="0"/>
    <material name="wood" rgba="0.62 0.45 0.3 1" specular="0.1"/>
    <material name="can" rgba="0.8 0.12 0.1 1" specular="0.3"/>
    <!-- ArUco id 26, DICT_ARUCO_ORIGINAL, made by reemvs_make_markers. -->
    <texture name="aruco_26" type="2d" file="aruco_26.png"/>
    <material name="aruco_26" texture="aruco_26" specular="0" shininess="0" reflectance="0"/>
    <!-- Markers of other ids for the distractors (scenario key distractors[].marker_id). -->
    <texture name="aruco_100" type="2d" file="aruco_100.png"/>
    <material name="aruco_100" texture="aruco_100" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_213" type="2d" file="aruco_213.png"/>
    <material name="aruco_213" texture="aruco_213" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_444" type="2d" file="aruco_444.png"/>
    <material name="aruco_444" texture="aruco_444" specular="0" shininess="0" reflectance="0"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.6 -0.6 2.6" dir="-0.2 0.2 -1" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1" castshadow="false"/>
    <light name="fill" pos="-0.5 0.8 2.2" dir="0.3 -0.3 -1" diffuse="0.3 0.3 0.3" specular="0 0 0" castshadow="false"/>
    <!-- The floor: a plane for contacts, in group 3 (not drawn), and the two
         halves of its checkerboard, drawn and never in contact. -->
    <geom name="floor" type="plane" size="3 3 1" group="3"/>
    <geom name="floor_light" type="mesh" mesh="floor_light" material="floor_light" contype="0" conaffinity="0"/>
    <geom name="floor_dark" type="mesh" mesh="floor_dark" material="floor_dark" contype="0" conaffinity="0"/>

    <!-- table (a counter): top surface at z = 0.85 m, front edge at x = 0.05 m -->
    <body name="table" pos="0.35 -0.2 0">
      <geom name="table_top" type="box" size="0.3 0.45 0.02" pos="0 0 0.83" material="wood"/>
      <geom name="table_leg_1" type="box" size="0.025 0.025 0.405" pos="0.25 0.4 0.405" material="wood"/>
      <geom name="table_leg_2" type="box" size="0.025 0.025 0.405" pos="-0.25 0.4 0.405" material="wood"/>
      <geom name="table_leg_3" type="box" size="0.025 0.025 0.405" pos="0.25 -0.4 0.405" material="wood"/>
      <geom name="table_leg_4" type="box" size="0.025 0.025 0.405" pos="-0.25 -0.4 0.405" material="wood"/>
    </body>

    <!-- The can: a mocap body so that a scenario can place it (object.pose); its frame is at the
         centre of the lid, z up.  Cylinder 0.075 m across, 0.23 m tall. -->
    <body name="object" mocap="true" pos="0.38 -0.05 1.08" euler="0 0 0.610865">
      <geom name="can_body" type="cylinder" size="0.0375 0.115" pos="0 0 -0.115" material="can" contype="0" conaffinity="0"/>
      <!-- object marker: ArUco frame (centre, z out = up); plate as for the hand marker (9/7 x 0.08 m). -->
      <site name="object_marker" pos="0 0 0.002" size="0.005" group="4"/>
      <geom name="object_marker_plate" type="box" size="0.0514286 0.0514286 0.001" pos="0 0 0.001"
            material="aruco_26" rgba="1 1 1 1" contype="0" conaffinity="0"/>
    </body>

    <!-- Distractor slots (scenario key distractors; run/runner.cpp trueWorldModel): mocap
         bodies whose frame is the centre of the distractor's base, parked far below the
         floor (beyond the far plane) and hidden in group 3 until a scenario uses them.
         The run sets each used slot's shape, size, colour and marker plate.  Seen, never
         touched: no contacts.  The far plane is zfar x the extent above (1.2 m): a model
         without <statistic extent> would have MuJoCo compute its extent over the parked
         slots too, and its near plane would move out to metres. -->
    <body name="distractor_1" mocap="true" pos="0 0 -1000">
      <geom name="distractor_1_shape" type="box" size="0.04 0.04 0.04" pos="0 0 0.04" rgba="0.5 0.5 0.5 1"
            group="3" contype="0" conaffinity="0"/>
      <geom name="distractor_1_plate" type="box" size="0.03 0.03 0.001" pos="0 0 0.081" material="aruco_100"
            rgba="1 1 1 1" group="3" contype="0" conaffinity="0"/>
    </body>
    <body name="distractor_2" mocap="true" pos="0 0 -1000">
      <geom name="distractor_2_shape" type="box" size="0.04 0.04 0.04" pos="0 0 0.04" rgba="0.5 0.5 0.5 1"
            group="3" contype="0" conaffinity="0"/>
      <geom name="distractor_2_plate" type="box" size="0.03 0.03 0.001" pos="0 0 0.081" material="aruco_100"
            rgba="1 1 1 1" group="3" contype="0" conaffinity="0"/>
    </body>
    <body name="distractor_3" mocap="true" pos="0 0 -1000">
      <geom name="distractor_3_shape" type="box" size="0.04 0.04 0.04" pos="0 0 0.04" rgba="0.5 0.5 0.5 1"
            group="3" contype="0" conaffinity="0"/>
      <geom name="distractor_3_plate" type="box" size="0.03 0.03 0.001" pos="0 0 0.081" material="aruco_100"
            rgba="1 1 1 1" group="3" contype="0" conaffinity="0"/>
    </body>
    <body name="distractor_4" mocap="true" pos="0 0 -1000">
      <geom name="distractor_4_shape" type="box" size="0.04 0.04 0.04" pos="0 0 0.04" rgba="0.5 0.5 0.5 1"
            group="3" contype="0" conaffinity="0"/>
      <geom name="distractor_4_plate" type="box" size="0.03 0.03 0.001" pos="0 0 0.081" material="aruco_100"
            rgba="1 1 1 1" group="3" contype="0" conaffinity="0"/>
    </body>

    <!-- Third-person view for videos: front-left of the robot, looking at robot, table and can. -->
    <camera name="external_camera" pos="1.6 1.1 1.7" xyaxes="-0.57 0.82 0 -0.3 -0.21 0.93" fovy="50"/>
  </worldbody>
</mujoco>
