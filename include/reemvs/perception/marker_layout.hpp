#pragma once
// The ArUco markers of the scene, in one place: dictionary, ids, the layout of
// the textures (black square plus white quiet zone), and the marker side that
// the detector is told, derived from the plate geom in the MJCF so that the
// model and the detector cannot drift apart.
#include <mujoco/mujoco.h>

#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <string>

namespace reemvs {

// The 2013 system's markers (aruco_ros double.launch): original ArUco dictionary.
inline constexpr int kHandMarkerId = 582;
inline constexpr int kObjectMarkerId = 26;
inline constexpr cv::aruco::PREDEFINED_DICTIONARY_NAME kMarkerDictionary = cv::aruco::DICT_ARUCO_ORIGINAL;

// Texture layout: the 5x5-bit marker with its 1-module black border is 7
// modules wide; one white module of quiet zone on each side makes 9.
inline constexpr int kMarkerModules = 7;
inline constexpr int kQuietZoneModules = 1;
inline constexpr int kPlateModules = kMarkerModules + 2 * kQuietZoneModules;
inline constexpr double kBlackSquareShare = static_cast<double>(kMarkerModules) / kPlateModules;
inline constexpr int kTexturePixelsPerModule = 32;

cv::Ptr<cv::aruco::Dictionary> markerDictionary();

// The texture image of marker `id`: 9 x 32 px square, grey, marker centred in its quiet zone.
cv::Mat makeMarkerTexture(int id);

// File name of a marker texture under models/markers/.
std::string markerTextureFile(int id);

// A marker as the model places it: its site (the ArUco frame) and its plate geom.
struct MarkerSpec {
  int id = -1;
  std::string site;        // e.g. "hand_marker"
  std::string plate_geom;  // e.g. "hand_marker_plate"
  double side = 0.0;       // m: black-square side, from the plate geom
};

// Side of the black square of a marker whose plate is box geom `plate_geom`:
// plate width (2 x half-size) times kBlackSquareShare.  Throws ModelError if the
// geom is missing, not a box, or not square.
double markerSideFromModel(const mjModel& m, const std::string& plate_geom);

MarkerSpec handMarkerSpec(const mjModel& m);
MarkerSpec objectMarkerSpec(const mjModel& m);

}  // namespace reemvs
