#pragma once
// What perception hands to the controllers: one observation per marker.
#include <array>
#include <opencv2/core.hpp>

#include "reemvs/core/pose.hpp"

namespace reemvs {

enum class PerceptionSource { Aruco, Ideal };
const char* toString(PerceptionSource s);

// Fresh: detected in the image of `stamp`.  Held: the last fresh estimate,
// re-used while younger than the hold time.  Lost: not seen for longer.
enum class MarkerStatus { Fresh, Held, Lost };
const char* toString(MarkerStatus s);

struct MarkerObservation {
  int id = -1;
  bool detected = false;               // found in this image
  std::array<cv::Point2f, 4> corners{};  // px, ArUco order (top-left, top-right, bottom-right, bottom-left)
  Pose cMm = Pose::Identity();         // marker pose in the optical frame
  double reprojection_error = 0.0;     // px, RMS over the 4 corners
  double stamp = 0.0;                  // s, simulation time of the image it came from
  MarkerStatus status = MarkerStatus::Lost;
  PerceptionSource source = PerceptionSource::Aruco;
};

// Both markers of one image.
struct Observations {
  MarkerObservation hand;    // id 582, cMm
  MarkerObservation object;  // id 26, cMo
};

// Smallest distance (px) of the corners to the image border; negative if outside.
double borderMargin(const std::array<cv::Point2f, 4>& corners, int width, int height);

}  // namespace reemvs
