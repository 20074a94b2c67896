// Your own control law in reemvs's closed loop (rendering, perception,
// motors, recording, metrics), from a program linked against the installed
// package: a plain PBVS on the hand task, without joint-limit avoidance and
// without the gaze task, run on a shipped scenario.
//   my_controller SCENARIO.yaml SECONDS
// Prints the status and the true hand error at the start and the end; exits 0
// when the error decreased.
#include <Eigen/QR>
#include <cstdio>
#include <memory>

#include <reemvs/control/hand_task.hpp>
#include <reemvs/run/control_cycle.hpp>
#include <reemvs/run/runner.hpp>
#include <reemvs/scenario/scenario.hpp>

namespace {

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
    return out;
  }

 private:
  reemvs::ControlParams p_;
  reemvs::KinematicModel model_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: my_controller SCENARIO.yaml SECONDS\n");
    return 2;
  }
  reemvs::Scenario s = reemvs::loadScenario(argv[1]);
  s.perception.mode = reemvs::PerceptionMode::Ideal;
  s.stop.duration_s = std::atof(argv[2]);
  reemvs::RunOptions opt;
  opt.controller = [](reemvs::ModelPtr nominal, const reemvs::ControlParams& p) {
    return std::make_unique<PlainPbvs>(std::move(nominal), p);
  };
  const reemvs::RunResult r = reemvs::runScenario(s, opt);
  if (r.trace.empty()) return 1;
  std::printf("status %s after %.1f s: true hand error %.1f mm -> %.1f mm\n", reemvs::toString(r.status), r.sim_time_s,
              1e3 * r.trace.front().true_err_t, 1e3 * r.trace.back().true_err_t);
  return r.trace.back().true_err_t < r.trace.front().true_err_t ? 0 : 1;
}
