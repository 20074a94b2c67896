#include "reemvs/perception/marker_layout.hpp"

#include <cmath>

#include "reemvs/core/errors.hpp"
#include "reemvs/sim/mujoco.hpp"

namespace reemvs {

cv::Ptr<cv::aruco::Dictionary> markerDictionary() { return cv::aruco::getPredefinedDictionary(kMarkerDictionary); }

cv::Mat makeMarkerTexture(int id) {
  const int marker_px = kMarkerModules * kTexturePixelsPerModule;
  const int border_px = kQuietZoneModules * kTexturePixelsPerModule;
  cv::Mat marker;
  cv::aruco::drawMarker(markerDictionary(), id, marker_px, marker, 1);
  cv::Mat plate(marker_px + 2 * border_px, marker_px + 2 * border_px, CV_8UC1, cv::Scalar(255));
  marker.copyTo(plate(cv::Rect(border_px, border_px, marker_px, marker_px)));
  return plate;
}

std::string markerTextureFile(int id) { return "aruco_" + std::to_string(id) + ".png"; }

double markerSideFromModel(const mjModel& m, const std::string& plate_geom) {
  const int g = requireId(m, mjOBJ_GEOM, plate_geom);
  if (m.geom_type[g] != mjGEOM_BOX) throw ModelError("marker plate '" + plate_geom + "' is not a box");
  const double hx = m.geom_size[3 * g], hy = m.geom_size[3 * g + 1];
  if (std::abs(hx - hy) > 1e-9) throw ModelError("marker plate '" + plate_geom + "' is not square");
  return 2.0 * hx * kBlackSquareShare;
}

MarkerSpec handMarkerSpec(const mjModel& m) {
  return {kHandMarkerId, "hand_marker", "hand_marker_plate", markerSideFromModel(m, "hand_marker_plate")};
}
MarkerSpec objectMarkerSpec(const mjModel& m) {
  return {kObjectMarkerId, "object_marker", "object_marker_plate", markerSideFromModel(m, "object_marker_plate")};
}

}  // namespace reemvs
