#include "reemvs/run/control_cycle.hpp"

#include "reemvs/control/gaze_task.hpp"
#include "reemvs/control/hand_task.hpp"

namespace reemvs {

ControlParams controlParams(const Scenario& s, const CameraIntrinsics& K) {
  ControlParams p;
  p.hand = s.hand;
  p.gaze = s.gaze;
  p.oMmstar = s.goal();
  p.camera = s.camera.name;
  p.K = K;
  return p;
}

PaperController::PaperController(ModelPtr nominal, ControlParams params)
    : p_(std::move(params)), belief_(std::move(nominal), "arm_right_tool", "hand_marker", p_.camera) {}

ControlOutput PaperController::step(const ControlInput& in) {
  const int n = belief_.robot().size();
  ControlOutput out;
  out.qdot = VecX::Zero(n);
  out.jla = VecX::Zero(n);
  belief_.update(in.joints);
  const MarkerObservation& hand_ob = in.markers.hand;
  const MarkerObservation& obj_ob = in.markers.object;
  const bool object_ok = obj_ob.status != MarkerStatus::Lost;
  const bool hand_ok = hand_ob.status != MarkerStatus::Lost;
  const bool kinematic = p_.hand.error_source == HandErrorSource::Kinematic;
  if (kinematic && !kinematic_goal_set_ && object_ok) {
    // Open loop: the goal is fixed once, from the first look at the object.
    wMmstar_believed_ = belief_.cameraPose() * obj_ob.cMx.cMx() * p_.oMmstar;
    kinematic_goal_set_ = true;
  }
  const bool servo_ok = kinematic ? kinematic_goal_set_ : (object_ok && hand_ok);
  const HandTaskParams& hp = p_.hand.params;
  VecX qdot_h = VecX::Zero(hp.joints.size());
  if (p_.hand.enabled && servo_ok) {
    const Pose mstarMm = kinematic ? Pose(wMmstar_believed_.inverse() * belief_.handMarkerPose())
                                   : relativeToGoal(p_.oMmstar, obj_ob.cMx.cMx(), hand_ob.cMx.cMx());
    const HandCommand hc = computeHandCommand(mstarMm, belief_, hp);
    if (!hc.finite) {
      out.qdot.setZero();
      out.fault = "non-finite hand command; robot stopped";
      return out;
    }
    qdot_h = hc.qdot;
    for (int i = 0; i < hp.joints.size(); ++i) {
      out.qdot[hp.joints[i]] = hc.qdot[i];
      out.jla[hp.joints[i]] = hc.jla_activation[i];
    }
    out.e = hc.e;
    out.blend = hc.blend;
    out.hand_scale = hc.scale;
    out.hand_active = true;
  }
  if (p_.gaze.enabled && object_ok && (hand_ok || kinematic)) {
    // The point to centre: between the hand marker (seen, or where the model puts it) and the object marker.
    const Vec3 cPm = hand_ok ? hand_ob.cMx.translation()
                             : Vec3((belief_.cameraPose().inverse() * belief_.handMarkerPose()).translation());
    const GazeCommand gc = computeGazeCommand(cPm, obj_ob.cMx.translation(), belief_, hp.joints, qdot_h, p_.gaze.params);
    if (gc.finite) {
      for (int i = 0; i < p_.gaze.params.joints.size(); ++i) out.qdot[p_.gaze.params.joints[i]] = gc.qdot[i];
      out.gaze_e = gc.e;
      out.gaze_e_px = Vec2(gc.e.x() * p_.K.fx, gc.e.y() * p_.K.fy);
      out.gaze_scale = gc.scale;
      out.gaze_active = true;
    }
  }
  if (!out.qdot.allFinite()) {
    out.qdot.setZero();
    out.fault = "non-finite command; robot stopped";
    return out;
  }
  return out;
}

}  // namespace reemvs
