#pragma once
// Marker tracking over time: what the controllers act on when an image does
// not show a marker.  The last fresh estimate of a marker is held for the hold
// time (2013: 1 s), then the marker is reported lost; it is fresh again as
// soon as an image shows it.  Between images (a control rate above the
// camera's) the tracked estimate is held the same way.
#include "reemvs/perception/observation.hpp"

namespace reemvs {

class MarkerTrack {
 public:
  explicit MarkerTrack(double hold_time_s) : hold_(hold_time_s) {}

  // The observation to act on at `now`, given this cycle's observation of the
  // marker (detected or not; an undetected default when no new image came):
  // that observation if detected (Fresh); else the last fresh one, marked
  // Held while it is at most the hold time old, Lost after (or before any).
  MarkerObservation update(const MarkerObservation& ob, double now);
  bool everSeen() const { return ever_; }

 private:
  double hold_;
  MarkerObservation last_;
  bool ever_ = false;
};

// Both markers.
class MarkerTracker {
 public:
  explicit MarkerTracker(double hold_time_s) : hand_(hold_time_s), object_(hold_time_s) {}
  // `fresh`: the observations of an image that arrived for this cycle, or null.
  Observations update(const Observations* fresh, double now);

 private:
  MarkerTrack hand_, object_;
};

}  // namespace reemvs
