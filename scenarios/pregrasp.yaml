# The full framework (paper Fig. 8-9): hand PBVS on torso + right arm with
# joint-limit avoidance through the large projection operator, gaze IBVS with
# torso and arm feed-forward, velocity scaling at 0.2 rad/s, ArUco on rendered
# 656 x 492 images at 25 Hz.  Start: initial_grasp_pose_step2; goal: the 2013
# oMm*.  Every key not written here takes its default (scenarios/reference.yaml).
name: pregrasp
stop:
  duration_s: 40
