#include "reemvs/run/runner.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "reemvs/core/errors.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/perception/ideal_perception.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/sim/kinematic_model.hpp"
#include "reemvs/sim/world.hpp"
#include "camera_worker.hpp"
#include "stopwatch.hpp"
#include "video_out.hpp"

namespace reemvs {

const char* toString(RunStatus s) {
  switch (s) {
    case RunStatus::Converged: return "converged";
    case RunStatus::Timeout: return "timeout";
    case RunStatus::Lost: return "lost";
    case RunStatus::Fault: return "fault";
  }
  return "?";
}

namespace {

// The external view in the video (the pane beside the head camera's).
constexpr int kExternalWidth = 640, kExternalHeight = 480;

// Holds the last fresh estimate of one marker for hold_time, then reports it lost.
struct MarkerTrack {
  MarkerObservation last;
  bool ever = false;
  MarkerObservation update(const MarkerObservation& ob, double now, double hold) {
    if (ob.detected) {
      last = ob;
      ever = true;
      return ob;
    }
    MarkerObservation out = ever ? last : ob;
    out.detected = false;
    out.status = (ever && now - last.stamp <= hold) ? MarkerStatus::Held : MarkerStatus::Lost;
    return out;
  }
};

bool hidden(const Scenario& s, const std::string& marker, double t) {
  for (const auto& e : s.events)
    if (e.type == "hide_marker" && e.marker == marker && t >= e.start_s && t < e.end_s) return true;
  return false;
}

void drawAxes(cv::Mat& img, const CameraIntrinsics& K, const Pose& cMx, double len) {
  const Vec3 o = cMx.translation();
  if (o.z() <= 0.01) return;
  const Vec2 po = K.project(o);
  const cv::Scalar colors[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};
  for (int a = 0; a < 3; ++a) {
    const Vec3 p = o + len * cMx.linear().col(a);
    if (p.z() <= 0.01) continue;
    const Vec2 pp = K.project(p);
    cv::line(img, {int(po.x()), int(po.y())}, {int(pp.x()), int(pp.y())}, colors[a], 2, cv::LINE_AA);
  }
}

}  // namespace

void checkScenarioAgainstModel(const Scenario& s, const mjModel& m) {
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
  try {
    for (const MarkerSpec& spec : {handMarkerSpec(m), objectMarkerSpec(m)}) requireId(m, mjOBJ_SITE, spec.site);
  } catch (const std::exception& e) {
    throw s.errorAt("model", e.what());
  }
}

RunResult runScenario(const Scenario& s, const RunOptions& opt) {
  const auto wall0 = Clock::now();
  RunResult res;
  // The true world runs on its own copy of the model, at the scenario's timestep;
  // the controllers' nominal model is the file as compiled.
  ModelPtr model = loadModel(s.modelPath());
  checkScenarioAgainstModel(s, *model);
  std::shared_ptr<mjModel> physics_model(mj_copyModel(nullptr, model.get()), MjModelDeleter{});
  physics_model->opt.timestep = s.timestep_s;
  World sim(physics_model);
  const Robot& robot = sim.robot();
  const int n = robot.size();
  sim.reset(s.initialQ());
  sim.setObjectPose(s.objectPose());
  const mjModel& m = sim.model();

  MotorLoops motors(robot, s.motors);
  motors.startHolding(m, sim.data());
  EncoderParams ep;
  ep.bias = s.encoderBias();
  ep.noise_std = s.encoders.noise_std;
  ep.resolution = s.encoders.resolution;
  Encoders encoders(n, ep, Rng(s.seed, kStreamEncoders));
  KinematicModel belief(model);

  const int cam = requireId(m, mjOBJ_CAMERA, s.camera.name);
  const CameraIntrinsics K = intrinsicsFromModel(m, cam, s.camera.width, s.camera.height);
  const MarkerSpec hand_spec = handMarkerSpec(m), object_spec = objectMarkerSpec(m);
  const int hand_site = requireId(m, mjOBJ_SITE, hand_spec.site), object_site = requireId(m, mjOBJ_SITE, object_spec.site);
  const double dt = s.timestep_s;
  const double frame_period = 1.0 / s.camera.rate_hz;
  const long frame_every = std::max(1L, std::lround(frame_period / dt));
  const long latency_steps = std::lround(s.camera.latency_s / dt);
  // The image of a frame is due latency_steps after its capture: with one
  // step or more, it can be rendered meanwhile on a thread of its own.
  const bool pipelined =
      opt.pipelined_camera && s.perception.mode == PerceptionMode::Aruco && !opt.video && latency_steps >= 1;
  std::unique_ptr<CameraWorker> camera;
  std::unique_ptr<OffscreenRenderer> renderer;
  res.camera_pipelined = pipelined;
  if (pipelined) {
    const int in_flight = static_cast<int>((latency_steps + frame_every - 1) / frame_every) + 1;
    camera = std::make_unique<CameraWorker>(m, cam, cv::Size(s.camera.width, s.camera.height), s.camera.render,
                                            in_flight + 1);
  } else if (s.perception.mode == PerceptionMode::Aruco || opt.video) {
    renderer = std::make_unique<OffscreenRenderer>(m);
  }
  ArucoPerception aruco(K, hand_spec, object_spec);
  IdealPerception ideal(K, hand_spec, object_spec, s.perception.ideal, s.seed);

  std::unique_ptr<VideoOut> video;
  if (opt.video) {
    const int ext_cam = mj_name2id(&m, mjOBJ_CAMERA, "external_camera");
    if (ext_cam < 0) throw ModelError("--video needs a camera named 'external_camera' in the model");
    video = std::make_unique<VideoOut>(opt.video_path, s.camera.rate_hz, m, ext_cam,
                                       cv::Size(s.camera.width, s.camera.height), cv::Size(kExternalWidth, kExternalHeight));
  }

  const Pose oMmstar = s.goal();
  const double control_period = s.control.rate_hz > 0 ? 1.0 / s.control.rate_hz : 0.0;
  const long steps = std::lround(s.stop.duration_s / dt);
  const long control_every = control_period > 0 ? std::max(1L, std::lround(control_period / dt)) : 0;

  res.lower = robot.lower();
  res.upper = robot.upper();
  res.velocity_bounds = VecX::Zero(n);
  if (s.hand.enabled)
    for (int j : s.hand.params.joints.indices()) res.velocity_bounds[j] = s.hand.params.max_velocity;
  if (s.gaze.enabled)
    for (int j : s.gaze.params.joints.indices()) res.velocity_bounds[j] = s.gaze.params.max_velocity;

  // Frames waiting for their latency: due step, capture time, observations
  // (made at capture, or when due from a pipelined camera's image).
  struct PendingFrame {
    long due;
    double stamp;
    Observations ob;
  };
  std::deque<PendingFrame> pending;
  const auto maskHidden = [&s](Observations& ob, double stamp) {
    if (hidden(s, "hand", stamp)) ob.hand.detected = false, ob.hand.status = MarkerStatus::Lost;
    if (hidden(s, "object", stamp)) ob.object.detected = false, ob.object.status = MarkerStatus::Lost;
  };
  Observations latest;
  bool have_new = false;
  MarkerTrack hand_track, object_track;
  VecX qdot_cmd = VecX::Zero(n);
  VecX q_true = sim.trueJointPositions();
  MeasuredJoints q_meas = encoders.read(q_true, 0.0);
  bool kinematic_goal_set = false;
  Pose wMmstar_believed = Pose::Identity();
  double converged_since = -1;
  double last_progress = -1;
  TraceRow last_row;

  const auto loop0 = Clock::now();
  res.setup_time_s = since(wall0);
  for (long k = 0; k <= steps; ++k) {
    const double t = k * dt;
    // --- camera: image of the current true state, available after the latency
    if (k % frame_every == 0) sim.syncPositions();  // the image is of the current joint positions
    if (k % frame_every == 0 && camera) {
      camera->submit(sim.data());  // observations made when the image is due, below
      pending.push_back({k + latency_steps, t, {}});
      ++res.frames;
    } else if (k % frame_every == 0) {
      Observations ob;
      const Pose wMc = opticalCameraPose(sim.data(), cam);
      const cv::Mat* img = nullptr;
      if (renderer) {
        img = &renderer->render(m, sim.data(), cam, s.camera.width, s.camera.height, s.camera.render);
        res.stages.render += renderer->lastDrawSeconds();
        res.stages.readback += renderer->lastReadbackSeconds();
      }
      if (s.perception.mode == PerceptionMode::Aruco) {
        auto t1 = Clock::now();
        ob = aruco.detect(*img, t);
        res.stages.detection += since(t1);
      } else {
        const Pose cMm = wMc.inverse() * sim.siteWorldPose(hand_site);
        const Pose cMo = wMc.inverse() * sim.siteWorldPose(object_site);
        ob = ideal.observe(cMm, cMo, t);
      }
      maskHidden(ob, t);
      if (video) {
        // What the controllers see: the image and the observations as masked.
        auto tv = Clock::now();
        cv::Mat head = video->headPane();
        img->copyTo(head);
        for (const auto* o : {&ob.hand, &ob.object})
          if (o->detected) drawAxes(head, K, o->cMm, 0.05);
        cv::drawMarker(head, {int(K.cx), int(K.cy)}, {255, 255, 255}, cv::MARKER_CROSS, 20, 1);
        if (ob.hand.detected && ob.object.detected) {
          const Vec3 mid = 0.5 * (ob.hand.cMm.translation() + ob.object.cMm.translation());
          const Vec2 p = K.project(mid);
          cv::circle(head, {int(p.x()), int(p.y())}, 6, {0, 255, 255}, 2);
        }
        char buf[160];
        std::snprintf(buf, sizeof buf, "t %.2f s  |e_t| %.1f mm  |e_r| %.2f deg  gaze %.1f px", t,
                      1000 * last_row.e.head<3>().norm(), last_row.e.tail<3>().norm() * 180 / M_PI,
                      last_row.gaze_e_px.norm());
        cv::putText(head, buf, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1, cv::LINE_AA);
        const bool jla_on = last_row.jla.size() && last_row.jla.maxCoeff() > 0;
        video->commit(sim.data(), sim.siteWorldPose(hand_site).translation(), jla_on);
        res.stages.video += since(tv);
      }
      ++res.frames;
      pending.push_back({k + latency_steps, t, ob});
    }
    while (!pending.empty() && pending.front().due <= k) {
      PendingFrame& f = pending.front();
      if (camera) {
        const cv::Mat& img = camera->oldest();
        const auto t1 = Clock::now();
        f.ob = aruco.detect(img, f.stamp);
        res.stages.detection += since(t1);
        camera->release();
        maskHidden(f.ob, f.stamp);
      }
      latest = f.ob;
      have_new = true;
      pending.pop_front();
    }

    // --- encoders (every step: the motor loops read them)
    robot.jointPositions(sim.data(), q_true);
    encoders.read(q_true, t, q_meas);

    // --- control cycle
    const bool control_tick = control_every > 0 ? (k % control_every == 0) : have_new;
    if (control_tick) {
      const auto tc = Clock::now();
      const bool fresh_image = have_new;
      have_new = false;
      const MarkerObservation hand_ob = hand_track.update(fresh_image ? latest.hand : MarkerObservation{}, t, s.perception.hold_time_s);
      const MarkerObservation obj_ob = object_track.update(fresh_image ? latest.object : MarkerObservation{}, t, s.perception.hold_time_s);
      belief.update(q_meas);
      TraceRow row;
      row.t = t;
      row.q_true = q_true;
      row.q_meas = q_meas.q();
      row.jla = VecX::Zero(n);
      row.hand_status = hand_ob.status;
      row.object_status = obj_ob.status;
      row.both_visible = fresh_image && latest.hand.detected && latest.object.detected;
      row.hand_margin_px = hand_ob.detected ? borderMargin(hand_ob.corners, K.width, K.height) : -1;
      row.object_margin_px = obj_ob.detected ? borderMargin(obj_ob.corners, K.width, K.height) : -1;
      VecX cmd = VecX::Zero(n);
      const bool object_ok = obj_ob.status != MarkerStatus::Lost;
      const bool hand_ok = hand_ob.status != MarkerStatus::Lost;
      const bool kinematic = s.hand.error_source == HandErrorSource::Kinematic;
      if (kinematic && !kinematic_goal_set && object_ok) {
        // Open loop: the goal is fixed once, from the first look at the object.
        wMmstar_believed = belief.cameraPose() * obj_ob.cMm * oMmstar;
        kinematic_goal_set = true;
      }
      const bool servo_ok = kinematic ? kinematic_goal_set : (object_ok && hand_ok);
      VecX qdot_h;
      if (s.hand.enabled && servo_ok) {
        const Pose mstarMm = kinematic ? Pose(wMmstar_believed.inverse() * belief.handMarkerPose())
                                       : relativeToGoal(oMmstar, obj_ob.cMm, hand_ob.cMm);
        const HandCommand hc = computeHandCommand(mstarMm, belief, s.hand.params);
        if (!hc.finite) {
          res.status = RunStatus::Fault;
          res.message = "non-finite hand command; robot stopped";
          qdot_cmd.setZero();
          break;
        }
        qdot_h = hc.qdot;
        for (int i = 0; i < s.hand.params.joints.size(); ++i) {
          cmd[s.hand.params.joints[i]] = hc.qdot[i];
          row.jla[s.hand.params.joints[i]] = hc.jla_activation[i];
        }
        row.e = hc.e;
        row.blend = hc.blend;
        row.hand_scale = hc.scale;
        row.hand_active = true;
      }
      if (s.gaze.enabled && object_ok && (hand_ok || kinematic)) {
        const Vec3 cPm = hand_ok ? hand_ob.cMm.translation()
                                 : Vec3((belief.cameraPose().inverse() * belief.handMarkerPose()).translation());
        const VecX qh = qdot_h.size() ? qdot_h : VecX::Zero(s.hand.params.joints.size());
        const GazeCommand gc = computeGazeCommand(cPm, obj_ob.cMm.translation(), belief, s.hand.params.joints, qh, s.gaze.params);
        if (gc.finite) {
          for (int i = 0; i < s.gaze.params.joints.size(); ++i) cmd[s.gaze.params.joints[i]] = gc.qdot[i];
          row.gaze_e = gc.e;
          row.gaze_e_px = Vec2(gc.e.x() * K.fx, gc.e.y() * K.fy);
          row.gaze_scale = gc.scale;
          row.gaze_active = true;
        }
      }
      if (!cmd.allFinite()) {
        res.status = RunStatus::Fault;
        res.message = "non-finite command; robot stopped";
        qdot_cmd.setZero();
        break;
      }
      qdot_cmd = cmd;
      row.qdot_cmd = qdot_cmd;
      res.stages.control += since(tc);
      // Ground truth, for the record only.
      const auto tr = Clock::now();
      const Pose wMo_true = sim.siteWorldPose(object_site);
      const Pose mstarMm_true = (wMo_true * oMmstar).inverse() * sim.siteWorldPose(hand_site);
      row.true_err_t = mstarMm_true.translation().norm();
      row.true_err_r = rotationAngle(mstarMm_true.linear());
      row.belief_offset_t = (belief.handMarkerPose().translation() - sim.siteWorldPose(hand_site).translation()).norm();
      res.trace.push_back(row);
      last_row = row;
      res.stages.recording += since(tr);
      // Convergence: the controller's own error, held.
      const bool small = row.hand_active && row.e.head<3>().norm() < s.stop.converged_translation_m &&
                         row.e.tail<3>().norm() < s.stop.converged_rotation_rad;
      if (small) {
        if (converged_since < 0) converged_since = t;
        if (t - converged_since >= s.stop.converged_hold_s) {
          res.status = RunStatus::Converged;
          res.time_to_converge_s = converged_since;
          res.sim_time_s = t;
          break;
        }
      } else {
        converged_since = -1;
      }
      if (opt.progress && (last_progress < 0 || t - last_progress >= 0.5)) {
        last_progress = t;
        opt.progress(t, s.stop.duration_s, row.e.norm(), t / std::max(since(wall0), 1e-9));
      }
    }

    // --- motor loops and physics
    const auto tm = Clock::now();
    motors.update(qdot_cmd, q_meas.q(), dt, m, sim.data());
    res.stages.motors += since(tm);
    const auto tp = Clock::now();
    const auto fault = sim.step();
    res.stages.physics += since(tp);
    if (fault) {
      res.status = RunStatus::Fault;
      res.message = *fault;
      break;
    }
    res.sim_time_s = t;
  }
  if (res.status == RunStatus::Timeout && !res.trace.empty()) {
    const TraceRow& last = res.trace.back();
    if (last.hand_status == MarkerStatus::Lost || last.object_status == MarkerStatus::Lost) {
      res.status = RunStatus::Lost;
      res.message = "a marker was lost at the end of the run";
    }
  }
  if (camera) {
    res.stages.render = camera->renderSeconds();
    res.stages.readback = camera->readbackSeconds();
    res.stages.camera_wait = camera->waitSeconds();
  }
  if (video) {
    video->finish();
    res.stages.video_external = video->externalSeconds();
    res.stages.video_encode = video->encodeSeconds();
  }
  res.loop_time_s = since(loop0);
  res.wall_time_s = since(wall0);
  return res;
}

}  // namespace reemvs
