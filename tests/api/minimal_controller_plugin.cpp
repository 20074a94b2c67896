// The smallest controller plugin: it holds every joint still and records the
// time it has run in a column of its own.  check_plugin_headers.sh compiles
// it with only Eigen and reemvs's core and control headers on the include
// path (no MuJoCo, no OpenCV) and runs it in the loop.
#include <reemvs/control/controller_plugin.hpp>

namespace {

class HoldStill : public reemvs::Controller {
 public:
  HoldStill(const reemvs::ModelPtr&, const reemvs::ControlParams& p) : joints_(p.hand.params.joints.size()) {}
  reemvs::ControlOutput step(const reemvs::ControlInput& in) override {
    reemvs::ControlOutput out;
    out.qdot = reemvs::VecX::Zero(in.joints.q().size());
    out.columns.set("hold_joints", joints_);
    return out;
  }
  std::vector<std::string> columns() const override { return {"hold_joints"}; }

 private:
  int joints_;
};

}  // namespace

REEMVS_CONTROLLER_PLUGIN(HoldStill, "hold_still")
