#include "reemvs/campaign/feasibility.hpp"

#include "reemvs/run/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "reemvs/control/linalg.hpp"
#include "reemvs/core/rng.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/perception/ideal_perception.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/perception/observation.hpp"
#include "reemvs/perception/occlusion.hpp"
#include "reemvs/perception/sight.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/sim/world.hpp"

namespace reemvs {

namespace {
// The share of the run's duration at which the oracle places the
// distractors: just before its end (a presence is [from_s, until_s)).
constexpr double kEndOfRun = 1.0 - 1e-9;
}  // namespace

namespace {

// Damped least squares: the damping (m or rad) and the iteration budget.
constexpr double kDamping = 0.05;
constexpr int kIterations = 300;
// Rng stream of the restarts (the scenario's seed; no other consumer uses it).
constexpr std::uint64_t kRestartStream = 0xFEA5;

struct Box {
  VecX lo, hi;  // every joint's, rad
};

// Each joint's box in truth: where the limit guard lets it go.  The guard
// keeps the reading q + b inside the limits less its margin, so the true
// joint inside them less the margin, shifted by the scenario's true bias b
// (the oracle is the simulator's: it knows b), and never past the limits.
Box jointBox(const Scenario& s, const Robot& robot) {
  Box b{robot.lower(), robot.upper()};
  if (!s.robust.limit_guard.enabled) return b;
  const RobustParams rp = s.robustParams();
  const VecX bias = s.encoderBias();
  for (int j = 0; j < robot.size(); ++j) {
    const double m = rp.guardMargin(robot.joint(j).name, s.isGazeJoint(j));
    b.lo[j] = std::max(robot.lower()[j], robot.lower()[j] + m - bias[j]);
    b.hi[j] = std::min(robot.upper()[j], robot.upper()[j] - m - bias[j]);
    if (b.lo[j] > b.hi[j]) b.lo[j] = b.hi[j] = 0.5 * (b.lo[j] + b.hi[j]);
  }
  return b;
}

// The robot at q, the object where it was placed: positions, the cameras and
// the quantities the site Jacobian needs, nothing else (World::reset would also
// put the object back at the model's pose).
void place(World& w, const VecX& q) {
  w.robot().setJointPositions(w.data(), q);
  mj_kinematics(&w.model(), &w.data());
  mj_comPos(&w.model(), &w.data());
  mj_camlight(&w.model(), &w.data());  // the cameras' poses: not mj_kinematics' work
}

// The hand-marker site's pose error against the goal: translation (m) and theta-u (rad), world frame.
Vec6 poseError(const Pose& goal, const Pose& now) {
  Vec6 e;
  e.head<3>() = goal.translation() - now.translation();
  e.tail<3>() = thetaU(goal.linear() * now.linear().transpose());
  return e;
}

// From q, toward the goal over the hand joints; returns the residual.
Vec6 solveReach(World& w, VecX& q, const std::vector<int>& joints, const Box& box, int site, const Pose& goal) {
  const mjModel& m = w.model();
  std::vector<mjtNum> jacp(3 * static_cast<size_t>(m.nv)), jacr(3 * static_cast<size_t>(m.nv));
  Vec6 e = Vec6::Zero();
  for (int it = 0; it < kIterations; ++it) {
    place(w, q);
    e = poseError(goal, w.siteWorldPose(site));
    if (e.head<3>().norm() < 0.1 * kReachTranslationM && e.tail<3>().norm() < 0.1 * kReachRotationRad) break;
    mj_jacSite(&m, &w.data(), jacp.data(), jacr.data(), site);
    MatX J(6, static_cast<Eigen::Index>(joints.size()));
    for (size_t k = 0; k < joints.size(); ++k) {
      const int dof = w.robot().joint(joints[k]).dof_adr;
      for (int r = 0; r < 3; ++r) {
        J(r, static_cast<Eigen::Index>(k)) = jacp[static_cast<size_t>(r * m.nv + dof)];
        J(r + 3, static_cast<Eigen::Index>(k)) = jacr[static_cast<size_t>(r * m.nv + dof)];
      }
    }
    const VecX dq = dampedLeastSquaresStep(J, e, kDamping);
    for (size_t k = 0; k < joints.size(); ++k) {
      const int j = joints[k];
      q[j] = std::clamp(q[j] + dq[static_cast<Eigen::Index>(k)], box.lo[j], box.hi[j]);
    }
  }
  return e;
}

// Points over a geom of the hand, in its own frame, no farther apart than
// about kObstructionSpacingM (its surface and inside).  A box: a grid over its
// extents.  A cylinder, a capsule or a sphere (a capsule without length):
// layers along its axis, each with rings out to its radius there.  Other types
// (none on REEM's hand): the geom's origin alone.
std::vector<Vec3> geomPoints(int type, const mjtNum* size) {
  const auto steps = [](double half) { return 1 + 2 * static_cast<int>(std::ceil(half / kObstructionSpacingM)); };
  const auto at = [](double half, int k, int n) { return n == 1 ? 0.0 : -half + 2 * half * k / (n - 1); };
  std::vector<Vec3> out;
  switch (type) {
    case mjGEOM_BOX: {
      const int nx = steps(size[0]), ny = steps(size[1]), nz = steps(size[2]);
      for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
          for (int k = 0; k < nz; ++k) out.emplace_back(at(size[0], i, nx), at(size[1], j, ny), at(size[2], k, nz));
      break;
    }
    case mjGEOM_CAPSULE:
    case mjGEOM_CYLINDER:
    case mjGEOM_SPHERE: {
      const double r = size[0];
      const double shaft = type == mjGEOM_SPHERE ? 0.0 : size[1];
      const double half = shaft + (type == mjGEOM_CYLINDER ? 0.0 : r);
      const int nz = steps(half);
      for (int k = 0; k < nz; ++k) {
        const double z = at(half, k, nz);
        const double beyond = std::max(0.0, std::abs(z) - shaft);  // into a cap
        const double rho = type == mjGEOM_CYLINDER ? r : std::sqrt(std::max(0.0, r * r - beyond * beyond));
        out.emplace_back(0, 0, z);
        const int rings = static_cast<int>(std::ceil(rho / kObstructionSpacingM));
        for (int ring = 1; ring <= rings; ++ring) {
          const double radius = rho * ring / rings;
          const int around = std::max(6, static_cast<int>(std::ceil(2 * M_PI * radius / kObstructionSpacingM)));
          for (int a = 0; a < around; ++a)
            out.emplace_back(radius * std::cos(2 * M_PI * a / around), radius * std::sin(2 * M_PI * a / around), z);
        }
      }
      break;
    }
    default:
      out.emplace_back(0, 0, 0);
      break;
  }
  return out;
}

// Is the point p (the geom's frame) inside a box or cylinder of these sizes?
bool inside(int type, const mjtNum* size, const Vec3& p) {
  if (type == mjGEOM_BOX) return std::abs(p.x()) < size[0] && std::abs(p.y()) < size[1] && std::abs(p.z()) < size[2];
  if (type == mjGEOM_CYLINDER) return p.head<2>().squaredNorm() < size[0] * size[0] && std::abs(p.z()) < size[1];
  return false;
}

// The first distractor (its slot's name) that the hand, put at the goal,
// passes through: the geoms of the hand marker's body and of the bodies fixed
// to it, moved rigidly from where they are (w placed) to where the goal puts
// them, their points tested against each distractor's shape.  "" when none.
std::string handObstructedBy(const World& w, int hand_site, const Pose& goal) {
  const mjModel& m = w.model();
  const mjData& d = w.data();
  const int hand_body = m.site_bodyid[hand_site];
  // The hand marker set's other plates are on the hand only where they are
  // shown (perception.hand_markers: set puts them in the primary plate's group).
  const std::vector<int> extra_plates = extraHandPlates(m);
  const int shown_group = m.geom_group[requireId(m, mjOBJ_GEOM, handMarkerSpec(m).plate_geom)];
  const auto absent = [&](int g) {
    return std::find(extra_plates.begin(), extra_plates.end(), g) != extra_plates.end() && m.geom_group[g] != shown_group;
  };
  const auto fixedToHand = [&](int b) {
    for (; b != hand_body; b = m.body_parentid[b])
      if (b == 0 || m.body_jntnum[b] > 0) return false;
    return true;
  };
  const Pose move = goal * w.siteWorldPose(hand_site).inverse();  // the hand now -> the hand at the goal
  std::vector<Vec3> points;                                        // world, at the goal
  for (int g = 0; g < m.ngeom; ++g) {
    if (!fixedToHand(m.geom_bodyid[g]) || absent(g)) continue;
    const Pose at = move * poseFromMujoco(d.geom_xpos + 3 * g, d.geom_xmat + 9 * g);
    for (const Vec3& p : geomPoints(m.geom_type[g], m.geom_size + 3 * g)) points.push_back(at * p);
  }
  for (int k = 0; k < distractorSlots(m); ++k) {
    const std::string slot = distractorSlotName(k);
    const int shape = mj_name2id(&m, mjOBJ_GEOM, (slot + "_shape").c_str());
    if (shape < 0) continue;
    const Pose to_shape = poseFromMujoco(d.geom_xpos + 3 * shape, d.geom_xmat + 9 * shape).inverse();
    for (const Vec3& p : points)
      if (inside(m.geom_type[shape], m.geom_size + 3 * shape, to_shape * p)) return slot;
  }
  return "";
}

}  // namespace

Feasibility checkFeasibility(const Scenario& s, const mjModel& compiled) {
  const ModelPtr model = trueWorldModel(compiled, s);
  World w(model);
  const mjModel& m = *model;
  const Box box = jointBox(s, w.robot());
  const std::vector<int> hand(s.hand.params.joints.indices().begin(), s.hand.params.joints.indices().end());
  const std::vector<int> neck(s.gaze.params.joints.indices().begin(), s.gaze.params.joints.indices().end());
  const HandMarkerSet hand_set = handMarkers(m, s.perception.hand_markers);
  const MarkerSpec object = objectMarkerSpec(m);
  const int hand_site = requireId(m, mjOBJ_SITE, hand_set.primary().site);
  const int object_site = requireId(m, mjOBJ_SITE, object.site);
  const int cam = requireId(m, mjOBJ_CAMERA, s.camera.name);
  const CameraIntrinsics K = intrinsicsFromModel(m, cam, s.camera.width, s.camera.height);
  // The built-in ArUco does not use a member of a set seen beyond its gate
  // (aruco_perception.hpp), so neither does the view test: gate_deg, each
  // member's (no gate but ArUco's).
  const bool set_gate = s.perception.mode == PerceptionMode::Aruco && hand_set.members.size() > 1;
  std::vector<double> gate_deg(hand_set.members.size(), std::numeric_limits<double>::infinity());
  if (set_gate)
    for (size_t k = 0; k < gate_deg.size(); ++k) gate_deg[k] = memberGateDeg(hand_set, k, s.perception.set_plate_gate_deg);
  std::vector<OcclusionTest> hand_occlusion;
  for (const HandMarker& h : hand_set.members) hand_occlusion.emplace_back(m, h.spec);
  const OcclusionTest object_occlusion(m, object);

  VecX q0 = s.initialQ().cwiseMax(box.lo).cwiseMin(box.hi);
  w.reset(q0);
  w.setObjectPose(s.objectPose());
  // The distractors as they stand at the run's end, where the goal is judged.
  w.setMocapSchedule(distractorSchedule(m, s));
  w.showMocapScheduleAt(s.stop.duration_s * kEndOfRun);
  const Pose goal = w.siteWorldPose(object_site) * s.goal();
  const std::string obstruction = handObstructedBy(w, hand_site, goal);
  if (!obstruction.empty()) {
    Feasibility f;
    f.feasible = false;
    f.reason = kReasonObstructed;
    f.detail = "the hand at the goal passes through " + obstruction +
               " (the simulated distractors are never touched; a real hand could not be there)";
    f.reach_error_t_m = f.reach_error_r_rad = std::numeric_limits<double>::quiet_NaN();  // not searched: null in metrics.json
    f.q = VecX();
    return f;
  }

  // A marker is seen when the sight rules pass and its corners are inside the image with the margin.
  const auto seen = [&](const Pose& wMc, const MarkerSpec& spec, const Pose& wMx, const OcclusionTest& occ) {
    const Pose cMx = wMc.inverse() * wMx;
    if (markerSight(K, spec.side, cMx, s.perception.ideal, &occ, m, w.data(), wMc.translation(), wMx).cause !=
        SightCause::InView)
      return false;
    return borderMargin(projectMarkerCorners(K, cMx, spec.side), K.width, K.height) >= kViewMarginPx;
  };
  // The first neck pose of the grid that sees both markers with the hand joints at q.
  const auto viewFrom = [&](VecX& q) {
    if (neck.size() != 2) return false;
    for (double a = box.lo[neck[0]]; a <= box.hi[neck[0]] + 1e-12; a += kNeckGridStepRad)
      for (double b = box.lo[neck[1]]; b <= box.hi[neck[1]] + 1e-12; b += kNeckGridStepRad) {
        q[neck[0]] = a, q[neck[1]] = b;
        place(w, q);
        const Pose wMc = opticalCameraPose(w.data(), cam);
        if (!seen(wMc, object, w.siteWorldPose(object_site), object_occlusion)) continue;
        const Pose wMm = w.siteWorldPose(hand_site);
        for (size_t k = 0; k < hand_set.members.size(); ++k) {
          const Pose wMx = wMm * hand_set.members[k].mMx;
          if (incidenceDeg(wMc.inverse() * wMx) > gate_deg[k]) continue;
          if (seen(wMc, hand_set.members[k].spec, wMx, hand_occlusion[k])) return true;
        }
      }
    return false;
  };

  Feasibility f;
  Rng rng(s.seed, kRestartStream);
  double best = 1e300;
  bool reached_any = false;
  for (int start = 0; start <= kRestarts; ++start) {
    VecX q = q0;
    if (start > 0)
      for (int j : hand) q[j] = box.lo[j] + (box.hi[j] - box.lo[j]) * rng.uniform();
    const Vec6 e = solveReach(w, q, hand, box, hand_site, goal);
    const double score = e.head<3>().norm() / kReachTranslationM + e.tail<3>().norm() / kReachRotationRad;
    if (score < best) {
      best = score;
      f.reach_error_t_m = e.head<3>().norm();
      f.reach_error_r_rad = e.tail<3>().norm();
      f.q = q;
    }
    if (e.head<3>().norm() < kReachTranslationM && e.tail<3>().norm() < kReachRotationRad) {
      reached_any = true;
      if (viewFrom(q)) {
        f.q = q;
        f.reach_error_t_m = e.head<3>().norm();
        f.reach_error_r_rad = e.tail<3>().norm();
        return f;
      }
    }
  }
  char buf[320];
  f.feasible = false;
  if (!reached_any) {
    f.reason = "unreachable";
    std::snprintf(buf, sizeof buf,
                  "no configuration of the hand task's joints inside their limits less the guard's margins puts the "
                  "hand at the goal: the closest found is %.1f mm / %.2f deg from it (%d starts)",
                  1e3 * f.reach_error_t_m, f.reach_error_r_rad * 180 / M_PI, kRestarts + 1);
  } else {
    f.reason = "not_in_view";
    std::snprintf(buf, sizeof buf,
                  "the hand reaches the goal, but from no neck pose inside its limits less the guard's margins are "
                  "both markers in the image (%.0f px inside, within the sight rules%s)",
                  kViewMarginPx, set_gate ? "; a hand set member within ArUco's set gate" : "");
  }
  f.detail = buf;
  return f;
}

}  // namespace reemvs
