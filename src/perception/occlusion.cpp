#include "reemvs/perception/occlusion.hpp"

#include "reemvs/sim/mujoco.hpp"

namespace reemvs {

OcclusionTest::OcclusionTest(const mjModel& m, const MarkerSpec& marker)
    : plate_geom_(requireId(m, mjOBJ_GEOM, marker.plate_geom)), side_(marker.side) {}

bool OcclusionTest::hidden(const mjModel& m, const mjData& d, const Vec3& wPc, const Pose& wMx) const {
  static const mjtByte kRenderedGroups[mjNGROUP] = {1, 1, 1, 0, 0, 0};  // mjvOption's default geomgroup
  const double h = kInset * side_ / 2;
  const double pts[9][2] = {{0, 0}, {-h, h}, {h, h}, {h, -h}, {-h, -h}, {0, h}, {h, 0}, {0, -h}, {-h, 0}};
  for (const auto& p : pts) {
    const Vec3 target = wMx * Vec3(p[0], p[1], 0);
    const Vec3 ray = target - wPc;
    const double dist = ray.norm();
    if (dist < 1e-9) continue;
    const Vec3 dir = ray / dist;
    int geom = -1;
    // The first geom on the ray: the plate itself, or something in front of it
    // (the hand's own fingers and thumb included).
    const mjtNum hit = mj_ray(&m, &d, wPc.data(), dir.data(), kRenderedGroups, 1, -1, &geom);
    if (hit >= 0 && geom != plate_geom_ && hit < dist - kToleranceM) return true;
  }
  return false;
}

}  // namespace reemvs
