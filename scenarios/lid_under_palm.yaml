# The lid under the palm from the first image (the harder-world issue's
# "acquisition that acts"): hard.yaml's draw 2 of seed 47, a step2-like
# start with the hand over the can, the can at the counter's right turned
# -35 deg, the realistic camera drawn, biases within the stated 0.04 rad.
# From the start the palm is between the head camera and the lid: the hand
# is seen, the can is not, and the head's scan never finds it (the hand
# stays in front of it).  Without clearing the view
# (--set robust.acquisition_clear=false) the run ends lost at the
# acquisition time-out, 24.3 s, no marker pair ever seen; with it, once the
# scan has gone along the table's row (7 s), the arm moves toward
# initial_grasp_pose_step1's configuration while the object has not been
# seen and the model's hand is in the image; the lid is seen as the scan
# comes back over the table (18.2 s), and the hand task brings the hand back
# to its goal beside it: converged at 50.3 s, 1.61 mm / 0.13 deg.
#   reemvs run scenarios/lid_under_palm.yaml
#   reemvs run scenarios/lid_under_palm.yaml --set robust.acquisition_clear=false
name: lid_under_palm
seed: 5506451886542277494
initial_q:
  torso_2: 0.19349
  head_1: -0.72991
  head_2: 0.45805
  arm_right_1: 0.40297
  arm_right_2: 0.55261
  arm_right_3: -0.41794
  arm_right_4: 1.6612
  arm_right_5: -0.35909
  arm_right_6: -0.12934
  arm_right_7: 0.55681
object:
  position: [0.40238, -0.17222, 1.08]
  yaw_deg: -34.908
goal:
  translation: [0.12829, -0.076238, 0.038315]
  quaternion_xyzw: [-0.6547, 0.035588, 0.016264, 0.75488]
camera:
  latency_s: 0.0030707
  distortion: [-0.25, 0.08, 0.001, -5e-04, 0]
  noise:
    read_std_dn: 3.2965
    gain_e_per_dn: 19.354
    jpeg_quality: 80
  bayer: rggb
  mount_offset_m: [0.002, -0.001, 0.002]
  mount_offset_deg: [0.3, -0.2, 0.1]
lighting:
  scale: 0.76306
  turn_deg: -56.38
  count: 1
appearance:
  table_colour: [0.6, 0.9, 1.5]
  object_colour: [1, 6, 8]
  floor_colour: [1.5, 1.4, 1.2]
perception:
  calibration:
    focal_scale: 1.0018
    principal_offset_px: [2, -1.5]
    distortion_offset: [0.01, 0, 0, 0, 0]
encoders:
  bias:
    arm_right_1: -0.017778
    arm_right_2: -0.022188
    arm_right_4: -0.020378
    torso_2: -0.015577
  bias_bound_rad: 0.04
robust:
  view_plan: true
stop:
  duration_s: 60
  filter: moving_mean
