# The open-loop baseline for encoder_bias.yaml (same biases): the hand is
# positioned from the kinematic model at the encoder readings, against a goal
# fixed once from the first look at the object; the hand marker is not used.
# The task converges in the robot's belief while the true hand misses the goal
# by the calibration error: what visual servoing buys (paper Sec. V, Fig. 12).
name: open_loop_bias
# Start: initial_grasp_pose_step2 (2013) with the head pointed at the midpoint
# of the two markers (gaze error ~3 px), so that the gaze plots show what
# the hand's motion does to the gaze (paper Fig. 9b-c).
initial_q:
  head_1: -0.50
  head_2: 0.77
encoders:
  bias:
    torso_2: 0.03
    arm_right_1: 0.06
    arm_right_2: -0.04
    arm_right_4: 0.08
hand:
  error_source: kinematic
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
