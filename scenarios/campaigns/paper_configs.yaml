# The paper's "different start/end configurations" (Sec. V): pregrasp with the
# start pose perturbed joint by joint around initial_grasp_pose_step2 and the
# goal turned about the can's axis, the 2013 controller as shipped.
# reemvs sweep scenarios/campaigns/paper_configs.yaml --out campaigns/paper_configs
name: paper_configs
base: ../pregrasp.yaml
seed: 2013
draws: 24
run_timeout_s: 600
factors:
  start_perturbation:
    around: base
    joints: [torso_2, arm_right_1, arm_right_2, arm_right_3, arm_right_4, arm_right_5]
    delta: {uniform: [-0.08, 0.08]}
  goal_turn_deg: {uniform: [-15, 15]}
