#include "reemvs/control/hand_task.hpp"

#include <stdexcept>
#include <string>

#include "reemvs/control/linalg.hpp"
#include "reemvs/control/velocity_scaling.hpp"

namespace reemvs {

MatX handTaskJacobian(const PbvsError& err, const KinematicModel& model, const JointSet& joints) {
  return err.L * model.markerFromHandTwist() * model.handJacobian(joints);
}

HandCommand computeHandCommand(const Pose& mstarMm, const KinematicModel& model, const HandTaskParams& p,
                               const VecX& descent) {
  HandCommand out;
  const int n = p.joints.size();
  const PbvsError err = pbvsError(mstarMm);
  out.e = err.e;
  out.J = handTaskJacobian(err, model, p.joints);
  const MatX Jp = pseudoInverse(out.J);
  out.lambda = gainValue(p.gain, err.e);
  out.qdot_primary = -out.lambda * Jp * err.e;

  out.jla_activation = VecX::Zero(n);
  out.qdot_secondary = VecX::Zero(n);
  if (p.projector.type != ProjectorType::None) {
    const Projector proj = computeProjector(err.e, out.J, Jp, p.projector);
    out.blend = proj.blend;
    VecX q(n), qmin(n), qmax(n);
    for (int k = 0; k < n; ++k) {
      const JointInfo& j = model.robot().joint(p.joints[k]);
      q[k] = model.q()[p.joints[k]];
      qmin[k] = j.lower;
      qmax[k] = j.upper;
    }
    const JlaResult jla = jointLimitAvoidance(q, out.qdot_primary, qmin, qmax, proj.P, p.jla);
    out.qdot_secondary = jla.qdot2;
    out.jla_activation = jla.activation;
  }
  if (descent.size() != 0 && descent.size() != n)
    throw std::invalid_argument("computeHandCommand: descent has " + std::to_string(descent.size()) +
                                " entries for " + std::to_string(n) + " joints");
  if (descent.size() == n) out.qdot_secondary -= descent - Jp * (out.J * descent);
  const ScaledVelocity s = scaleToBounds(out.qdot_primary + out.qdot_secondary, VecX::Constant(n, p.max_velocity));
  out.qdot = s.qdot;
  out.scale = s.factor;
  out.finite = s.finite;
  return out;
}

}  // namespace reemvs
