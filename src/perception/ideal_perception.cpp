#include "reemvs/perception/ideal_perception.hpp"

namespace reemvs {

std::array<cv::Point2f, 4> projectMarkerCorners(const CameraIntrinsics& K, const Pose& cMx, double side) {
  const double h = side / 2.0;
  const Vec3 obj[4] = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
  std::array<cv::Point2f, 4> c{};
  for (int i = 0; i < 4; ++i) {
    const Vec3 p = cMx * obj[i];
    const Vec2 px = p.z() > 1e-6 ? K.project(p) : Vec2(-1e6, -1e6);
    c[static_cast<size_t>(i)] = cv::Point2f(static_cast<float>(px.x()), static_cast<float>(px.y()));
  }
  return c;
}

IdealPerception::IdealPerception(const CameraIntrinsics& K, const MarkerSpec& hand, const MarkerSpec& object,
                                 const IdealPerceptionParams& params, std::uint64_t seed)
    : K_(K), hand_(hand), object_(object), params_(params),
      noise_(seed, kStreamPerceptionNoise), dropout_(seed, kStreamPerceptionDropout) {}

Observations IdealPerception::observe(const Pose& cMm, const Pose& cMo, double stamp) {
  Observations out;
  out.hand = make(hand_.id, hand_.side, cMm, stamp);
  out.object = make(object_.id, object_.side, cMo, stamp);
  return out;
}

MarkerObservation IdealPerception::make(int id, double side, const Pose& cMx, double stamp) {
  MarkerObservation ob;
  ob.id = id;
  ob.stamp = stamp;
  ob.source = PerceptionMode::Ideal;
  ob.corners = projectMarkerCorners(K_, cMx, side);
  // Draw every random number whatever the outcome, so streams stay aligned across scenarios.
  const Vec3 dt(noise_.normal(), noise_.normal(), noise_.normal());
  const Vec3 dr(noise_.normal(), noise_.normal(), noise_.normal());
  const bool dropped = dropout_.uniform() < params_.dropout_probability;
  const Vec3 to_camera = -cMx.translation().normalized();
  const bool facing = cMx.linear().col(2).dot(to_camera) > 0.1;  // > ~84 deg incidence is not seen
  const bool in_view = borderMargin(ob.corners, K_.width, K_.height) >= 0.0;
  if (dropped || !facing || !in_view) return ob;
  ob.cMx = ObservedPose::fromGroundTruth(makePose(cMx.linear() * rotationFromThetaU(params_.rotation_noise_std * dr),
                                                  cMx.translation() + params_.translation_noise_std * dt));
  ob.detected = true;
  ob.status = MarkerStatus::Fresh;
  return ob;
}

}  // namespace reemvs
