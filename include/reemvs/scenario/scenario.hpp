#pragma once
// A scenario: everything one run needs, as plain structs with defaults.
// Units: radians, metres, seconds, unless a key says otherwise (`_deg`, `_hz`).
// YAML is read and written only in scenario.cpp; the schema is documented in
// scenarios/reference.yaml.
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "reemvs/control/acquisition.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/control/task_params.hpp"
#include "reemvs/perception/ideal_perception.hpp"
#include "reemvs/perception/image_chain.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/sim/encoder.hpp"
#include "reemvs/sim/motor_loop.hpp"
#include "reemvs/sim/render_flags.hpp"

namespace reemvs {

struct CameraConfig {
  std::string name = "head_camera";
  double rate_hz = 25.0;     // REEM's stereo camera
  int width = 656, height = 492;
  double latency_s = 0.0;    // image time to availability (from the end of the exposure)
  double exposure_s = 0.0;   // motion blur: the scene integrated over this (ArUco); 0: an instant
  int blur_subframes = 4;    // renders averaged over the exposure (>= 2 for blur)
  RenderFlags render{};
  // The image formation between the render and the detector (lens, exposure,
  // sensor, JPEG): keys camera.distortion, noise, bayer, auto_exposure_target_dn.
  ImageEffectsConfig effects{};
  // The true camera's mounting against the kinematic model's, in the optical
  // frame (x right, y down, z forward): the robot believes the model's.
  Vec3 mount_offset_m = Vec3::Zero();
  Vec3 mount_offset_deg = Vec3::Zero();  // rotation vector (deg), optical frame
};

// The scene's lighting against the model's (the MJCF's lights and headlight).
struct LightingConfig {
  double scale = 1.0;               // every light's diffuse and specular term
  Vec3 colour{1.0, 1.0, 1.0};       // their colour (r, g, b), multiplied in
  double ambient_scale = 1.0;       // the ambient term (lights' and headlight's)
  // Every light turned about the vertical through the object (its position and
  // direction), deg: the light from another side.
  double turn_deg = 0.0;
  // How many of the model's lights are on, in the model's order (the first
  // `count`); the headlight stays.  kAllLights: every one.
  int count = kAllLights;
  static constexpr int kAllLights = 100;  // mjMAXLIGHT (MuJoCo 2.2.2), the most a scene holds
};

// The scene's colours against the model's: each multiplies the model's
// material colour per channel (r, g, b), clamped to 1.  The materials of
// models/scene_pregrasp.xml: wood (the table), can (the object's body),
// floor_light and floor_dark (the floor).
struct AppearanceConfig {
  Vec3 table_colour{1.0, 1.0, 1.0};
  Vec3 object_colour{1.0, 1.0, 1.0};
  Vec3 floor_colour{1.0, 1.0, 1.0};
  bool identity() const {
    return table_colour == Vec3::Ones() && object_colour == Vec3::Ones() && floor_colour == Vec3::Ones();
  }
};

// A distractor: an object on the table that the camera sees and that can hide
// a marker or show one of another id; never touched (no contacts).  It takes
// one of the model's slots (bodies distractor_1, distractor_2, ... of
// models/scene_pregrasp.xml), in the list's order.
enum class DistractorShape { Box, Cylinder };
inline constexpr EnumName<DistractorShape> kDistractorShapeNames[] = {{DistractorShape::Box, "box"},
                                                                      {DistractorShape::Cylinder, "cylinder"}};
constexpr const auto& enumNames(DistractorShape) { return kDistractorShapeNames; }

struct Distractor {
  DistractorShape shape = DistractorShape::Box;
  // m: a box's sides (x, y, z in its own frame); a cylinder's diameter (x = y) and height.
  Vec3 size_m{0.08, 0.08, 0.15};
  Vec3 position{0.45, -0.3, 0.85};  // m, the centre of its base in the world (the table's top: z 0.85)
  double yaw_deg = 0.0;             // about the vertical
  Vec3 colour{0.25, 0.4, 0.75};     // r, g, b
  // An ArUco marker (DICT_ARUCO_ORIGINAL) on its top face, filling it less a
  // white border of a ninth; -1: none.  The model must hold its texture, as
  // material aruco_<id> (scene_pregrasp.xml: 100, 213, 444).
  int marker_id = -1;
  // s: on the table over [from_s, until_s) of the run; elsewhere (parked
  // beyond the far plane) before and after.
  double from_s = 0.0, until_s = 1e5;
};

// What the detector believes about the camera, against the truth: the
// calibration errors a real robot has.
struct CalibrationError {
  double focal_scale = 1.0;                  // believed fx, fy = true x this
  Vec2 principal_offset_px = Vec2::Zero();   // believed cx, cy = true + this
  DistortionCoeffs distortion_offset = DistortionCoeffs::Zero();  // believed = true + this
};

struct PerceptionConfig {
  PerceptionMode mode = PerceptionMode::Aruco;
  HandMarkers hand_markers = HandMarkers::Set;  // the paper's: plate
  IdealPerceptionParams ideal{};
  double hold_time_s = 1.0;  // 2013: a marker older than 1 s counts as lost
  // The built-in ArUco follows each marker from its previous corners and
  // searches only when that fails (ArucoPerception::setFollowing); false
  // searches every image, as before issue 33.
  bool follow_markers = true;
  // ArUco's gate for the hand set's members as large as the primary plate
  // (deg of incidence; markers.hpp, aruco_perception.hpp): beyond it such a
  // member is not used.  The smaller dorsal marker keeps kSetMemberGateDeg.
  double set_plate_gate_deg = kSetPlateGateDeg;
  CalibrationError calibration{};
  // A detector looks at images: every frame with ArUco perception, the
  // frames in ArUco's bands with ideal perception.
  bool looksAtImages() const { return mode == PerceptionMode::Aruco || !ideal.aruco_bands.empty(); }
};

// Largest encoder bias accepted (rad), by the scenario and by a campaign's
// draws: beyond this it is a wrong file, not a miscalibration.
inline constexpr double kMaxEncoderBias = 0.5;

struct EncoderConfig {
  std::map<std::string, double> bias;  // rad, by joint name, |bias| <= kMaxEncoderBias
  // The calibration tolerance the robot is told (rad): every joint's, or a
  // joint's own where bias_bound_by_joint_rad names it; 0: none stated.  The
  // limit guard keeps at least this margin (control/acquisition.hpp); the
  // scenario's bias may exceed it (a robot worse than its specification).
  double bias_bound_rad = 0.0;
  std::map<std::string, double> bias_bound_by_joint_rad;
  double noise_std = 0.0;
  double resolution = 0.0;
};

struct ControlConfig {
  double rate_hz = 0.0;  // 0: on each new image; else own rate, zero-order hold on the last detection
};

// A scripted event of the run.  The only kind so far: a perception mask, the
// marker reported unseen over [start_s, end_s).
enum class EventType { HideMarker };
inline constexpr EnumName<EventType> kEventTypeNames[] = {{EventType::HideMarker, "hide_marker"}};
constexpr const auto& enumNames(EventType) { return kEventTypeNames; }
// Which marker an event is about.
enum class EventMarker { Hand, Object };
inline constexpr EnumName<EventMarker> kEventMarkerNames[] = {{EventMarker::Hand, "hand"}, {EventMarker::Object, "object"}};
constexpr const auto& enumNames(EventMarker) { return kEventMarkerNames; }

struct Event {
  EventType type = EventType::HideMarker;
  EventMarker marker = EventMarker::Hand;
  double start_s = 0.0, end_s = 0.0;
};

// What the stop rule judges: the controller's error of each cycle (2013), or
// (moving_mean) the mean of its recent cycles over the shortest of the windows
// filter_window_s, 2x, 4x, ... up to filter_max_window_s whose mean is
// resolved: its standard error (the cycles' sample spread over sqrt(n)) below
// each threshold (run/stop_rule.hpp).  Noise on one image's pose then averages out (n
// images leave 1/sqrt(n) of it) and a noisier estimate is judged over a longer
// window; none resolved: not converged.
enum class StopFilter { None, MovingMean };
inline constexpr EnumName<StopFilter> kStopFilterNames[] = {{StopFilter::None, "none"},
                                                            {StopFilter::MovingMean, "moving_mean"}};
constexpr const auto& enumNames(StopFilter) { return kStopFilterNames; }

struct StopConfig {
  double duration_s = 40.0;
  double converged_translation_m = 0.002;  // vision hand error below which the task counts as done
  double converged_rotation_rad = 0.01;
  double converged_hold_s = 0.5;           // for this long
  StopFilter filter = StopFilter::None;
  // s: the moving mean's shortest window (a window counts once the hand task
  // has run that long without a break; 1 s: 25 images at REEM's rate, a fifth
  // of one image's noise) and its longest (8 s: the noisiest image_quality
  // draw, 11 mm of spread per image, resolved to 0.8 mm).
  double filter_window_s = 1.0;
  double filter_max_window_s = 8.0;
  // Before the run, the feasibility oracle on the true model (campaign/feasibility.hpp):
  // its verdict in metrics.json, an infeasible draw counted apart by report.
  bool check_feasibility = true;
};

// The 2013 start configuration (reem13_parameters.md, initial_grasp_pose_step2).
std::map<std::string, double> initialGraspPoseStep2();

inline constexpr const char* kDefaultModel = "../models/scene_pregrasp.xml";

struct Scenario {
  std::filesystem::path file;  // where it was read from (for messages and relative paths)
  std::string name;
  // Relative to the scenario file.  Left at this default by a scenario outside
  // the tree it ships in, the data directory's models/ (core/data_dir.hpp,
  // REEMVS_DATA_DIR) is used instead when the relative one does not exist.
  std::filesystem::path model = kDefaultModel;
  double timestep_s = 0.001;
  std::map<std::string, double> initial_q = initialGraspPoseStep2();  // rad
  Vec3 object_position{0.38, -0.05, 1.08};  // m, lid centre in the world
  double object_yaw_deg = 35.0;
  Vec3 goal_translation{0.133628108411115, -0.0664458944781502, 0.0383148987995896};  // oMm*, 2013
  Eigen::Vector4d goal_quaternion_xyzw{-0.655569879633558, 0.0111028802485602, 0.0444558360360455,
                                       0.7537430182826};
  CameraConfig camera{};
  LightingConfig lighting{};
  AppearanceConfig appearance{};
  std::vector<Distractor> distractors;
  PerceptionConfig perception{};
  EncoderConfig encoders{};
  MotorLoopParams motors{};
  ControlConfig control{};
  HandConfig hand{};
  GazeConfig gaze{};
  RobustParams robust{};  // beyond the paper (control/acquisition.hpp): on by default
  std::vector<Event> events;
  StopConfig stop{};
  std::uint64_t seed = 1;
  // Line of every key the file set, by key path ("camera.width"), for checks
  // made after parsing (against the model); empty for defaults.
  std::map<std::string, int> key_lines;
  // Keys set by a `--set KEY=VALUE` override, with that argument.
  std::map<std::string, std::string> key_overrides;

  std::filesystem::path modelPath() const;
  int lineOf(const std::string& key) const;
  // The error for a key found wrong after parsing: names the override that set
  // it, or the file and the key's line.
  InputError errorAt(const std::string& key, const std::string& what) const;
  Pose goal() const;         // oMm*
  Pose objectPose() const;   // wMo
  VecX initialQ() const;     // full joint vector
  VecX encoderBias() const;  // full joint vector
  // The stated bias bound of every joint that has one (> 0), by name.
  std::map<std::string, double> encoderBiasBound() const;
  // robust with the stated bias bound: what the controller is given (and
  // what its limit guard's margins are made of: RobustParams::guardMargin).
  RobustParams robustParams() const;
  // Whether joint j (REEM's index) is one of the gaze task's (the neck's margins).
  bool isGazeJoint(int j) const;
};

// Read and validate a scenario.  Throws InputError naming the file, key path and line.
Scenario loadScenario(const std::filesystem::path& file);
// The same with overrides "key.path=value" (the value in YAML: 0.3, classical,
// [0.3, -0.1, 1.08], {arm_right_1: 0.05}), applied in order, as `reemvs run
// --set` does for comparisons and sweeps.  The file is validated first (its
// errors name its lines); an invalid override is reported as "--set K=V".
Scenario loadScenario(const std::filesystem::path& file, const std::vector<std::string>& overrides);
// Parse from text (tests); `file` is used in messages and for relative paths.
Scenario parseScenario(const std::string& yaml, const std::filesystem::path& file);

// The scenario with every default filled in, as YAML.
std::string toYaml(const Scenario& s);

// Every key path the reader looks up ("camera.width"), for the test that keeps
// the reader, toYaml and scenarios/reference.yaml in step.
std::set<std::string> scenarioKeys();

}  // namespace reemvs
