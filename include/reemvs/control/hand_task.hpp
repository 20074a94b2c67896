#pragma once
// The hand controller (paper, Sec. III-A): PBVS on the hand marker, on the
// joints q_h (torso + right arm by default), with joint-limit avoidance through
// a projection operator and velocity scaling.
//
//   qdot_h = -lambda J_h^+ e + P_lambda g                            (eq. 5)
//   e, L_e from eq. 6;  J_h = L_e mV_h hJ(q_h)                       (eq. 7)
//   P_lambda from eq. 4 (or P_e, or none); g from jointLimitAvoidance
//   then scaleToBounds (Sec. IV)
// Inputs: m*Mm (from vision or from the kinematic model) and the nominal
// kinematic model at q_meas.  Nothing here sees the true world.
#include "reemvs/control/gain.hpp"
#include "reemvs/control/task_params.hpp"
#include "reemvs/control/joint_limit_avoidance.hpp"
#include "reemvs/control/pbvs.hpp"
#include "reemvs/control/projectors.hpp"
#include "reemvs/core/joints.hpp"
#include "reemvs/sim/kinematic_model.hpp"

namespace reemvs {

struct HandCommand {
  VecX qdot;            // over params.joints, after scaling
  VecX qdot_primary;    // -lambda J^+ e, before scaling
  VecX qdot_secondary;  // P g, before scaling
  Vec6 e = Vec6::Zero();
  MatX J;               // J_h (6 x n)
  double lambda = 0.0;
  double blend = 0.0;   // lbar(||e||) of eq. 4
  VecX jla_activation;  // per joint of params.joints
  double scale = 1.0;   // velocity-scaling factor
  bool finite = true;   // false: a non-finite value appeared; qdot is then zero
};

// J_h of eq. 7 at the model's current configuration.
MatX handTaskJacobian(const PbvsError& err, const KinematicModel& model, const JointSet& joints);

// `descent`, when given (one per joint of params.joints): a secondary
// task's gradient, scaled by its gain; -(I - J^+ J) descent is added to the
// secondary command, in the hand task's exact null space (hand_view.hpp).
HandCommand computeHandCommand(const Pose& mstarMm, const KinematicModel& model, const HandTaskParams& params,
                               const VecX& descent = VecX());

}  // namespace reemvs
