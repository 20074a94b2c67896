#include "reemvs/control/servo_controller.hpp"

#include <algorithm>
#include <limits>

#include "reemvs/core/joints.hpp"

#include "reemvs/control/gaze_task.hpp"
#include "reemvs/control/hand_task.hpp"
#include "reemvs/control/hand_view.hpp"
#include "reemvs/control/velocity_scaling.hpp"

namespace reemvs {

namespace {
// How long the controller keeps its encoder readings, to find those of an
// image's time for the object memory: above the largest camera latency a
// scenario may set (camera.latency_s <= 1 s).
constexpr double kReadingsHistoryS = 1.1;
}  // namespace

ServoController::ServoController(ModelPtr nominal, ControlParams params)
    : p_(std::move(params)),
      belief_(nominal, p_.hand_frame, p_.hand_marker_frame, p_.camera),
      past_(nominal, p_.hand_frame, p_.hand_marker_frame, p_.camera),
      scan_(p_.robust),
      plan_model_(std::move(nominal), p_.hand_frame, p_.hand_marker_frame, p_.camera) {
  for (int j = 0; j < belief_.robot().size(); ++j)
    jla_columns_.push_back(jlaColumn(belief_.robot().joint(j).name));
}

Pose ServoController::cameraPoseAt(double t) {
  if (past_t_ == t) return past_wMc_;  // both markers of one image: the belief set once
  // The readings at t, interpolated between the two cycles around it (the
  // oldest or newest kept when t lies outside them).
  const auto after = std::find_if(recent_q_.begin(), recent_q_.end(), [t](const auto& r) { return r.first >= t; });
  VecX q;
  if (after == recent_q_.begin()) {
    q = after->second;
  } else if (after == recent_q_.end()) {
    q = recent_q_.back().second;
  } else {
    const auto before = std::prev(after);
    const double w = (t - before->first) / std::max(after->first - before->first, 1e-12);
    q = (1 - w) * before->second + w * after->second;
  }
  past_.update(MeasuredJoints::fromReadings(q, t));
  past_t_ = t;
  past_wMc_ = past_.cameraPose();
  return past_wMc_;
}

MarkerStatus ServoController::objectPose(const ControlInput& in, Pose& cMo) {
  const MarkerObservation& ob = in.markers.object;
  object_ever_seen_ |= ob.detected;
  if (!p_.robust.object_memory) {
    cMo = ob.cMx.cMx();
    return ob.status;
  }
  // The can is static: its pose in the world, through the camera pose at the
  // image's readings; a detection the memory does not take is not acted on.
  if (ob.detected && object_memory_.offer(cameraPoseAt(ob.stamp) * ob.cMx.cMx(), p_.robust.memory_gate)) {
    cMo = ob.cMx.cMx();
    return MarkerStatus::Fresh;
  }
  if (!object_memory_.value()) return MarkerStatus::Lost;
  cMo = belief_.cameraPose().inverse() * *object_memory_.value();
  return MarkerStatus::Remembered;
}

MarkerStatus ServoController::handPose(const ControlInput& in, Pose& cMm) {
  const MarkerObservation& ob = in.markers.hand;
  hand_ever_seen_ |= ob.detected;
  if (!hand_ever_seen_ && p_.robust.acquisition && p_.robust.acquisition_reach) {
    // Never seen (acquisition_reach): the kinematic model's hand, good to a
    // few cm, brings the hand toward its goal, which the gaze keeps in view,
    // until a detection takes over.
    cMm = belief_.cameraPose().inverse() * belief_.handMarkerPose();
    return MarkerStatus::Remembered;
  }
  if (!p_.robust.hand_memory) {
    cMm = ob.cMx.cMx();
    return ob.status;
  }
  if (ob.detected) {
    // The calibration error, measured: the hand seen, in the frame where the model put it at the image's readings.
    const Pose wMc = cameraPoseAt(ob.stamp);
    if (hand_offset_.offer(past_.handMarkerPose().inverse() * wMc * ob.cMx.cMx(), p_.robust.memory_gate)) {
      cMm = ob.cMx.cMx();
      return MarkerStatus::Fresh;
    }
  }
  if (!hand_offset_.value()) return MarkerStatus::Lost;
  cMm = belief_.cameraPose().inverse() * belief_.handMarkerPose() * *hand_offset_.value();
  return MarkerStatus::Remembered;
}

double ServoController::guardMarginAt(int j, bool neck) const {
  return p_.robust.limit_guard.enabled ? p_.robust.guardMargin(belief_.robot().joint(j).name, neck) : 0.0;
}

VelocityBox ServoController::guardBox(const JointSet& joints, double vmax, bool neck) const {
  const int n = joints.size();
  VecX q(n), qmin(n), qmax(n), margin(n);
  for (int k = 0; k < n; ++k) {
    const JointInfo& j = belief_.robot().joint(joints[k]);
    q[k] = belief_.q()[joints[k]];
    qmin[k] = j.lower;
    qmax[k] = j.upper;
    margin[k] = guardMarginAt(joints[k], neck);
  }
  return limitVelocityBox(q, qmin, qmax, vmax, p_.robust.limit_guard, margin);
}

ControlOutput ServoController::step(const ControlInput& in) {
  const int n = belief_.robot().size();
  ControlOutput out;
  out.qdot = VecX::Zero(n);
  d_ = ServoDiagnostics{};
  d_.jla = VecX::Zero(n);
  belief_.update(in.joints);
  recent_q_.emplace_back(in.t, in.joints.q());
  while (recent_q_.size() > 2 && in.t - recent_q_[1].first > kReadingsHistoryS) recent_q_.pop_front();

  Pose cMo = Pose::Identity(), cMm = Pose::Identity();
  d_.object_source = objectPose(in, cMo);
  d_.hand_source = handPose(in, cMm);
  const bool object_ok = d_.object_source != MarkerStatus::Lost;
  const bool hand_ok = d_.hand_source != MarkerStatus::Lost;
  const bool kinematic = p_.hand.error_source == HandErrorSource::Kinematic;
  if (kinematic && !kinematic_goal_set_ && object_ok) {
    // Open loop: the goal is fixed once, from the first look at the object.
    wMmstar_believed_ = belief_.cameraPose() * cMo * p_.oMmstar;
    kinematic_goal_set_ = true;
  }
  const bool servo_ok = kinematic ? kinematic_goal_set_ : (object_ok && hand_ok);
  out.acquiring = p_.robust.acquisition && !servo_ok;
  const HandTaskParams& hp = p_.hand.params;
  VecX qdot_h = VecX::Zero(hp.joints.size());
  if (p_.hand.enabled && servo_ok) {
    const Pose mstarMm = kinematic ? Pose(wMmstar_believed_.inverse() * belief_.handMarkerPose())
                                   : relativeToGoal(p_.oMmstar, cMo, cMm);
    VecX descent;
    // The view kept while both markers are seen (a face beyond the set's gate
    // is not: the face then turns back toward the camera before it is lost);
    // on remembered poses it would drive the torso on an estimate that no
    // image corrects, and push the neck against its limits (hard.yaml draw 11).
    if (p_.robust.hand_view && !kinematic && d_.hand_source == MarkerStatus::Fresh &&
        d_.object_source == MarkerStatus::Fresh) {
      const double theta0 = p_.robust.hand_view_deg * M_PI / 180;
      const HandView v = handViewGradient(cMm, p_.hand_faces, belief_, hp.joints, theta0, p_.hand_face_gates_rad);
      descent = p_.robust.hand_view_gain * (v.gradient + markerViewGradient(cMo, belief_, hp.joints, theta0));
    }
    if (p_.robust.view_plan && !kinematic) {
      const VecX posture = viewPlanDescent(in);
      if (posture.size() > 0) descent = descent.size() > 0 ? VecX(descent + posture) : posture;
    }
    const HandCommand hc = computeHandCommand(mstarMm, belief_, hp, descent);
    if (!hc.finite) {
      out.qdot.setZero();
      out.fault = "non-finite hand command; robot stopped";
      recordColumns(out);
      return out;
    }
    qdot_h = hc.qdot;
    double hand_scale = hc.scale;
    if (p_.robust.limit_guard.enabled) {
      // Guarded before it is scaled (limit_guard.hpp's guardThenScale):
      // hard.yaml --seed 37 draw 6, scaled first, had torso_2 pressed toward
      // its limit and held still by the guard set the whole command's factor
      // to 0.22-0.5 for 60 s, and timed out 20 mm from the goal.
      const GuardedScaled g = guardThenScale(hc.J, hc.qdot_primary + hc.qdot_secondary,
                                             guardBox(hp.joints, std::numeric_limits<double>::infinity(), false),
                                             hp.max_velocity);
      if (!g.finite) {
        out.qdot.setZero();
        out.fault = "non-finite guarded hand command; robot stopped";
        recordColumns(out);
        return out;
      }
      qdot_h = g.qdot;
      hand_scale = g.scale;
      d_.saturated += g.saturated;
    }
    if (reconfigure_since_ >= 0) {
      const VecX off = offPlan();
      if (off.cwiseAbs().maxCoeff() < kArrivedRad || in.t - reconfigure_since_ > kMaxReconfigureS) {
        reconfigure_since_ = -1;
        planned_at_ = in.t;  // the view is judged again from here
      } else {
        qdot_h = jointSpaceMove(-kReconfigureGain * off).qdot;
      }
    }
    for (int i = 0; i < hp.joints.size(); ++i) {
      out.qdot[hp.joints[i]] = qdot_h[i];
      d_.jla[hp.joints[i]] = hc.jla_activation[i];
    }
    out.e = hc.e;
    if (p_.robust.view_plan && !kinematic) seekView(in.t, hc.e, out);
    d_.blend = hc.blend;
    d_.hand_scale = hand_scale;
    out.hand_active = true;
  } else if (p_.hand.enabled && p_.robust.acquisition && p_.robust.acquisition_clear && !object_ever_seen_ &&
             scan_.tableRowCovered() && handMayHideObject()) {
    // The object never seen, the hand where it could hide it: the arm toward
    // kClearArmPose in joint space, within the velocity bound and the guard.
    VecX toward = VecX::Zero(hp.joints.size());
    for (const auto& [name, q] : kClearArmPose) {
      const int k = hp.joints.find(reemJointIndex(name));
      if (k >= 0) toward[k] = kClearGain * (q - belief_.q()[hp.joints[k]]);
    }
    const GuardedVelocity g = jointSpaceMove(toward);
    qdot_h = g.qdot;
    d_.saturated += g.saturated;
    for (int i = 0; i < hp.joints.size(); ++i) out.qdot[hp.joints[i]] = qdot_h[i];
    d_.clearing = true;
  }
  if (p_.gaze.enabled) runGaze(hand_ok, object_ok, cMm, cMo, qdot_h, out);
  if (!out.qdot.allFinite()) {
    out.qdot.setZero();
    out.fault = "non-finite command; robot stopped";
  }
  recordColumns(out);
  return out;
}

VecX ServoController::viewPlanDescent(const ControlInput& in) {
  const JointSet& joints = p_.hand.params.joints;
  // Planned from the object seen (the goal measured in this image, through
  // the camera pose at its readings, as the object memory stores it) and the
  // hand's offset as measured (none before the hand is first seen: the
  // model's hand); planned again when either has moved by kReplanM or kReplanRad.
  const Pose offset = hand_offset_.value() ? *hand_offset_.value() : Pose::Identity();
  const auto moved = [](const Pose& a, const Pose& b) {
    return (a.translation() - b.translation()).norm() > kReplanM ||
           rotationAngle(a.linear().transpose() * b.linear()) > kReplanRad;
  };
  const MarkerObservation& ob = in.markers.object;
  const bool seen = d_.object_source == MarkerStatus::Fresh && ob.detected;
  const Pose wMo = seen ? cameraPoseAt(ob.stamp) * ob.cMx.cMx() : Pose::Identity();
  const Pose goal = wMo * p_.oMmstar;
  const bool fresh_plan = seen && (!plan_ || moved(goal, plan_goal_) || moved(offset, plan_offset_));
  if (fresh_plan || (replan_ && plan_)) {
    ViewPlanQuery query;
    query.wMm_goal = fresh_plan ? goal : plan_goal_;
    query.wMo = fresh_plan ? wMo : plan_wMo_;
    query.refuted_cameras = refuted_;
    if (p_.hand.params.projector.type != ProjectorType::None) query.jla = p_.hand.params.jla;
    query.offset = offset;
    query.faces = p_.hand_faces;
    query.face_sides_m = p_.hand_face_sides_m;
    query.face_gates_rad = p_.hand_face_gates_rad;
    query.object_side_m = p_.object_marker_side_m;
    query.joints = joints;
    query.neck = p_.gaze.params.joints;
    query.gaze_desired = p_.gaze.params.desired;
    query.K = p_.K;
    query.margin_px = kPlanImageMarginPx;
    const int n = belief_.robot().size();
    query.lo = VecX(n);
    query.hi = VecX(n);
    for (int j = 0; j < n; ++j) {
      const JointInfo& info = belief_.robot().joint(j);
      const double margin = guardMarginAt(j, query.neck.contains(j));
      query.lo[j] = info.lower + margin;
      query.hi[j] = std::max(query.lo[j], info.upper - margin);
    }
    ViewPlan next = planView(plan_model_, belief_.q(), query);
    // No view found (none left away from the refuted ones, on a refutation):
    // the last plan, if any, stays the posture.
    if (next.found || !plan_)
      plan_ = std::move(next);
    else if (replan_ && !fresh_plan)
      views_exhausted_ = true;
    replan_ = false;
    planned_at_ = in.t;
    plan_goal_ = query.wMm_goal;
    plan_wMo_ = query.wMo;
    plan_offset_ = offset;
  }
  if (!plan_ || !plan_->found) return {};
  d_.view_planned = true;
  // The gradient of view_plan_gain / 2 |q - q_plan|^2 (computeHandCommand
  // projects its negative into the hand task's null space).
  return p_.robust.view_plan_gain * offPlan();
}

GuardedVelocity ServoController::jointSpaceMove(const VecX& wanted) const {
  const HandTaskParams& hp = p_.hand.params;
  const ScaledVelocity v = scaleToBounds(wanted, VecX::Constant(hp.joints.size(), hp.max_velocity));
  return clipToBox(v.qdot, guardBox(hp.joints, hp.max_velocity, /*neck=*/false));
}

bool ServoController::handMayHideObject() const {
  // The hand from its marker to its fingers' tips, each point with the
  // palm's half-width around it, against the image.
  const Pose cMm = belief_.cameraPose().inverse() * belief_.handMarkerPose();
  const Vec3 tips(kFingertipsInMarkerM[0], kFingertipsInMarkerM[1], kFingertipsInMarkerM[2]);
  for (double s : {0.0, 0.5, 1.0}) {
    const Vec3 cP = cMm * Vec3(s * tips);
    if (!(cP.z() > 0)) continue;
    const Vec2 px = p_.K.project(cP);
    const double r = p_.K.fx * kPalmHalfWidthM / cP.z();
    if (px.x() > -r && px.x() < p_.K.width + r && px.y() > -r && px.y() < p_.K.height + r) return true;
  }
  return false;
}

VecX ServoController::offPlan() const {
  const JointSet& joints = p_.hand.params.joints;
  VecX off(joints.size());
  for (int k = 0; k < joints.size(); ++k) off[k] = belief_.q()[joints[k]] - plan_->q[joints[k]];
  return off;
}

void ServoController::seekView(double t, const Vec6& e, ControlOutput& out) {
  const bool remembered = d_.hand_source == MarkerStatus::Remembered || d_.object_source == MarkerStatus::Remembered;
  if (reconfigure_since_ >= 0) {
    out.seeking_view = true;
    return;
  }
  const bool near = e.head<3>().norm() < kSeekNearM && e.tail<3>().norm() < kSeekNearRad;
  if (!remembered || !near || !plan_ || !plan_->found || views_exhausted_) {
    unseen_since_ = -1;
    return;
  }
  out.seeking_view = true;
  const double off = offPlan().cwiseAbs().maxCoeff();
  if (off > kArrivedRad && t - planned_at_ < kMaxTravelS) {
    unseen_since_ = -1;  // still on its way to the view
    return;
  }
  if (unseen_since_ < 0) unseen_since_ = t;
  if (t - unseen_since_ >= kRefuteAfterS) {
    if (p_.robust.view_plan_reconfigure && off > kArrivedRad && !reconfigured_) {
      reconfigure_since_ = t;
      reconfigured_ = true;
      unseen_since_ = -1;
      return;
    }
    if (views_refuted_ >= kMaxRefutedViews) {
      views_exhausted_ = true;
      out.seeking_view = false;
      return;
    }
    // This view is refuted where the camera is now (the believed pose) and
    // where it was planned (the configuration may have stopped short of it).
    refuted_.push_back(belief_.cameraPose().translation());
    if ((plan_->camera - refuted_.back()).norm() > 0) refuted_.push_back(plan_->camera);
    ++views_refuted_;
    replan_ = true;
    unseen_since_ = -1;
  }
}

void ServoController::recordColumns(ControlOutput& out) const {
  TraceColumns& c = out.columns;
  c.set(kColumnGazeX, d_.gaze_e.x());
  c.set(kColumnGazeY, d_.gaze_e.y());
  c.set(kColumnGazePxX, d_.gaze_e_px.x());
  c.set(kColumnGazePxY, d_.gaze_e_px.y());
  c.set(kColumnBlend, d_.blend);
  for (int j = 0; j < d_.jla.size(); ++j) c.set(jla_columns_[static_cast<size_t>(j)], d_.jla[j]);
  c.set(kColumnHandScale, d_.hand_scale);
  c.set(kColumnGazeScale, d_.gaze_scale);
  c.set(kColumnGazeActive, d_.gaze_active ? 1 : 0);
  c.set(kColumnHandRemembered, d_.hand_source == MarkerStatus::Remembered ? 1 : 0);
  c.set(kColumnObjectRemembered, d_.object_source == MarkerStatus::Remembered ? 1 : 0);
}

void ServoController::runGaze(bool hand_ok, bool object_ok, const Pose& cMm, const Pose& cMo, const VecX& qdot_h,
                              ControlOutput& out) {
  const GazeTaskParams& gp = p_.gaze.params;
  const bool kinematic = p_.hand.error_source == HandErrorSource::Kinematic;
  // Where the model puts the hand marker, in the optical frame.
  const auto modelHand = [&] { return Vec3((belief_.cameraPose().inverse() * belief_.handMarkerPose()).translation()); };
  VecX qdot_n;
  if (object_ok && (hand_ok || kinematic || p_.robust.acquisition)) {
    // The point to centre: between the hand marker (seen, or where the model
    // puts it: open loop, or looking for it) and the object marker.
    scan_.reset();
    const Vec3 cPm = hand_ok ? Vec3(cMm.translation()) : modelHand();
    const GazeCommand gc = computeGazeCommand(cPm, cMo.translation(), belief_, p_.hand.params.joints, qdot_h, gp);
    if (!gc.finite) return;
    qdot_n = gc.qdot;
    d_.gaze_e = gc.e;
    d_.gaze_e_px = Vec2(gc.e.x() * p_.K.fx, gc.e.y() * p_.K.fy);
    d_.gaze_scale = gc.scale;
  } else if (!object_ok && p_.robust.acquisition && gp.joints.size() == 2) {
    // The object never seen: scan the workspace with the head.
    const Vec2 head(belief_.q()[gp.joints[0]], belief_.q()[gp.joints[1]]);
    qdot_n = scan_.velocity(head, gp.max_velocity);
  } else {
    return;
  }
  if (p_.robust.limit_guard.enabled) {
    const GuardedVelocity g = clipToBox(qdot_n, guardBox(gp.joints, gp.max_velocity, /*neck=*/true));
    qdot_n = g.qdot;
    d_.saturated += g.saturated;
  }
  for (int i = 0; i < gp.joints.size(); ++i) out.qdot[gp.joints[i]] = qdot_n[i];
  d_.gaze_active = true;
}

}  // namespace reemvs
