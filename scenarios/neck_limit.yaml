# The gaze task drives the neck into its stop (failure 1 of the 2013 controller):
# pregrasp with the can 6 cm further from the robot.  Without the limit
# guard head_1 ends 0.8 mrad past its limit (the gaze task has no avoidance
# and velocity scaling does not stop a joint at its limit):
#   reemvs run scenarios/neck_limit.yaml --set robust.limit_guard=false
# With the guard (the default, in every shipped scenario) head_1 stops short
# of its limit, strictly inside, and the hand still converges (the 2-DOF
# neck then leaves a gaze error, which is correct).
name: neck_limit
initial_q:
  head_1: -0.50
  head_2: 0.77
object:
  position: [0.44, -0.05, 1.08]
stop:
  duration_s: 40
# The paper's hand marker and controller otherwise.
perception:
  hand_markers: plate
robust:
  object_memory: false
  hand_memory: false
  acquisition: false
