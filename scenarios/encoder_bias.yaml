# Paper Fig. 11-12: encoders not properly zeroed, as on REEM.  The biases put
# the hand the robot believes (kinematic model at the encoder readings) several
# centimetres from the true one (metrics.json initial_belief_offset_m).  Visual
# servoing closes the loop on the markers, so it still reaches the goal.
# open_loop_bias.yaml has the same biases without hand-marker feedback.
name: encoder_bias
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
