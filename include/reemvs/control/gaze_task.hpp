#pragma once
// The gaze controller (paper, Sec. III-B): IBVS on the neck joints q_n that
// centres the image of the midpoint of the hand-marker and object-marker
// origins, with feed-forward of the torso and arm motion the hand controller
// commands.
//
//   de/dt = J_n qdot_n + J_t qdot_t + J_h qdot_h (+ de/dt, 0 here)    (eq. 8)
//   qdot_n = J_n^+ (-lambda e - J_t qdot_t - J_h qdot_h)              (eq. 9)
//   J_n = L_e cJ(q_n),  J_t = L_e cJ(q_t),  J_h = -1/2 L_e cJ(q_h)     (eq. 10)
//   e = (x - x*, y - y*),  L_e the point interaction matrix            (eq. 11)
// For J_h, cJ(q_h) is the velocity of the hand-marker *origin* (a point):
// only the translational part of its Jacobian moves the midpoint, so the
// term is -1/2 L_v cRw Jp_m(q_h), with L_v the first three columns of L_e.
#include "reemvs/control/gain.hpp"
#include "reemvs/control/task_params.hpp"
#include "reemvs/core/enum_names.hpp"
#include "reemvs/core/joints.hpp"
#include "reemvs/sim/kinematic_model.hpp"

namespace reemvs {

// The point interaction matrix of eq. 11 at normalised (x, y) and depth Z.
Eigen::Matrix<double, 2, 6> pointInteractionMatrix(double x, double y, double Z);

struct GazeCommand {
  VecX qdot;               // over params.joints, after scaling
  Vec2 e = Vec2::Zero();   // normalised
  Vec2 s = Vec2::Zero();   // current feature (x, y)
  double depth = 0.0;      // Z of the midpoint (m)
  double scale = 1.0;
  bool finite = true;
};

// cPm, cPo: marker origins in the optical frame (from the pose estimates);
// qdot_h over hand_joints: the hand controller's command of this cycle.
GazeCommand computeGazeCommand(const Vec3& cPm, const Vec3& cPo, const KinematicModel& model,
                               const JointSet& hand_joints, const VecX& qdot_h, const GazeTaskParams& params);

}  // namespace reemvs
