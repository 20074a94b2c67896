# The neck pressing on its stop under an encoder bias (harder-world issue,
# failure 1): neck_limit's scene (the can 6 cm further from the robot, so that
# the gaze task drives head_1 to its limit) with both neck encoders off by
# 0.04 rad, each toward the limit its joint approaches (head_1 reads high as
# it nears its lower limit, head_2 reads low), and the calibration tolerance
# stated: encoders.bias_bound_rad.  The limit guard works on readings, so its
# margin on every joint is raised to the bound plus the motor loops'
# overshoot (0.05 rad here): head_1 stops short of its limit in truth and the
# hand converges, the neck's gaze error clipped where the guard holds it.
# Without the stated bound the guard keeps the neck's 0.01 rad margin on the
# readings and head_1 is carried past its limit onto its stop:
#   reemvs run scenarios/neck_bias.yaml --set encoders.bias_bound_rad=0
name: neck_bias
initial_q:
  head_1: -0.50
  head_2: 0.77
object:
  position: [0.44, -0.05, 1.08]
encoders:
  bias: {head_1: 0.04, head_2: -0.04}
  bias_bound_rad: 0.04
stop:
  duration_s: 40
