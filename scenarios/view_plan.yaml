# A goal whose hand faces are seen only from some of the configurations that
# reach it (the harder-world issue's large-rotation failure, the hand never
# seen): hard.yaml's draw 17 (seed 29), the can at the counter's right, turned
# -40 deg, the goal turned about it, a step2-like start, the realistic camera
# with its parameters drawn, biases within the stated 0.04 rad, the neck's
# included, and three plain distractors on the table (the box moved 4 cm
# back from where the draw put it, which the fingers at the goal cut by 16 mm:
# the feasibility oracle's `obstructed`; the runs' outcomes are unchanged by
# the move).  Without
# robust.view_plan the hand task reaches the goal in a configuration from
# which neither of the hand's markers is ever found: the hand is servoed on
# the kinematic model alone and the run ends converged_remembered, 25 mm from
# the goal in truth.  With it, the configuration that reaches the goal with
# the best view of both markers is chosen at the first look at the can (the
# hand, not yet seen, reached for on the model) and
# driven to in the hand task's null space: the hand is seen, and the run
# converges on detections.
#   reemvs run scenarios/view_plan.yaml
#   reemvs run scenarios/view_plan.yaml --set robust.view_plan=false
name: view_plan
initial_q:
  torso_2: 0.1335
  head_1: 0.0519
  head_2: 0.4583
  arm_right_1: -0.7829
  arm_right_2: 0.6815
  arm_right_3: 0.9122
  arm_right_4: 1.7724
  arm_right_5: 0.1449
  arm_right_6: 0.0493
  arm_right_7: 0.0601
object:
  position: [0.45698, -0.18797, 1.08]
  yaw_deg: -39.902
goal:
  translation: [0.08848, -0.12018, 0.03831]
  quaternion_xyzw: [-0.63458, 0.16493, -0.13401, 0.74306]
camera:
  latency_s: 0.0076
  distortion: [-0.25, 0.08, 0.001, -0.0005, 0]
  noise:
    read_std_dn: 1.36
    gain_e_per_dn: 32.2
    jpeg_quality: 80
  bayer: rggb
  mount_offset_m: [0.002, -0.001, 0.002]
  mount_offset_deg: [0.3, -0.2, 0.1]
lighting:
  scale: 1.488
  turn_deg: 37.42
  count: 2
appearance:
  table_colour: [1.4, 1.3, 1.2]
  floor_colour: [1.5, 1.4, 1.2]
distractors:
  - shape: cylinder
    size_m: [0.0409, 0.0409, 0.2124]
    position: [0.26735, -0.18920, 0.85]
    yaw_deg: 334.78
    colour: [0.358, 0.960, 0.609]
  - shape: box
    size_m: [0.0681, 0.0615, 0.2996]
    position: [0.49588, -0.54967, 0.85]
    yaw_deg: 200.23
    colour: [0.648, 0.538, 0.767]
  - shape: cylinder
    size_m: [0.0406, 0.0406, 0.0503]
    position: [0.37949, -0.34735, 0.85]
    yaw_deg: 303.61
    colour: [0.394, 0.270, 0.335]
perception:
  hand_markers: set
  calibration:
    focal_scale: 1.00199
    principal_offset_px: [2, -1.5]
    distortion_offset: [0.01, 0, 0, 0, 0]
encoders:
  bias: {arm_right_1: -0.0204, head_1: -0.0355, head_2: -0.0379, torso_2: 0.0060}
  bias_bound_rad: 0.04
robust:
  view_plan: true
stop:
  filter: moving_mean
  duration_s: 60
