// A detector of the user's as a plugin of the reemvs executable:
//   reemvs run SCENARIO.yaml --detector libsubpix_detector.so
// ArUco with its sub-pixel corners only: no edge refinement, no search
// region carried from the last image (the built-in detector has both), and
// every marker's corners checked inside the image before it counts.  It
// calls reemvs's ArucoPerception, which the executable exports; built with
// find_package(reemvs) against reemvs::plugin (headers only).
#include <reemvs/perception/aruco_perception.hpp>
#include <reemvs/perception/detector_plugin.hpp>

namespace consumer {

class SubpixDetector : public reemvs::Detector {
 public:
  explicit SubpixDetector(const reemvs::DetectorParams& p) : aruco_(p.K, p.hand, p.object), K_(p.K) {
    aruco_.setEdgeRefinement(false);
    aruco_.setPlateGateDeg(p.set_plate_gate_deg);
    aruco_.setRegionOfInterest(false);
  }
  reemvs::Observations detect(const cv::Mat& bgr, double stamp) override {
    reemvs::Observations ob = aruco_.detect(bgr, stamp);
    for (reemvs::MarkerObservation* m : {&ob.hand, &ob.object})
      if (m->detected && reemvs::borderMargin(m->corners, K_.width, K_.height) < 0) {
        m->detected = false;
        m->status = reemvs::MarkerStatus::Lost;
      }
    return ob;
  }
  void reset() override { aruco_.reset(); }

 private:
  reemvs::ArucoPerception aruco_;
  reemvs::CameraIntrinsics K_;
};

}  // namespace consumer

REEMVS_DETECTOR_PLUGIN(consumer::SubpixDetector, "subpix_aruco")
