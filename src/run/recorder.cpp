#include "reemvs/run/recorder.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "reemvs/core/errors.hpp"

#include "reemvs/run/outputs.hpp"

namespace reemvs {

Recorder::Recorder(int hand_site, int object_site, const Pose& oMmstar, int width, int height, ModelPtr nominal)
    : hand_site_(hand_site), object_site_(object_site), oMmstar_(oMmstar), width_(width), height_(height),
      belief_(std::move(nominal)) {
  for (int j = 0; j < belief_.robot().size(); ++j)
    jla_columns_.push_back(jlaColumn(belief_.robot().joint(j).name));
}

void Recorder::setExtraColumns(std::vector<std::string> names) {
  // A controller's own columns go into trace.csv's header as they are: a
  // name of letters, digits and '_', none of the loop's, none twice.
  std::string loop_header = "," + traceCsvHeader();
  loop_header.back() = ',';  // ",time,e_0,...,both_visible,"
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    const bool plain = !name.empty() && name.size() <= kMaxColumnNameLength &&
                       std::all_of(name.begin(), name.end(), [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; });
    if (!plain) throw InputError("controller", "columns", 0, "the controller's trace column '" + name + "' is not a name of letters, digits and '_' (at most " + std::to_string(kMaxColumnNameLength) + ")");
    if (loop_header.find("," + name + ",") != std::string::npos ||
        std::find(names.begin(), names.begin() + static_cast<long>(i), name) != names.begin() + static_cast<long>(i))
      throw InputError("controller", "columns", 0, "the controller's trace column '" + name + "' is already a column of trace.csv");
    for (const std::string_view known : {kColumnGazeActive, kColumnHandRemembered, kColumnObjectRemembered})
      if (name == known)
        throw InputError("controller", "columns", 0,
                         "the controller's trace column '" + name + "' is a well-known name (set it, do not declare it)");
  }
  extra_columns_ = std::move(names);
}

TraceRow Recorder::row(const ControlInput& in, const ControlOutput& out, const VecX& q_true, const World& truth) {
  TraceRow row;
  row.t = in.t;
  row.q_true = q_true;
  row.q_meas = in.joints.q();
  row.qdot_cmd = out.qdot;
  // The well-known columns the controller set; a controller that computes no
  // avoidance or gaze (a user's) leaves them at 0, its scales at 1.
  const TraceColumns& c = out.columns;
  row.jla = VecX::Zero(q_true.size());
  for (size_t j = 0; j < jla_columns_.size() && j < static_cast<size_t>(row.jla.size()); ++j)
    row.jla[static_cast<Eigen::Index>(j)] = c.get(jla_columns_[j]).value_or(0.0);
  const MarkerObservation& hand = in.markers.hand;
  const MarkerObservation& object = in.markers.object;
  // The marker poses the controller acted on: the tracker's, or its memory's.
  row.hand_status = c.get(kColumnHandRemembered).value_or(0) > 0 ? MarkerStatus::Remembered : hand.status;
  row.object_status = c.get(kColumnObjectRemembered).value_or(0) > 0 ? MarkerStatus::Remembered : object.status;
  row.both_visible = in.fresh_image && hand.detected && object.detected;
  row.hand_seen = hand.detected;
  row.object_seen = object.detected;
  row.hand_margin_px = hand.detected ? borderMargin(hand.corners, width_, height_) : 0.0;
  row.object_margin_px = object.detected ? borderMargin(object.corners, width_, height_) : 0.0;
  row.e = out.e;
  row.hand_active = out.hand_active;
  row.blend = c.get(kColumnBlend).value_or(0.0);
  row.hand_scale = c.get(kColumnHandScale).value_or(1.0);
  row.gaze_e = Vec2(c.get(kColumnGazeX).value_or(0.0), c.get(kColumnGazeY).value_or(0.0));
  row.gaze_e_px = Vec2(c.get(kColumnGazePxX).value_or(0.0), c.get(kColumnGazePxY).value_or(0.0));
  row.gaze_scale = c.get(kColumnGazeScale).value_or(1.0);
  row.gaze_active = c.get(kColumnGazeActive).value_or(0) > 0;
  row.extra.reserve(extra_columns_.size());
  for (const std::string& name : extra_columns_)
    row.extra.push_back(c.get(name).value_or(std::numeric_limits<double>::quiet_NaN()));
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
