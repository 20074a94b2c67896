# Paper Fig. 6-7: joint-limit avoidance with the hand task alone on the arm
# (torso excluded and held; the gaze task keeps both markers in view).  The
# goal puts the hand close in front of the can with the elbow bent to 2.07 rad,
# inside the avoidance zone of arm_right_4 (safe zone ends at 2.04 rad, limit
# 2.27 rad): the elbow enters the zone near the end of the approach and the
# avoidance (Marey-Chaumette, large projection operator) acts on it while ||e||
# keeps its exponential decrease.  Measured: it enters when ||e|| is already
# below e0, where the large operator has switched to the classical one, so
# large and classical behave alike here (README, regression table).
# The goal was made from the hand-marker pose at an arm configuration
# (arm_right_1..7 = 0.061, 0.892, -0.129, 2.069, -0.677, -0.323, 0.077) with the
# can at its default pose, so it is reachable by the arm alone.
name: hand_only_joint_limit
goal:
  translation: [-0.274392, -0.039173, 0.076919]
  quaternion_xyzw: [-0.660143, 0.122574, 0.006496, 0.741043]
hand:
  joints: [arm_right_1, arm_right_2, arm_right_3, arm_right_4, arm_right_5, arm_right_6, arm_right_7]
stop:
  duration_s: 45
# The 2013 hand marker (one plate) and controller: no marker memory, no
# marker acquisition (a marker lost
# beyond the hold time stops the hand and the gaze).  The limit guard stays
# on, as in every mode: no joint is driven past its limit less 0.06 rad.
perception:
  hand_markers: plate
robust:
  object_memory: false
  hand_memory: false
  acquisition: false
