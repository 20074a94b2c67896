# A distractor hides the lid (the harder-world issue's clutter): pregrasp with
# a box set down between the head camera and the can 5 s into the run and
# left there; from the head's view then it covers the lid's near corners,
# enough for ArUco to lose the marker (a real detector needs the whole black
# border).  The 2013 controller stops once the lid has been unseen for the
# hold time, so its view never changes, and it ends lost (occluded by
# distractor_1):
#   reemvs run scenarios/distractor_hides_lid.yaml --set robust.object_memory=false \
#     --set robust.hand_memory=false --set robust.acquisition=false --set perception.hand_markers=plate
# With object memory (the default) it servoes on the lid's remembered pose;
# the torso's and the head's motion show the lid past the box 2.3 s later
# (the lid's corners under the box's edge refused with the hand marker set),
# and it converges on detections.
name: distractor_hides_lid
initial_q:
  head_1: -0.50
  head_2: 0.77
distractors:
  - shape: box
    size_m: [0.10, 0.14, 0.32]
    position: [0.24, -0.02, 0.85]
    yaw_deg: 35
    colour: [0.2, 0.5, 0.3]
    from_s: 5
stop:
  duration_s: 60
