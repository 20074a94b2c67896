# A harder neighbourhood of pregrasp (the harder-world issue), with ArUco on a
# camera drawn around realistic_camera.yaml's and the robust controller with
# its harder-world switches: the hand marker set, object and hand memory,
# acquisition that reaches, the end configuration planned for the view
# (robust.view_plan), the limit guard's margins at the stated encoder
# tolerance (0.04 rad, the neck included), the moving-mean stop rule, 60 s.
# Each draw's feasibility is checked before it runs (stop.check_feasibility):
# report counts infeasible draws apart.
#   reemvs sweep scenarios/campaigns/hard.yaml --out campaigns/hard --jobs 2
#   reemvs report campaigns/hard
# The arm starts near initial_grasp_pose_step2 (the hand over the table) or
# near initial_grasp_pose_step1 (the arm down, out of view: start_step1.yaml's
# case), one of the two per draw (start.around: 0 step1, 1 step2).
# The counter is cluttered: up to four boxes and cylinders, half of them
# bearing an ArUco marker of another id (100, 213, 444), placed clear of the
# can; they can hide either marker and put other markers in view (seen,
# never touched).  The table's, the can's and the floor's colours, the
# lights' direction and number are drawn too.
name: hard
base: ../realistic_camera.yaml
seed: 29
draws: 30
run_timeout_s: 900
set:
  perception.hand_markers: set
  robust.object_memory: true
  robust.hand_memory: true
  robust.acquisition: true
  robust.acquisition_reach: true
  robust.view_plan: true
  encoders.bias_bound_rad: 0.04
  stop.filter: moving_mean
  stop.duration_s: 60
factors:
  can_on_table:                    # anywhere on the counter in front of the right arm, turned either way
    x: {uniform: [0.30, 0.48]}
    y: {uniform: [-0.22, 0.10]}
    yaw_deg: {uniform: [-60, 120]}
  goal_turn_deg: {uniform: [-40, 40]}
  start_perturbation:
    around: [initial_grasp_pose_step1, initial_grasp_pose_step2]
    joints: [arm_right_1, arm_right_2, arm_right_3, arm_right_4, arm_right_5, arm_right_6, arm_right_7]
    delta: {uniform: [-0.15, 0.15]}
  initial_q.torso_2: {uniform: [0.0, 0.3]}
  initial_q.head_1: {uniform: [-0.8, 0.1]}
  initial_q.head_2: {uniform: [0.35, 0.77]}
  encoder_bias:                    # within the stated 0.04 rad tolerance, the neck included
    joints: [torso_2, arm_right_1, arm_right_2, arm_right_4, head_1, head_2]
    count: 4
    value: {uniform: [-0.04, 0.04]}
  camera.noise.read_std_dn: {uniform: [0.5, 4.0]}
  camera.noise.gain_e_per_dn: {uniform: [15, 40]}
  camera.noise.jpeg_quality: {choice: [60, 80, 95]}
  perception.calibration.focal_scale: {uniform: [0.995, 1.01]}
  lighting.scale: {uniform: [0.5, 1.6]}
  camera.latency_s: {uniform: [0, 0.06]}
  distractors:                     # clutter on the counter, clear of the can
    count: {choice: [0, 1, 2, 3, 4]}
    x: {uniform: [0.12, 0.62]}
    y: {uniform: [-0.6, 0.22]}
    yaw_deg: {uniform: [0, 360]}
    width_m: {uniform: [0.04, 0.12]}
    depth_m: {uniform: [0.04, 0.12]}
    height_m: {uniform: [0.04, 0.3]}
    shapes: [box, cylinder]
    marker_ids: [100, 213, 444]
    marker_share: 0.5
  appearance.table_colour: {choice: [[1, 1, 1], [0.5, 0.5, 0.5], [1.4, 1.3, 1.2], [0.6, 0.9, 1.5]]}
  appearance.object_colour: {choice: [[1, 1, 1], [0.3, 4, 1], [1, 6, 8]]}
  appearance.floor_colour: {choice: [[1, 1, 1], [0.6, 0.6, 0.6], [1.5, 1.4, 1.2]]}
  lighting.turn_deg: {uniform: [-180, 180]}
  lighting.count: {choice: [1, 2]}
