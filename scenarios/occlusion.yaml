# Marker loss and recovery: pregrasp.yaml with the hand marker hidden from
# perception (a mask) from t = 6 s to t = 8 s.  The last detection is held for
# perception.hold_time_s (1 s, as in 2013); after that both controllers command
# zero and the marker status is `lost` until the marker is seen again, when the
# servo resumes and converges.
name: occlusion
# Start: initial_grasp_pose_step2 (2013) with the head pointed at the midpoint
# of the two markers (gaze error ~3 px), so that the gaze plots show what
# the hand's motion does to the gaze (paper Fig. 9b-c).
initial_q:
  head_1: -0.50
  head_2: 0.77
events:
  - type: hide_marker
    marker: hand
    start_s: 6.0
    end_s: 8.0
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
