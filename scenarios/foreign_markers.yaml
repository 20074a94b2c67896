# Markers of other ids in view (the harder-world issue's clutter): pregrasp
# with another can beside the real one and a box on the hand's side, each
# bearing an ArUco marker of the same dictionary (ids 213 and 444), in the
# head camera's image throughout.  Perception takes a marker by its id and
# ignores the others: the hand goes to the can bearing id 26.
name: foreign_markers
initial_q:
  head_1: -0.50
  head_2: 0.77
distractors:
  - shape: cylinder
    size_m: [0.075, 0.075, 0.23]
    position: [0.40, 0.09, 0.85]
    colour: [0.8, 0.12, 0.1]
    marker_id: 213
  - shape: box
    size_m: [0.08, 0.08, 0.10]
    position: [0.56, 0.00, 0.85]
    yaw_deg: 20
    colour: [0.85, 0.85, 0.8]
    marker_id: 444
stop:
  duration_s: 60
