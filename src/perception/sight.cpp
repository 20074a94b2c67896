#include "reemvs/perception/sight.hpp"

#include "reemvs/perception/ideal_perception.hpp"
#include "reemvs/perception/observation.hpp"

namespace reemvs {

MarkerSight markerSight(const CameraIntrinsics& K, double side, const Pose& cMx, const IdealPerceptionParams& rules,
                        const OcclusionTest* occlusion, const mjModel& m, const mjData& d, const Vec3& wPc,
                        const Pose& wMx) {
  MarkerSight s;
  if (!(cMx.translation().z() > 0)) {
    s.cause = SightCause::BehindCamera;
  } else if (borderMargin(projectMarkerCorners(K, cMx, side), K.width, K.height) < 0) {
    s.cause = SightCause::OutsideImage;
  } else if (incidenceDeg(cMx) > rules.max_incidence_deg) {
    s.cause = SightCause::BeyondIncidence;
  } else if (projectedMarkerWidth(K, cMx, side) < rules.min_width_px) {
    s.cause = SightCause::TooSmall;
  } else if (const int g = occlusion ? occlusion->occluder(m, d, wPc, wMx) : -1; g >= 0) {
    s.cause = SightCause::Occluded;
    s.occluder_body = m.geom_bodyid[g];
  }
  return s;
}

}  // namespace reemvs
