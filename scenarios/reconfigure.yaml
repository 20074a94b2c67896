# A goal at which the plan's view is on another branch of the arm's
# solutions than the one the hand task's null space carries the posture
# along (the harder-world issue's "convergence declared on memories"
# failure): hard.yaml's draw 27 of seed 31, the can turned 105 deg, a
# step2-like start, the realistic camera drawn, biases within the stated
# 0.04 rad, the neck's included, a marked distractor beside the can.  The
# lid is hidden behind the hand and forearm from the configuration the hand
# task reaches; the view plan's configuration, where it is seen, stays 2-3
# rad away in the null space.  Without the reconfiguration
# (--set robust.view_plan_reconfigure=false) the view is refuted though
# never reached, and the run ends converged_remembered on the lid's memory,
# 15 mm / 1.6 deg from the goal in truth (36 mm / 5.7 deg before the lid's
# corner fit, session 22); with it the hand joints go to the
# plan in joint space once, the hand leaving the goal and servoed back to
# it there, and the run converges on detections.
#   reemvs run scenarios/reconfigure.yaml
#   reemvs run scenarios/reconfigure.yaml --set robust.view_plan_reconfigure=false
name: reconfigure
seed: 793635859418063809
initial_q:
  torso_2: 0.027242
  head_1: -0.71839
  head_2: 0.4351
  arm_right_1: -0.74774
  arm_right_2: 0.84905
  arm_right_3: 0.85456
  arm_right_4: 1.674
  arm_right_5: 0.079673
  arm_right_6: -0.04591
  arm_right_7: -0.052428
object:
  position: [0.3798, -0.077805, 1.08]
  yaw_deg: 105.0988
goal:
  translation: [0.14875, -0.012083, 0.038315]
  quaternion_xyzw: [-0.64585, -0.11303, 0.18615, 0.73175]
camera:
  latency_s: 0.0022989
  distortion: [-0.25, 0.08, 0.001, -5e-04, 0]
  noise:
    read_std_dn: 1.0655
    gain_e_per_dn: 16.6045
    jpeg_quality: 60
  bayer: rggb
  mount_offset_m: [0.002, -0.001, 0.002]
  mount_offset_deg: [0.3, -0.2, 0.1]
lighting:
  scale: 1.5284
  turn_deg: -101.7687
  count: 2
appearance:
  table_colour: [0.5, 0.5, 0.5]
  object_colour: [0.3, 4, 1]
  floor_colour: [0.6, 0.6, 0.6]
distractors:
- shape: cylinder
  size_m: [0.046004, 0.046004, 0.2101]
  position: [0.20484, -0.070611, 0.85]
  yaw_deg: 220.6519
  colour: [0.97324, 0.13961, 0.029501]
  marker_id: 100
  from_s: 0
  until_s: 1e+05
- shape: cylinder
  size_m: [0.10797, 0.10797, 0.19791]
  position: [0.51811, -0.0096864, 0.85]
  yaw_deg: 141.2546
  colour: [0.17962, 0.043166, 0.48707]
  marker_id: -1
  from_s: 0
  until_s: 1e+05
perception:
  calibration:
    focal_scale: 1.0015
    principal_offset_px: [2, -1.5]
    distortion_offset: [0.01, 0, 0, 0, 0]
encoders:
  bias:
    arm_right_1: -0.011505
    arm_right_4: 0.039664
    head_1: 0.0049015
    head_2: 0.032825
  bias_bound_rad: 0.04
robust:
  view_plan: true
stop:
  duration_s: 60
  filter: moving_mean
