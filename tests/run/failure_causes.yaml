# A campaign whose draws fail in known ways, for the failure table's test
# (tests/run/check_failures.py): scripted hide_marker events on either marker,
# and a neck turned away with the gaze task off (both markers outside the
# image).  Ideal perception and 6 s: each draw runs in well under a second.
name: failure_causes
base: ../../scenarios/pregrasp.yaml
seed: 5
set:
  perception.mode: ideal
  stop.duration_s: 6
  gaze.enabled: false
factors:
  events:
    grid:
      - []
      - [{type: hide_marker, marker: hand, start_s: 2, end_s: 100}]
      - [{type: hide_marker, marker: object, start_s: 1, end_s: 100}]
  initial_q.head_1: {grid: [-0.4, 0.6]}
