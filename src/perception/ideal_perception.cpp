#include "reemvs/perception/ideal_perception.hpp"

#include "reemvs/perception/aruco_perception.hpp"

#include <algorithm>
#include <cmath>

namespace reemvs {

std::array<ImagePoint, 4> projectMarkerCorners(const CameraIntrinsics& K, const Pose& cMx, double side) {
  const double h = side / 2.0;
  const Vec3 obj[4] = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
  std::array<ImagePoint, 4> c{};
  for (int i = 0; i < 4; ++i) {
    const Vec3 p = cMx * obj[i];
    const Vec2 px = p.z() > 1e-6 ? K.project(p) : Vec2(-1e6, -1e6);
    c[static_cast<size_t>(i)] = ImagePoint{static_cast<float>(px.x()), static_cast<float>(px.y())};
  }
  return c;
}

double projectedMarkerWidth(const CameraIntrinsics& K, const Pose& cMx, double side) {
  std::array<cv::Point2f, 4> c;
  const auto projected = projectMarkerCorners(K, cMx, side);
  for (size_t i = 0; i < 4; ++i) c[i] = toCv(projected[i]);
  for (int i = 0; i < 4; ++i)
    if ((cMx * Vec3((i == 0 || i == 3 ? -0.5 : 0.5) * side, (i < 2 ? 0.5 : -0.5) * side, 0)).z() <= 1e-6) return 0.0;
  const auto mid = [&](int a, int b) { return 0.5f * (c[static_cast<size_t>(a)] + c[static_cast<size_t>(b)]); };
  return std::min(cv::norm(mid(0, 1) - mid(3, 2)), cv::norm(mid(0, 3) - mid(1, 2)));
}

IdealPerception::IdealPerception(const CameraIntrinsics& K, const HandMarkerSet& hand, const MarkerSpec& object,
                                 const IdealPerceptionParams& params, std::uint64_t seed, double plate_gate_deg)
    : K_(K), hand_(hand), object_(object), params_(params), member_rules_(hand.members.size(), params),
      noise_(seed, kStreamPerceptionNoise), dropout_(seed, kStreamPerceptionDropout) {
  // ArUco perception does not use a member of a set seen beyond its gate (aruco_perception.hpp).
  for (size_t k = 0; k < hand_.members.size(); ++k)
    member_rules_[k].max_incidence_deg = std::min(params_.max_incidence_deg, memberGateDeg(hand_, k, plate_gate_deg));
}

bool inBand(const std::vector<MissedBand>& bands, int id, const Pose& cMx) {
  for (const MissedBand& b : bands) {
    if (b.marker != id) continue;
    const double a = viewAngleDeg(cMx, b.angle);
    if (a >= b.from_deg && a < b.to_deg) return true;
  }
  return false;
}

bool idealRulesPass(const CameraIntrinsics& K, const IdealPerceptionParams& p, int id, double side, const Pose& cMx,
                    bool bands) {
  if (bands && inBand(p.missed_bands, id, cMx)) return false;
  const double incidence = incidenceDeg(cMx);
  return incidence <= p.max_incidence_deg && projectedMarkerWidth(K, cMx, side) >= p.min_width_px &&
         borderMargin(projectMarkerCorners(K, cMx, side), K.width, K.height) >= 0.0;
}

Observations IdealPerception::observe(const Pose& cMm, const Pose& cMo, double stamp, const Occlusion& hidden,
                                      bool followed) {
  Observations out;
  // The hand: the first member that would be seen gives the corners (the primary's when none is).
  int seen = -1;
  for (size_t k = 0; k < hand_.members.size() && seen < 0; ++k) {
    const HandMarker& hm = hand_.members[k];
    const bool occluded = params_.occlusion && k < hidden.hand.size() && hidden.hand[k];
    if (!occluded && idealRulesPass(K_, member_rules_[k], hm.spec.id, hm.spec.side, cMm * hm.mMx, !followed))
      seen = static_cast<int>(k);
  }
  const HandMarker& shown = hand_.members[static_cast<size_t>(std::max(seen, 0))];
  out.hand = make(hand_.primary().id, cMm, stamp, seen >= 0, projectMarkerCorners(K_, cMm * shown.mMx, shown.spec.side));
  const bool object_seen = !(hidden.object && params_.occlusion) &&
                           idealRulesPass(K_, params_, object_.id, object_.side, cMo, !followed);
  out.object = make(object_.id, cMo, stamp, object_seen, projectMarkerCorners(K_, cMo, object_.side));
  return out;
}

MarkerObservation IdealPerception::make(int id, const Pose& cMx, double stamp, bool seen,
                                        const std::array<ImagePoint, 4>& corners) {
  MarkerObservation ob;
  ob.id = id;
  ob.stamp = stamp;
  ob.source = PerceptionMode::Ideal;
  ob.corners = corners;
  // Draw every random number whatever the outcome, so streams stay aligned across scenarios.
  const Vec3 dt(noise_.normal(), noise_.normal(), noise_.normal());
  const Vec3 dr(noise_.normal(), noise_.normal(), noise_.normal());
  const bool dropped = dropout_.uniform() < params_.dropout_probability;
  if (dropped || !seen) return ob;
  const bool from_rig = params_.noise == IdealNoise::FromRig;
  const double t_std = from_rig ? kRigTranslationStdPerMetre * cMx.translation().norm() : params_.translation_noise_std;
  const double r_std = from_rig ? kRigRotationStdRad : params_.rotation_noise_std;
  ob.cMx = ObservedPose::fromGroundTruth(
      makePose(cMx.linear() * rotationFromThetaU(r_std * dr), cMx.translation() + t_std * dt));
  ob.detected = true;
  ob.status = MarkerStatus::Fresh;
  ob.markers_used = 1;
  return ob;
}

}  // namespace reemvs
