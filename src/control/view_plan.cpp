#include "reemvs/control/view_plan.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "reemvs/control/gaze_task.hpp"
#include "reemvs/control/hand_view.hpp"
#include "reemvs/control/linalg.hpp"
#include "reemvs/core/measured_joints.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/perception/observation.hpp"
#include "reemvs/perception/occlusion.hpp"

namespace reemvs {

namespace {
// Damped least squares: the damping (m or rad), the largest step a joint
// takes in one iteration (rad), and the iteration budget per start.
constexpr double kDamping = 0.05;
// The step bound keeps a start far from the goal from overshooting into the
// box's faces; 150 iterations reach a goal within kPlanReachM from any start
// of the shipped scenarios that reaches it at all (45-52 of the 58 on
// hard.yaml's draws 4, 13, 17).
constexpr double kMaxStepRad = 0.3;
constexpr int kIterations = 150;
// The cost's weight on the distance from the current configuration (per
// rad): between two views within a degree or so, the nearer configuration.
constexpr double kNearWeight = 0.02;
// The occlusion test's grid of rays per marker (5 x 5: points 2.6 cm apart
// over a hand face's square with its quiet zone, 3.3 cm over the lid's
// grown one; finer than the forearm's 9 cm width).
constexpr int kHiddenGrid = 5;
// A marker's black square grown by its white quiet zone (marker_layout.hpp).
constexpr double kQuietZoneGrowth = 1.0 / kBlackSquareShare;

}  // namespace

bool reachGoal(KinematicModel& model, VecX& q, const ViewPlanQuery& query) {
  const Pose target = query.wMm_goal * query.offset.inverse();
  const int n = query.joints.size();
  for (int it = 0; it < kIterations; ++it) {
    model.update(MeasuredJoints::fromReadings(q, 0));
    const Pose mMg = model.handMarkerPose().inverse() * target;
    Vec6 e;
    e.head<3>() = mMg.translation();
    e.tail<3>() = thetaU(mMg.linear());
    if (e.head<3>().norm() < kPlanReachM && e.tail<3>().norm() < kPlanReachRad) return true;
    const MatX J = model.markerFromHandTwist() * model.handJacobian(query.joints);
    VecX dq = dampedLeastSquaresStep(J, e, kDamping);
    const double biggest = dq.cwiseAbs().maxCoeff();
    if (!std::isfinite(biggest)) return false;
    if (biggest > kMaxStepRad) dq *= kMaxStepRad / biggest;
    for (int k = 0; k < n; ++k) {
      const int j = query.joints[k];
      q[j] = std::clamp(q[j] + dq[k], query.lo[j], query.hi[j]);
    }
  }
  return false;
}

namespace {

// The neck turned (Gauss-Newton on eq. 11's point, inside its box) until
// `point` is seen where the gaze task puts it (gaze_desired: the image's
// centre by default); the model is left at the result.
constexpr int kPointIterations = 20;  // Gauss-Newton on two joints: converged in a few (the residual test ends it)
constexpr double kInFrontM = 1e-6;    // a point this close to the camera's plane (or behind it) cannot be pointed at
constexpr double kPointedRad = 1e-4;  // normalised image units: 0.05 px at the head camera's 460 px focal
void pointAt(KinematicModel& model, VecX& q, const ViewPlanQuery& query, const Vec3& point) {
  for (int it = 0; it < kPointIterations; ++it) {
    model.update(MeasuredJoints::fromReadings(q, 0));
    const Vec3 cP = model.cameraPose().inverse() * point;
    if (!(cP.z() > kInFrontM)) return;
    const Vec2 s(cP.x() / cP.z(), cP.y() / cP.z());
    const Vec2 e = s - query.gaze_desired;
    if (e.norm() < kPointedRad) return;
    const MatX J = pointInteractionMatrix(s.x(), s.y(), cP.z()) * model.cameraJacobian(query.neck);
    const VecX dq = -(pseudoInverse(J) * e);
    if (!dq.allFinite()) return;
    for (int k = 0; k < query.neck.size(); ++k) {
      const int j = query.neck[k];
      q[j] = std::clamp(q[j] + std::clamp(dq[k], -kMaxStepRad, kMaxStepRad), query.lo[j], query.hi[j]);
    }
  }
  model.update(MeasuredJoints::fromReadings(q, 0));
}

// A point at wP inside the image by margin_px, from the camera at wMc.
bool inImage(const Pose& wMc, const Vec3& wP, const ViewPlanQuery& query) {
  const Vec3 cP = wMc.inverse() * wP;
  if (!(cP.z() > 0)) return false;
  const Vec2 px = query.K.project(cP);
  return px.x() >= query.margin_px && px.x() <= query.K.width - query.margin_px && px.y() >= query.margin_px &&
         px.y() <= query.K.height - query.margin_px;
}

// The radical inverse of i in base b: the Halton sequence's coordinate.
double halton(int i, int b) {
  double f = 1, r = 0;
  for (; i > 0; i /= b) {
    f /= b;
    r += f * (i % b);
  }
  return r;
}
constexpr std::array<int, 11> kPrimes = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31};

// The robot's own primitive geoms that the camera renders (groups 0-2):
// those of the bodies with the hand's root.
std::vector<int> robotGeoms(const mjModel& m, int hand_site) {
  const int root = m.body_rootid[m.site_bodyid[hand_site]];
  std::vector<int> geoms;
  for (int g = 0; g < m.ngeom; ++g) {
    const int type = m.geom_type[g];
    if (m.body_rootid[m.geom_bodyid[g]] != root || m.geom_group[g] > 2 || m.geom_rgba[4 * g + 3] == 0) continue;
    if (type == mjGEOM_PLANE || type == mjGEOM_HFIELD || type == mjGEOM_MESH) continue;
    geoms.push_back(g);
  }
  return geoms;
}

// The points a marker of side `side` is tested at.  Inset: its centre and
// the four corners of OcclusionTest's inset square (what this image's
// detector needs: ArUco's polygon fit absorbs a clipped corner).  Whole: a
// kHiddenGrid x kHiddenGrid grid over its square grown by the quiet zone and
// by clearance_m on each side (the whole quad clear, with room for the
// model's error).  The centre alone for a side of 0.
std::vector<Vec2> insetPoints(double side) {
  const double h = 0.5 * OcclusionTest::kCornerInset * side;
  if (side <= 0) return {Vec2::Zero()};
  return {{0, 0}, {h, h}, {-h, h}, {-h, -h}, {h, -h}};
}
std::vector<Vec2> wholePoints(double side, double clearance_m) {
  if (side <= 0) return {Vec2::Zero()};
  const double h = 0.5 * side * kQuietZoneGrowth + clearance_m;
  std::vector<Vec2> points;
  for (int a = 0; a < kHiddenGrid; ++a)
    for (int b = 0; b < kHiddenGrid; ++b)
      points.emplace_back(-h + 2 * h * a / (kHiddenGrid - 1), -h + 2 * h * b / (kHiddenGrid - 1));
  return points;
}

// A marker's two point sets, made once per plan.
struct MarkerPoints {
  std::vector<Vec2> inset, whole;
  MarkerPoints(double side, double clearance_m) : inset(insetPoints(side)), whole(wholePoints(side, clearance_m)) {}
};

// How clear a marker is of the robot's body: 2 hidden (at one of its inset
// points, which the grid does not contain), 1 clear only at its inset
// points, 0 whole (its grid too).  own_body: the marker's body (the hand's,
// whose own geoms hide a point only beyond OcclusionTest::kToleranceM before
// the marker), or -1 (the object marker: every robot geom in front hides it).
int hiddenTier(const mjModel& m, const mjData& d, const std::vector<int>& geoms, const Vec3& c, const Pose& wMx,
               const MarkerPoints& points, int own_body) {
  if (OcclusionTest::firstOccluder(m, d, geoms, own_body, c, wMx, points.inset) >= 0) return 2;
  return OcclusionTest::firstOccluder(m, d, geoms, own_body, c, wMx, points.whole) >= 0 ? 1 : 0;
}

}  // namespace

ViewPlan planView(KinematicModel& scratch, const VecX& q_now, const ViewPlanQuery& query) {
  ViewPlan best;
  // The starts: the configuration now, then the torso's joints over a grid of their box.
  std::vector<int> torso;
  const JointSet torso_joints = JointSet::torso();
  for (int j : torso_joints.indices())
    if (query.joints.contains(j)) torso.push_back(j);
  std::vector<VecX> starts{q_now};
  const int cells = static_cast<int>(std::pow(kPlanTorsoSteps, static_cast<double>(torso.size())));
  for (int c = 0; c < cells; ++c) {
    VecX q = q_now;
    int rest = c;
    for (int j : torso) {
      const int step = rest % kPlanTorsoSteps;
      rest /= kPlanTorsoSteps;
      q[j] = query.lo[j] + (query.hi[j] - query.lo[j]) * (step + 0.5) / kPlanTorsoSteps;
    }
    starts.push_back(q);
  }
  // And every planned joint over its box, at the points of a Halton sequence
  // (deterministic: the same starts in every run).
  for (int c = 1; c <= kPlanSpreadStarts; ++c) {
    VecX q = q_now;
    for (int k = 0; k < query.joints.size(); ++k) {
      const int j = query.joints[k];
      q[j] = query.lo[j] + (query.hi[j] - query.lo[j]) * halton(c, kPrimes[k % kPrimes.size()]);
    }
    starts.push_back(q);
  }
  const std::vector<int> geoms = robotGeoms(scratch.model(), scratch.markerSite());
  const int hand_body = scratch.model().site_bodyid[scratch.markerSite()];
  const MarkerPoints object_points(query.object_side_m, kPlanClearanceM);
  std::vector<MarkerPoints> face_points;
  for (size_t k = 0; k < query.faces.size(); ++k)
    face_points.emplace_back(k < query.face_sides_m.size() ? query.face_sides_m[k] : 0.0, 0.0);
  double best_cost = 1e300;
  for (VecX q : starts) {
    for (int k = 0; k < query.joints.size(); ++k) {
      const int j = query.joints[k];
      q[j] = std::clamp(q[j], query.lo[j], query.hi[j]);
    }
    if (!reachGoal(scratch, q, query)) continue;
    ++best.reached;
    pointAt(scratch, q, query, 0.5 * (query.wMm_goal.translation() + query.wMo.translation()));
    const Pose wMc = scratch.cameraPose();
    if (!inImage(wMc, query.wMm_goal.translation(), query) || !inImage(wMc, query.wMo.translation(), query)) continue;
    const Vec3 c = wMc.translation();
    const auto near = [&](const Vec3& r) { return (c - r).norm() < query.refuted_radius_m; };
    if (std::any_of(query.refuted_cameras.begin(), query.refuted_cameras.end(), near)) continue;
    const Pose cMw = wMc.inverse();
    const auto incidence = [&cMw](const Pose& wMx) { return incidenceDeg(cMw * wMx) * M_PI / 180.0; };
    const mjModel& m = scratch.model();
    const mjData& d = scratch.data();
    const double object = incidence(query.wMo);
    if (object >= M_PI / 2) continue;
    const int object_tier = hiddenTier(m, d, geoms, c, query.wMo, object_points, -1);
    if (object_tier == 2) continue;
    // The faces as the model places them (the model's hand is where the plan
    // put it); a face clear only at its inset points counts kPlanPartlyHiddenRad
    // farther from the camera, and each face counts against its own gate.
    const Pose wMm_model = scratch.handMarkerPose();
    double hand = M_PI, hand_incidence = M_PI;
    int hand_face = -1;
    for (size_t k = 0; k < query.faces.size(); ++k) {
      const int tier = hiddenTier(m, d, geoms, c, wMm_model * query.faces[k], face_points[k], hand_body);
      if (tier == 2) continue;
      const double face = incidence(query.wMm_goal * query.faces[k]);
      if (face >= M_PI / 2) continue;
      const double counted = face + gateShortfallRad(query.face_gates_rad, k) + tier * kPlanPartlyHiddenRad;
      if (counted < hand) {
        hand = counted;
        hand_incidence = face;
        hand_face = static_cast<int>(k);
      }
    }
    if (hand_incidence >= M_PI / 2) continue;
    double moved = 0, jla = 0;
    for (int j : query.joints.indices()) {
      moved += std::abs(q[j] - q_now[j]);
      if (query.jla) {
        const JointInfo& info = scratch.robot().joint(j);
        jla += jlaActivation(q[j], info.lower, info.upper, *query.jla);
      }
    }
    const double cost = hand + std::max(0.0, object - kPlanObjectFreeRad) + object_tier * kPlanPartlyHiddenRad +
                        kPlanJlaRad * jla + kNearWeight * moved;
    if (cost < best_cost) {
      best_cost = cost;
      best.found = true;
      best.q = q;
      best.hand_incidence_rad = hand_incidence;
      best.hand_face = hand_face;
      best.camera = c;
      best.object_incidence_rad = object;
    }
  }
  return best;
}

}  // namespace reemvs
