#pragma once
// What perception hands to the controllers: one observation per marker.
// Plain values over Eigen (no OpenCV): a controller's interface
// (control/controller.hpp) includes this; perception/observation.hpp adds
// the geometry of views and OpenCV's point type.
#include <array>

#include "reemvs/core/enum_names.hpp"
#include "reemvs/core/pose.hpp"

namespace reemvs {

// A point in an image, px (OpenCV's convention: the centre of pixel (u, v) at
// integer (u, v)); single precision, as ArUco's corners are.
struct ImagePoint {
  float x = 0, y = 0;
};

// Where observations come from: ArUco on rendered images, or ground truth
// plus seeded noise (the fast mode).  The scenario's perception.mode.
enum class PerceptionMode { Aruco, Ideal };
inline constexpr EnumName<PerceptionMode> kPerceptionModeNames[] = {{PerceptionMode::Aruco, "aruco"},
                                                                    {PerceptionMode::Ideal, "ideal"}};
constexpr const auto& enumNames(PerceptionMode) { return kPerceptionModeNames; }
inline const char* toString(PerceptionMode m) { return nameOf(m); }

// Fresh: detected in the image of `stamp`.  Held: the last fresh estimate,
// re-used while younger than the hold time.  Lost: not seen for longer.
// Remembered: never set by perception or the tracker; a controller with
// object memory (control/acquisition.hpp) reports that it acted on the
// object's last detected pose carried through its kinematic model.
enum class MarkerStatus { Fresh, Held, Lost, Remembered };
inline constexpr EnumName<MarkerStatus> kMarkerStatusNames[] = {{MarkerStatus::Fresh, "fresh"},
                                                                {MarkerStatus::Held, "held"},
                                                                {MarkerStatus::Lost, "lost"},
                                                                {MarkerStatus::Remembered, "remembered"}};
constexpr const auto& enumNames(MarkerStatus) { return kMarkerStatusNames; }
inline const char* toString(MarkerStatus s) { return nameOf(s); }

// A marker's pose as perception reported it, in the optical frame of the
// camera whose image it came from.  Its own type, so that a true pose (a
// Pose) cannot be given where an observation is expected: the ways to make
// one are a detection in an image (ArUco) and the explicit
// ObservedPose::fromGroundTruth, which only ideal perception (and tests that
// stand in for it) calls.  Controllers read it; nothing turns it back into truth.
class ObservedPose {
 public:
  ObservedPose() = default;  // identity: what an undetected marker carries
  // Solved from the marker's corners in an image (ArUco).
  static ObservedPose fromImage(const Pose& cMx) { return ObservedPose(cMx); }
  // Ground truth (plus the ideal mode's noise) presented as an observation:
  // ideal perception only.  grep fromGroundTruth lists every use.
  static ObservedPose fromGroundTruth(const Pose& cMx) { return ObservedPose(cMx); }

  const Pose& cMx() const { return cMx_; }  // x: the marker's frame
  Vec3 translation() const { return cMx_.translation(); }
  Mat3 rotation() const { return cMx_.linear(); }
  bool allFinite() const { return cMx_.matrix().allFinite(); }

 private:
  explicit ObservedPose(const Pose& cMx) : cMx_(cMx) {}
  Pose cMx_ = Pose::Identity();
};

struct MarkerObservation {
  int id = -1;
  bool detected = false;               // found in this image
  std::array<ImagePoint, 4> corners{};  // px, ArUco order (top-left, top-right, bottom-right, bottom-left)
  ObservedPose cMx;                    // marker pose in the optical frame (cMm for the hand, cMo for the object)
  double reprojection_error = 0.0;     // px, RMS over the 4 corners
  double stamp = 0.0;                  // s, simulation time of the image it came from
  MarkerStatus status = MarkerStatus::Lost;
  PerceptionMode source = PerceptionMode::Aruco;
  int markers_used = 0;                // markers that gave the pose (the hand's set: more than one when fused)
};

// Both markers of one image.
struct Observations {
  MarkerObservation hand;    // id 582: hand.cMx is cMm
  MarkerObservation object;  // id 26: object.cMx is cMo
};

}  // namespace reemvs
