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

namespace reemvs {

// The 2013 system's markers (aruco_ros double.launch): original ArUco dictionary.
inline constexpr int kHandMarkerId = 582;
inline constexpr int kObjectMarkerId = 26;
// The hand marker set's further markers (models/reem_upper_body.xml), for the
// texture generator; the detector reads them from the model's textures.
inline constexpr int kHandSetMarkerIds[] = {300, 700};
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

// The id the texture on a marker plate shows (ArUco run on the texture
// itself, flipped if MuJoCo maps it mirrored), or -1: what the camera will
// see, so that the model is the one description of the markers.
int textureMarkerId(const mjModel& m, const std::string& plate_geom);

// Which markers the hand carries: the paper's single plate, or the set (the
// plate and the markers on the hand's other faces, so that the hand is seen
// from more than one side).  The scenario's perception.hand_markers.
enum class HandMarkers { Plate, Set };
inline constexpr EnumName<HandMarkers> kHandMarkersNames[] = {{HandMarkers::Plate, "plate"}, {HandMarkers::Set, "set"}};
constexpr const auto& enumNames(HandMarkers) { return kHandMarkersNames; }

// One marker of the hand, with its pose in the primary marker's frame {m}.
struct HandMarker {
  MarkerSpec spec;
  Pose mMx = Pose::Identity();
};

// The hand's markers; the first is the primary (the paper's plate, whose
// frame {m} the hand task servoes).  From a MarkerSpec: that plate alone.
struct HandMarkerSet {
  HandMarkerSet(const MarkerSpec& plate) : members{{plate, Pose::Identity()}} {}  // NOLINT: the single plate
  explicit HandMarkerSet(std::vector<HandMarker> all) : members(std::move(all)) {}
  const MarkerSpec& primary() const { return members.front().spec; }
  // Index of the member with ArUco id `id`, or -1.
  int find(int id) const;
  std::vector<HandMarker> members;
};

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
