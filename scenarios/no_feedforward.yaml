# Paper Fig. 9c: pregrasp.yaml with the gaze task's feed-forward switched off.
# The hand task's motion (mostly the torso) now disturbs the gaze feature
# before the feedback catches up: the gaze error rises at the start.
# Compare its metrics.json gaze_peak_error_px with pregrasp's.
name: no_feedforward
# Start: initial_grasp_pose_step2 (2013) with the head pointed at the midpoint
# of the two markers (gaze error ~3 px), so that the gaze plots show what
# the hand's motion does to the gaze (paper Fig. 9b-c).
initial_q:
  head_1: -0.50
  head_2: 0.77
gaze:
  feed_forward: none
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
