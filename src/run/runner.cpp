#include "reemvs/run/runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "reemvs/core/data_dir.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/run/scene.hpp"
#include "reemvs/run/stop_rule.hpp"
#include "reemvs/sim/robot.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/perception/marker_tracker.hpp"
#include "reemvs/run/recorder.hpp"
#include "reemvs/control/servo_controller.hpp"
#include "reemvs/sim/encoder.hpp"
#include "reemvs/sim/motor_loop.hpp"
#include "reemvs/sim/world.hpp"
#include "head_camera.hpp"
#include "stopwatch.hpp"
#include "video_out.hpp"

namespace reemvs {


void checkScenarioAgainstModel(const Scenario& s, const mjModel& m, bool video, bool check_textures) {
  // What the world and the robot need of the model: every joint with its
  // actuator, range and velocity limit; the can's mocap body.
  try {
    const Robot robot(m);
    const int object = mj_name2id(&m, mjOBJ_BODY, "object");
    if (object < 0 || m.body_mocapid[object] < 0) throw ModelError("model has no mocap body named 'object' (the can)");
    const VecX q = s.initialQ();
    for (int j = 0; j < robot.size(); ++j)
      if (q[j] < robot.joint(j).lower || q[j] > robot.joint(j).upper)
        throw s.errorAt("initial_q." + robot.joint(j).name,
                        std::to_string(q[j]) + " rad is outside the joint's range [" + std::to_string(robot.joint(j).lower) +
                            ", " + std::to_string(robot.joint(j).upper) + "]");
  } catch (const ModelError& e) {
    throw s.errorAt("model", std::string(e.what()) + " (" + s.modelPath().string() + ")");
  }
  checkSceneAgainstModel(s, m);
  if (video && mj_name2id(&m, mjOBJ_CAMERA, "external_camera") < 0)
    throw s.errorAt("model", "--video needs a camera named 'external_camera' in " + s.modelPath().string());
  if (mj_name2id(&m, mjOBJ_CAMERA, s.camera.name.c_str()) < 0)
    throw s.errorAt("camera.name", "no camera '" + s.camera.name + "' in " + s.modelPath().string());
  if (s.camera.width > m.vis.global.offwidth)
    throw s.errorAt("camera.width",
                     std::to_string(s.camera.width) + " px is wider than the model's off-screen buffer (visual/global offwidth " +
                         std::to_string(m.vis.global.offwidth) + ")");
  if (s.camera.height > m.vis.global.offheight)
    throw s.errorAt("camera.height",
                     std::to_string(s.camera.height) + " px is taller than the model's off-screen buffer (visual/global offheight " +
                         std::to_string(m.vis.global.offheight) + ")");
  std::vector<MarkerSpec> specs;
  try {
    for (const HandMarker& hm : handMarkers(m, s.perception.hand_markers).members) specs.push_back(hm.spec);
    specs.push_back(objectMarkerSpec(m));
    for (const MarkerSpec& spec : specs) requireId(m, mjOBJ_SITE, spec.site);
  } catch (const std::exception& e) {
    throw s.errorAt("model", e.what());
  }
  // A plate showing another marker's texture would be reported lost for the
  // whole run: the primary plate's and the object's, whose ids are the 2013
  // system's (the set's other members took their ids from their textures).
  if (!check_textures) return;
  for (const MarkerSpec& spec : {specs.front(), specs.back()})
    if (const int shown = textureMarkerId(m, spec.plate_geom); shown != spec.id)
      throw s.errorAt("model", "plate '" + spec.plate_geom + "' shows " +
                                   (shown < 0 ? std::string("no marker") : "marker " + std::to_string(shown)) +
                                   ", not marker " + std::to_string(spec.id) + " (" + s.modelPath().string() + ")");
}

ModelPtr loadScenarioModel(const Scenario& s) {
  try {
    return loadModel(s.modelPath());
  } catch (const ModelError& e) {
    throw s.errorAt("model", std::string(e.what()) + " (resolved from '" + s.model.string() + "'" +
                                 (s.model.is_absolute() ? std::string() : " next to " + s.file.parent_path().string()) +
                                 "; set model: to an MJCF file, e.g. " +
                                 (dataDir() / "models" / "scene_pregrasp.xml").string() + ")");
  }
}

ModelPtr trueWorldModel(const mjModel& compiled, const Scenario& s) {
  std::shared_ptr<mjModel> m(mj_copyModel(nullptr, &compiled), MjModelDeleter{});
  m->opt.timestep = s.timestep_s;
  if (s.perception.hand_markers == HandMarkers::Set) showHandMarkerSet(*m);
  if (s.camera.mount_offset_m.norm() > 0 || s.camera.mount_offset_deg.norm() > 0) {
    // The true camera moved on its body, in its optical frame; MuJoCo's camera
    // frame is the optical one turned half a turn about x (y up, z backward).
    const int cam = requireId(*m, mjOBJ_CAMERA, s.camera.name);
    const Vec3 t(s.camera.mount_offset_m.x(), -s.camera.mount_offset_m.y(), -s.camera.mount_offset_m.z());
    const Vec3 r = Vec3(s.camera.mount_offset_deg.x(), -s.camera.mount_offset_deg.y(), -s.camera.mount_offset_deg.z()) * M_PI / 180.0;
    mjtNum* pos = m->cam_pos + 3 * cam;
    mjtNum* quat = m->cam_quat + 4 * cam;
    const Eigen::Quaterniond q(quat[0], quat[1], quat[2], quat[3]);
    const Vec3 moved = Vec3(pos[0], pos[1], pos[2]) + q.normalized() * t;
    const Eigen::Quaterniond turned = q.normalized() * Eigen::Quaterniond(rotationFromThetaU(r));
    for (int i = 0; i < 3; ++i) pos[i] = moved[i];
    quat[0] = turned.w(), quat[1] = turned.x(), quat[2] = turned.y(), quat[3] = turned.z();
  }
  const LightingConfig& l = s.lighting;
  for (int c = 0; c < 3; ++c) {
    const float direct = static_cast<float>(l.scale * l.colour[c]), ambient = static_cast<float>(l.ambient_scale);
    for (int i = 0; i < m->nlight; ++i) {
      m->light_diffuse[3 * i + c] *= direct;
      m->light_specular[3 * i + c] *= direct;
      m->light_ambient[3 * i + c] *= ambient;
    }
    m->vis.headlight.diffuse[c] *= direct;
    m->vis.headlight.specular[c] *= direct;
    m->vis.headlight.ambient[c] *= ambient;
  }
  dressScene(*m, s);
  return m;
}

ControlParams controlParams(const Scenario& s, const CameraIntrinsics& believed, const mjModel& m) {
  ControlParams p;
  p.hand_marker_frame = handMarkerSpec(m).site;
  p.hand_faces.clear();
  p.hand_face_sides_m.clear();
  const HandMarkerSet set = handMarkers(m, s.perception.hand_markers);
  for (size_t k = 0; k < set.members.size(); ++k) {
    p.hand_faces.push_back(set.members[k].mMx);
    p.hand_face_sides_m.push_back(set.members[k].spec.side);
    p.hand_face_gates_rad.push_back(memberGateDeg(set, k, s.perception.set_plate_gate_deg) * M_PI / 180.0);
  }
  p.object_marker_side_m = objectMarkerSpec(m).side;
  p.hand = s.hand;
  p.gaze = s.gaze;
  p.oMmstar = s.goal();
  p.camera = s.camera.name;
  p.K = believed;
  p.robust = s.robustParams();
  return p;
}

namespace {

// The external view in the video (the pane beside the head camera's).
constexpr int kExternalWidth = 640, kExternalHeight = 480;

EncoderParams encoderParams(const Scenario& s) {
  EncoderParams ep;
  ep.bias = s.encoderBias();
  ep.noise_std = s.encoders.noise_std;
  ep.resolution = s.encoders.resolution;
  return ep;
}

// When the camera captures and its observations arrive, in physics steps.
CameraSchedule cameraSchedule(const Scenario& s) {
  CameraSchedule c;
  c.timestep_s = s.timestep_s;
  c.frame_every = std::max(1L, std::lround(1.0 / s.camera.rate_hz / s.timestep_s));
  c.latency_steps = std::lround(s.camera.latency_s / s.timestep_s);
  // Motion blur is rendered for images a detector looks at (ideal perception has none).
  if (s.perception.mode == PerceptionMode::Aruco && s.camera.exposure_s > 0 && s.camera.blur_subframes >= 2) {
    c.exposure_steps = std::max(1L, std::lround(s.camera.exposure_s / s.timestep_s));
    // At most one render per physics step of the exposure (its first and last
    // step included), so that the renders never outlast it into the next frame.
    c.subframes = static_cast<int>(std::min<long>(s.camera.blur_subframes, c.exposure_steps + 1));
  }
  return c;
}

// The scenario's hide_marker events: a marker reported unseen in the images
// stamped within [start_s, end_s).
class EventMask {
 public:
  explicit EventMask(const std::vector<Event>& events) : events_(events) {}
  void apply(Observations& ob, double stamp) const {
    for (const Event& e : events_) {
      if (e.type != EventType::HideMarker || stamp < e.start_s || stamp >= e.end_s) continue;
      MarkerObservation& o = e.marker == EventMarker::Hand ? ob.hand : ob.object;
      o.detected = false;
      o.status = MarkerStatus::Lost;
    }
  }

 private:
  std::vector<Event> events_;
};

// Everything a run is made of, built once from the compiled model and the
// scenario: the true world (its own copy of the model, at the scenario's
// timestep) with its motors, encoders and head camera; the marker tracker;
// the controllers on the nominal model; the recorder; the video.
struct Rig {
  Rig(const ModelPtr& model, const Scenario& s, const RunOptions& opt)
      : world(trueWorldModel(*model, s)),
        hand_site(requireId(world.model(), mjOBJ_SITE, handMarkerSpec(world.model()).site)),
        motors(world.robot(), s.motors),
        encoders(world.robot().size(), encoderParams(s), Rng(s.seed, kStreamEncoders)),
        camera(world.model(), s.camera, s.perception, cameraSchedule(s), s.seed, opt.detector, opt.pipelined_camera,
               opt.video, opt.region_render),
        events(s.events),
        tracker(s.perception.hold_time_s),
        recorder(hand_site, requireId(world.model(), mjOBJ_SITE, objectMarkerSpec(world.model()).site), s.goal(),
                 s.camera.width, s.camera.height, model) {
    world.setMocapSchedule(distractorSchedule(world.model(), s));
    world.reset(s.initialQ());
    world.setObjectPose(s.objectPose());
    motors.startHolding(world.model(), world.data());
    if (opt.video) {
      const int ext_cam = mj_name2id(&world.model(), mjOBJ_CAMERA, "external_camera");
      if (ext_cam < 0) throw ModelError("--video needs a camera named 'external_camera' in the model");
      video = std::make_unique<VideoOut>(opt.video_path, s.camera.rate_hz, world.model(), ext_cam,
                                         cv::Size(s.camera.width, s.camera.height),
                                         cv::Size(kExternalWidth, kExternalHeight));
    }
  }
  // The video's frame of a capture made in the loop: what the controllers
  // saw, with the last recorded errors, beside the external view.
  void filmFrame(const HeadCamera::Capture& cap, double t, const std::vector<TraceRow>& trace, StageTimes& st) {
    const auto tv = Clock::now();
    const bool jla_on = !trace.empty() && trace.back().jla.maxCoeff() > 0;
    Observations seen = cap.observations;
    events.apply(seen, cap.stamp);
    video->addFrame(*cap.image, seen, camera.intrinsics(), videoCaption(t, trace), world.data(),
                    world.siteWorldPose(hand_site).translation(), jla_on);
    st.video += since(tv);
  }

  World world;
  int hand_site;  // the true hand-marker site, for the video's trail
  MotorLoops motors;
  Encoders encoders;
  HeadCamera camera;
  EventMask events;
  MarkerTracker tracker;
  Recorder recorder;
  std::unique_ptr<VideoOut> video;
};

// Converged: the controller's own error (or its moving mean, stop.filter)
// below the thresholds, held.
class ConvergenceCheck {
 public:
  explicit ConvergenceCheck(const StopConfig& stop) : stop_(stop) {}
  // True once the error has been small for the hold time; since() is then
  // when it became small.  While the controller seeks a view
  // (ControlOutput::seeking_view), a cycle on a remembered pose holds nothing.
  bool update(const TraceRow& row, bool seeking_view) {
    Vec6 e;
    const bool judged = judgedError(row, e);
    const bool small = judged && e.head<3>().norm() < stop_.converged_translation_m &&
                       e.tail<3>().norm() < stop_.converged_rotation_rad;
    const bool on_memory =
        row.hand_status == MarkerStatus::Remembered || row.object_status == MarkerStatus::Remembered;
    if (!small || (seeking_view && on_memory)) {
      since_ = -1;
      hand_remembered_ = object_remembered_ = false;
      return false;
    }
    if (since_ < 0) since_ = row.t;
    hand_remembered_ |= row.hand_status == MarkerStatus::Remembered;
    object_remembered_ |= row.object_status == MarkerStatus::Remembered;
    return row.t - since_ >= stop_.converged_hold_s;
  }
  double since() const { return since_; }
  // The markers whose remembered pose some cycle of the hold used: "" (none),
  // "hand", "object" or "hand_and_object".
  std::string onMemory() const {
    return hand_remembered_ && object_remembered_ ? "hand_and_object"
           : hand_remembered_                     ? "hand"
           : object_remembered_                   ? "object"
                                                  : "";
  }

 private:
  // The error the rule judges this cycle; false when there is none (the hand
  // task did not run, or, moving_mean, no window resolves the error).
  bool judgedError(const TraceRow& row, Vec6& e) {
    if (stop_.filter == StopFilter::None) {
      e = row.e;
      return row.hand_active;
    }
    window_.add(row.t, row.e, row.hand_active);
    const std::optional<Vec6> mean = window_.resolvedMean();
    if (mean) e = *mean;
    return mean.has_value();
  }

  const StopConfig& stop_;
  double since_ = -1;
  bool hand_remembered_ = false, object_remembered_ = false;
  MeanErrorWindow window_{stop_};  // moving_mean only
};

// Given up: the controller has been looking for a marker (ControlOutput::acquiring)
// for longer than the scenario's acquisition time-out.
class AcquisitionTimeout {
 public:
  explicit AcquisitionTimeout(double timeout_s) : timeout_(timeout_s) {}
  bool update(double t, bool acquiring) {
    since_ = acquiring ? (since_ < 0 ? t : since_) : -1;
    return since_ >= 0 && t - since_ > timeout_;
  }

 private:
  double timeout_;
  double since_ = -1;  // s: since when it has been looking (-1: it is not)
};

// Per joint: the velocity bound of the controller that owns it (0: none).
VecX velocityBounds(const Scenario& s, int n) {
  VecX b = VecX::Zero(n);
  if (s.hand.enabled)
    for (int j : s.hand.params.joints.indices()) b[j] = s.hand.params.max_velocity;
  if (s.gaze.enabled)
    for (int j : s.gaze.params.joints.indices()) b[j] = s.gaze.params.max_velocity;
  return b;
}

bool finiteRow(const TraceRow& r) {
  return std::isfinite(r.t) && r.e.allFinite() && r.gaze_e.allFinite() && r.q_true.allFinite() && r.q_meas.allFinite() &&
         r.qdot_cmd.allFinite() && std::isfinite(r.true_err_t) && std::isfinite(r.true_err_r) &&
         std::isfinite(r.belief_offset_t) && std::isfinite(r.hand_margin_px) && std::isfinite(r.object_margin_px);
}

// Whether a run ends after a recorded cycle, and how: a non-finite value in
// the record (fault: nothing after it can be trusted), the markers not
// acquired for the acquisition time-out (lost), or converged.
class StopRules {
 public:
  explicit StopRules(const Scenario& s) : converged_(s.stop),
        configured_s_(s.robust.acquisition_timeout_s),
        timeout_s_(acquisitionTimeoutOf(s)),
        given_up_(timeout_s_) {}
  bool update(const TraceRow& row, bool acquiring, bool seeking_view, RunResult& res) {
    if (!finiteRow(row)) {
      res.status = RunStatus::Fault;
      res.message = "non-finite value in the recorded errors or joint state; robot stopped";
      return true;
    }
    if (given_up_.update(row.t, acquiring)) {
      res.status = RunStatus::Lost;
      char buf[200];
      std::snprintf(buf, sizeof buf, "the markers were not acquired within the acquisition time-out, %.1f s (%s)",
                    timeout_s_, timeout_s_ > configured_s_ ? "a whole head scan from the start, then the hand"
                                                        : "robust.acquisition_timeout_s");
      res.message = buf;
      return true;
    }
    if (seeking_view) res.seeking_view_s += row.t - last_t_;
    last_t_ = row.t;
    if (converged_.update(row, seeking_view)) {
      res.converged_on_memory = converged_.onMemory();
      res.status = res.converged_on_memory.empty() ? RunStatus::Converged : RunStatus::ConvergedRemembered;
      res.time_to_converge_s = converged_.since();
      res.sim_time_s = row.t;
      return true;
    }
    return false;
  }

 private:
  // The time-out a run is given: the configured one, or a whole head scan
  // from the neck's start (acquisition.hpp), when the scan applies.
  static double acquisitionTimeoutOf(const Scenario& s) {
    const auto& neck = s.gaze.params.joints.indices();
    if (!s.robust.acquisition || !s.gaze.enabled || neck.size() != 2) return s.robust.acquisition_timeout_s;
    const VecX q = s.initialQ();
    return acquisitionTimeout(s.robust, Vec2(q[neck[0]], q[neck[1]]), s.gaze.params.max_velocity);
  }
  ConvergenceCheck converged_;
  double configured_s_, timeout_s_;
  AcquisitionTimeout given_up_;
  double last_t_ = 0;  // s: the cycle before's time
};

// A run that timed out with a marker lost in its last cycle ended lost.
bool endedLost(const std::vector<TraceRow>& trace) {
  return !trace.empty() &&
         (trace.back().hand_status == MarkerStatus::Lost || trace.back().object_status == MarkerStatus::Lost);
}

}  // namespace

RunResult runScenario(const Scenario& s, const RunOptions& opt) {
  const ModelPtr model = loadScenarioModel(s);
  checkScenarioAgainstModel(s, *model);
  return runScenario(model, s, opt);
}

// The loop's state between two control cycles.
struct Session::Impl {
  Impl(const ModelPtr& model, const Scenario& scenario, const RunOptions& options)
      : wall0(Clock::now()),
        s(scenario),
        opt(options),
        rig(model, s, opt),
        n(rig.world.robot().size()),
        dt(s.timestep_s),
        steps(std::lround(s.stop.duration_s / dt)),
        // Controllers on each new image, or at their own rate on the last one (zero-order hold).
        control_every(s.control.rate_hz > 0 ? std::max(1L, std::lround(1.0 / s.control.rate_hz / dt)) : 0),
        q_true(rig.world.trueJointPositions()),
        q_meas(rig.encoders.read(q_true, 0.0)),
        qdot_cmd(VecX::Zero(n)),
        stop(s),
        params(controlParams(s, rig.camera.believedIntrinsics(), *model)) {
    if (s.stop.check_feasibility) {
      const auto t0 = Clock::now();
      res.feasibility = checkFeasibility(s, *model);
      res.feasibility_time_s = since(t0);
    }
    res.lower = rig.world.robot().lower();
    res.upper = rig.world.robot().upper();
    res.velocity_bounds = velocityBounds(s, n);
    res.camera_pipelined = rig.camera.pipelined();
    const mjModel& wm = rig.world.model();
    for (int b = 0; b < wm.nbody; ++b) {
      const char* name = mj_id2name(&wm, mjOBJ_BODY, b);
      res.body_names.emplace_back(name ? std::string(name) : std::string("body ").append(std::to_string(b)));
    }
  }

  // Why each marker was missed in the first image of its latest run of
  // images without it (what began a loss): hidden by an event when
  // perception had found it, else the camera's sight.
  void noteMisses(const HeadCamera::Arrival& a, bool hand_found, bool object_found) {
    const auto note = [](const MarkerObservation& ob, bool found, const MarkerSight& sight,
                         std::optional<MarkerSight>& miss, bool& missing) {
      if (ob.detected) {
        missing = false;
        return;
      }
      if (missing) return;  // the run of misses goes on: its first image's cause stands
      miss = found ? MarkerSight{SightCause::HiddenByEvent, -1} : sight;
      missing = true;
    };
    note(latest.hand, hand_found, a.sights.hand, hand_miss, hand_missing);
    note(latest.object, object_found, a.sights.object, object_miss, object_missing);
  }

  // Motor loops and physics for step k (time t); false (and ended) when the run ends there.
  bool stepPhysics(double t) {
    World& world = rig.world;
    const auto tm = Clock::now();
    rig.motors.update(qdot_cmd, q_meas.q(), dt, world.model(), world.data());
    res.stages.motors += since(tm);
    const auto tp = Clock::now();
    const auto fault = world.step();
    res.stages.physics += since(tp);
    if (fault) {
      res.status = RunStatus::Fault;
      res.message = *fault;
      ended = true;
      return false;
    }
    res.sim_time_s = t;
    if (opt.interrupt && opt.interrupt->load() != 0) {
      res.status = RunStatus::Interrupted;
      res.message = "interrupted by signal " + std::to_string(opt.interrupt->load());
      ended = true;
      return false;
    }
    ++k;
    return true;
  }

  Clock::time_point wall0, loop0, tc;
  Scenario s;
  RunOptions opt;
  Rig rig;
  int n;
  double dt;
  long steps, control_every;
  long k = 0;
  Observations latest;  // of the newest image that has arrived
  bool have_new = false;
  std::optional<MarkerSight> hand_miss, object_miss;    // noteMisses
  bool hand_missing = false, object_missing = false;  // the newest image missed the marker
  VecX q_true;
  MeasuredJoints q_meas;
  VecX qdot_cmd;
  StopRules stop;
  ControlParams params;
  RunResult res;
  ControlInput in;  // the cycle next() gave, until apply()
  bool started = false, pending = false, ended = false, finished = false;
  double last_progress = -1;
};

Session::Session(const ModelPtr& model, const Scenario& s, const RunOptions& opt)
    : impl_(std::make_unique<Impl>(model, s, opt)) {}
Session::~Session() = default;

const ControlParams& Session::params() const { return impl_->params; }

void Session::setExtraColumns(std::vector<std::string> names) {
  if (impl_->started) throw std::logic_error("Session::setExtraColumns after the first cycle");
  impl_->rig.recorder.setExtraColumns(std::move(names));
}

bool Session::next(ControlInput& in) {
  Impl& m = *impl_;
  if (m.pending) throw std::logic_error("Session::next before apply() of the last cycle");
  if (m.ended) return false;
  if (!m.started) {
    m.started = true;
    m.res.extra_columns = m.rig.recorder.extraColumns();
    if (m.opt.on_columns) m.opt.on_columns(m.res.extra_columns);
    m.loop0 = Clock::now();
    m.res.setup_time_s = since(m.wall0) - m.res.feasibility_time_s;
  }
  Rig& rig = m.rig;
  World& world = rig.world;
  while (m.k <= m.steps) {
    const long k = m.k;
    const double t = static_cast<double>(k) * m.dt;
    // --- camera and perception: frame k's image now, its observations after the latency
    try {
      if (rig.camera.wantsImage(k)) {
        world.syncPositions();  // the image is of the current joint positions
        const HeadCamera::Capture* cap = rig.camera.capture(k, t, world, m.res.stages);
        if (rig.video && cap) rig.filmFrame(*cap, t, m.res.trace, m.res.stages);
      }
      if (auto a = rig.camera.arrived(k, m.res.stages)) {
        m.latest = a->observations;
        const bool hand_found = m.latest.hand.detected, object_found = m.latest.object.detected;
        rig.events.apply(m.latest, a->stamp);
        m.have_new = true;
        m.noteMisses(*a, hand_found, object_found);
      }
    } catch (const OutputError&) {
      throw;  // the video could not be written: the run directory's business (exit 3), not the robot's
    } catch (const std::filesystem::filesystem_error&) {
      throw;
    } catch (const std::exception& e) {
      // A detector that throws (a user's) stops the robot like a fault: no command is sent after it.
      m.res.status = RunStatus::Fault;
      m.res.message = std::string("perception failed: ") + e.what();
      m.qdot_cmd.setZero();
      m.ended = true;
      return false;
    }
    // --- encoders (every step: the motor loops read them)
    world.robot().jointPositions(world.data(), m.q_true);
    rig.encoders.read(m.q_true, t, m.q_meas);
    // --- control cycle: only what the robot has goes in
    if (m.control_every > 0 ? (k % m.control_every == 0) : m.have_new) {
      m.tc = Clock::now();
      m.in = ControlInput{t, m.q_meas, rig.tracker.update(m.have_new ? &m.latest : nullptr, t), m.have_new};
      m.have_new = false;
      m.pending = true;
      in = m.in;
      return true;
    }
    if (!m.stepPhysics(t)) return false;
  }
  m.ended = true;
  return false;
}

void Session::apply(const ControlOutput& out) {
  Impl& m = *impl_;
  if (!m.pending) throw std::logic_error("Session::apply without a cycle from next()");
  m.pending = false;
  RunResult& res = m.res;
  const double t = m.in.t;
  const bool bad = out.fault || out.qdot.size() != m.n || !out.qdot.allFinite();
  if (bad) {
    // A fault, or a command no joint may be sent (a controller of the user's): stop the robot.
    res.status = RunStatus::Fault;
    res.message = out.fault ? *out.fault : "the controller's command is not finite or not one per joint; robot stopped";
    m.qdot_cmd.setZero();
    m.ended = true;
    return;
  }
  m.qdot_cmd = out.qdot;
  res.stages.control += since(m.tc);
  const auto tr = Clock::now();
  if (!m.opt.keep_trace) res.trace.clear();  // the latest row only (its storage reused)
  res.trace.push_back(m.rig.recorder.row(m.in, out, m.q_true, m.rig.world));
  TraceRow& row = res.trace.back();
  row.hand_miss = m.hand_miss;
  row.object_miss = m.object_miss;
  if (m.opt.on_row) m.opt.on_row(res.trace.back());
  res.stages.recording += since(tr);
  if (m.stop.update(res.trace.back(), out.acquiring, out.seeking_view, res)) {
    m.ended = true;
    return;
  }
  if (m.opt.progress && (m.last_progress < 0 || t - m.last_progress >= 0.5)) {
    m.last_progress = t;
    m.opt.progress(t, m.s.stop.duration_s, out.e.norm(), t / std::max(since(m.wall0), 1e-9));
  }
  m.stepPhysics(t);
}

bool Session::ended() const { return impl_->ended; }

const cv::Mat* Session::lastImage() const { return impl_->rig.camera.lastImage(); }

RunResult Session::finish() {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("Session::finish called twice");
  m.finished = true;
  m.ended = true;
  if (!m.started) m.loop0 = Clock::now();
  RunResult& res = m.res;
  if (res.status == RunStatus::Timeout && endedLost(res.trace)) {
    res.status = RunStatus::Lost;
    res.message = "a marker was lost at the end of the run";
  }
  res.frames = m.rig.camera.frames();
  res.camera_region_frames = m.rig.camera.regionFrames();
  res.camera_region_misses = m.rig.camera.regionMisses();
  res.camera_followed_frames = m.rig.camera.followedFrames();
  m.rig.camera.finish(res.stages);
  if (m.rig.video) {
    m.rig.video->finish();
    res.stages.video_external = m.rig.video->externalSeconds();
    res.stages.video_encode = m.rig.video->encodeSeconds();
  }
  res.loop_time_s = since(m.loop0);
  res.wall_time_s = since(m.wall0);
  return std::move(res);
}

RunResult runScenario(const ModelPtr& model, const Scenario& s, const RunOptions& opt) {
  Session session(model, s, opt);
  std::unique_ptr<Controller> control =
      opt.controller ? opt.controller(model, session.params()) : std::make_unique<ServoController>(model, session.params());
  if (!control) throw std::invalid_argument("RunOptions::controller made no controller");
  session.setExtraColumns(control->columns());
  ControlInput in;
  while (session.next(in)) {
    ControlOutput out;
    try {
      out = control->step(in);
    } catch (const std::exception& e) {
      out = ControlOutput{};  // a controller that throws (a user's) stops the robot like a fault
      out.fault = std::string("the controller threw: ") + e.what();
    }
    session.apply(out);
  }
  return session.finish();
}

}  // namespace reemvs
