# A goal at which the hand ends seen at a grazing angle (the harder-world
# issue's large-rotation failure): hard.yaml's draw 13 (seed 29), the goal
# turned about the can and the can moved to the counter's right edge, the
# realistic camera with its parameters drawn, biases within the stated 0.04
# rad, the neck's included.  Without robust.hand_view the controller converges
# to a configuration whose best hand face, the plate, is 63 deg from its line
# of sight.  With the set's large plates gated at 60 deg, as every member was
# before session 21 (perception.set_plate_gate_deg=60), ArUco then stops using
# the hand, and the run ends converged_remembered on the hand's memory; at
# their measured 70 deg the plate is used and it converges all the same.
# With the hand view, the torso and arm turn the hand's face back toward the
# camera (45 deg) in the hand task's null space while both markers are seen,
# and the run converges on detections under either gate.
#   reemvs run scenarios/hand_view.yaml
#   reemvs run scenarios/hand_view.yaml --set robust.hand_view=false --set perception.set_plate_gate_deg=60
name: hand_view
initial_q:
  torso_2: 0.2487
  head_1: 0.0014
  head_2: 0.4054
  arm_right_1: 0.3391
  arm_right_2: 0.7601
  arm_right_3: -0.3020
  arm_right_4: 1.5462
  arm_right_5: -0.3370
  arm_right_6: -0.0146
  arm_right_7: 0.4427
object:
  position: [0.3638, -0.2121, 1.08]
  yaw_deg: 19.41
goal:
  translation: [0.08218, -0.12457, 0.03831]
  quaternion_xyzw: [-0.63012, 0.18122, -0.15311, 0.73937]
camera:
  latency_s: 0.029
  distortion: [-0.25, 0.08, 0.001, -0.0005, 0]
  noise:
    read_std_dn: 1.04
    gain_e_per_dn: 38.8
    jpeg_quality: 95
  bayer: rggb
  mount_offset_m: [0.002, -0.001, 0.002]
  mount_offset_deg: [0.3, -0.2, 0.1]
lighting:
  scale: 0.614
perception:
  hand_markers: set
  calibration:
    focal_scale: 0.9972
    principal_offset_px: [2, -1.5]
    distortion_offset: [0.01, 0, 0, 0, 0]
encoders:
  bias: {arm_right_1: -0.0359, arm_right_2: 0.0076, arm_right_4: -0.0234, head_2: 0.0327}
  bias_bound_rad: 0.04
robust:
  hand_view: true
stop:
  filter: moving_mean
  duration_s: 60
