# The hand passes over the object marker (failure 2 of the 2013 controller): pregrasp with
# the goal turned 20 deg about the can's axis (translation and rotation of
# oMm* turned about the object marker's z), so that the hand crosses the lid
# marker about 5 s in.  The 2013 controller stops for good once the marker
# has been hidden for the hold time (status lost, the hand ~12 cm from the
# goal):
#   reemvs run scenarios/occlusion_by_hand.yaml --set robust.object_memory=false \
#     --set robust.hand_memory=false --set robust.acquisition=false --set perception.hand_markers=plate
# With object memory (the default) it servoes on the lid's remembered pose
# until the marker shows again, and converges.
name: occlusion_by_hand
initial_q:
  head_1: -0.50
  head_2: 0.77
goal:
  translation: [0.14829518175632334, -0.01673521193152934, 0.038314898799589603]
  quaternion_xyzw: [-0.64753829502642501, -0.10290431238214807, 0.17466655354888244, 0.73457229326920803]
stop:
  duration_s: 60
