# The scenario schema: every key reemvs reads, each set to its default.
# A scenario file needs none of them; write only what differs from here.
# tests/scenario checks that this file parses to exactly the defaults, so it
# cannot drift from the code.  Units: rad, m, s unless the key says otherwise
# (_deg, _hz, _px).  Unknown keys, wrong types, out-of-range values and unknown
# joint names are errors (file, key path and line; exit code 2).
name: reference                    # default: the file name without .yaml; one directory name: letters, digits, _ - . (<= 100)
model: ../models/scene_pregrasp.xml  # MJCF scene, relative to this file; left out, the data directory's scene is used when this one is not there
timestep_s: 0.001                  # physics and motor-loop period, 1e-5 <= dt <= 0.01 s
seed: 1                            # every random source derives from it (integer 0..2^64-1)

# Start configuration by joint name; joints not listed keep these values
# (initial_grasp_pose_step2 of the 2013 implementation).  |q| <= 2 pi, and inside
# the model's joint range (checked against the model).
initial_q:
  torso_1: 0
  torso_2: 0.15
  head_1: -0.4
  head_2: 0.47
  arm_right_1: 0.35
  arm_right_2: 0.67
  arm_right_3: -0.35
  arm_right_4: 1.65
  arm_right_5: -0.3
  arm_right_6: 0
  arm_right_7: 0.5
  arm_left_1: -0.4
  arm_left_2: 0.6
  arm_left_3: -0.1
  arm_left_4: 0.6109
  arm_left_5: 0
  arm_left_6: 0
  arm_left_7: 0

object:                            # the can (mocap body "object"); its frame is the lid centre, z up
  position: [0.38, -0.05, 1.08]    # m, world (robot base) frame: x forward, y to the robot's left, z up; |x_i| <= 10
  yaw_deg: 35                      # rotation about the vertical, |yaw| <= 3600; the marker's axes turn with it

goal:                              # oMm*: the hand marker's goal pose in the object marker frame (2013): it turns with the can
  translation: [0.133628108411115, -0.0664458944781502, 0.0383148987995896]   # m, |x_i| <= 2
  quaternion_xyzw: [-0.655569879633558, 0.0111028802485602, 0.0444558360360455, 0.7537430182826]  # |q_i| <= 10, normalised

camera:
  name: head_camera                # camera in the MJCF that the controllers see through
  rate_hz: 25                      # 0 < rate <= 1000
  width: 656                       # px, 16..4096 and at most the model's offwidth (656 here)
  height: 492
  latency_s: 0                     # 0..1 s: from the end of the exposure to availability (simulated time); from one physics step, ArUco
  exposure_s: 0                    # 0..0.5 s, below 1 / rate_hz: motion blur over the exposure (ArUco); 0: an instant
  blur_subframes: 4                # 1..64: renders averaged over the exposure, at most one per physics step (each costs a render)
                                   # runs without video render it on a thread of their own meanwhile (same trace)
  render:
    shadows: false                 # triples the render cost with Mesa
    reflections: false
    skybox: false
  distortion: [0, 0, 0, 0, 0]      # the lens, OpenCV's k1, k2, p1, p2, k3 (|k_i| <= 2); zero: a pinhole.
                                   # The rendered image is remapped through it; the robot rectifies it with its
                                   # calibration (below) before ArUco.  Ideal perception ignores the lens.
  noise:                           # the sensor, after the lens (perception/sensor.hpp); ideal perception ignores it
    read_std_dn: 0                 # 0..100 DN: Gaussian read noise
    gain_e_per_dn: 0               # 0 (none) or up to 1e6 electrons per DN: shot noise sqrt(v / gain) DN
    jpeg_quality: 0                # 0 (raw) or 1..100: JPEG transport at this quality
  bayer: none                      # none (three samples per pixel) or the colour filter's 2 x 2 tile, rggb, bggr, grbg,
                                   # gbrg: one sample per pixel, the noise on it, demosaiced (bilinear) before JPEG
  auto_exposure_target_dn: 0       # 0 (fixed exposure) or 0..255 DN: each image scaled to this mean (gain 1/4..4)
  mount_offset_m: [0, 0, 0]        # the true camera's mounting against the model's, optical frame (x right, y down,
  mount_offset_deg: [0, 0, 0]      # z forward); |x| <= 0.1 m, rotation vector |r_i| <= 10 deg; the robot believes the model's

lighting:                          # the scene's lights against the MJCF's (rendered images only)
  scale: 1.0                       # 0..10: every light's diffuse and specular term
  colour: [1, 1, 1]                # 0..10 per channel (r, g, b)
  ambient_scale: 1.0               # 0..10: the ambient term
  turn_deg: 0                      # |turn| <= 360 deg: every light turned about the vertical through the object (lights of the world body only)
  count: 100                       # 0..100: how many of the model's lights are on, in its order (100: all)

appearance:                        # the scene's colours: each multiplies the model's material colour (clamped to 1)
  table_colour: [1, 1, 1]          # 0..10 per channel: material wood
  object_colour: [1, 1, 1]         # 0..10 per channel: material can (the can's body)
  floor_colour: [1, 1, 1]          # 0..10 per channel: materials floor_light and floor_dark

# Objects on the table that the camera sees (and that can hide a marker or
# show one of another id), never touched; each takes one of the model's
# slots (scene_pregrasp.xml: 4).  The feasibility oracle judges the scene
# as it stands at the end of stop.duration_s (a distractor set down later
# than a run converges still counts there).  Every key of an entry is optional:
#   - shape: box                   # box | cylinder
#     size_m: [0.08, 0.08, 0.15]   # 0.005..1 m: a box's sides x, y, z; a cylinder's [diameter, diameter, height]
#     position: [0.45, -0.3, 0.85] # |x| <= 10 m: the centre of its base in the world (the table's top: z 0.85)
#     yaw_deg: 0                   # about the vertical
#     colour: [0.25, 0.4, 0.75]    # 0..1 per channel
#     marker_id: -1                # an ArUco id on its top face (the model's material aruco_<id>:
#                                  # 100, 213, 444); -1: none; not the scene's own 26, 582, 300, 700
#     from_s: 0                    # on the table over [from_s, until_s) of the run, parked away otherwise
#     until_s: 1e5
distractors: []

perception:
  mode: aruco                      # aruco (rendered images) | ideal (ground truth + noise)
  hand_markers: set                # plate (the paper: one marker on the hand) | set (markers on three faces of the hand)
  hold_time_s: 1                   # 0..3600 s: a marker unseen for longer is lost (2013: 1 s)
  follow_markers: true             # ArUco follows each marker from its last corners (edge fit, code read back) and
                                   # searches the image only when that fails; false: the search on every image
  set_plate_gate_deg: 70           # 0..90 deg: with hand_markers set, ArUco does not use the primary or lower plate
                                   # seen beyond this incidence (the smaller dorsal marker: 60 deg)
  calibration:                     # what ArUco believes about the camera, against the truth (calibration error)
    focal_scale: 1                 # 0.5..2: believed fx, fy = true x this
    principal_offset_px: [0, 0]    # |x| <= 100 px: believed cx, cy = true + this
    distortion_offset: [0, 0, 0, 0, 0]  # |k_i| <= 2: believed coefficients = camera.distortion + this
  ideal:                           # used when mode is ideal: ground truth where ArUco would see the marker
    noise: fixed                   # fixed (the two stds below) | from_rig (ArUco's, measured on the rendered rig)
    translation_noise_std: 0       # 0..1 m, per axis
    rotation_noise_std: 0          # 0..1 rad, per axis of a rotation vector
    dropout_probability: 0         # 0..1, per marker and image
    occlusion: true                # scene geometry in front of a marker hides it (rays to 25 points of it: centre, corners, border modules)
    max_incidence_deg: 78          # 0 < deg <= 90; seen further from its normal: missing (ArUco's limit on the rig)
    min_width_px: 12               # 0..1000 px; foreshortened width below this: missing (ArUco's limit on the rig)
    missed_bands: []               # where ArUco misses a marker in this scene although the rules above pass it:
                                   # [{marker: ID, from_deg: A, to_deg: B, angle: incidence}] (the view's angle in
                                   # [A, B)); angle: incidence (default), along_x or along_y (the slant within the
                                   # marker's x-z or y-z plane), as measured by reemvs calibrate-ideal on recorded
                                   # runs; at most 1000
    aruco_bands: []                # the same kind of bands, where ArUco decides: a marker in one (that the other
                                   # rules pass, nothing hides) is decided by ArUco on a frame rendered for it, and
                                   # the missed bands do not apply there; calibrate-ideal prints them (ArUco's rate
                                   # below 0.95); at most 1000

encoders:
  bias: {}                         # rad by joint name, |bias| <= 0.5, e.g. {arm_right_1: 0.05}
  bias_bound_rad: 0                # 0..0.5 rad: the calibration tolerance the robot is told (0: none); the limit
                                   # guard's margin on every joint is at least this + 0.01 rad (the motor loops'
                                   # overshoot), the neck included; the bias above may exceed it
  bias_bound_by_joint_rad: {}      # rad by joint name, 0..0.5: a joint's own tolerance instead of bias_bound_rad
  noise_std: 0                     # 0..0.5 rad
  resolution: 0                    # 0..0.5 rad, 0 = no quantisation

motors:                            # velocity PI per joint group: P is the MJCF actuator kv
  torso: {ki: 3000, lag_s: 0}      # ki: 0..1e6 N m / rad; lag_s: 0..10 s, first-order command lag
  arm: {ki: 400, lag_s: 0}
  head: {ki: 40, lag_s: 0}

control:
  rate_hz: 0                       # 0: on each new image; else 0.1..10000 Hz, zero-order hold

hand:                              # PBVS hand task (paper eq. 5-7)
  enabled: true
  joints: [torso_1, torso_2, arm_right_1, arm_right_2, arm_right_3, arm_right_4, arm_right_5, arm_right_6, arm_right_7]
  lambda: 0.2                      # 0 < lambda <= 100 1/s
  # adaptive_gain: {enabled: true, lambda_zero: 0.8, lambda_inf: 0.2, slope_zero: 4}  # ViSP vpAdaptiveGain form (off by default; gains 0 < l <= 100, slope 0 < s <= 1e4)
  max_velocity: 0.2                # 0 < v <= 10 rad/s: joint velocity scaling bound (2013)
  error_source: vision             # vision | kinematic (open loop from the model and one look at the object)
  projector: large                 # none | classical | large (paper eq. 3-4)
  e0: 0.1                          # switching sigmoid of eq. 4, 0 <= e0 < e1 <= 100
  e1: 0.7
  jla:                             # joint-limit avoidance, Marey & Chaumette 2010 (paper ref. [14])
    rho: 0.1                       # 0 < rho < 0.5: share of the range at each end
    rho1: 0.3                      # 0 < rho1 <= 1: share of rho for the sigmoid transition
    lambda_tune: 0.7               # 0..1

gaze:                              # IBVS gaze task on head_1, head_2 (paper eq. 8-11)
  enabled: true
  lambda: 0.5                      # 0 < lambda <= 100 1/s
  max_velocity: 0.2                # 0 < v <= 10 rad/s
  feed_forward: torso_arm          # none | torso | torso_arm
  desired: [0, 0]                  # normalised image coordinates of the goal (the centre), |x_i| <= 2

robust:                            # beyond the paper (control/acquisition.hpp); the 2013 controller: the memories and acquisition false
  limit_guard: true                # no joint of either task driven past (limit - limit_margin_rad), the neck included
  limit_margin_rad: 0.06           # 0..0.5 rad, the hand task's joints; on encoder readings: keep it above the largest
                                   # bias, or state encoders.bias_bound_rad (which raises every margin to it)
  neck_limit_margin_rad: 0.01      # 0..0.5 rad; the neck's (head_2 starts 0.015 rad from its limit in pregrasp)
  limit_gain: 4.0                  # 0 < gain <= 1000 1/s: velocity toward a limit <= gain x the distance left
  object_memory: true              # object not seen: its last detected pose, carried through the kinematic model
  hand_memory: true                # no hand marker seen: the model's hand, corrected by the offset last measured
  acquisition: true                # a marker not seen: hand waits (but see acquisition_reach, _clear), the head looks at the model's hand / scans for the object
  acquisition_reach: true          # with acquisition: until the hand is first seen, the hand task servoes the model's
                                   # hand toward its goal (status remembered), which brings it into view
  acquisition_clear: true          # with acquisition: the scan along the table's row without the object, never seen, and
                                   # the model's hand in the image: the arm moves toward initial_grasp_pose_step1's (out
                                   # of view) until the hand has left the image or the object is seen
  acquisition_timeout_s: 15.0      # 0 < T <= 1e5 s: not acquired for this long, the run ends lost
  acquisition_timeout_from_scan: true  # the time-out raised to a whole head scan from the neck's start (at the gaze's
                                   # max_velocity, round scan_pan x scan_tilt) plus 5 s for the hand: 24.9 s from pregrasp's start
  memory_gate: true                # a memory takes a detection only when within 3 cm / 10 deg of what it holds, or
                                   # when 3 in a row agree (a pose flipped for one image is not remembered)
  hand_view: false                 # the hand's best marker turned toward the camera through the hand task's null space
  hand_view_deg: 45.0              # 0..89 deg: ... when seen beyond this from its normal
  hand_view_gain: 2.0              # 0..100 1/s
  view_plan: false                 # the end configuration chosen for the camera's view of both markers, driven to in the hand task's null space; at the goal on a memory, other views sought (no stop on the memory meanwhile)
  view_plan_gain: 1.0              # 0..100 1/s
  view_plan_reconfigure: true      # with view_plan: a view not reached through the null space is gone to in joint space, once in a run
  scan_pan: [-0.9, 0.3]            # head_1 range of the scan (rad), min < max
  scan_tilt: [0.25, 0.7]           # head_2 range of the scan (rad), min < max

events: []                         # at most 1000, times 0..1e5 s, e.g. [{type: hide_marker, marker: hand, start_s: 6, end_s: 8}]

stop:
  duration_s: 40                   # 0 < T <= 1e5 s: time out
  converged_translation_m: 0.002   # 0 < e <= 1 m: vision hand error below which the task counts as done ...
  converged_rotation_rad: 0.01     # 0 < e <= pi rad
  converged_hold_s: 0.5            # 0..1e5 s: ... for this long
  filter: none                     # none | moving_mean: the error judged, each cycle's (2013) or the mean of the
                                   # recent cycles (hand task running) over the shortest window of filter_window_s,
                                   # 2x, 4x ... up to filter_max_window_s whose standard error is below half of each
                                   # threshold (noisy images)
  filter_window_s: 1.0             # 0 < T <= 1e5 s
  filter_max_window_s: 8.0         # filter_window_s <= T <= 1e5 s
  check_feasibility: true          # before the run, on the true model: can the hand reach the goal inside its limits
                                   # less the guard's margins, with both markers in view from some neck pose? The
                                   # verdict in metrics.json's feasibility; report counts infeasible draws apart
