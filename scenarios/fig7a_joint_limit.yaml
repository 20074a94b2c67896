# Paper Fig. 7a: error components rising while ||e|| decays, as joint-limit
# avoidance acts through the large projection operator with ||e|| above e0.
# hand_only_joint_limit's goal moved 1.5 cm toward the robot (along the
# world's -x, in the object frame: 0.015 x (-0.819, 0.574, 0)), so that the
# elbow must bend further: it enters its avoidance zone at 8.4 s with
# ||e|| = 0.20 (above e0 = 0.1; hand_only_joint_limit enters at 0.05), the
# avoidance then moves the arm in the null space of ||e|| rather than of e,
# and the rotation error about y (e_4) rises from 0.011 to 0.0215 rad while
# ||e|| keeps decreasing (ideal perception; tests/regression asserts it).
# 3.5 cm or more toward the robot the goal is out of the arm's reach with
# the elbow kept inside its limits: the runs time out.
name: fig7a_joint_limit
goal:
  translation: [-0.286677, -0.030563, 0.076919]
  quaternion_xyzw: [-0.660143, 0.122574, 0.006496, 0.741043]
hand:
  joints: [arm_right_1, arm_right_2, arm_right_3, arm_right_4, arm_right_5, arm_right_6, arm_right_7]
stop:
  duration_s: 45
# The paper's hand marker (one plate) and controller; the limit guard on.
perception:
  hand_markers: plate
robust:
  object_memory: false
  hand_memory: false
  acquisition: false
