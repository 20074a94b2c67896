# The full framework (paper Fig. 8-9): hand PBVS on torso + right arm with
# joint-limit avoidance through the large projection operator, gaze IBVS with
# torso and arm feed-forward, velocity scaling at 0.2 rad/s, ArUco on rendered
# 656 x 492 images at 25 Hz.  Goal: the 2013 oMm*.  Every key not written here takes its default (scenarios/reference.yaml).
name: pregrasp
# Start: initial_grasp_pose_step2 (2013) with the head pointed at the midpoint
# of the two markers (gaze error ~3 px), so that the gaze plots show what
# the hand's motion does to the gaze (paper Fig. 9b-c).
initial_q:
  head_1: -0.50
  head_2: 0.77
stop:
  duration_s: 40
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
