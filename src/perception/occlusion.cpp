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
}

bool OcclusionTest::hidden(const mjModel& m, const mjData& d, const Vec3& wPc, const Pose& wMx) const {
  const double h = kInset * side_ / 2;
  const double pts[9][2] = {{0, 0}, {-h, h}, {h, h}, {h, -h}, {-h, -h}, {0, h}, {h, 0}, {0, -h}, {-h, 0}};
  for (const auto& p : pts) {
    const Vec3 target = wMx * Vec3(p[0], p[1], 0);
    const Vec3 ray = target - wPc;
    const double dist = ray.norm();
    if (dist < 1e-9) continue;
    const Vec3 dir = ray / dist;
    for (int g : geoms_) {
      // Cull by the geom's bounding sphere against the segment camera -> point.
      const Vec3 c(d.geom_xpos[3 * g], d.geom_xpos[3 * g + 1], d.geom_xpos[3 * g + 2]);
      const double along = std::clamp((c - wPc).dot(dir), 0.0, dist);
      if ((wPc + along * dir - c).norm() > m.geom_rbound[g] && m.geom_rbound[g] > 0) continue;
      const mjtNum hit = mju_rayGeom(d.geom_xpos + 3 * g, d.geom_xmat + 9 * g, m.geom_size + 3 * g, wPc.data(), dir.data(),
                                     m.geom_type[g]);
      if (hit >= 0 && hit < dist - kToleranceM) return true;  // something in front of the marker
    }
  }
  return false;
}

}  // namespace reemvs
