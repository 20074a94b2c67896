#pragma once
// A plain PBVS on the hand task, without joint-limit avoidance and without
// the gaze task: the user's own control law, shared by the program that runs
// it (my_controller.cpp) and the plugin that reemvs runs (plain_pbvs_plugin.cpp).
#include <Eigen/QR>
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <reemvs/control/hand_task.hpp>
#include <reemvs/control/controller.hpp>
#include <reemvs/sim/kinematic_model.hpp>

namespace consumer {

class PlainPbvs : public reemvs::Controller {
 public:
  PlainPbvs(reemvs::ModelPtr nominal, const reemvs::ControlParams& p) : p_(p), model_(std::move(nominal)) {}

  reemvs::ControlOutput step(const reemvs::ControlInput& in) override {
    reemvs::ControlOutput out;
    out.qdot = reemvs::VecX::Zero(model_.robot().size());
    model_.update(in.joints);  // the robot's belief at the encoder readings
    const auto& hand = in.markers.hand;
    const auto& object = in.markers.object;
    if (hand.status == reemvs::MarkerStatus::Lost || object.status == reemvs::MarkerStatus::Lost) return out;
    // e from the observed poses (paper eq. 6), J_h = L_e mV_h hJ (eq. 7), qdot = -lambda J^+ e.
    const reemvs::Pose mstarMm = reemvs::relativeToGoal(p_.oMmstar, object.cMx.cMx(), hand.cMx.cMx());
    const reemvs::PbvsError err = reemvs::pbvsError(mstarMm);
    const reemvs::JointSet& joints = p_.hand.params.joints;
    const reemvs::MatX J = reemvs::handTaskJacobian(err, model_, joints);
    reemvs::VecX qdot = -p_.hand.params.gain.lambda * J.completeOrthogonalDecomposition().solve(err.e);
    const double peak = qdot.cwiseAbs().maxCoeff();
    if (peak > p_.hand.params.max_velocity) qdot *= p_.hand.params.max_velocity / peak;
    for (int i = 0; i < joints.size(); ++i) out.qdot[joints[i]] = qdot[i];
    out.e = err.e;
    out.hand_active = true;
    out.columns.set("plain_peak_qdot", std::min(peak, p_.hand.params.max_velocity));  // a column of its own
    return out;
  }
  // trace.csv gets a column for it.
  std::vector<std::string> columns() const override { return {"plain_peak_qdot"}; }

 private:
  reemvs::ControlParams p_;
  reemvs::KinematicModel model_;
};

}  // namespace consumer
