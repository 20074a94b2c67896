#pragma once
// Perception as a stage you can replace: a Detector turns each head-camera
// image into observations of the hand marker and the object marker.  ArUco
// (aruco_perception.hpp) is the built-in one; bring your own as a plugin
// (detector_plugin.hpp) with `reemvs run|sweep ... --detector PLUGIN.so`.
//
// A detector sees what a robot's would: the image (BGR, 8 bits per channel,
// camera.width x camera.height, through every camera effect of the scenario
// and rectified with the robot's calibration, so that it is a pinhole image
// of the believed intrinsics), its time, and the camera's calibration as the
// robot believes it.  Never the truth.  Ideal perception
// (ideal_perception.hpp) is not a detector: it is the fast mode that reads
// the true poses in place of an image, and stays inside the simulated sensor.
#include <functional>
#include <memory>
#include <opencv2/core.hpp>

#include "reemvs/core/camera_intrinsics.hpp"
#include "reemvs/core/observations.hpp"
#include "reemvs/perception/markers.hpp"

namespace reemvs {

// What a detector is made from: the believed intrinsics of the images it
// will be given, and the markers to find (their ArUco ids, black-square
// sides in m and, for the hand's set, each member's pose in the hand-marker
// frame {m}: report the hand as cMm whichever member was seen).
struct DetectorParams {
  CameraIntrinsics K{};
  HandMarkerSet hand{MarkerSpec{}};
  MarkerSpec object{};
  // The scenario's perception.set_plate_gate_deg: the incidence beyond which
  // the built-in ArUco does not use a member of the set as large as the
  // primary plate (markers.hpp's memberGateDeg gives each member's gate).
  // The feasibility oracle and ideal perception assume it; a detector may
  // follow it or say why not.
  double set_plate_gate_deg = kSetPlateGateDeg;
};

class Detector {
 public:
  virtual ~Detector() = default;
  // Both markers in the image taken at `stamp` (s).  A marker not found
  // comes back with detected = false; a found one with detected = true, its
  // corners (px, top-left, top-right, bottom-right, bottom-left), its pose in
  // the optical frame (ObservedPose::fromImage), stamp = `stamp` and status
  // Fresh.  The loop's tracker decides held and lost from there.
  virtual Observations detect(const cv::Mat& bgr, double stamp) = 0;
  // The next image is not the one after the last (ideal perception's frames
  // that ArUco decides): forget what consecutive images taught.
  virtual void reset() {}
};

using DetectorFactory = std::function<std::unique_ptr<Detector>(const DetectorParams& params)>;

}  // namespace reemvs
