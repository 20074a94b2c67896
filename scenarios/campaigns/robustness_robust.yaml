# The robustness campaign's 60 draws (robustness.yaml: the same seed, the
# same factors) with the controller beyond the paper: the hand marker set,
# object and hand memory, marker acquisition, the end configuration planned
# for the view (pregrasp.yaml, the base, turns them off to be the 2013
# controller).  README, "Campaigns".
name: robustness_robust
base: ../pregrasp.yaml
seed: 16
draws: 60
run_timeout_s: 600
# Ideal perception calibrated against ArUco on this scene (used with
# --perception ideal; ArUco runs ignore it): the hand plate is missed while
# its view slants 41-45 deg within the plate's y-z plane (angle: along_y),
# where ArUco found it in fewer than half of 7,990 recorded states of other
# draws of this campaign (seed 1621, both perceptions); the slant along y
# agrees with ArUco on 98.1 % of those states, the incidence (a band at 56-60
# deg) on 97.0 %:
#   reemvs sweep scenarios/campaigns/robustness.yaml --seed 1621 --out CAL_A -j 2
#   reemvs sweep scenarios/campaigns/robustness.yaml --seed 1621 --out CAL_I -j 2 --perception ideal \
#       --set "perception.ideal.missed_bands=[]" --set "perception.ideal.aruco_bands=[]"
#   reemvs calibrate-ideal CAL_A CAL_I
# Where ArUco's rate there lies below 0.95 (the missed band's edges, and a
# few bins of low slant where it misses one state in twelve to twenty),
# ArUco decides on a frame rendered for it (aruco_bands: the campaign's
# ideal runs then take 2.3 times pure ideal perception's time, and 0.4 times
# ArUco's). For the rules alone: --set "perception.ideal.aruco_bands=[]".
set:
  perception.hand_markers: set
  robust.object_memory: true
  robust.hand_memory: true
  robust.acquisition: true
  robust.view_plan: true
  perception.ideal.missed_bands: [{marker: 582, from_deg: 41, to_deg: 45, angle: along_y}]
  perception.ideal.aruco_bands: [{marker: 582, from_deg: 8, to_deg: 10, angle: along_y}, {marker: 582, from_deg: 13, to_deg: 15, angle: along_y}, {marker: 582, from_deg: 16, to_deg: 19, angle: along_y}, {marker: 582, from_deg: 39, to_deg: 45, angle: along_y}]
factors:
  can_on_table:                    # the lid centre on the 0.85 m counter (z kept from pregrasp)
    x: {uniform: [0.33, 0.43]}
    y: {uniform: [-0.10, 0.00]}
    yaw_deg: {uniform: [20, 50]}
  start_perturbation:
    around: base
    joints: [arm_right_1, arm_right_2, arm_right_3, arm_right_4, arm_right_5, arm_right_6, arm_right_7]
    delta: {uniform: [-0.1, 0.1]}
  goal_turn_deg: {uniform: [-30, 30]}
  encoder_bias:
    joints: [torso_2, arm_right_1, arm_right_2, arm_right_4]
    count: 3
    value: {uniform: [-0.05, 0.05]}
  encoders.noise_std: {uniform: [0, 0.0005]}   # rad
  camera.latency_s: {uniform: [0, 0.08]}
