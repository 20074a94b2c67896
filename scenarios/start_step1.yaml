# Neither marker in view at the start (failure 4 of the 2013 controller): the 2013
# initial_grasp_pose_step1 (reem13_parameters.md), hand low and to the side,
# torso upright.  The 2013 controller never sees a marker and ends lost:
#   reemvs run scenarios/start_step1.yaml --set robust.acquisition=false
# With acquisition (the default) the head scans for the can, the table first
# (found at 0.5 s), and the hand task servoes the kinematic model's hand
# toward its goal until the hand marker is seen (robust.acquisition_reach: at
# 2.3 s), then the detections; converged at 28.7 s, inside the default 40 s.
# Without the reach, the hand waits for the head to find it (both seen at 4.7 s):
#   reemvs run scenarios/start_step1.yaml --set robust.acquisition_reach=false
name: start_step1
initial_q:
  torso_1: 0.0
  torso_2: 0.0
  head_1: -0.3
  head_2: 0.47
  arm_right_1: -0.75
  arm_right_2: 0.7
  arm_right_3: 0.8
  arm_right_4: 1.8
  arm_right_5: 0.0
  arm_right_6: 0.0
  arm_right_7: 0.0
