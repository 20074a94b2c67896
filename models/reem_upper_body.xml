<!--
  REEM upper body (PAL Robotics), written for reemvs from the numbers in
  shared/reference/reem_facts.md (joint origins, axes, limits, velocity limits,
  efforts, damping, friction, masses and inertias of pal-robotics/reem_robot's
  reem_description). No REEM file or mesh is copied: every shape is a primitive
  sized from the link bounding boxes of that table.

  Conventions
  - URDF rpy is a rotation about fixed axes, R = Rz(y) Ry(p) Rx(r); with
    eulerseq="XYZ" (capitals: extrinsic) the rpy values are pasted unchanged.
  - Every URDF joint turns about +z of its child frame, so each body below is
    the URDF child link, placed at the joint origin, with its hinge on local z.
  - Fixed base: base_link is the world frame (z = 0 is the floor).
  - Robot geoms do not collide (contype = conaffinity = 0): the servo tasks
    here are free-space pre-grasp motions; the geoms give mass, shape in the
    images and nothing else.
  - Armature stands for the reflected rotor inertia of REEM's geared motors
    (not in the URDF; chosen so that the 1 ms velocity loops are well damped).
  - Velocity actuators (kv) are the proportional part of each motor loop;
    forcerange is the URDF effort. The integral part and the lag live in the
    simulation core (src/sim/motor_loop.cpp), which writes ctrl.
-->
<mujoco model="reem_upper_body">
  <compiler angle="radian" eulerseq="XYZ" autolimits="true" texturedir="markers" meshdir="meshes"/>
  <option timestep="0.001" integrator="implicit" gravity="0 0 -9.81"/>

  <visual>
    <!-- The off-screen buffer must hold every camera rendered (head 656x492, the
         video's external view 640x480); a larger one costs render time.  A
         scenario asking for a larger image is refused with the model's size.
         Rendering settings measured with `reemvs bench` on Mesa's software
         rasteriser: no multisampling (18 -> 10.6 ms per frame, same marker pose
         accuracy), coarser primitives (cylinders 12 slices, one quad per box face)
         and the floor grid of scene_pregrasp.xml: 10.6 -> about 5 ms; the floor's
         checkerboard as geometry instead of a texture (scene_pregrasp.xml):
         rasterisation 3.3-4.6 -> 1.6-2.5 ms.  The shadow map is made with every
         context, shadows on or off: 1024 instead of 2048 saves 33 ms of setup
         per run (mjr_makeContext 147 -> 114 ms). -->
    <global offwidth="656" offheight="492"/>
    <quality shadowsize="1024" offsamples="0" numslices="12" numstacks="6" numquads="1"/>
  </visual>

  <default>
    <default class="reem">
      <geom contype="0" conaffinity="0" group="1" rgba="0.85 0.85 0.88 1"/>
      <joint axis="0 0 1" limited="true" frictionloss="1"/>
      <default class="torso_1"><joint damping="5" armature="0.5"/></default>
      <default class="torso_2"><joint damping="10" armature="0.5"/></default>
      <default class="head"><joint damping="0.5" armature="0.02"/></default>
      <default class="arm"><joint damping="1" armature="0.1"/></default>
      <default class="wrist"><joint damping="1" armature="0.05"/></default>
      <default class="dark"><geom rgba="0.25 0.25 0.28 1"/></default>
      <default class="skin"><geom rgba="0.95 0.95 0.97 1"/></default>
    </default>
  </default>

  <asset>
    <!-- ArUco id 582, DICT_ARUCO_ORIGINAL, made by reemvs_make_markers (tools/make_markers.cpp). -->
    <texture name="aruco_582" type="2d" file="aruco_582.png"/>
    <material name="aruco_582" texture="aruco_582" specular="0" shininess="0" reflectance="0"/>
    <!-- The hand marker set's other faces (perception.hand_markers: set): ids 300 and 700. -->
    <texture name="aruco_300" type="2d" file="aruco_300.png"/>
    <material name="aruco_300" texture="aruco_300" specular="0" shininess="0" reflectance="0"/>
    <texture name="aruco_700" type="2d" file="aruco_700.png"/>
    <material name="aruco_700" texture="aruco_700" specular="0" shininess="0" reflectance="0"/>
  </asset>

  <worldbody>
    <!-- base_link: the mobile base, PAL's capsule-model cylinder -->
    <geom name="base_shell" class="reem" type="cylinder" size="0.2 0.35" pos="-0.2 0 0.35" rgba="0.3 0.3 0.33 1"/>

    <body name="torso_1_link" childclass="reem" pos="-0.1407 0 0.8725">
      <inertial pos="-0.00476 0.00413 0.13972" mass="9.807" diaginertia="0.015591 0.015591 0.024165"/>
      <joint name="torso_1" class="torso_1" range="-1.308997 1.308997"/>
      <geom name="torso_1_hip" type="cylinder" size="0.15 0.08" pos="0 0 0.09" class="dark"/>

      <body name="torso_2_link" pos="0 0 0.1985" euler="-1.570796 0 0">
        <inertial pos="0.00675 -0.16711 0.00016" mass="13.299" diaginertia="0.41183 0.22165 0.27884"/>
        <joint name="torso_2" class="torso_2" range="-0.261799 0.785398"/>
        <!-- chest; local y is world down at q = 0, local z the lateral axis -->
        <geom name="torso_2_chest" type="box" size="0.15 0.17 0.2" pos="-0.02 -0.2 0"/>
        <geom name="torso_2_waist" type="cylinder" size="0.13 0.15" pos="0 0 0" class="dark"/>

        <body name="head_1_link" pos="-0.024 -0.412 0" euler="1.570796 0 0">
          <inertial pos="0.01741 0.00466 -0.00434" mass="0.98547" diaginertia="0.0014125 0.0014125 0.0017738"/>
          <joint name="head_1" class="head" range="-1.308997 1.308997"/>
          <geom name="head_1_neck" type="cylinder" size="0.04 0.04" pos="0 0 -0.02" class="dark"/>

          <body name="head_2_link" pos="0.0445 0 0" euler="-1.570796 0 0">
            <inertial pos="-0.04431 -0.13008 0.00011" mass="1.20862" diaginertia="0.011353 0.012294 0.015345"/>
            <joint name="head_2" class="head" range="-0.261799 0.785398"/>
            <!-- skull behind the cameras (local -y is up); the front stays clear of the camera at x 0.085 -->
            <geom name="head_2_skull" type="box" size="0.11 0.12 0.1" pos="-0.05 -0.12 0" class="skin"/>

            <!-- stereo_link: the left stereo camera, calibrated pose [CAL]; x forward, z up, y left -->
            <body name="stereo_link" pos="0.0849924 -0.110313 0.0443663" euler="1.58032 -0.0563735 0.0174399">
              <!-- MuJoCo camera: looks along -z, +y up.  x_cam = -y_stereo, y_cam = z_stereo.
                   fovy = 2 atan(246 / 459.840874) = 56.2905 deg (Gazebo hfov 71 deg at 656 x 492). -->
              <camera name="head_camera" pos="0 0 0" xyaxes="0 -1 0 0 0 1" fovy="56.2905"/>
            </body>
          </body>
        </body>

        <!-- right arm (reflect = +1) -->
        <body name="arm_right_1_link" pos="-0.015 -0.273 0" euler="-2.879793 0 0">
          <inertial pos="0.00701 -0.00011 0.18627" mass="1.53614" diaginertia="0.003273 0.003160 0.001576"/>
          <joint name="arm_right_1" class="arm" range="-0.785398 3.141593"/>
          <geom name="arm_right_1_geom" type="capsule" size="0.05" fromto="0 0 0.17 0 0 0.2385"/>
          <body name="arm_right_2_link" pos="0 0 0.2385" euler="-1.570796 -1.308997 1.570796">
            <inertial pos="0.01435 -0.06294 0.01039" mass="1.60393" diaginertia="0.004620 0.001854 0.004936"/>
            <joint name="arm_right_2" class="arm" range="-0.261799 2.094395"/>
            <geom name="arm_right_2_geom" type="capsule" size="0.05" fromto="0.01 0 0 0.02 -0.1 0" class="dark"/>
            <body name="arm_right_3_link" pos="0.02 -0.142 0" euler="1.570796 0 0">
              <inertial pos="0.00606 -0.0113 0.05748" mass="1.64293" diaginertia="0.003727 0.003445 0.001922"/>
              <joint name="arm_right_3" class="arm" range="-2.356194 2.748894"/>
              <geom name="arm_right_3_geom" type="capsule" size="0.045" fromto="0 0 0 0 0 0.09"/>
              <body name="arm_right_4_link" pos="0 -0.02 0.088" euler="0 1.570796 0">
                <inertial pos="-0.04129 0.0118 -0.01387" mass="1.20222" diaginertia="0.001564 0.002772 0.003074"/>
                <joint name="arm_right_4" class="arm" range="0 2.268928"/>
                <geom name="arm_right_4_geom" type="capsule" size="0.042" fromto="0 0.01 0 -0.07 0.02 0" class="dark"/>
                <body name="arm_right_5_link" pos="-0.088 0.02 0" euler="0 -1.570796 0">
                  <inertial pos="-0.00044 0.00012 0.07445" mass="1.21524" diaginertia="0.001935 0.001778 0.000571"/>
                  <joint name="arm_right_5" class="wrist" range="-2.094395 2.094395"/>
                  <geom name="arm_right_5_geom" type="capsule" size="0.04" fromto="0 0 0.01 0 0 0.12"/>
                  <body name="arm_right_6_link" pos="0 0 0.15" euler="-1.570796 0 0">
                    <inertial pos="-0.00005 -0.00252 0.00007" mass="0.41597" diaginertia="0.000203 0.000152 0.000167"/>
                    <joint name="arm_right_6" class="wrist" range="-1.570796 1.570796"/>
                    <geom name="arm_right_6_geom" type="cylinder" size="0.035 0.019" class="dark"/>
                    <body name="arm_right_7_link" pos="0 0 0" euler="1.570796 0 0">
                      <inertial pos="-0.00004 0 -0.02887" mass="0.06697" diaginertia="1.24e-5 1.24e-5 5.95e-6"/>
                      <joint name="arm_right_7" class="wrist" range="-2.094395 2.094395"/>
                      <geom name="arm_right_7_geom" type="cylinder" size="0.02 0.0115" pos="0 0 0.0345" class="dark"/>
                      <!-- arm_right_tool_link = hand_right_palm_link: x along the fingers, +y toward the palm side -->
                      <body name="hand_right_palm_link" pos="0 0 0.046" euler="1.570796 -1.570796 0">
                        <inertial pos="0.05904 -0.00925 -0.00075" mass="0.68275" diaginertia="0.000456 0.000761 0.000525"/>
                        <site name="arm_right_tool" pos="0 0 0" size="0.005" group="4"/>
                        <site name="hand_right_grasping_frame" pos="0.055 0.054 0.018" size="0.005" group="4"/>
                        <geom name="hand_right_palm" type="box" size="0.063 0.022 0.048" pos="0.063 -0.004 0" class="skin"/>
                        <geom name="hand_right_fingers" type="box" size="0.05 0.014 0.034" pos="0.175 0.008 0" class="skin"/>
                        <geom name="hand_right_thumb" type="capsule" size="0.012" fromto="0.03 0.03 0.015 0.09 0.04 0.025" class="skin"/>
                        <!-- Hand marker, on a plate on the hand's upper (thumb-side, palm +z) face.  REEM's
                             dorsal face (palm -y) faces away from the head camera at initial_grasp_pose_step2
                             (marker normal . direction to the camera = -0.13), this face toward it (0.96).
                             The plate's +z face carries the texture; its frame is the ArUco marker frame
                             (origin at the centre, z out of the marker, x along the fingers).  Plate width =
                             0.08 m black square x 9/7 (one white module of quiet zone each side of the
                             7-module marker): half-width 0.0514286.  See perception/marker_layout.hpp. -->
                        <site name="hand_marker" pos="0.063 -0.004 0.05" size="0.005" group="4"/>
                        <geom name="hand_marker_plate" type="box" size="0.0514286 0.0514286 0.001" pos="0.063 -0.004 0.049"
                              material="aruco_582" rgba="1 1 1 1"/>
                        <!-- The hand marker set (perception.hand_markers: set; perception/marker_layout.hpp):
                             sites hand_marker_<k> with plates hand_marker_<k>_plate on the same body, each
                             plate's frame its ArUco frame, the site on the plate's textured face; the
                             detector reads each id from the texture, each side from the plate, each pose
                             in {m} from the sites.  They are in geom group 5 (not rendered, not occluders):
                             the set mode moves them to the primary plate's group.  Dorsal face (palm -y): a 0.06 m marker (half-width
                             0.03 x 9/7), the face being 0.096 m tall; lower face (palm -z): 0.08 m. -->
                        <site name="hand_marker_2" pos="0.063 -0.028 0" euler="1.570796 0 0" size="0.005" group="4"/>
                        <geom name="hand_marker_2_plate" type="box" size="0.0385714 0.0385714 0.001" pos="0.063 -0.027 0"
                              euler="1.570796 0 0" material="aruco_300" rgba="1 1 1 1" group="5"/>
                        <site name="hand_marker_3" pos="0.063 -0.004 -0.05" euler="3.141593 0 0" size="0.005" group="4"/>
                        <geom name="hand_marker_3_plate" type="box" size="0.0514286 0.0514286 0.001" pos="0.063 -0.004 -0.049"
                              euler="3.141593 0 0" material="aruco_700" rgba="1 1 1 1" group="5"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>

        <!-- left arm (reflect = -1), held still by its motor loops -->
        <body name="arm_left_1_link" pos="-0.015 -0.273 0" euler="2.879793 0 0">
          <inertial pos="0.00701 -0.00011 -0.18627" mass="1.53614" diaginertia="0.003273 0.003160 0.001576"/>
          <joint name="arm_left_1" class="arm" range="-0.785398 3.141593"/>
          <geom name="arm_left_1_geom" type="capsule" size="0.05" fromto="0 0 -0.17 0 0 -0.2385"/>
          <body name="arm_left_2_link" pos="0 0 -0.2385" euler="1.570796 1.308997 1.570796">
            <inertial pos="0.01435 -0.06294 -0.01039" mass="1.60393" diaginertia="0.004620 0.001854 0.004936"/>
            <joint name="arm_left_2" class="arm" range="-0.261799 2.094395"/>
            <geom name="arm_left_2_geom" type="capsule" size="0.05" fromto="0.01 0 0 0.02 -0.1 0" class="dark"/>
            <body name="arm_left_3_link" pos="0.02 -0.142 0" euler="-1.570796 0 0">
              <inertial pos="0.00606 -0.0113 -0.05748" mass="1.64293" diaginertia="0.003727 0.003445 0.001922"/>
              <joint name="arm_left_3" class="arm" range="-2.356194 2.748894"/>
              <geom name="arm_left_3_geom" type="capsule" size="0.045" fromto="0 0 0 0 0 -0.09"/>
              <body name="arm_left_4_link" pos="0 -0.02 -0.088" euler="0 -1.570796 0">
                <inertial pos="-0.04129 0.0118 0.01387" mass="1.20222" diaginertia="0.001564 0.002772 0.003074"/>
                <joint name="arm_left_4" class="arm" range="0 2.268928"/>
                <geom name="arm_left_4_geom" type="capsule" size="0.042" fromto="0 0.01 0 -0.07 0.02 0" class="dark"/>
                <body name="arm_left_5_link" pos="-0.088 0.02 0" euler="0 1.570796 0">
                  <inertial pos="-0.00044 0.00012 -0.07445" mass="1.21524" diaginertia="0.001935 0.001778 0.000571"/>
                  <joint name="arm_left_5" class="wrist" range="-2.094395 2.094395"/>
                  <geom name="arm_left_5_geom" type="capsule" size="0.04" fromto="0 0 -0.01 0 0 -0.12"/>
                  <body name="arm_left_6_link" pos="0 0 -0.15" euler="1.570796 0 0">
                    <inertial pos="-0.00005 -0.00252 -0.00007" mass="0.41597" diaginertia="0.000203 0.000152 0.000167"/>
                    <joint name="arm_left_6" class="wrist" range="-1.570796 1.570796"/>
                    <geom name="arm_left_6_geom" type="cylinder" size="0.035 0.019" class="dark"/>
                    <body name="arm_left_7_link" pos="0 0 0" euler="-1.570796 0 0">
                      <inertial pos="-0.00004 0 0.02887" mass="0.06697" diaginertia="1.24e-5 1.24e-5 5.95e-6"/>
                      <joint name="arm_left_7" class="wrist" range="-2.094395 2.094395"/>
                      <geom name="arm_left_7_geom" type="cylinder" size="0.02 0.0115" pos="0 0 -0.0345" class="dark"/>
                      <body name="hand_left_palm_link" pos="0 0 -0.046" euler="1.570796 1.570796 0">
                        <inertial pos="0.05904 0.00925 -0.00075" mass="0.68275" diaginertia="0.000456 0.000761 0.000525"/>
                        <site name="arm_left_tool" pos="0 0 0" size="0.005" group="4"/>
                        <geom name="hand_left_palm" type="box" size="0.063 0.022 0.048" pos="0.063 0.004 0" class="skin"/>
                        <geom name="hand_left_fingers" type="box" size="0.05 0.014 0.034" pos="0.175 -0.008 0" class="skin"/>
                      </body>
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

  <!-- One velocity actuator per joint: kv is the motor loop's proportional gain (N m s / rad),
       forcerange the URDF effort (N m).  ctrl is written by the motor loop, never by a controller. -->
  <actuator>
    <velocity name="torso_1" joint="torso_1" kv="150" forcerange="-30 30" forcelimited="true" ctrllimited="false"/>
    <velocity name="torso_2" joint="torso_2" kv="300" forcerange="-80 80" forcelimited="true" ctrllimited="false"/>
    <velocity name="head_1" joint="head_1" kv="4" forcerange="-3.4 3.4" forcelimited="true" ctrllimited="false"/>
    <velocity name="head_2" joint="head_2" kv="4" forcerange="-3.26 3.26" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_right_1" joint="arm_right_1" kv="40" forcerange="-44.64 44.64" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_right_2" joint="arm_right_2" kv="40" forcerange="-22.32 22.32" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_right_3" joint="arm_right_3" kv="20" forcerange="-17.86 17.86" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_right_4" joint="arm_right_4" kv="20" forcerange="-17.86 17.86" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_right_5" joint="arm_right_5" kv="6" forcerange="-3 3" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_right_6" joint="arm_right_6" kv="6" forcerange="-6.6 6.6" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_right_7" joint="arm_right_7" kv="6" forcerange="-6.6 6.6" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_left_1" joint="arm_left_1" kv="40" forcerange="-44.64 44.64" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_left_2" joint="arm_left_2" kv="40" forcerange="-22.32 22.32" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_left_3" joint="arm_left_3" kv="20" forcerange="-17.86 17.86" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_left_4" joint="arm_left_4" kv="20" forcerange="-17.86 17.86" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_left_5" joint="arm_left_5" kv="6" forcerange="-3 3" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_left_6" joint="arm_left_6" kv="6" forcerange="-6.6 6.6" forcelimited="true" ctrllimited="false"/>
    <velocity name="arm_left_7" joint="arm_left_7" kv="6" forcerange="-6.6 6.6" forcelimited="true" ctrllimited="false"/>
  </actuator>

  <!-- Velocity limits of the URDF <limit velocity> tags (rad/s), read by reemvs (Robot::velocity_limit). -->
  <custom>
    <numeric name="velocity_limit/torso_1" data="1.0"/>
    <numeric name="velocity_limit/torso_2" data="1.0"/>
    <numeric name="velocity_limit/head_1" data="3.0"/>
    <numeric name="velocity_limit/head_2" data="3.0"/>
    <numeric name="velocity_limit/arm_right_1" data="2.7"/>
    <numeric name="velocity_limit/arm_right_2" data="3.66"/>
    <numeric name="velocity_limit/arm_right_3" data="4.58"/>
    <numeric name="velocity_limit/arm_right_4" data="4.58"/>
    <numeric name="velocity_limit/arm_right_5" data="1.95"/>
    <numeric name="velocity_limit/arm_right_6" data="1.76"/>
    <numeric name="velocity_limit/arm_right_7" data="1.76"/>
    <numeric name="velocity_limit/arm_left_1" data="2.7"/>
    <numeric name="velocity_limit/arm_left_2" data="3.66"/>
    <numeric name="velocity_limit/arm_left_3" data="4.58"/>
    <numeric name="velocity_limit/arm_left_4" data="4.58"/>
    <numeric name="velocity_limit/arm_left_5" data="1.95"/>
    <numeric name="velocity_limit/arm_left_6" data="1.76"/>
    <numeric name="velocity_limit/arm_left_7" data="1.76"/>
  </custom>
</mujoco>
