#pragma once
// The markers as plain values: their ArUco ids, their black squares' sides
// and, for the hand's set, each member's pose in the hand-marker frame {m}.
// What a detector is told (detector.hpp); marker_layout.hpp reads them from
// the model and makes the plates' textures.
#include <string>
#include <vector>

#include "reemvs/core/enum_names.hpp"
#include "reemvs/core/pose.hpp"

namespace reemvs {

inline constexpr int kHandMarkerId = 582;
inline constexpr int kObjectMarkerId = 26;
// The hand marker set's further markers (models/reem_upper_body.xml), for the
// texture generator; the detector reads them from the model's textures.
inline constexpr int kHandSetMarkerIds[] = {300, 700};
// Markers of other ids from the same dictionary, for the scene's distractors
// (scenario key distractors[].marker_id; models/scene_pregrasp.xml): what a
// detector must ignore.
inline constexpr int kDistractorMarkerIds[] = {100, 213, 444};
// An id the scene's own markers use (the object's, the hand plate's, the hand set's).
constexpr bool isSceneMarkerId(int id) {
  if (id == kObjectMarkerId || id == kHandMarkerId) return true;
  for (int k : kHandSetMarkerIds)
    if (k == id) return true;
  return false;
}

// A marker as the model places it: its site (the ArUco frame) and its plate geom.
struct MarkerSpec {
  int id = -1;
  std::string site;        // e.g. "hand_marker"
  std::string plate_geom;  // e.g. "hand_marker_plate"
  double side = 0.0;       // m: black-square side, from the plate geom
};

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

// The incidence beyond which the built-in ArUco does not use a member of a
// hand marker set (the measurements behind both values are in
// aruco_perception.hpp): for a member as large as the primary plate, the
// scenario's perception.set_plate_gate_deg (kSetPlateGateDeg unless it says
// otherwise); for a smaller one (the dorsal marker), kSetMemberGateDeg.
inline constexpr double kSetPlateGateDeg = 70.0;
inline constexpr double kSetMemberGateDeg = 60.0;
// Member k's gate (deg); 90 (none) when the set is the single plate.
double memberGateDeg(const HandMarkerSet& set, size_t k, double plate_gate_deg = kSetPlateGateDeg);

}  // namespace reemvs
