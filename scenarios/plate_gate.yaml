# A goal at which the hand's plate is seen 60-68 deg from its normal from
# every view the controller finds (the harder-world issue's "convergence
# declared on memories" failure, its last cause on hard.yaml): hard.yaml's
# draw 3 (seed 41), the can at the counter's left, a step2-like start, the
# realistic camera with its parameters drawn, biases within the stated
# 0.04 rad, the neck's included.  With the set's large plates gated at 60 deg,
# as every member was before session 21 (--set perception.set_plate_gate_deg=60),
# the plate is refused from 29 s on, as the hand arrives: the hand is servoed
# on its memory and the run ends converged_remembered, 4.3 mm / 0.6 deg from
# the goal in truth.  At the plates' measured gate (70 deg; the plates' pose
# error at 60-70 deg is that of 45-60 deg, aruco_perception.hpp) the plate is
# used and the run converges on detections.
#   reemvs run scenarios/plate_gate.yaml
#   reemvs run scenarios/plate_gate.yaml --set perception.set_plate_gate_deg=60
name: plate_gate
seed: 5022182235581742452
initial_q:
  torso_2: 0.10718
  head_1: -0.74633
  head_2: 0.44111
  arm_right_1: -0.75353
  arm_right_2: 0.59676
  arm_right_3: 0.85686
  arm_right_4: 1.7021
  arm_right_5: 0.092098
  arm_right_6: -0.14307
  arm_right_7: 0.064849
object:
  position: [0.4246, 0.072144, 1.08]
  yaw_deg: -8.843
goal:
  translation: [0.13862, -0.055278, 0.038315]
  quaternion_xyzw: [-0.65547, -0.015775, 0.07531, 0.75129]
camera:
  latency_s: 0.049059
  distortion: [-0.25, 0.08, 0.001, -5e-04, 0]
  noise:
    read_std_dn: 3.8702
    gain_e_per_dn: 21.8353
    jpeg_quality: 60
  bayer: rggb
  mount_offset_m: [0.002, -0.001, 0.002]
  mount_offset_deg: [0.3, -0.2, 0.1]
lighting:
  scale: 1.5082
  turn_deg: -154.0642
  count: 2
appearance:
  table_colour: [1.4, 1.3, 1.2]
  object_colour: [1, 6, 8]
perception:
  hand_markers: set
  calibration:
    focal_scale: 1.008
    principal_offset_px: [2, -1.5]
    distortion_offset: [0.01, 0, 0, 0, 0]
encoders:
  bias:
    arm_right_2: 0.015344
    arm_right_4: -0.0089274
    head_2: 0.031501
    torso_2: 0.0016418
  bias_bound_rad: 0.04
robust:
  view_plan: true
stop:
  duration_s: 60
  filter: moving_mean
