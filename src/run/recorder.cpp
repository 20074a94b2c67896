#include "reemvs/run/recorder.hpp"

namespace reemvs {

TraceRow Recorder::row(const ControlInput& in, const ControlOutput& out, const VecX& q_true, const World& truth) {
  TraceRow row;
  row.t = in.t;
  row.q_true = q_true;
  row.q_meas = in.joints.q();
  row.qdot_cmd = out.qdot;
  // A controller that computes no avoidance (a user's) leaves jla empty: 0 per joint.
  row.jla = out.jla.size() == q_true.size() ? out.jla : VecX::Zero(q_true.size());
  const MarkerObservation& hand = in.markers.hand;
  const MarkerObservation& object = in.markers.object;
  row.hand_status = out.hand_source == MarkerStatus::Remembered ? MarkerStatus::Remembered : hand.status;
  // The object pose the controller acted on: the tracker's, or its memory's.
  row.object_status = out.object_source == MarkerStatus::Remembered ? MarkerStatus::Remembered : object.status;
  row.both_visible = in.fresh_image && hand.detected && object.detected;
  row.hand_margin_px = hand.detected ? borderMargin(hand.corners, width_, height_) : -1;
  row.object_margin_px = object.detected ? borderMargin(object.corners, width_, height_) : -1;
  row.e = out.e;
  row.blend = out.blend;
  row.hand_scale = out.hand_scale;
  row.hand_active = out.hand_active;
  row.gaze_e = out.gaze_e;
  row.gaze_e_px = out.gaze_e_px;
  row.gaze_scale = out.gaze_scale;
  row.gaze_active = out.gaze_active;
  // Ground truth, for the record only.
  const Pose wMm_true = truth.siteWorldPose(hand_site_);
  const Pose mstarMm_true = (truth.siteWorldPose(object_site_) * oMmstar_).inverse() * wMm_true;
  row.true_err_t = mstarMm_true.translation().norm();
  row.true_err_r = rotationAngle(mstarMm_true.linear());
  belief_.update(in.joints);
  row.belief_offset_t = (belief_.handMarkerPose().translation() - wMm_true.translation()).norm();
  return row;
}

}  // namespace reemvs
