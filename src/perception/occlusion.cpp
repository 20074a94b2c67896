#include "reemvs/perception/occlusion.hpp"

#include <algorithm>

#include "reemvs/sim/mujoco.hpp"

namespace reemvs {

OcclusionTest::OcclusionTest(const mjModel& m, const MarkerSpec& marker)
    : plate_geom_(requireId(m, mjOBJ_GEOM, marker.plate_geom)), side_(marker.side) {
  constexpr int kRenderedGroups = 3;  // mjvOption's default geomgroup shows groups 0, 1 and 2
  for (int g = 0; g < m.ngeom; ++g)
    if (g != plate_geom_ && m.geom_group[g] >= 0 && m.geom_group[g] < kRenderedGroups && m.geom_type[g] != mjGEOM_MESH &&
        m.geom_type[g] != mjGEOM_HFIELD)
      geoms_.push_back(g);
  // The centre, the corners just inside (kCornerInset), and the middle of each
  // other module of the black border.
  const double module = side_ / kMarkerModules, ring = (kMarkerModules - 1) * module / 2, corner = kCornerInset * side_ / 2;
  points_ = {{0.0, 0.0}, {-corner, corner}, {corner, corner}, {corner, -corner}, {-corner, -corner}};
  for (int i = 1; i < kMarkerModules - 1; ++i) {
    const double a = -ring + i * module;
    points_.insert(points_.end(), {{a, ring}, {a, -ring}, {ring, a}, {-ring, a}});
  }
}

bool OcclusionTest::hidden(const mjModel& m, const mjData& d, const Vec3& wPc, const Pose& wMx) const {
  return occluder(m, d, wPc, wMx) >= 0;
}

int OcclusionTest::occluder(const mjModel& m, const mjData& d, const Vec3& wPc, const Pose& wMx) const {
  return firstOccluder(m, d, geoms_, m.geom_bodyid[plate_geom_], wPc, wMx, points_);
}

int OcclusionTest::firstOccluder(const mjModel& m, const mjData& d, const std::vector<int>& geoms, int own_body,
                                 const Vec3& wPc, const Pose& wMx, const std::vector<Vec2>& points) {
  for (const Vec2& p : points) {
    const Vec3 target = wMx * Vec3(p.x(), p.y(), 0);
    const Vec3 ray = target - wPc;
    const double dist = ray.norm();
    if (dist < 1e-9) continue;
    const Vec3 dir = ray / dist;
    for (int g : geoms) {
      // Cull by the geom's bounding sphere against the segment camera -> point.
      const Vec3 c(d.geom_xpos[3 * g], d.geom_xpos[3 * g + 1], d.geom_xpos[3 * g + 2]);
      const double along = std::clamp((c - wPc).dot(dir), 0.0, dist);
      if ((wPc + along * dir - c).norm() > m.geom_rbound[g] && m.geom_rbound[g] > 0) continue;
      const mjtNum hit = mju_rayGeom(d.geom_xpos + 3 * g, d.geom_xmat + 9 * g, m.geom_size + 3 * g, wPc.data(), dir.data(),
                                     m.geom_type[g]);
      const double tolerance = m.geom_bodyid[g] == own_body ? kToleranceM : kOtherBodyToleranceM;
      if (hit >= 0 && hit < dist - tolerance) return g;  // something in front of the marker
    }
  }
  return -1;
}

}  // namespace reemvs
