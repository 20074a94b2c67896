#include "reemvs/perception/marker_layout.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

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

int textureMarkerId(const mjModel& m, const std::string& plate_geom) {
  const int g = mj_name2id(&m, mjOBJ_GEOM, plate_geom.c_str());
  if (g < 0 || m.geom_matid[g] < 0) return -1;
  const int tex = m.mat_texid[m.geom_matid[g]];
  if (tex < 0) return -1;
  const cv::Mat rgb(m.tex_height[tex], m.tex_width[tex], CV_8UC3, m.tex_rgb + m.tex_adr[tex]);
  cv::Mat grey, padded;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  cv::copyMakeBorder(grey, padded, 16, 16, 16, 16, cv::BORDER_CONSTANT, cv::Scalar(255));
  std::vector<int> ids;
  std::vector<std::vector<cv::Point2f>> corners;
  cv::aruco::detectMarkers(padded, markerDictionary(), corners, ids);
  if (ids.empty()) {  // the texture may be mirrored as MuJoCo maps it: try the flips
    for (int flip : {0, 1, -1}) {
      cv::Mat f;
      cv::flip(padded, f, flip);
      cv::aruco::detectMarkers(f, markerDictionary(), corners, ids);
      if (!ids.empty()) break;
    }
  }
  return ids.size() == 1 ? ids.front() : -1;
}

double memberGateDeg(const HandMarkerSet& set, size_t k, double plate_gate_deg) {
  if (set.members.size() <= 1) return 90.0;
  // A member whose black square is the primary's size (to the plate geom's
  // float rounding) has the plates' gate.
  constexpr double kSameSideM = 1e-6;
  return set.members.at(k).spec.side >= set.primary().side - kSameSideM ? plate_gate_deg : kSetMemberGateDeg;
}

int HandMarkerSet::find(int id) const {
  for (size_t k = 0; k < members.size(); ++k)
    if (members[k].spec.id == id) return static_cast<int>(k);
  return -1;
}

namespace {
Pose siteInBody(const mjModel& m, int site) {
  const mjtNum* q = m.site_quat + 4 * site;
  const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  return makePose(quat.normalized().toRotationMatrix(), Vec3(m.site_pos[3 * site], m.site_pos[3 * site + 1], m.site_pos[3 * site + 2]));
}
std::string setSiteName(int k) { return "hand_marker_" + std::to_string(k); }
}  // namespace

HandMarkerSet handMarkers(const mjModel& m, HandMarkers which) {
  HandMarkerSet set(handMarkerSpec(m));
  if (which == HandMarkers::Plate) return set;
  const int primary = requireId(m, mjOBJ_SITE, set.primary().site);
  const Pose bMm = siteInBody(m, primary);
  for (int k = 2; mj_name2id(&m, mjOBJ_SITE, setSiteName(k).c_str()) >= 0; ++k) {
    const std::string site = setSiteName(k), plate = site + "_plate";
    const int sid = requireId(m, mjOBJ_SITE, site);
    if (m.site_bodyid[sid] != m.site_bodyid[primary])
      throw ModelError("hand marker site '" + site + "' is not on the body of '" + set.primary().site + "'");
    const int id = textureMarkerId(m, plate);
    if (id < 0) throw ModelError("hand marker plate '" + plate + "' shows no ArUco marker");
    if (set.find(id) >= 0 || id == kObjectMarkerId)
      throw ModelError("hand marker plate '" + plate + "' shows marker " + std::to_string(id) + ", already used");
    set.members.push_back({MarkerSpec{id, site, plate, markerSideFromModel(m, plate)}, bMm.inverse() * siteInBody(m, sid)});
  }
  return set;
}

std::vector<int> extraHandPlates(const mjModel& m) {
  std::vector<int> plates;
  for (int k = 2; mj_name2id(&m, mjOBJ_SITE, setSiteName(k).c_str()) >= 0; ++k)
    plates.push_back(requireId(m, mjOBJ_GEOM, setSiteName(k) + "_plate"));
  return plates;
}

void showHandMarkerSet(mjModel& m) {
  const int primary = requireId(m, mjOBJ_GEOM, handMarkerSpec(m).plate_geom);
  for (int g : extraHandPlates(m)) m.geom_group[g] = m.geom_group[primary];
}

}  // namespace reemvs
