#pragma once
// Ideal perception: observations built from ground-truth marker poses, with
// seeded Gaussian noise on translation and rotation and an optional drop-out
// probability.  For fast sweeps (no rendering) and to separate control errors
// from vision errors.  It reports a marker missing where ArUco loses it
// (measured on the rendered rig, tests/perception/ideal_agreement_test.cpp):
// a corner outside the image; seen at more than max_incidence_deg from its
// normal; foreshortened to less than min_width_px; or, with occlusion, partly
// hidden by scene geometry (OcclusionTest, decided by the caller, which has
// the world).
#include <vector>

#include "reemvs/core/enum_names.hpp"
#include "reemvs/core/rng.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/perception/observation.hpp"
#include "reemvs/sim/camera.hpp"

namespace reemvs {

// Noise: fixed standard deviations, or ArUco's as measured on the rig.
enum class IdealNoise { Fixed, FromRig };
inline constexpr EnumName<IdealNoise> kIdealNoiseNames[] = {{IdealNoise::Fixed, "fixed"}, {IdealNoise::FromRig, "from_rig"}};
constexpr const auto& enumNames(IdealNoise) { return kIdealNoiseNames; }

// ArUco's pose noise on the rendered rig (40 poses per marker, 0.4-1.2 m,
// tilts up to 60 deg; IdealAgreement.RigNoiseIsArucosMeasuredNoise re-measures
// it): the RMS per-axis translation error, 0.00155 of the distance, and the
// RMS per-axis rotation error, 0.0066 rad.  ArUco's errors are heavy-tailed
// (medians 0.01-0.02 % of the distance and 0.03-0.06 deg): a Gaussian of the
// same RMS has the same energy, not the same shape.
inline constexpr double kRigTranslationStdPerMetre = 0.0015;
inline constexpr double kRigRotationStdRad = 0.0065;

// Where ArUco stops detecting on the rendered rig (1,494 poses of both
// markers, 0.4-8 m, tilts 50-88 deg; IdealAgreement.ArucoStopsWhereTheRulesSay):
// detection rate below 0.5 under a foreshortened width of 12-14 px, and from
// 78-80 deg of incidence; the rule "width >= 12 px and incidence <= 78 deg"
// agrees with ArUco on 91.6 % of those poses (the best fit, 12 px and 79 deg,
// on 92.1 %), most of which lie in the transition, where detection comes and goes.
inline constexpr double kArucoMaxIncidenceDeg = 78.0;
inline constexpr double kArucoMinWidthPx = 12.0;

// A band of viewing angles in which ArUco misses one marker although the
// rules above pass it: what a scene adds to the rig (the marker's plate
// against what lies behind it, its shading), measured by rendering recorded
// states again (reemvs calibrate-ideal, include/reemvs/campaign/ideal_calibration.hpp).
struct MissedBand {
  int marker = -1;       // ArUco id
  double from_deg = 0.0;  // the view's angle in [from_deg, to_deg): missed
  double to_deg = 0.0;
  ViewAngle angle = ViewAngle::Incidence;  // how the angle is measured (observation.hpp)
};

struct IdealPerceptionParams {
  IdealNoise noise = IdealNoise::Fixed;
  double translation_noise_std = 0.0;  // m, per axis (noise: fixed)
  double rotation_noise_std = 0.0;     // rad, per axis of a small rotation (noise: fixed)
  double dropout_probability = 0.0;    // per marker and image
  bool occlusion = true;               // scene geometry hides markers (as in the rendered image)
  double max_incidence_deg = kArucoMaxIncidenceDeg;
  double min_width_px = kArucoMinWidthPx;
  std::vector<MissedBand> missed_bands;  // measured for a scene; none by default
  // Bands (the same kind) where ArUco decides: for a marker in one that the
  // other rules pass and nothing hides, the head camera renders the frame and
  // runs ArUco, where its result comes and goes from frame to frame (ArUco's
  // cost in these bands only; the missed bands do not apply there).  None by default.
  std::vector<MissedBand> aruco_bands;
};

// Whether ArUco would find marker `id` of `side` at cMx (optical frame) by the
// rules of `p`: in the image, within the incidence and size limits, outside
// every missed band of that marker.  Occlusion is the caller's (OcclusionTest).
// With `bands` false, the missed bands are not applied (a followed marker).
bool idealRulesPass(const CameraIntrinsics& K, const IdealPerceptionParams& p, int id, double side, const Pose& cMx,
                    bool bands = true);
// Whether marker `id` at cMx lies in one of `bands`.
bool inBand(const std::vector<MissedBand>& bands, int id, const Pose& cMx);

// Which markers scene geometry hides in this image (OcclusionTest): per
// member of the hand's marker set (empty: none hidden), and the object's.
struct Occlusion {
  std::vector<bool> hand;
  bool object = false;
};

class IdealPerception {
 public:
  // plate_gate_deg: ArUco's gate for the set's large plates (markers.hpp's memberGateDeg).
  IdealPerception(const CameraIntrinsics& K, const HandMarkerSet& hand, const MarkerSpec& object,
                  const IdealPerceptionParams& params, std::uint64_t seed, double plate_gate_deg = kSetPlateGateDeg);

  // cMm_true, cMo_true: ground truth (optical frame) at image time `stamp`.
  // The hand is detected when any member of its set would be, within the
  // member's incidence gate as ArUco applies it (its pose is then the primary
  // frame's, with the noise of one marker).  `followed`:
  // the detector follows both markers from the previous image (ArUco with
  // perception.follow_markers, both found in it).  The missed bands (and
  // ArUco's bands, run/head_camera.cpp) are where the search misses a marker
  // it has to find anew; a followed marker is read back from where it was
  // (marker_follow.hpp), so for it only the other rules apply.
  Observations observe(const Pose& cMm_true, const Pose& cMo_true, double stamp, const Occlusion& hidden = {},
                       bool followed = false);

 private:
  // The observation of a marker at cMx, `seen` or not; corners of the marker of `side` at corners_at.
  MarkerObservation make(int id, const Pose& cMx, double stamp, bool seen, const std::array<ImagePoint, 4>& corners);
  CameraIntrinsics K_;
  HandMarkerSet hand_;
  MarkerSpec object_;
  IdealPerceptionParams params_;
  // The rules for each of the hand's members: params_, and with a set (more
  // than one member) at most memberGateDeg (markers.hpp) of incidence, the
  // gate ArUco applies to that member (a face turned further is not used).
  std::vector<IdealPerceptionParams> member_rules_;
  Rng noise_, dropout_;
};

// Image corners (ArUco order) of a square marker of `side` at pose cMx.
std::array<ImagePoint, 4> projectMarkerCorners(const CameraIntrinsics& K, const Pose& cMx, double side);
// The marker's foreshortened width in the image (px): the smaller of the two
// distances between the midpoints of opposite sides; 0 behind the camera.
double projectedMarkerWidth(const CameraIntrinsics& K, const Pose& cMx, double side);

}  // namespace reemvs
