#pragma once
// Ideal perception calibrated against ArUco on a scene (`reemvs calibrate-ideal`):
// the states of recorded runs (each run's trace.csv and scenario.resolved.yaml)
// are rendered again from the head camera, every `period_s` of the trace
// (each distinct state once: kDistinctStateRad), and
// for each marker that ideal perception's rules pass (in the image, within
// the rig's incidence and size limits, not occluded) ArUco is asked whether it
// finds it.  The rates, per marker and per degree of the view's angle, show
// where a scene makes ArUco miss what the rig would find (the hand plate
// against the palm behind it, its shading); the bins where ArUco finds the
// marker in fewer than half the states become MissedBands, the scenario key
// perception.ideal.missed_bands, the same "detection rate below 0.5" by
// which the rig's limits were chosen.  The angle is counted three ways
// (ViewAngle: the incidence, and its parts along the marker's x and y axes);
// each marker's bands are those of the way whose bands agree with ArUco on
// the most states (ties: the incidence).  Measured on the robustness
// campaign's states: the hand plate's loss follows its slant along its y axis
// (found below 39 deg, lost from 40.5 deg whatever the slant along x), not
// the incidence (lost anywhere from 54 to 61 deg).
//
// The camera is rendered as the scenario renders it, without the camera
// effects (noise, lens, blur: camera.*): those change ArUco, not the scene,
// and campaigns that vary them measure with ArUco itself.
#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <iterator>
#include <vector>

#include "reemvs/core/pose.hpp"
#include "reemvs/perception/ideal_perception.hpp"

namespace reemvs {

struct DetectionCount {
  int seen = 0, total = 0;  // states ArUco found the marker in, of those the rules pass
};

struct IdealCalibration {
  static constexpr int kBins = 90;  // 1 deg of incidence each, 0..90 deg
  // A bin becomes part of a missed band when ArUco's detection rate in it is
  // below this, the rate at which the rig's limits were set (ideal_perception.hpp) ...
  static constexpr double kMissedBelowRate = 0.5;
  // ... over at least this many states (fewer say little about a rate).
  static constexpr int kMinStates = 10;
  // Where ArUco decides (perception.ideal.aruco_bands): the bins, of the same
  // angle, where it misses more than one state in twenty that the rules pass,
  // the edges of a missed band included (its rate there lies between the two).
  static constexpr double kArucoDecidesBelowRate = 0.95;

  // A state counts once: a row whose joints have all moved less than this
  // since the last state rendered is the same view (2 mrad moves the hand
  // 1-2 mm, a pixel or two, at the head camera's 0.4-1 m), so a run that
  // stands still for seconds does not outweigh the runs that move.
  static constexpr double kDistinctStateRad = 0.002;

  static constexpr ViewAngle kAngles[] = {ViewAngle::Incidence, ViewAngle::AlongX, ViewAngle::AlongY};
  using Counts = std::array<std::vector<DetectionCount>, std::size(kAngles)>;  // kBins counts per angle
  std::map<int, Counts> by_marker;  // ArUco id -> counts
  int runs = 0, states = 0;

  // A state the rules pass, marker `marker` at cMx (optical frame), found or not.
  void add(int marker, const Pose& cMx, bool seen);
  // Adjacent bins of one angle with a rate below kMissedBelowRate (and
  // kMinStates states), merged into bands.
  std::vector<MissedBand> bandsOf(int marker, ViewAngle a, double below_rate = kMissedBelowRate) const;
  // The states those bands and ArUco agree on (in a band and missed, or out of every band and found).
  int agreement(int marker, ViewAngle a) const;
  // Each marker's bands by the angle that agrees most.
  std::vector<MissedBand> missedBands() const;
  // Each marker's bins below kArucoDecidesBelowRate, by that same angle.
  std::vector<MissedBand> arucoBands() const;
  // Counts, rates and bands, with the scenario snippet that applies the bands.
  nlohmann::json toJson() const;
};

// The recorded runs under each of `dirs`: every directory holding both
// trace.csv and scenario.resolved.yaml (a `reemvs run` output or a campaign's
// runs/<id>/out), sorted.  Throws InputError when none is found.
std::vector<std::filesystem::path> findRecordedRuns(const std::vector<std::filesystem::path>& dirs);

// Render the runs' states every period_s and count ArUco's detections (see
// above), each run in its own scene (its model, compiled once per file; its
// lighting and camera mounting: trueWorldModel).  Throws InputError (file,
// column, line) for a malformed trace or scenario.
IdealCalibration calibrateIdeal(const std::vector<std::filesystem::path>& runs, double period_s);

}  // namespace reemvs
