# Neither marker in view at the start (failure 4 of the 2013 controller): the 2013
# initial_grasp_pose_step1 (reem13_parameters.md), hand low and to the side,
# torso upright.  The 2013 controller never sees a marker and ends lost:
#   reemvs run scenarios/start_step1.yaml --set robust.acquisition=false
# With acquisition (the default) the head turns to where the kinematic model
# puts the hand (and scans for the can if it is not in view), the hand task
# waits until both markers are seen, then servoes.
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
stop:
  duration_s: 60
