#pragma once
// The ArUco markers of the scene, in one place: dictionary, ids, the layout of
// the textures (black square plus white quiet zone), and the marker side that
// the detector is told, derived from the plate geom in the MJCF so that the
// model and the detector cannot drift apart.
#include <mujoco/mujoco.h>

#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "reemvs/core/enum_names.hpp"
#include "reemvs/core/pose.hpp"
#include "reemvs/perception/markers.hpp"

namespace reemvs {

// The 2013 system's markers (aruco_ros double.launch): original ArUco dictionary.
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


// Side of the black square of a marker whose plate is box geom `plate_geom`:
// plate width (2 x half-size) times kBlackSquareShare.  Throws ModelError if the
// geom is missing, not a box, or not square.
double markerSideFromModel(const mjModel& m, const std::string& plate_geom);

MarkerSpec handMarkerSpec(const mjModel& m);
MarkerSpec objectMarkerSpec(const mjModel& m);

// The id the texture on a marker plate shows (ArUco run on the texture
// itself, flipped if MuJoCo maps it mirrored), or -1: what the camera will
// see, so that the model is the one description of the markers.
int textureMarkerId(const mjModel& m, const std::string& plate_geom);




// The hand's markers in the model.  The set: the primary plate (site
// hand_marker, geom hand_marker_plate) and every further site hand_marker_2,
// hand_marker_3, ... with its geom <site>_plate, on the same body; each id
// read from its texture, each side from its plate, each pose from its site.
// Throws ModelError if a member's texture shows no marker or a site is not on
// the primary's body.
HandMarkerSet handMarkers(const mjModel& m, HandMarkers which);

// The plates of the set beyond the primary (geom ids).  The model keeps
// them in a geom group the camera does not render (5; mjvOption shows 0-2)
// and the occlusion test ignores, so that plate mode sees the paper's hand;
// showHandMarkerSet moves them to the primary plate's group, in the model
// that is rendered (the world's copy), for set mode.
std::vector<int> extraHandPlates(const mjModel& m);
void showHandMarkerSet(mjModel& m);

}  // namespace reemvs
