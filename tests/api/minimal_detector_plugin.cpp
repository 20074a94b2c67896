// The smallest detector plugin: it reports both markers unseen.
// check_plugin_headers.sh compiles it with only Eigen, OpenCV's core and
// reemvs's core and perception interface headers on the include path (no
// MuJoCo, no ArUco) and runs it in the loop.
#include <reemvs/perception/detector_plugin.hpp>

namespace {

class Blind : public reemvs::Detector {
 public:
  explicit Blind(const reemvs::DetectorParams& p) : object_id_(p.object.id) {}
  reemvs::Observations detect(const cv::Mat&, double stamp) override {
    reemvs::Observations ob;
    ob.object.id = object_id_;
    ob.object.stamp = ob.hand.stamp = stamp;
    return ob;  // detected = false: neither marker seen
  }

 private:
  int object_id_;
};

}  // namespace

REEMVS_DETECTOR_PLUGIN(Blind, "blind")
