#pragma once
// Position-based visual servoing of the hand marker (paper, Sec. III-A).
//
//   m*Mm = (oMm*)^-1 (cMo)^-1 cMm                                 (Sec. III-A)
//   e = (m*t_m, m*thetau_m),   L_e = [m*R_m  0; 0  L_thetau]        (eq. 6)
//   L_thetau = I + theta/2 [u]x + (1 - sinc(theta)/sinc^2(theta/2)) [u]x^2
// The paper prints -theta/2 in eq. 6.  For e = thetau(m*Rm) and the twist of
// {m} expressed in {m}, the derivative has +theta/2: checked by central
// differences (tests/control) and against ViSP's vpFeatureThetaU(cdRc).
//   J_h = L_e mV_h hJ(q_h)                                         (eq. 7)
// L_e maps the twist of {m} expressed in {m} to de/dt (the goal is fixed to
// the static object).  No minus sign: the features are in {m}, not in {c}.
#include "reemvs/core/pose.hpp"

namespace reemvs {

struct PbvsError {
  Vec6 e;         // (m*t_m [m], m*thetau_m [rad])
  Mat6 L;         // eq. 6
  Pose mstarMm;   // the relative pose the error was taken from
};

// m*Mm from the goal and the two marker poses.
Pose relativeToGoal(const Pose& oMmstar, const Pose& cMo, const Pose& cMm);

// L_thetau of eq. 6 for an axis-angle vector theta*u.
Mat3 thetaUInteraction(const Vec3& tu);

// e and L_e of eq. 6 from m*Mm.
PbvsError pbvsError(const Pose& mstarMm);

}  // namespace reemvs
