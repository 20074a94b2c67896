#pragma once
// Ideal perception: observations built from ground-truth marker poses, with
// seeded Gaussian noise on translation and rotation and an optional drop-out
// probability.  For fast sweeps (no rendering) and to separate control errors
// from vision errors.  A marker whose corners fall outside the image, or that
// faces away from the camera, is reported missing, as ArUco would.
#include "reemvs/core/rng.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/perception/observation.hpp"
#include "reemvs/sim/camera.hpp"

namespace reemvs {

struct IdealPerceptionParams {
  double translation_noise_std = 0.0;  // m, per axis
  double rotation_noise_std = 0.0;     // rad, per axis of a small rotation
  double dropout_probability = 0.0;    // per marker and image
};

class IdealPerception {
 public:
  IdealPerception(const CameraIntrinsics& K, const MarkerSpec& hand, const MarkerSpec& object,
                  const IdealPerceptionParams& params, std::uint64_t seed);

  // cMm_true, cMo_true: ground truth (optical frame) at image time `stamp`.
  Observations observe(const Pose& cMm_true, const Pose& cMo_true, double stamp);

 private:
  MarkerObservation make(int id, double side, const Pose& cMx, double stamp);
  CameraIntrinsics K_;
  MarkerSpec hand_, object_;
  IdealPerceptionParams params_;
  Rng noise_, dropout_;
};

// Image corners (ArUco order) of a square marker of `side` at pose cMx.
std::array<cv::Point2f, 4> projectMarkerCorners(const CameraIntrinsics& K, const Pose& cMx, double side);

}  // namespace reemvs
